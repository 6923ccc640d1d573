// julia4d validate: check a timeline or a scene without rendering.

#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "fractal/queries.h"
#include "io/frame_sequence.h"
#include "io/image_io.h"
#include "io/video.h"
#include "pipeline/animation.h"
#include "render/renderer.h"
#include "timeline/inert_keys.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace fs = std::filesystem;

/// "3", "3-7" or "3-7, 12, 20-24": a sorted list of frames as ranges.
std::string frameRanges(const std::vector<int>& frames) {
    std::string out;
    for (size_t i = 0; i < frames.size();) {
        size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        out += (out.empty() ? "" : ", ") +
               (i == j ? std::to_string(frames[i]) : fmt::format("{}-{}", frames[i], frames[j]));
        i = j + 1;
    }
    return out;
}

/// The eye inside the set is legal (the near clip then cuts the set open, and the cut is shaded
/// flat) but rarely meant, so validate says where it happens.
void warnEyeInside(const SourceLoc& loc, const std::string& where) {
    std::cerr << fmt::format(
        "{}: warning: camera.position: the eye is inside the set{}; the near clip cuts the set open there\n",
        loc.str(), where);
}

int validateCommand(const std::string& file) {
    if (looksLikeTimeline(file)) {
        Timeline tl = loadWithSets(file, {});
        // Every frame, in parallel (results as in order); progress on long timelines.
        std::vector<int> all(size_t(tl.frameCount));
        for (int f = 0; f < tl.frameCount; ++f) all[size_t(f)] = f;
        std::vector<char> eyeInside(all.size(), 0);
        tl.validateFrames(
            all, [&](size_t i, const Scene& s) { eyeInside[i] = eyeInsideSet(s); },
            [&](size_t done, size_t total) {
                std::cerr << fmt::format("validate: {} of {} frames checked\n", done, total);
            });
        std::vector<int> inside;
        for (size_t i = 0; i < all.size(); ++i)
            if (eyeInside[i]) inside.push_back(all[i]);
        if (!inside.empty()) {
            // At the track that moves the eye, if one does (the last one wins, as in evaluate()).
            SourceLoc loc = tl.base.locOf("camera.position");
            for (const Track& t : tl.tracks)
                if (t.target.param->path == "camera.position" || t.target.param->path.rfind("camera.rotate.", 0) == 0)
                    loc = t.loc;
            warnEyeInside(loc, " in frames " + frameRanges(inside));
        }
        std::cout << fmt::format("{}: ok: timeline, {} frames at {} fps, {} tracks, {}x{}\n", file, tl.frameCount,
                                 tl.fps, tl.tracks.size(), tl.base.scene.image.width, tl.base.scene.image.height);
    } else {
        SceneDoc doc = loadSceneFile(file);
        for (const auto& w : inertKeyWarnings(doc)) std::cerr << w << "\n";
        if (eyeInsideSet(doc.scene)) warnEyeInside(doc.locOf("camera.position"), "");
        std::cout << fmt::format("{}: ok: scene, {}x{}\n", file, doc.scene.image.width, doc.scene.image.height);
    }
    return 0;
}

}  // namespace j4d::cli
