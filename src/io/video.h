#pragma once
// Video encoding in-process with FFmpeg's libavcodec/libavformat/libswscale, which live in the
// module libjulia4d_av.so (io/modules.h), loaded by the first call that needs them.
//
// Container by extension: .mp4 .mkv .webm .mov. Codecs (--codec): h264 (libx264, the default
// for .mp4/.mkv), h265 (libx265), vp9 (libvpx-vp9, default for .webm), av1 (libaom-av1),
// prores (prores_ks, default for .mov), ffv1 (lossless; .mkv). Frames arrive as 16-bit sRGB
// (or 8-bit, widened) and are converted with BT.709 matrices; 8-bit YUV is dithered after that
// conversion (io/av_dither.h). Streams are tagged BT.709 (primaries, transfer, matrix) with
// limited range, or as full-range RGB for ffv1, which takes the renderer's dithered 8-bit frames
// and keeps them bit-exact. Quality "web" (the default) is 8-bit H.264 tuned for smooth
// gradients; "master" 10-bit or better (H.265 Main10, ProRes 4444, VP9 profile 2, 16-bit FFV1).
// Subsampled formats (yuv420p) need even sizes: an odd width or height is padded by one
// repeated edge column or row.
// The file is written under a temporary name and renamed by finish(); a writer destroyed
// without finish() (an error) removes it, so no broken file ever appears under the final name.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "io/audio_mux.h"

namespace j4d {

class VideoEncoder;  // io/av_module.h

struct VideoOptions {
    double fps = 30;
    std::string codec;    // "" = the container's default
    int crf = -1;         // -1 = codec default (8-bit h264: 16, h265: 18, vp9/av1: 24)
    std::string preset;   // "" = faster (x264), medium (x265)
    int64_t bitrate = 0;  // bits per second; 0 = constant quality (CRF)
    std::string pixFmt;   // "" = yuv420p (prores: yuv422p10le, ffv1: bgr0); see quality
    std::string quality;  // "" or "web"; "master": h265 by default, 10-bit (prores: yuv444p10le,
                          // ffv1: gbrp16le, others yuv420p10le)
    std::string title;    // container metadata
    std::string comment;
    SoundtrackOptions audio;  // a soundtrack to mux in (io/audio_mux.h); file "" = silent
};

/// Loads libjulia4d_av.so (io/modules.h) if it is not loaded yet; throws ModuleError. Every
/// function below except isVideoPath() loads it on first use anyway.
void requireVideoModule();

/// The containers a video is written in, by file extension: the one list.
inline constexpr std::array<std::string_view, 4> VIDEO_EXTENSIONS{".mp4", ".mkv", ".webm", ".mov"};

/// ".mp4 .mkv .webm .mov", for messages and help.
inline std::string videoExtensionList() {
    std::string s;
    for (std::string_view e : VIDEO_EXTENSIONS) (s += s.empty() ? "" : " ") += e;
    return s;
}

/// True if the extension (in any case) is one of VIDEO_EXTENSIONS.
bool isVideoPath(const std::string& path);

/// What is wrong with encoder options for a video at `path`, checked without creating
/// anything (the codec exists and fits the container, the pixel format, the CRF range, the
/// preset): `flag` is the command-line flag concerned ("--codec", "--crf", ...). Empty when fine.
struct VideoOptionProblem {
    std::string flag, message;
};
VideoOptionProblem checkVideoOptions(const std::string& path, const VideoOptions& options);

class VideoWriter {
  public:
    VideoWriter(const std::string& path, int width, int height, const VideoOptions& options);
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    /// Encodes one frame: width * height * 3 bytes of sRGB RGB, rows top to bottom.
    void write(const uint8_t* rgb);
    /// The same from 16-bit sRGB, undithered: what YUV streams want (takesDeepFrames()).
    void write16(const uint16_t* rgb);
    /// True when write16() is the better input (YUV streams); false for 8-bit RGB (ffv1's bgr0),
    /// which takes the renderer's dithered bytes through write().
    bool takesDeepFrames() const;
    /// Flushes the encoder, writes the trailer and renames the file into place.
    void finish();
    int64_t framesWritten() const;
    /// Encoded size (after padding to even sizes where needed).
    int encodedWidth() const;
    int encodedHeight() const;
    std::string codecName() const;

  private:
    std::unique_ptr<VideoEncoder> m;
};

/// What a video file holds, read back with libavformat/libavcodec (for tests and `encode`).
struct VideoInfo {
    int width = 0, height = 0;
    int64_t frames = 0;  // decoded frames
    double fps = 0;      // the stream's average frame rate
    int fpsNum = 0, fpsDen = 1;
    double duration = 0;  // seconds, from the container
    std::string codec;
    std::string pixFmt;
    std::string colorPrimaries, colorTransfer, colorSpace, colorRange;
    std::string comment, title;
};

/// Opens and decodes the whole file; if `onFrame` is given it receives each frame as sRGB RGB
/// (converted back with the matching BT.709 matrices).
VideoInfo readVideo(const std::string& path,
                    const std::function<void(int64_t index, const uint8_t* rgb, int w, int h)>& onFrame = {});

}  // namespace j4d
