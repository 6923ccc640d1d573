#pragma once
// An animation as a library call: which frames to render, the render -> sink pipeline (the next
// frame renders while the writer thread stores the last one; a bounded queue keeps memory
// flat), resume, interrupt and progress.

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "io/frame_sink.h"
#include "timeline/timeline.h"

namespace j4d {

/// The frames of a `count`-frame timeline selected by `range` ("A-B" inclusive, or "N"; ""
/// = all) and `shard` ("I/N": the frames f with f mod N = I; "" = all), in increasing order.
/// An empty result is legal (a shard beyond a short timeline). Bad specs throw InputError at
/// `where` with key "--frames" or "--shard"; numbers are bounded (N <= MAX_FRAMES).
std::vector<int> selectFrames(int count, const std::string& range, const std::string& shard, const SourceLoc& where);

/// The scene frame f renders (the --preview draft when `preview`), validated.
Scene animationFrameScene(const Timeline& tl, int frame, bool preview);

/// The scene at frame f plus an offset in frames (RenderOptions::sceneAt: motion blur's sub-frame
/// times, the motion vectors' neighbouring frames), validated; `tl` must outlive it.
std::function<Scene(double)> animationSceneAt(const Timeline& tl, int frame, bool preview);

/// A video has one frame size: throws InputError at the first track that drives
/// image.width or image.height (the track's file:line:column).
void requireFixedFrameSize(const Timeline& tl);

struct AnimationOptions {
    int threads = 0;  // 0 = every core
    bool preview = false;
    bool passes = false;  // frames carry the compositing passes (for EXR sequences)
    /// Not empty: frames already in this pattern count as done if they are whole images of the
    /// animation's size (sequence: the output pattern; video: the kept frames). Others are
    /// rendered again, with a note.
    std::string resumePattern;
    const std::atomic<bool>* cancel = nullptr;  // when true, stop after the frame in hand
    /// When true, the frame in hand stops too (it is not kept); the frames before it are
    /// finished into the sink as on `cancel`.
    const std::atomic<bool>* cancelFrame = nullptr;
    std::FILE* notes = nullptr;                 // where notes go (nullptr: stderr)
};

struct AnimationStats {
    int frames = 0;      // selected
    int rendered = 0;    // rendered in this run
    int resumed = 0;     // kept from an earlier run
    int rerendered = 0;  // found on disk but not whole or of another size
    uint64_t iterations = 0;
    uint64_t samples = 0;  // rays traced: pixel centres plus antialiasing samples
    double renderSeconds = 0, writeSeconds = 0, seconds = 0;
    int width = 0, height = 0;  // of the first selected frame
    bool interrupted = false;
};

/// Renders `frames` (increasing) into `sink` and finishes it (also when interrupted, so a video
/// plays). Frames reach the sink in order. Errors from rendering or the sink are rethrown after
/// the writer has stopped.
AnimationStats renderAnimation(const Timeline& tl, const std::vector<int>& frames, FrameSink& sink,
                               const AnimationOptions& options, ProgressReporter& progress);

std::string animationStatsJson(const AnimationStats& s);

}  // namespace j4d
