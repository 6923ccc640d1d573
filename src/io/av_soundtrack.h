#pragma once
// The soundtrack encoder of libjulia4d_av.so (io/audio_mux.h says what goes into the video).
// Private to the module.

#include <memory>
#include <string>

#include "io/audio_mux.h"

struct AVFormatContext;

namespace j4d::detail {

class SoundtrackEncoder {
  public:
    /// Opens the file and the encoder and adds the audio stream to `out` (before its header).
    SoundtrackEncoder(AVFormatContext* out, const std::string& ext, const SoundtrackOptions& options);
    ~SoundtrackEncoder();
    SoundtrackEncoder(const SoundtrackEncoder&) = delete;
    SoundtrackEncoder& operator=(const SoundtrackEncoder&) = delete;

    /// Encodes and writes (interleaved) the audio of the first `seconds` of the video.
    void encodeUntil(double seconds);
    /// Writes the rest, exactly `seconds` of audio in all, and flushes the encoder.
    void finish(double seconds);

  private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace j4d::detail
