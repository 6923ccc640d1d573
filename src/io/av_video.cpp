// libjulia4d_av.so: video encoding and decoding (io/video.h). Over 500 lines because the encoder
// and the reader share this file's codec and pixel-format helpers, which stay private to it.
#include "io/av_impl.h"

#include <algorithm>
#include <filesystem>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include "core/error.h"
#include "io/av_dither.h"
#include "core/interrupt.h"
#include "io/av_raii.h"
#include "io/av_soundtrack.h"
#include "io/image_io.h"
#include "io/temp_file.h"

namespace j4d {

namespace {

namespace fs = std::filesystem;

// RAII for the libav objects (io/av_raii.h).
using FormatPtr = detail::AvOutputPtr;
using InputPtr = detail::AvInputPtr;
using CodecPtr = detail::AvCodecPtr;
using FramePtr = detail::AvFramePtr;
using PacketPtr = detail::AvPacketPtr;
using SwsPtr = detail::SwsPtr;

std::string avError(int err) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
    av_strerror(err, buf, sizeof buf);
    return buf;
}

/// Every libav call goes through here: a negative return becomes a one-line RuntimeError.
int checkAv(int ret, const std::string& what) {
    if (ret < 0) throw RuntimeError(what + ": " + avError(ret));
    return ret;
}

std::string extOf(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

struct CodecChoice {
    std::string user;     // the name the user gave (or the default)
    std::string encoder;  // libavcodec encoder name
};

// --quality web, the default: 8-bit H.264 4:2:0 that keeps the dark background gradient.
// Measured on a 30-frame 1280x720 orbit of the defaults (scripts/measure-banding.py, docs/video.md).
// aq-mode 3 (variance AQ biased to dark blocks) at strength 1.75 lowers the quantiser where the
// background is flat and dark, so the dither is coded rather than smoothed away; CRF 16 (not 18)
// gives the set back what the stronger AQ takes from its textured blocks (the set's luma PSNR:
// 44.5 dB, 44.4 before; 43.8 at CRF 17), for 2.3 times the bits.
constexpr const char* WEB_X264 = "aq-mode=3:aq-strength=1.75";
// With the default preset (faster), subpixel refinement 2 rather than faster's 4: a fifth less of
// x264's CPU for 0.2 dB of the set's luma PSNR and 1.5% fewer bits, the background's figures the
// same (docs/video.md, "Cost"). A --preset of the user's keeps its own.
constexpr const char* WEB_X264_DEFAULT_PRESET = "aq-mode=3:aq-strength=1.75:subme=2";
constexpr int WEB_X264_CRF = 16;
constexpr double WEB_DITHER_LUMA = 1.5, WEB_DITHER_CHROMA = 1.5;  // code values (io/av_dither.h)

bool isMaster(const VideoOptions& o) {
    return o.quality == "master";
}

CodecChoice chooseCodec(const std::string& ext, const std::string& requested, bool master) {
    std::string c = requested;
    // --quality master: the container's 10-bit choice for editing and archiving (H.265 Main10
    // where web gets H.264).
    if (c.empty()) c = ext == ".webm" ? "vp9" : ext == ".mov" ? "prores" : master ? "h265" : "h264";
    static const std::vector<std::pair<std::string, std::string>> table = {
        {"h264", "libx264"},     {"x264", "libx264"},   {"h265", "libx265"},   {"hevc", "libx265"},
        {"x265", "libx265"},     {"vp9", "libvpx-vp9"}, {"av1", "libaom-av1"}, {"svtav1", "libsvtav1"},
        {"prores", "prores_ks"}, {"ffv1", "ffv1"}};
    std::string encoder;
    for (const auto& [name, enc] : table)
        if (name == c || enc == c) encoder = enc;
    if (encoder.empty()) throw RuntimeError("unknown --codec \"" + c + "\": use h264, h265, vp9, av1, prores or ffv1");
    // Containers and the codecs they carry.
    auto allowed = [&](std::initializer_list<const char*> encs) {
        for (const char* e : encs)
            if (encoder == e) return true;
        return false;
    };
    bool ok = ext == ".mkv" ||
              (ext == ".mp4" && allowed({"libx264", "libx265", "libaom-av1", "libsvtav1", "libvpx-vp9"})) ||
              (ext == ".webm" && allowed({"libvpx-vp9", "libaom-av1", "libsvtav1"})) ||
              (ext == ".mov" && allowed({"prores_ks", "libx264", "libx265"}));
    if (!ok)
        throw RuntimeError("codec " + c + " cannot go into a " + ext +
                           " file: use .mkv, or h264/h265 in .mp4, vp9/av1 in .webm, prores in .mov");
    return {c, encoder};
}

bool subsampled(AVPixelFormat f) {
    const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(f);
    return d && (d->log2_chroma_w > 0 || d->log2_chroma_h > 0);
}
bool isRgbFormat(AVPixelFormat f) {
    const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(f);
    return d && (d->flags & AV_PIX_FMT_FLAG_RGB);
}
int bitDepth(AVPixelFormat f) {
    const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(f);
    return d ? d->comp[0].depth : 0;
}

/// True for the 8-bit planar Y, Cb, Cr formats (yuv420p, yuv422p, yuv444p, ...) that av_dither
/// converts to itself; the others go through libswscale.
bool ditheredYuv(AVPixelFormat f) {
    const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(f);
    if (!d || isRgbFormat(f) || d->nb_components != 3 || d->comp[0].depth != 8 || !(d->flags & AV_PIX_FMT_FLAG_PLANAR))
        return false;
    for (int i = 0; i < 3; ++i)
        if (d->comp[i].plane != i || d->comp[i].step != 1) return false;
    return d->log2_chroma_w <= 1 && d->log2_chroma_h <= 1;
}

/// The pixel format frames are encoded in: `requested` (--pix-fmt), or the codec's usual one
/// when it is empty. AV_PIX_FMT_NONE, with the reason in `why`, when the codec cannot take it.
AVPixelFormat encodingPixFmt(const AVCodec* codec, const CodecChoice& choice, const std::string& requested,
                             bool master, std::string& why) {
    std::string name = requested;
    if (name.empty() && master)  // ProRes 4444, 16-bit RGB for FFV1, else 10-bit 4:2:0
        name = choice.encoder == "prores_ks" ? "yuv444p10le" : choice.encoder == "ffv1" ? "gbrp16le" : "yuv420p10le";
    if (name.empty())
        name = choice.encoder == "prores_ks" ? "yuv422p10le" : choice.encoder == "ffv1" ? "bgr0" : "yuv420p";
    const AVPixelFormat pix = av_get_pix_fmt(name.c_str());
    if (pix == AV_PIX_FMT_NONE) {
        why = "unknown pixel format \"" + name + "\"";
        return pix;
    }
    if (!codec->pix_fmts) return pix;
    std::string list;
    for (const AVPixelFormat* p = codec->pix_fmts; *p != AV_PIX_FMT_NONE; ++p) {
        if (*p == pix) return pix;
        if (list.size() < 200) list += std::string(list.empty() ? "" : " ") + av_get_pix_fmt_name(*p);
    }
    why = "codec " + choice.user + " does not take " + name + " (it takes: " + list + ")";
    return AV_PIX_FMT_NONE;
}

}  // namespace

VideoOptionProblem detail::avCheckVideoOptions(const std::string& path, const VideoOptions& o) {
    if (!isVideoPath(path))
        return {"--output", "unknown video extension in \"" + path + "\" (" + videoExtensionList() + ")"};
    if (!o.quality.empty() && o.quality != "web" && !isMaster(o))
        return {"--quality", "\"" + o.quality +
                                 "\" is not a quality: web (8-bit H.264 that plays everywhere, the default) or master "
                                 "(10-bit or lossless, for editing and archiving)"};
    CodecChoice choice;
    try {
        choice = chooseCodec(extOf(path), o.codec, isMaster(o));
    } catch (const RuntimeError& e) {
        return {"--codec", e.what()};
    }
    const AVCodec* codec = avcodec_find_encoder_by_name(choice.encoder.c_str());
    if (!codec)
        return {"--codec", "this FFmpeg has no " + choice.encoder + " encoder for " + choice.user +
                               "; choose another (h264, vp9, ffv1 ...)"};
    std::string why;
    const AVPixelFormat pix = encodingPixFmt(codec, choice, o.pixFmt, isMaster(o), why);
    if (pix == AV_PIX_FMT_NONE) return {"--pix-fmt", why};
    if (isMaster(o) && bitDepth(pix) < 10)
        return {"--quality", "master is 10 bits or more, and --pix-fmt " + o.pixFmt + " has " +
                                 std::to_string(bitDepth(pix))};
    bool x26x = choice.encoder == "libx264" || choice.encoder == "libx265";
    bool crfCodec =
        x26x || choice.encoder == "libvpx-vp9" || choice.encoder == "libaom-av1" || choice.encoder == "libsvtav1";
    if (o.crf >= 0) {
        int maxCrf = x26x ? 51 : 63;
        if (!crfCodec) return {"--crf", "does not apply to codec " + choice.user + " (use --bitrate, or none)"};
        if (o.crf > maxCrf)
            return {"--crf", std::to_string(o.crf) + " is out of range for " + choice.user + " (0-" +
                                 std::to_string(maxCrf) + ")"};
    }
    if (o.crf < -1) return {"--crf", std::to_string(o.crf) + " is out of range"};
    if (o.bitrate < 0) return {"--bitrate", "must be positive"};
    if (!o.preset.empty()) {
        if (x26x) {
            static const char* presets[] = {"ultrafast", "superfast", "veryfast", "faster",   "fast",
                                            "medium",    "slow",      "slower",   "veryslow", "placebo"};
            bool known = false;
            for (const char* p : presets) known |= o.preset == p;
            if (!known)
                return {"--preset", "\"" + o.preset +
                                        "\" is not an x264/x265 preset (ultrafast superfast veryfast faster fast "
                                        "medium slow slower veryslow placebo)"};
        } else if (choice.encoder == "libvpx-vp9" || choice.encoder == "libaom-av1") {
            bool number = o.preset.size() <= 2 && o.preset.find_first_not_of("-0123456789") == std::string::npos &&
                          o.preset != "-" && std::abs(std::stoi(o.preset)) <= 8;
            if (!number) return {"--preset", "for " + choice.user + " it is the cpu-used speed, a number -8..8"};
        } else {
            return {"--preset", "does not apply to codec " + choice.user};
        }
    }
    if (!(o.fps > 0) || o.fps > 1000) return {"--fps", "must be above 0 and at most 1000"};
    return {};
}

namespace {

struct Impl {
    std::string path, tmp;
    int width = 0, height = 0;  // input frame size
    int encW = 0, encH = 0;     // encoded (padded) size
    FormatPtr fmt;
    CodecPtr enc;
    AVStream* stream = nullptr;
    FramePtr frame;
    PacketPtr packet;
    SwsPtr sws;
    // YUV formats take 16-bit RGB (8-bit input is widened); 8-bit YUV is converted and dithered
    // by av_dither, the rest by libswscale. 8-bit RGB (FFV1's bgr0) takes the dithered bytes as
    // they are, so frames round-trip exactly.
    bool deepInput = false;
    std::unique_ptr<detail::YuvDither> dither;
    std::vector<uint8_t> padded;
    std::vector<uint16_t> padded16, widened;
    int64_t count = 0;
    bool finished = false;
    std::string codecUser;
    std::unique_ptr<ScopedTemporary> registered;
    double fps = 30;
    std::unique_ptr<detail::SoundtrackEncoder> audio;  // after fmt: destroyed before it

