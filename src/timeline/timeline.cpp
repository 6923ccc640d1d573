#include "timeline/timeline.h"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <fmt/format.h>
#include <mutex>

#include "core/check.h"
#include "core/parallel.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "scene/validate.h"

namespace j4d {

Scene Timeline::evaluate(double frame) const {
    Scene s = base.scene;
    for (const Track& t : tracks) {
        if (t.target.param->kind == ParamKind::Enum) {
            int i = std::max(0, segmentAt(t.keys, frame));
            J4D_CHECK_EQ(t.enumValues.size(), t.keys.size());
            J4D_CHECK(setEnum(s, *t.target.param, t.enumValues[size_t(i)]));
        } else {
            std::vector<double> v = t.valueAt(frame, varsAt(frame));
            // An integer key holds what an int holds; a formula that drives it past that is
            // reported with the value it gave, not the sentinel setNumeric() stores.
            if (t.target.param->kind == ParamKind::Integer)
                for (double x : v)
                    if (!(std::abs(std::round(x)) < 2e9))
                        throw InputError(t.loc, t.target.path,
                                         fmt::format("{} is out of range at frame {} (t = {:.4g} s)", x, frame,
                                                     frame / fps));
            setNumeric(s, t.target, v);
        }
    }
    return s;
}

Scene Timeline::frameScene(double frame) const {
    Scene s = evaluate(frame);
    auto locOf = [&](const std::string& key) -> SourceLoc {
        // The track that drives this key (or a component of it), else the base scene's location.
        for (const Track& t : tracks)
            if (t.target.param->path == key) return t.loc;
        if (key.rfind("camera.", 0) == 0)
            for (const Track& t : tracks)
                if (t.target.param->path.rfind("camera.", 0) == 0) return t.loc;
        return base.locOf(key);
    };
    try {
        validateScene(s, locOf);
    } catch (const InputError& e) {
        throw InputError(e.loc(), e.key(),
                         fmt::format("{} at frame {:g} (t = {:.4g} s)", e.message(), frame, frame / fps));
    }
    return s;
}

void Timeline::validateAllFrames() const {
    std::vector<int> all(size_t(std::max(0, frameCount)));
    for (int f = 0; f < frameCount; ++f) all[size_t(f)] = f;
    validateFrames(all);
}

void Timeline::validateFrames(const std::vector<int>& frames,
                              const std::function<void(size_t, const Scene&)>& perFrame,
                              const std::function<void(size_t, size_t)>& progress) const {
    const size_t n = frames.size();
    // Tenths of a long list, one after the other (progress in order); each in parallel.
    const size_t blocks = n >= PROGRESS_FRAMES ? 10 : 1;
    std::atomic<size_t> firstBad{n};  // the index of the first bad frame found so far
    std::mutex badMutex;
    std::exception_ptr badError;
    for (size_t b = 0; b < blocks && firstBad.load() == n; ++b) {
        const size_t lo = n * b / blocks, hi = n * (b + 1) / blocks;
        parallelRanges(lo, hi, 256, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                checkInterrupt();
                if (i > firstBad.load(std::memory_order_relaxed)) return;  // a frame before it failed
                try {
                    Scene s = frameScene(frames[i]);
                    if (perFrame) perFrame(i, s);
                } catch (const InputError&) {
                    std::lock_guard lock(badMutex);
                    if (i < firstBad.load()) {
                        firstBad = i;
                        badError = std::current_exception();
                    }
                    return;
                }
            }
        });
        if (progress && blocks > 1 && firstBad.load() == n) progress(hi, n);
    }
    if (badError) std::rethrow_exception(badError);
}

ExprVars Timeline::varsAt(double frame) const {
    return {frame / fps, frame, frameCount / fps, fps};
}

std::string Timeline::hashHex() const {
    return fmt::format("{:016x}", hash);
}

Scene previewScene(const Scene& in) {
    Scene s = in;
    s.image.width = std::max(32, in.image.width / 4);
    s.image.height = std::max(32 * in.image.height / std::max(1, in.image.width), in.image.height / 4);
    s.image.height = std::max(1, s.image.height);
    s.march.zResolution = std::max(64, in.march.zResolution / 4);
    s.image.samples = 1;  // a draft: one ray a pixel
    return s;
}

}  // namespace j4d
