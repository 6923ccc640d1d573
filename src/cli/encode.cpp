// julia4d encode: an image sequence into a video.

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/audio_decode.h"
#include "io/frame_sequence.h"
#include "io/image_io.h"
#include "io/temp_file.h"
#include "io/video.h"
#include "pipeline/animation.h"
#include "render/renderer.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

int encodeCommand(const EncodeArgs& a) {
    if (!isFramePattern(a.pattern))
        throw InputError(CMDLINE, "pattern", "\"" + a.pattern + "\" has no frame number like %05d");
    FramePattern pattern = checkFramePattern(a.pattern, "pattern");
    if (fs::path(pattern.prefix).parent_path() != fs::path(a.pattern).parent_path())
        throw InputError(CMDLINE, "pattern", "the frame number must be in the file name");
    if (!isVideoPath(a.output))
        throw InputError(CMDLINE, "--output",
                         "unknown video extension in \"" + a.output + "\" (" + videoExtensionList() + ")");
    checkOutputPath(a.output, "--output");
    double fps = a.fps;
    int expectFirst = a.start, expectLast = -1;
    std::string provenance;
    SoundtrackOptions soundtrack;
    std::vector<NamedPath> paths;  // checked before anything is written
    if (!a.timeline.empty()) {
        Timeline tl = loadTimeline(a.timeline, decodeAudioMono);
        paths = timelineInputs(tl, "--timeline");
        soundtrack = soundtrackFor(tl, a.video, a.output, 0);
        fps = tl.fps;
        expectFirst = 0;
        expectLast = tl.frameCount - 1;
        provenance = fmt::format(" timeline {} hash {}", fs::path(a.timeline).filename().string(), tl.hashHex());
    }
    paths.push_back({"pattern", a.pattern, NamedPath::InputFrames});
    paths.push_back({"--output", a.output, NamedPath::Output});
    checkDistinctPaths(paths);
    checkVideoFlags(a.output, videoOptions(a.video, fps));
    requireImageModule();  // the frames are read through it
    if (a.timeline.empty() && !a.video.audioCodec.empty())
        throw InputError(CMDLINE, "--audio-codec", "a soundtrack comes from a timeline's audio: add --timeline T");
    // Find every file the pattern matches, then insist on an unbroken run of frame numbers.
    std::vector<int> found = scanSequence(a.pattern);
    // What the folder holds is the user's input: no frames, a gap or a stray number is exit 2.
    if (found.empty()) throw InputError(CMDLINE, "pattern", "no frames match " + a.pattern);
    int first = expectFirst >= 0 ? expectFirst : found.front();
    int last = expectLast >= 0 ? expectLast : found.back();
    if (last < first) throw InputError(CMDLINE, "pattern", fmt::format("{}: no frames from {} on", a.pattern, first));
    if (last - first + 1 > MAX_FRAMES)
        throw InputError(CMDLINE, "pattern", fmt::format("{}: frames {} to {} are more than {} frames (a stray file?)", a.pattern, first,
                                       last, MAX_FRAMES));
    std::vector<int> missing;
    size_t k = 0;
    for (int f = first; f <= last; ++f) {
        while (k < found.size() && found[k] < f) ++k;
        if (k == found.size() || found[k] != f) missing.push_back(f);
    }
    if (!missing.empty()) {
        std::string list;
        for (size_t i = 0; i < missing.size() && i < 20; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
        if (missing.size() > 20) list += fmt::format(" and {} more", missing.size() - 20);
        throw InputError(
            CMDLINE, "pattern",
            fmt::format("{}: {} frame(s) missing between {} and {}: {}", a.pattern, missing.size(), first, last, list));
    }
    // The frames are the user's input: one that cannot be decoded, or of another size, is exit 2
    // at its path; a read error stays an I/O failure.
    auto loadFrame = [&](int f, int& fw, int& fh, int expectW, int expectH) {
        const std::string path = pattern.path(f);
        try {
            return loadRgb8(path, fw, fh, expectW, expectH);
        } catch (const BadFileContent& e) {
            throw InputError(SourceLoc{e.path(), 0, 0}, "pattern", e.reason());
        }
    };
    int w = 0, h = 0;
    std::vector<uint8_t> rgb = loadFrame(first, w, h, 0, 0);
    VideoOptions o = videoOptions(a.video, fps);
    o.audio = soundtrack;
    o.title = fs::path(a.output).stem().string();
    o.comment =
        fmt::format("julia4d {} encode of {} frames {}-{}{}", JULIA4D_VERSION, a.pattern, first, last, provenance);
    removeStaleTemporaries(fs::path(a.output).parent_path().string());
    VideoSink sink(a.output, w, h, o);
    ProgressReporter progress(last - first + 1, "encode", a.quiet);
    for (int f = first; f <= last; ++f) {
        if (g_interrupted) break;
        auto t = Clock::now();
        if (f != first) {
            int fw = 0, fh = 0;
            rgb = loadFrame(f, fw, fh, w, h);
        }
        sink.writeRgb(rgb.data());
        progress.frameDone(f, std::chrono::duration<double>(Clock::now() - t).count());
    }
    {
        OrderlyStop orderly;  // the frames so far make a playable video (core/interrupt.h)
        sink.finish();
    }
    progress.done();
    if (g_interrupted) {
        std::cerr << fmt::format("julia4d: interrupted; {} holds {} frames\n", a.output, sink.framesWritten());
        return 130;
    }
    return 0;
}

}  // namespace j4d::cli
