// libjulia4d_av.so: the soundtrack encoder (io/av_soundtrack.h).
#include "io/av_soundtrack.h"

#include <algorithm>
#include <cmath>
#include <vector>

extern "C" {
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
}

#include "io/av_raii.h"

namespace j4d::detail {

namespace {

constexpr int RATE = 48000;

}  // namespace

struct SoundtrackEncoder::Impl {
    AVFormatContext* out = nullptr;
    std::string file;
    AudioInput in;
    AvCodecPtr enc;
    AVStream* stream = nullptr;
    SwrPtr swr;
    FifoPtr fifo;
    AvFramePtr decoded{av_frame_alloc()};
    AvFramePtr frame{av_frame_alloc()};
    AvPacketPtr packet{av_packet_alloc()};
    int64_t toSkip = 0;  // resampled samples before the video's first frame
    int64_t sent = 0;    // samples given to the encoder
    bool sourceDone = false;
    bool flushedSwr = false;

    explicit Impl(const std::string& path) : file(path), in(path) {}

    /// Resampled samples into the fifo until it holds `need` (or the source ends).
    void fill(int need) {
        while (av_audio_fifo_size(fifo.get()) < need && !sourceDone) {
            uint8_t** outData = nullptr;
            int inCount = 0;
            const uint8_t** inData = nullptr;
            if (in.next(decoded.get(), file)) {
                inCount = decoded->nb_samples;
                inData = const_cast<const uint8_t**>(decoded->extended_data);
            } else if (!flushedSwr) {
                flushedSwr = true;  // drain what the resampler holds
            } else {
                sourceDone = true;
                break;
            }
            int cap = swr_get_out_samples(swr.get(), inCount) + 32;
            checkAudioAv(av_samples_alloc_array_and_samples(&outData, nullptr, enc->ch_layout.nb_channels, cap,
                                                                    enc->sample_fmt, 0),
                                 "allocating audio samples");
            int got = swr_convert(swr.get(), outData, cap, inData, inCount);
            if (inCount) av_frame_unref(decoded.get());
            if (got < 0) {
                av_freep(&outData[0]);
                av_freep(&outData);
                checkAudioAv(got, "resampling " + file);
            }
            int keepFrom = int(std::min<int64_t>(toSkip, got));
            toSkip -= keepFrom;
            if (got > keepFrom) {
                // Skipping the start: shift each plane's (or the packed buffer's) pointer.
                int bytes = av_get_bytes_per_sample(enc->sample_fmt);
                bool planar = av_sample_fmt_is_planar(enc->sample_fmt);
                int chans = enc->ch_layout.nb_channels;
                std::vector<void*> planes(size_t(planar ? chans : 1));
                for (size_t p = 0; p < planes.size(); ++p)
                    planes[p] = outData[p] + size_t(keepFrom) * bytes * (planar ? 1 : chans);
                int r = av_audio_fifo_write(fifo.get(), planes.data(), got - keepFrom);
                if (r < 0) {
                    av_freep(&outData[0]);
                    av_freep(&outData);
                    checkAudioAv(r, "buffering audio");
                }
            }
            av_freep(&outData[0]);
            av_freep(&outData);
            if (inCount == 0 && got == 0) sourceDone = true;
        }
    }

    void drain() {
        for (;;) {
            int r = avcodec_receive_packet(enc.get(), packet.get());
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
            checkAudioAv(r, "encoding the soundtrack");
            av_packet_rescale_ts(packet.get(), enc->time_base, stream->time_base);
            packet->stream_index = stream->index;
            checkAudioAv(av_interleaved_write_frame(out, packet.get()), "writing the soundtrack");
        }
    }

    /// Sends one frame of n samples from the fifo, padded with silence where the source ended.
    void send(int n) {
        fill(n);
        frame->nb_samples = n;
        frame->format = enc->sample_fmt;
        frame->sample_rate = RATE;
        checkAudioAv(av_channel_layout_copy(&frame->ch_layout, &enc->ch_layout), "audio layout");
        checkAudioAv(av_frame_get_buffer(frame.get(), 0), "allocating an audio frame");
        int have = std::min(n, av_audio_fifo_size(fifo.get()));
        av_samples_set_silence(frame->extended_data, 0, n, enc->ch_layout.nb_channels, enc->sample_fmt);
        if (have > 0)
            checkAudioAv(av_audio_fifo_read(fifo.get(), reinterpret_cast<void**>(frame->extended_data), have),
                                 "reading buffered audio");
        frame->pts = sent;
        sent += n;
        checkAudioAv(avcodec_send_frame(enc.get(), frame.get()), "encoding the soundtrack");
        av_frame_unref(frame.get());
        drain();
    }

