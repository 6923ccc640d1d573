#pragma once
// The soundtrack of a video: a sound file decoded, resampled to 48 kHz stereo, encoded (AAC for
// .mp4/.mov, Opus for .webm/.mkv, or --audio-codec) and interleaved with the video by
// VideoWriter. The audio covers exactly [start, start + the video's duration) of the file: it
// begins at the video's first frame and is cut, or padded with silence, at the video's end.

#include <memory>
#include <string>

struct AVFormatContext;

namespace j4d {

struct SoundtrackOptions {
    std::string file;   // the sound file ("" = no soundtrack)
    std::string codec;  // "" = aac for .mp4/.mov, opus for .webm/.mkv; also vorbis, flac, pcm
    double start = 0;   // seconds into the file where the video's first frame sits
};

/// "" if the codec can go into a container with this extension (".mp4"), else why not.
std::string soundtrackCodecProblem(const std::string& ext, const std::string& codec);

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

}  // namespace j4d
