// julia4d animate: every frame of a timeline into an image sequence or a video.

#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <optional>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/frame_sequence.h"
#include "io/image_io.h"
#include "io/temp_file.h"
#include "io/video.h"
#include "pipeline/animation.h"
#include "render/renderer.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace fs = std::filesystem;

int animateCommand(const AnimateArgs& a) {
    return animateTimeline(a, [&] { return loadWithSets(a.timeline, a.sets); }, AnimateHooks{});
}

int animateTimeline(const AnimateArgs& a, const std::function<Timeline()>& load, const AnimateHooks& hooks) {
    // Every flag is checked before anything is created.
    if (a.output == "-")
        throw InputError(CMDLINE, "--output", "an animation cannot go to stdout: give a frame pattern or a video file");
    const bool video = isVideoPath(a.output);
    if (!video && !isFramePattern(a.output))
        throw InputError(
            CMDLINE, "--output",
            "\"" + a.output +
                "\" is neither a video (" + videoExtensionList() + ") nor a frame pattern like frames/frame_%05d.png");
    if (!video) {
        checkFramePattern(a.output, "--output");
        if (!isImagePath(a.output))
            throw InputError(CMDLINE, "--output", "unknown image extension in \"" + a.output + "\"");
    }
    if (video && !a.shard.empty())
        throw InputError(CMDLINE, "--shard", "shards write image sequences; join them afterwards with julia4d encode");
    std::string keep;
    if (!a.keepFrames.empty()) {
        if (!video) throw InputError(CMDLINE, "--keep-frames", "only applies to a video output");
        keep = (fs::path(a.keepFrames) / "frame_%05d.png").string();
    }
    if (video && a.resume && keep.empty())
        throw InputError(CMDLINE, "--resume", "a video can only resume from kept frames: add --keep-frames DIR");
    if (!a.statsFile.empty()) checkOutputPath(a.statsFile, "--stats");
    if (video) checkOutputPath(a.output, "--output");
    const bool passes = wantPasses(a.passes, video ? "" : a.output);

    Timeline tl = load();
    // Before anything is made: no output over an input or over another output.
    std::vector<NamedPath> paths = timelineInputs(tl, "timeline");
    paths.push_back({"--output", a.output, video ? NamedPath::Output : NamedPath::Frames});
    if (!a.keepFrames.empty()) paths.push_back({"--keep-frames", a.keepFrames, NamedPath::Folder});
    paths.push_back({"--stats", a.statsFile, NamedPath::Output});
    checkDistinctPaths(paths);
    VideoOptions vo = videoOptions(a.video, tl.fps);
    if (video) {
        checkVideoFlags(a.output, vo);
        requireFixedFrameSize(tl);
    }
    // PNG frames (--keep-frames' too) are written in the executable; other formats, and reading
    // frames back for --resume, go through the image module (a video: checkVideoFlags() loaded
    // FFmpeg's).
    if (a.resume) requireImageModule();
    if (!video) requireImageWriter(a.output);
    std::vector<int> frames = selectFrames(tl.frameCount, a.frames, a.shard, CMDLINE);
    tl.validateFrames(frames);  // what is rendered, before anything is written
    if (frames.empty()) {
        std::cerr << fmt::format("julia4d: note: shard {} of this {}-frame timeline has no frames; nothing to do\n",
                                 a.shard, tl.frameCount);
        if (!a.statsFile.empty()) writeFileAtomic(a.statsFile, animationStatsJson(AnimationStats{}));
        if (hooks.stats) *hooks.stats = AnimationStats{};
        return 0;
    }

    // Provably dead runs' temporaries (this host's, their process gone) are removed; other
    // hosts' are left alone.
    auto folderOf = [](const std::string& p) {
        std::string d = fs::path(p).parent_path().string();
        return d.empty() ? std::string(".") : d;
    };
    removeStaleTemporaries(folderOf(a.output));
    if (!keep.empty()) removeStaleTemporaries(folderOf(keep));

    Scene first = animationFrameScene(tl, frames.front(), a.preview);
    std::unique_ptr<FrameSink> sink;
    if (video) {
        vo.audio = soundtrackFor(tl, a.video, a.output, frames.front());
        vo.title = fs::path(a.timeline).filename().string();
        vo.comment = fmt::format("julia4d {} timeline {} hash {}", JULIA4D_VERSION, vo.title, tl.hashHex());
        sink = std::make_unique<VideoSink>(a.output, first.image.width, first.image.height, vo, keep);
    } else {
        sink = std::make_unique<ImageSequenceSink>(a.output);
    }

    AnimationOptions opt;
    opt.threads = a.threads;
    opt.preview = a.preview;
    opt.passes = passes;
    opt.cancel = hooks.cancel;
    // The frame in hand is cut off only by the signal's watchdog, never by a caller's own flag.
    opt.cancelFrame = hooks.cancel == &g_interrupted ? &g_interruptFrame : nullptr;
    if (a.resume) opt.resumePattern = video ? keep : a.output;
    std::optional<ProgressReporter> own;
    ProgressReporter& progress = hooks.progress ? hooks.progress(int(frames.size()))
                                                : own.emplace(int(frames.size()), fs::path(a.timeline).stem().string(), a.quiet);
    AnimationStats st = renderAnimation(tl, frames, *sink, opt, progress);
    progress.done();
    if (!a.statsFile.empty()) writeFileAtomic(a.statsFile, animationStatsJson(st));
    if (hooks.stats) *hooks.stats = st;
    if (st.interrupted) {
        std::cerr << fmt::format("julia4d: interrupted after {} of {} frames; {} holds every frame finished so far\n",
                                 st.rendered + st.resumed, frames.size(), a.output);
        return 130;
    }
    return 0;
}

}  // namespace j4d::cli
