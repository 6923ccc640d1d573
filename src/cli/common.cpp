#include "cli/commands.h"

#include <fmt/format.h>
#include <iostream>

#include "io/audio_decode.h"
#include "io/image_io.h"
#include "timeline/inert_keys.h"
#include "timeline/timeline.h"

namespace j4d::cli {

Timeline loadWithSets(const std::string& file, const std::vector<std::string>& sets) {
    Timeline tl = loadTimeline(file, decodeAudioMono);
    for (const auto& w : tl.warnings) std::cerr << w << "\n";
    for (size_t i = 0; i < sets.size(); ++i) applyOverride(tl.base, sets[i], int(i + 1));
    for (const auto& w : inertKeyWarnings(tl.base, tl.tracks)) std::cerr << w << "\n";
    tl.base.validate();
    return tl;
}

VideoOptions videoOptions(const VideoFlags& f, double fps) {
    VideoOptions o;
    o.codec = f.codec;
    o.crf = f.crf;
    o.preset = f.preset;
    o.bitrate = f.bitrate;
    o.pixFmt = f.pixFmt;
    o.quality = f.quality;
    o.fps = fps;
    return o;
}

void checkVideoFlags(const std::string& output, const VideoOptions& o) {
    VideoOptionProblem p = checkVideoOptions(output, o);
    if (!p.flag.empty()) throw InputError(CMDLINE, p.flag, p.message);
}

FramePattern checkFramePattern(const std::string& pattern, const std::string& flag) {
    try {
        return FramePattern::parse(pattern);
    } catch (const RuntimeError& e) {
        throw InputError(CMDLINE, flag, e.what());
    }
}

void checkOutputPath(const std::string& path, const std::string& flag) {
    try {
        outputTarget(path);
    } catch (const RuntimeError& e) {
        throw InputError(CMDLINE, flag, e.what());
    }
}

}  // namespace j4d::cli