    void send() {
        frame->pts = count++;
        checkAv(avcodec_send_frame(enc.get(), frame.get()), "encoding with " + codecUser);
        drain();
        if (audio) audio->encodeUntil(double(count) / fps);
    }

    void drain() {
        for (;;) {
            int r = avcodec_receive_packet(enc.get(), packet.get());
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
            checkAv(r, "encoding with " + codecUser);
            av_packet_rescale_ts(packet.get(), enc->time_base, stream->time_base);
            packet->stream_index = stream->index;
            checkAv(av_interleaved_write_frame(fmt.get(), packet.get()), "writing " + tmp);
        }
    }
};

/// The VideoWriter of io/video.h, behind the VideoEncoder interface.
class Encoder final : public VideoEncoder {
  public:
    Encoder(const std::string& path, int width, int height, const VideoOptions& o);
    ~Encoder() override;
    void write(const uint8_t* rgb) override;
    void write16(const uint16_t* rgb) override;
    bool takesDeepFrames() const override;
    void finish() override;
    int64_t framesWritten() const override;
    int encodedWidth() const override;
    int encodedHeight() const override;
    std::string codecName() const override;

  private:
    std::unique_ptr<Impl> m;
};

}  // namespace

Encoder::Encoder(const std::string& path, int width, int height, const VideoOptions& o)
    : m(std::make_unique<Impl>()) {
    // libav's own chatter (x264's statistics) goes through julia4d's logger (io/av_module.cpp):
    // shown only with --verbose; errors reach the user through checkAv.
    m->path = path;
    m->tmp = tempSibling(path);
    m->registered = std::make_unique<ScopedTemporary>(m->tmp);
    m->width = width;
    m->height = height;
    std::string ext = extOf(path);
    if (!isVideoPath(path)) throw RuntimeError(path + ": unknown video extension (use .mp4, .mkv, .webm or .mov)");
    CodecChoice choice = chooseCodec(ext, o.codec, isMaster(o));
    m->codecUser = choice.user;

    const AVCodec* codec = avcodec_find_encoder_by_name(choice.encoder.c_str());
    if (!codec)
        throw RuntimeError("this FFmpeg has no " + choice.encoder + " encoder for --codec " + choice.user +
                           "; choose another --codec (h264, vp9, ffv1 ...)");

    std::string why;
    const AVPixelFormat pix = encodingPixFmt(codec, choice, o.pixFmt, isMaster(o), why);
    if (pix == AV_PIX_FMT_NONE) throw RuntimeError("--pix-fmt: " + why);
    m->encW = subsampled(pix) ? (width + 1) & ~1 : width;
    m->encH = subsampled(pix) ? (height + 1) & ~1 : height;

    AVFormatContext* f = nullptr;
    checkAv(avformat_alloc_output_context2(&f, nullptr, nullptr, m->tmp.c_str()), "choosing a container for " + path);
    m->fmt.reset(f);

    m->enc.reset(avcodec_alloc_context3(codec));
    AVCodecContext* c = m->enc.get();
    c->width = m->encW;
    c->height = m->encH;
    c->pix_fmt = pix;
    AVRational rate = av_d2q(o.fps, 1000000);
    c->time_base = av_inv_q(rate);
    c->framerate = rate;
    c->gop_size = std::max(1, int(o.fps * 2));
    c->thread_count = 0;
    if (isRgbFormat(pix)) {
        c->colorspace = AVCOL_SPC_RGB;
        c->color_range = AVCOL_RANGE_JPEG;
    } else {
        c->colorspace = AVCOL_SPC_BT709;
        c->color_range = AVCOL_RANGE_MPEG;
    }
    c->color_primaries = AVCOL_PRI_BT709;
    // av_dither averages each chroma block, which sites chroma at its centre.
    if (ditheredYuv(pix) && subsampled(pix)) c->chroma_sample_location = AVCHROMA_LOC_CENTER;
    c->color_trc = AVCOL_TRC_BT709;
    if (m->fmt->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

    bool x26x = choice.encoder == "libx264" || choice.encoder == "libx265";
    if (o.bitrate > 0) {
        c->bit_rate = o.bitrate;
    } else if (x26x || choice.encoder == "libvpx-vp9" || choice.encoder == "libaom-av1" ||
               choice.encoder == "libsvtav1") {
        const bool web264 = choice.encoder == "libx264" && bitDepth(pix) == 8;
        int crf = o.crf >= 0 ? o.crf : web264 ? WEB_X264_CRF : x26x ? 18 : 24;
        if (choice.encoder == "libsvtav1")
            av_opt_set_int(c->priv_data, "crf", crf, 0);
        else
            checkAv(av_opt_set_int(c->priv_data, "crf", crf, 0), "setting --crf for " + choice.user);
        if (!x26x) c->bit_rate = 0;
    } else if (o.crf >= 0) {
        throw RuntimeError("--crf does not apply to codec " + choice.user + " (use --bitrate, or none)");
    }
    if (x26x) {
        // x264's default is faster rather than its own medium, since the renderer shares the cores
        // with it. Against medium on 100 frames of the defaults at 1280x720, CRF 18, fast gave the
        // same PSNR (49.02 against 49.04 dB) for 2.4% more bits and some 40% less encoder CPU.
        // Once the frames rendered in 0.12 s, fast added 10.5% to an animation's wall time; on
        // 100 such frames (ffmpeg's psnr against an ffv1 copy; x264's CPU alone, 2 threads):
        // fast 48.83 dB, 769 KB, 2.02 s; faster 48.40 dB, 699 KB, 1.63 s; veryfast 47.64 dB,
        // 606 KB, 0.93 s.
        const char* preset = !o.preset.empty() ? o.preset.c_str() : choice.encoder == "libx264" ? "faster" : "medium";
        checkAv(av_opt_set(c->priv_data, "preset", preset, 0), "setting --preset for " + choice.user);
        if (choice.encoder == "libx265") av_opt_set(c->priv_data, "x265-params", "log-level=error", 0);
        if (choice.encoder == "libx264" && bitDepth(pix) == 8)
            checkAv(av_opt_set(c->priv_data, "x264-params", o.preset.empty() ? WEB_X264_DEFAULT_PRESET : WEB_X264, 0),
                    "setting x264's parameters");
    } else if (!o.preset.empty()) {
        if (choice.encoder == "libvpx-vp9" || choice.encoder == "libaom-av1")
            checkAv(av_opt_set(c->priv_data, "cpu-used", o.preset.c_str(), 0),
                    "--preset for " + choice.user + " is its cpu-used speed (a number)");
        else
            throw RuntimeError("--preset does not apply to codec " + choice.user);
    } else if (choice.encoder == "libvpx-vp9") {
        av_opt_set(c->priv_data, "deadline", "good", 0);
        av_opt_set_int(c->priv_data, "cpu-used", 4, 0);
        av_opt_set_int(c->priv_data, "row-mt", 1, 0);
    } else if (choice.encoder == "libaom-av1") {
        av_opt_set_int(c->priv_data, "cpu-used", 6, 0);
        av_opt_set_int(c->priv_data, "row-mt", 1, 0);
    }
    if (choice.encoder == "ffv1") av_opt_set_int(c->priv_data, "level", 3, 0);
    if (choice.encoder == "libvpx-vp9" && bitDepth(pix) > 8) av_opt_set_int(c->priv_data, "profile", 2, 0);

    checkAv(avcodec_open2(c, codec, nullptr), "opening encoder " + choice.encoder);
    m->stream = avformat_new_stream(m->fmt.get(), nullptr);
    if (!m->stream) throw RuntimeError("cannot add a video stream to " + path);
    checkAv(avcodec_parameters_from_context(m->stream->codecpar, c), "copying codec parameters");
    m->stream->time_base = c->time_base;
    m->stream->avg_frame_rate = rate;
    m->stream->r_frame_rate = rate;
    if (!o.title.empty()) av_dict_set(&m->fmt->metadata, "title", o.title.c_str(), 0);
    if (!o.comment.empty()) av_dict_set(&m->fmt->metadata, "comment", o.comment.c_str(), 0);
    av_dict_set(&m->fmt->metadata, "encoder", "julia4d " JULIA4D_VERSION, 0);
    m->fps = o.fps;
    if (!o.audio.file.empty()) m->audio = std::make_unique<detail::SoundtrackEncoder>(m->fmt.get(), ext, o.audio);

    checkAv(avio_open(&m->fmt->pb, m->tmp.c_str(), AVIO_FLAG_WRITE), "creating " + m->tmp);
    AVDictionary* opts = nullptr;
    if (ext == ".mp4" || ext == ".mov") av_dict_set(&opts, "movflags", "+faststart", 0);
    int r = avformat_write_header(m->fmt.get(), &opts);
    av_dict_free(&opts);
    checkAv(r, "writing the header of " + path);

    m->frame.reset(av_frame_alloc());
    m->frame->format = pix;
    m->frame->width = m->encW;
    m->frame->height = m->encH;
    checkAv(av_frame_get_buffer(m->frame.get(), 0), "allocating a video frame");
    m->packet.reset(av_packet_alloc());
    m->deepInput = !(isRgbFormat(pix) && bitDepth(pix) == 8);
    if (ditheredYuv(pix)) {
        const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(pix);
        m->dither = std::make_unique<detail::YuvDither>(m->encW, m->encH, desc->log2_chroma_w, desc->log2_chroma_h,
                                                        c->color_range != AVCOL_RANGE_JPEG, WEB_DITHER_LUMA,
                                                        WEB_DITHER_CHROMA);
        return;
    }
    const AVPixelFormat input = m->deepInput ? AV_PIX_FMT_RGB48 : AV_PIX_FMT_RGB24;
    m->sws.reset(sws_getContext(m->encW, m->encH, input, m->encW, m->encH, pix,
                                SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT | SWS_FULL_CHR_H_INP, nullptr,
                                nullptr, nullptr));
    if (!m->sws) throw RuntimeError("libswscale cannot convert RGB to " + std::string(av_get_pix_fmt_name(pix)));
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(m->sws.get(), bt709, 1, bt709, c->color_range == AVCOL_RANGE_JPEG ? 1 : 0, 0, 1 << 16,
                             1 << 16);
}

Encoder::~Encoder() {
    if (m && !m->finished) {
        m->fmt.reset();
        std::error_code ec;
        fs::remove(m->tmp, ec);
    }
}

namespace {

/// `rgb` (width x height pixels of 3 samples) padded to encW x encH by repeating the last column
/// and row, into `out`; or `rgb` itself where no padding is needed.
template <class T>
const T* padFrame(const T* rgb, int width, int height, int encW, int encH, std::vector<T>& out) {
    if (encW == width && encH == height) return rgb;
    const int stride = width * 3;
    out.resize(size_t(encW) * encH * 3);
    for (int y = 0; y < encH; ++y) {
        const T* row = rgb + size_t(std::min(y, height - 1)) * stride;
        T* o = &out[size_t(y) * encW * 3];
        std::copy(row, row + stride, o);
        if (encW > width) std::copy(row + stride - 3, row + stride, o + stride);
    }
    return out.data();
}

}  // namespace

void Encoder::write(const uint8_t* rgb) {
    if (m->deepInput) {
        // 8-bit frames (a kept or assembled sequence) into the 16-bit path: 257 x v is v / 255.
        m->widened.resize(size_t(m->width) * m->height * 3);
        std::transform(rgb, rgb + m->widened.size(), m->widened.begin(), [](uint8_t v) { return uint16_t(v * 257); });
        write16(m->widened.data());
        return;
    }
    const uint8_t* src = padFrame(rgb, m->width, m->height, m->encW, m->encH, m->padded);
    checkAv(av_frame_make_writable(m->frame.get()), "preparing a video frame");
    const uint8_t* planes[1] = {src};
    int strides[1] = {m->encW * 3};
    sws_scale(m->sws.get(), planes, strides, 0, m->encH, m->frame->data, m->frame->linesize);
    m->send();
}

void Encoder::write16(const uint16_t* rgb) {
    if (!m->deepInput) {
        // An 8-bit RGB stream takes the renderer's dithered bytes (takesDeepFrames() is false);
        // 16-bit frames given anyway are rounded.
        std::vector<uint8_t> bytes(size_t(m->width) * m->height * 3);
        std::transform(rgb, rgb + bytes.size(), bytes.begin(),
                       [](uint16_t v) { return uint8_t((uint32_t(v) * 255 + 32767) / 65535); });
        write(bytes.data());
        return;
    }
    const uint16_t* src = padFrame(rgb, m->width, m->height, m->encW, m->encH, m->padded16);
    checkAv(av_frame_make_writable(m->frame.get()), "preparing a video frame");
    const uint8_t* planes[1] = {reinterpret_cast<const uint8_t*>(src)};
    int strides[1] = {m->encW * 6};
    if (m->dither) {
        m->dither->convert(src, m->frame->data, m->frame->linesize);
    } else {
        sws_scale(m->sws.get(), planes, strides, 0, m->encH, m->frame->data, m->frame->linesize);
    }
    m->send();
}

bool Encoder::takesDeepFrames() const {
    return m->deepInput;
}

void Encoder::finish() {
    if (m->finished) return;
    checkAv(avcodec_send_frame(m->enc.get(), nullptr), "flushing " + m->codecUser);
    m->drain();
    if (m->audio) m->audio->finish(double(m->count) / m->fps);
    checkAv(av_write_trailer(m->fmt.get()), "writing the trailer of " + m->path);
    // avio_closep flushes the last buffer: a full disk may only show here.
    checkAv(avio_closep(&m->fmt->pb), "writing " + m->path);
    m->fmt.reset();
    syncFile(m->tmp, m->path);
    m->finished = true;
    commitTemporary(m->tmp, m->path);
}

int64_t Encoder::framesWritten() const {
    return m->count;
}
int Encoder::encodedWidth() const {
    return m->encW;
}
int Encoder::encodedHeight() const {
    return m->encH;
}
std::string Encoder::codecName() const {
    return m->codecUser;
}

std::unique_ptr<VideoEncoder> detail::avOpenVideo(const std::string& path, int width, int height,
                                                 const VideoOptions& options) {
    return std::make_unique<Encoder>(path, width, height, options);
}

VideoInfo detail::avReadVideo(const std::string& path, const VideoFrameFn& onFrame) {
    // Opened as every input is (never a protocol such as http: or pipe:, never a FIFO).
    int err = 0;
    InputPtr in = detail::openAvInput(path, "a video file", UINTMAX_MAX, err);
    checkAv(err, "opening " + path);
    checkAv(avformat_find_stream_info(in.get(), nullptr), "reading stream info of " + path);
    const AVCodec* dec = nullptr;
    int si = checkAv(av_find_best_stream(in.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &dec, 0),
                     "finding a video stream in " + path);
    AVStream* st = in->streams[si];
    CodecPtr ctx(avcodec_alloc_context3(dec));
    checkAv(avcodec_parameters_to_context(ctx.get(), st->codecpar), "reading codec parameters");
    checkAv(avcodec_open2(ctx.get(), dec, nullptr), "opening decoder");

    VideoInfo info;
    info.width = st->codecpar->width;
    info.height = st->codecpar->height;
    info.fpsNum = st->avg_frame_rate.num;
    info.fpsDen = st->avg_frame_rate.den ? st->avg_frame_rate.den : 1;
    info.fps = av_q2d(st->avg_frame_rate);
    info.duration = in->duration > 0 ? double(in->duration) / AV_TIME_BASE : 0;
    info.codec = dec->name;
    const char* pf = av_get_pix_fmt_name(AVPixelFormat(st->codecpar->format));
    info.pixFmt = pf ? pf : "";
    auto name = [](const char* s) { return std::string(s ? s : ""); };
    info.colorPrimaries = name(av_color_primaries_name(st->codecpar->color_primaries));
    info.colorTransfer = name(av_color_transfer_name(st->codecpar->color_trc));
    info.colorSpace = name(av_color_space_name(st->codecpar->color_space));
    info.colorRange = name(av_color_range_name(st->codecpar->color_range));
    if (auto* e = av_dict_get(in->metadata, "comment", nullptr, 0)) info.comment = e->value;
    if (auto* e = av_dict_get(in->metadata, "title", nullptr, 0)) info.title = e->value;

    PacketPtr pkt(av_packet_alloc());
    FramePtr frame(av_frame_alloc());
    SwsPtr sws;
    std::vector<uint8_t> rgb;
    auto receive = [&] {
        for (;;) {
            int r = avcodec_receive_frame(ctx.get(), frame.get());
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
            checkAv(r, "decoding " + path);
            if (onFrame) {
                if (!sws) {
                    sws.reset(sws_getContext(frame->width, frame->height, AVPixelFormat(frame->format), frame->width,
                                             frame->height, AV_PIX_FMT_RGB24,
                                             SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr,
                                             nullptr));
                    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
                    // RGB (FFV1) is full range whatever its tag says.
                    const bool full = frame->color_range == AVCOL_RANGE_JPEG || isRgbFormat(AVPixelFormat(frame->format));
                    sws_setColorspaceDetails(sws.get(), bt709, full ? 1 : 0, bt709, 1, 0, 1 << 16, 1 << 16);
                    rgb.resize(size_t(frame->width) * frame->height * 3);
                }
                uint8_t* planes[1] = {rgb.data()};
                int strides[1] = {frame->width * 3};
                sws_scale(sws.get(), frame->data, frame->linesize, 0, frame->height, planes, strides);
                onFrame(info.frames, rgb.data(), frame->width, frame->height);
            }
            ++info.frames;
        }
    };
    while (av_read_frame(in.get(), pkt.get()) >= 0) {
        checkInterrupt();
        if (pkt->stream_index == si) {
            checkAv(avcodec_send_packet(ctx.get(), pkt.get()), "decoding " + path);
            receive();
        }
        av_packet_unref(pkt.get());
    }
    avcodec_send_packet(ctx.get(), nullptr);
    receive();
    return info;
}

}  // namespace j4d
