#pragma once
// Reading sound files with libavformat/libavcodec (in libjulia4d_av.so, io/modules.h): any
// format FFmpeg reads (wav, flac, mp3, ogg, opus, m4a ...), and the audio stream of a video.

#include <cstdint>
#include <string>

#include "core/audio.h"

namespace j4d {

/// Decodes the file's best audio stream to mono (channels averaged) at the file's own sample
/// rate, with no resampling: the samples are converted from the decoder's format in plain C++,
/// so a lossless file gives the same floats on every machine. Throws RuntimeError.
AudioClip decodeAudioMono(const std::string& path);

/// What the audio stream of a file holds, decoded back (for tests and `probe`).
struct AudioStreamInfo {
    bool present = false;
    std::string codec;
    int rate = 0, channels = 0;
    double firstSampleTime = 0;  // seconds: the first decoded frame's timestamp
    int64_t samples = 0;         // decoded samples per channel
    double duration() const { return rate > 0 ? double(samples) / rate : 0.0; }
};
/// Throws RuntimeError when the file cannot be opened; present = false when it has no audio.
AudioStreamInfo probeAudio(const std::string& path);

}  // namespace j4d
