#include "io/audio_mux.h"

namespace j4d {

namespace {

struct AudioCodec {
    std::string name;
    std::vector<std::string> encoders;  // tried in order
};

const std::vector<AudioCodec>& audioCodecs() {
    static const std::vector<AudioCodec> table = {{"aac", {"aac"}},
                                                  {"opus", {"libopus", "opus"}},
                                                  {"vorbis", {"libvorbis"}},
                                                  {"flac", {"flac"}},
                                                  {"pcm", {"pcm_s16le"}}};
    return table;
}

}  // namespace

std::string soundtrackCodec(const std::string& ext, const std::string& requested) {
    if (!requested.empty()) return requested;
    return ext == ".webm" || ext == ".mkv" ? "opus" : "aac";
}

std::vector<std::string> soundtrackEncoders(const std::string& codec) {
    for (const auto& a : audioCodecs())
        if (a.name == codec) return a.encoders;
    return {};
}

std::string soundtrackCodecProblem(const std::string& ext, const std::string& requested) {
    std::string c = soundtrackCodec(ext, requested);
    bool known = false;
    for (const auto& a : audioCodecs()) known |= a.name == c;
    if (!known) return "unknown audio codec \"" + c + "\": use aac, opus, vorbis, flac or pcm";
    // FFmpeg 5.1 calls FLAC and Opus in MP4 experimental; they are left out.
    bool ok = ext == ".mkv" || (ext == ".mp4" && c == "aac") || (ext == ".mov" && (c == "aac" || c == "pcm")) ||
              (ext == ".webm" && (c == "opus" || c == "vorbis"));
    if (!ok)
        return "audio codec " + c + " cannot go into a " + ext +
               " file: use aac in .mp4, aac or pcm in .mov, opus or vorbis in .webm, any in .mkv";
    return "";
}

}  // namespace j4d
