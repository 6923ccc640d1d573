// libjulia4d_av.so: decoding sound files (io/audio_decode.h).
#include "io/av_impl.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "core/input_file.h"
#include "core/interrupt.h"
#include "io/av_raii.h"

namespace j4d {

namespace detail {

AudioInput::AudioInput(const std::string& path) {
    // Opened as every input is (never a protocol such as http: or pipe:, never a FIFO).
    int err = 0;
    fmt = openAvInput(path, "a sound file", MAX_AUDIO_BYTES, err);
    checkAudioAv(err, "opening " + path);
    checkAudioAv(avformat_find_stream_info(fmt.get(), nullptr), "reading stream info of " + path);
    const AVCodec* codec = nullptr;
    stream = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_AUDIO, -1, -1, &codec, 0);
    if (stream < 0) {
        if (stream == AVERROR_STREAM_NOT_FOUND) return;
        checkAudioAv(stream, "finding an audio stream in " + path);
    }
    if (!codec) throw RuntimeError(path + ": no decoder for its audio codec");
    dec.reset(avcodec_alloc_context3(codec));
    checkAudioAv(avcodec_parameters_to_context(dec.get(), fmt->streams[stream]->codecpar), "reading " + path);
    dec->pkt_timebase = fmt->streams[stream]->time_base;
    checkAudioAv(avcodec_open2(dec.get(), codec, nullptr), "opening the audio decoder for " + path);
}

bool AudioInput::next(AVFrame* frame, const std::string& path) {
    for (;;) {
        checkInterrupt();
        int r = avcodec_receive_frame(dec.get(), frame);
        if (r == 0) return true;
        if (r == AVERROR_EOF) return false;
        if (r != AVERROR(EAGAIN)) checkAudioAv(r, "decoding " + path);
        if (m_flushed) return false;
        r = av_read_frame(fmt.get(), m_packet.get());
        if (r == AVERROR_EOF) {
            avcodec_send_packet(dec.get(), nullptr);
            m_flushed = true;
            continue;
        }
        checkAudioAv(r, "reading " + path);
        if (m_packet->stream_index == stream) {
            int s = avcodec_send_packet(dec.get(), m_packet.get());
            // A damaged packet is skipped, as players do; a broken file still fails below.
            if (s < 0 && s != AVERROR_INVALIDDATA) checkAudioAv(s, "decoding " + path);
        }
        av_packet_unref(m_packet.get());
    }
}

}  // namespace detail

namespace {

/// Sample i of channel c of a decoded frame, as a double in about [-1, 1].
double sampleAt(const AVFrame* f, int c, int i) {
    const int channels = f->ch_layout.nb_channels;
    const AVSampleFormat fmt = AVSampleFormat(f->format);
    const bool planar = av_sample_fmt_is_planar(fmt);
    const int bytes = av_get_bytes_per_sample(fmt);
    const uint8_t* p =
        planar ? f->extended_data[c] + size_t(i) * bytes : f->extended_data[0] + (size_t(i) * channels + c) * bytes;
    switch (av_get_packed_sample_fmt(fmt)) {
        case AV_SAMPLE_FMT_U8:
            return (double(*p) - 128.0) / 128.0;
        case AV_SAMPLE_FMT_S16:
            return double(*reinterpret_cast<const int16_t*>(p)) / 32768.0;
        case AV_SAMPLE_FMT_S32:
            return double(*reinterpret_cast<const int32_t*>(p)) / 2147483648.0;
        case AV_SAMPLE_FMT_S64:
            return double(*reinterpret_cast<const int64_t*>(p)) / 9223372036854775808.0;
        case AV_SAMPLE_FMT_FLT:
            return double(*reinterpret_cast<const float*>(p));
        case AV_SAMPLE_FMT_DBL:
            return *reinterpret_cast<const double*>(p);
        default:
            throw RuntimeError(std::string("unsupported audio sample format ") + av_get_sample_fmt_name(fmt));
    }
}

}  // namespace

AudioClip detail::avDecodeAudioMono(const std::string& path) {
    detail::AudioInput in(path);
    if (in.stream < 0) throw RuntimeError(path + " has no audio stream");
    AudioClip clip;
    clip.rate = in.dec->sample_rate;
    const AVStream* st = in.fmt->streams[in.stream];
    // The header's duration is a hint only (the decoded count decides), and a damaged or hostile
    // one may claim hours: the reservation is also held to 64 samples a byte of the file (more
    // than any codec here gives), so a 304-byte FLAC claiming 12 days no longer reserves 2 GB
    // (fuzz_audio found it: 12 s an input under ASan).
    std::error_code ec;
    const double bytes = double(std::filesystem::file_size(path, ec));
    if (st->duration > 0 && clip.rate > 0 && !ec)
        clip.samples.reserve(size_t(std::min({double(st->duration) * av_q2d(st->time_base) * clip.rate + 4096,
                                              48000.0 * 3600 * 3, 64 * bytes + 4096})));
    detail::AvFramePtr frame(av_frame_alloc());
    // Bounded: an hour at 192 kHz is 2.8 GB of floats; refuse more than 3 hours of samples at 48 kHz.
    const size_t limit = size_t(48000) * 3600 * 3;
    while (in.next(frame.get(), path)) {
        const int ch = frame->ch_layout.nb_channels;
        if (ch <= 0) throw RuntimeError(path + ": audio without channels");
        if (frame->sample_rate != clip.rate) throw RuntimeError(path + ": the sample rate changes mid-stream");
        for (int i = 0; i < frame->nb_samples; ++i) {
            double s = 0;
            for (int c = 0; c < ch; ++c) s += sampleAt(frame.get(), c, i);
            clip.samples.push_back(float(s / ch));
        }
        if (clip.samples.size() > limit) throw RuntimeError(path + ": longer than 3 hours; too long for a soundtrack");
        av_frame_unref(frame.get());
    }
    if (clip.rate <= 0) throw RuntimeError(path + ": no sample rate");
    return clip;
}

AudioStreamInfo detail::avProbeAudio(const std::string& path) {
    detail::AudioInput in(path);
    AudioStreamInfo info;
    if (in.stream < 0) return info;
    info.present = true;
    info.codec = in.dec->codec->name;
    info.rate = in.dec->sample_rate;
    info.channels = in.dec->ch_layout.nb_channels;
    const AVRational tb = in.fmt->streams[in.stream]->time_base;
    detail::AvFramePtr frame(av_frame_alloc());
    bool first = true;
    while (in.next(frame.get(), path)) {
        if (first) {
            int64_t ts = frame->best_effort_timestamp;
            info.firstSampleTime = ts == AV_NOPTS_VALUE ? 0.0 : double(ts) * av_q2d(tb);
            first = false;
        }
        info.samples += frame->nb_samples;
        av_frame_unref(frame.get());
    }
    return info;
}

}  // namespace j4d
