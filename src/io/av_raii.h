#pragma once
// RAII owners for the libav objects (io/av_*.cpp) and the audio code's error check. Private to
// libjulia4d_av.so.

#include <memory>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/audio_fifo.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

#include "core/error.h"

namespace j4d::detail {

/// An output context: closes its file (unless the format has none), then frees it.
struct AvOutputDeleter {
    void operator()(AVFormatContext* f) const {
        if (!f) return;
        if (f->pb && !(f->oformat && (f->oformat->flags & AVFMT_NOFILE))) avio_closep(&f->pb);
        avformat_free_context(f);
    }
};
/// An input context; one from openAvInput() also frees its AVIOContext and the file under it.
struct AvInputDeleter {
    void operator()(AVFormatContext* f) const;
};
struct AvCodecDeleter {
    void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct AvFrameDeleter {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct AvPacketDeleter {
    void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsDeleter {
    void operator()(SwsContext* s) const { sws_freeContext(s); }
};
struct SwrDeleter {
    void operator()(SwrContext* s) const { swr_free(&s); }
};
struct FifoDeleter {
    void operator()(AVAudioFifo* f) const { av_audio_fifo_free(f); }
};
using AvOutputPtr = std::unique_ptr<AVFormatContext, AvOutputDeleter>;
using AvInputPtr = std::unique_ptr<AVFormatContext, AvInputDeleter>;
using AvCodecPtr = std::unique_ptr<AVCodecContext, AvCodecDeleter>;
using AvFramePtr = std::unique_ptr<AVFrame, AvFrameDeleter>;
using AvPacketPtr = std::unique_ptr<AVPacket, AvPacketDeleter>;
using SwsPtr = std::unique_ptr<SwsContext, SwsDeleter>;
using SwrPtr = std::unique_ptr<SwrContext, SwrDeleter>;
using FifoPtr = std::unique_ptr<AVAudioFifo, FifoDeleter>;

/// Opens `path` for reading the way every input is opened (core/input_file.h: a regular file of at
/// most `maxBytes`, never waited on; else an InputError naming it as `what`, e.g. "a sound
/// file"), and libavformat on it through an AVIOContext over that descriptor. On a libav
/// failure returns null with the error in `err`.
AvInputPtr openAvInput(const std::string& path, const std::string& what, uintmax_t maxBytes, int& err);
/// Frees an AVIOContext made by openAvInput() (its buffer and its file).
void freeFileIo(AVIOContext* io);

/// A negative libav return becomes a one-line RuntimeError: "what: reason".
inline int checkAudioAv(int ret, const std::string& what) {
    if (ret < 0) {
        char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
        av_strerror(ret, buf, sizeof buf);
        throw RuntimeError(what + ": " + buf);
    }
    return ret;
}

/// An audio file opened for decoding: its best audio stream with an open decoder.
struct AudioInput {
    AvInputPtr fmt;
    AvCodecPtr dec;
    int stream = -1;

    explicit AudioInput(const std::string& path);
    /// Decodes up to the next frame; false at the end of the stream.
    bool next(AVFrame* frame, const std::string& path);

  private:
    AvPacketPtr m_packet{av_packet_alloc()};
    bool m_flushed = false;
};

}  // namespace j4d::detail
