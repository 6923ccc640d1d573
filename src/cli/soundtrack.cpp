// The soundtrack flags (--audio-codec, --no-audio) for animate and encode.

#include <algorithm>
#include <filesystem>

#include "cli/commands.h"
#include "io/audio_mux.h"
#include "timeline/timeline.h"

namespace j4d::cli {

SoundtrackOptions soundtrackFor(const Timeline& tl, const VideoFlags& f, const std::string& output, int firstFrame) {
    SoundtrackOptions s;
    if (f.noAudio && !f.audioCodec.empty())
        throw InputError(CMDLINE, "--audio-codec", "give --audio-codec or --no-audio, not both");
    if (f.noAudio) return s;
    if (tl.audioFile.empty()) {
        if (!f.audioCodec.empty())
            throw InputError(CMDLINE, "--audio-codec", "the timeline has no soundtrack (audio:)");
        return s;
    }
    std::string ext = std::filesystem::path(output).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    std::string problem = soundtrackCodecProblem(ext, f.audioCodec);
    if (!problem.empty()) throw InputError(CMDLINE, "--audio-codec", problem);
    s.file = tl.audioFile;
    s.codec = f.audioCodec;
    s.start = firstFrame / tl.fps;
    return s;
}

}  // namespace j4d::cli