    int frameSize() const { return enc->frame_size > 0 ? enc->frame_size : 1024; }
};

SoundtrackEncoder::SoundtrackEncoder(AVFormatContext* out, const std::string& ext, const SoundtrackOptions& o)
    : m(std::make_unique<Impl>(o.file)) {
    m->out = out;
    if (m->in.stream < 0) throw RuntimeError(o.file + " has no audio stream");
    std::string problem = soundtrackCodecProblem(ext, o.codec);
    if (!problem.empty()) throw RuntimeError(problem);
    std::string name = soundtrackCodec(ext, o.codec);
    const AVCodec* codec = nullptr;
    for (const auto& e : soundtrackEncoders(name))
        if (!codec) codec = avcodec_find_encoder_by_name(e.c_str());
    if (!codec) throw RuntimeError("this FFmpeg has no encoder for audio codec " + name);

    m->enc.reset(avcodec_alloc_context3(codec));
    AVCodecContext* c = m->enc.get();
    c->sample_rate = RATE;
    av_channel_layout_default(&c->ch_layout, 2);
    c->sample_fmt = codec->sample_fmts ? codec->sample_fmts[0] : AV_SAMPLE_FMT_FLTP;
    if (codec->sample_fmts)
        for (const AVSampleFormat* f = codec->sample_fmts; *f != AV_SAMPLE_FMT_NONE; ++f)
            if (*f == AV_SAMPLE_FMT_FLTP || *f == AV_SAMPLE_FMT_FLT) {
                c->sample_fmt = *f;
                break;
            }
    c->time_base = {1, RATE};
    if (name == "aac") c->bit_rate = 192000;
    if (name == "opus" || name == "vorbis") c->bit_rate = 128000;
    if (codec->capabilities & AV_CODEC_CAP_EXPERIMENTAL) c->strict_std_compliance = FF_COMPLIANCE_EXPERIMENTAL;
    if (out->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    checkAudioAv(avcodec_open2(c, codec, nullptr), std::string("opening audio encoder ") + codec->name);

    m->stream = avformat_new_stream(out, nullptr);
    if (!m->stream) throw RuntimeError("cannot add an audio stream");
    checkAudioAv(avcodec_parameters_from_context(m->stream->codecpar, c), "copying audio codec parameters");
    m->stream->time_base = c->time_base;

    SwrContext* s = nullptr;
    AVCodecContext* d = m->in.dec.get();
    // A file that gives only a channel count (some WAVs) gets the usual layout for it.
    AVChannelLayout inLayout{};
    if (d->ch_layout.order == AV_CHANNEL_ORDER_UNSPEC)
        av_channel_layout_default(&inLayout, d->ch_layout.nb_channels);
    else
        checkAudioAv(av_channel_layout_copy(&inLayout, &d->ch_layout), "audio layout");
    int r = swr_alloc_set_opts2(&s, &c->ch_layout, c->sample_fmt, RATE, &inLayout, d->sample_fmt, d->sample_rate, 0,
                                nullptr);
    av_channel_layout_uninit(&inLayout);
    checkAudioAv(r, "setting up the audio resampler");
    m->swr.reset(s);
    checkAudioAv(swr_init(m->swr.get()), "setting up the audio resampler");
    m->fifo.reset(av_audio_fifo_alloc(c->sample_fmt, c->ch_layout.nb_channels, m->frameSize() * 2));
    if (!m->fifo) throw RuntimeError("cannot allocate an audio buffer");
    m->toSkip = std::max<int64_t>(0, std::llround(o.start * RATE));
}

SoundtrackEncoder::~SoundtrackEncoder() = default;

void SoundtrackEncoder::encodeUntil(double seconds) {
    const int64_t target = std::llround(seconds * RATE);
    const int n = m->frameSize();
    while (m->sent + n <= target) m->send(n);
}

void SoundtrackEncoder::finish(double seconds) {
    const int64_t target = std::llround(seconds * RATE);
    const int n = m->frameSize();
    while (m->sent + n <= target) m->send(n);
    if (target > m->sent) m->send(int(target - m->sent));
    checkAudioAv(avcodec_send_frame(m->enc.get(), nullptr), "flushing the soundtrack encoder");
    m->drain();
}

}  // namespace j4d::detail
