#pragma once
// The table libjulia4d_av.so exports (io/modules.h): the FFmpeg half of io/video.h and
// io/audio_decode.h. The functions there forward to it; see those headers for the contracts.
// Private to src/io; no libav type appears here.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/audio.h"
#include "io/audio_decode.h"
#include "io/modules.h"
#include "io/video.h"

namespace j4d {

/// The open encoder behind a VideoWriter (the module's class; VideoWriter's members forward).
class VideoEncoder {
  public:
    virtual ~VideoEncoder() = default;
    virtual void write(const uint8_t* rgb) = 0;
    virtual void write16(const uint16_t* rgb) = 0;
    virtual bool takesDeepFrames() const = 0;
    virtual void finish() = 0;
    virtual int64_t framesWritten() const = 0;
    virtual int encodedWidth() const = 0;
    virtual int encodedHeight() const = 0;
    virtual std::string codecName() const = 0;
};

namespace detail {

using VideoFrameFn = std::function<void(int64_t index, const uint8_t* rgb, int w, int h)>;

struct AvModule {
    ModuleHeader header;
    VideoOptionProblem (*checkVideoOptions)(const std::string& path, const VideoOptions& options);
    std::unique_ptr<VideoEncoder> (*openVideo)(const std::string& path, int width, int height,
                                               const VideoOptions& options);
    VideoInfo (*readVideo)(const std::string& path, const VideoFrameFn& onFrame);
    AudioClip (*decodeAudioMono)(const std::string& path);
    AudioStreamInfo (*probeAudio)(const std::string& path);
};

inline constexpr const char* AV_MODULE_FILE = "libjulia4d_av.so";
inline constexpr const char* AV_MODULE_ENTRY = "julia4d_av_module";

/// The loaded table (the first call loads the module; throws ModuleError).
const AvModule& avModule();

}  // namespace detail

}  // namespace j4d
