#pragma once
// The soundtrack of a video: a sound file decoded, resampled to 48 kHz stereo, encoded (AAC for
// .mp4/.mov, Opus for .webm/.mkv, or --audio-codec) and interleaved with the video by
// VideoWriter. The audio covers exactly [start, start + the video's duration) of the file: it
// begins at the video's first frame and is cut, or padded with silence, at the video's end.
// The encoder itself is in libjulia4d_av.so (io/av_soundtrack.h); the choices here need no libav.

#include <string>
#include <vector>

namespace j4d {

struct SoundtrackOptions {
    std::string file;   // the sound file ("" = no soundtrack)
    std::string codec;  // "" = aac for .mp4/.mov, opus for .webm/.mkv; also vorbis, flac, pcm
    double start = 0;   // seconds into the file where the video's first frame sits
};

/// "" if the codec can go into a container with this extension (".mp4"), else why not.
std::string soundtrackCodecProblem(const std::string& ext, const std::string& codec);

/// The codec a soundtrack in a file with this extension gets: `requested`, or the container's
/// default when that is empty.
std::string soundtrackCodec(const std::string& ext, const std::string& requested);

/// The libavcodec encoders that write `codec` ("opus": libopus, then FFmpeg's own), in the order
/// tried; empty for an unknown codec.
std::vector<std::string> soundtrackEncoders(const std::string& codec);

}  // namespace j4d
