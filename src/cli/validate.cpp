// julia4d validate: check a timeline or a scene without rendering.

#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/frame_sequence.h"
#include "io/image_io.h"
#include "io/video.h"
#include "pipeline/animation.h"
#include "render/renderer.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace fs = std::filesystem;

int validateCommand(const std::string& file) {
    if (looksLikeTimeline(file)) {
        Timeline tl = loadWithSets(file, {});
        std::cout << fmt::format("{}: ok: timeline, {} frames at {} fps, {} tracks, {}x{}\n", file, tl.frameCount,
                                 tl.fps, tl.tracks.size(), tl.base.scene.image.width, tl.base.scene.image.height);
    } else {
        SceneDoc doc = loadSceneFile(file);
        std::cout << fmt::format("{}: ok: scene, {}x{}\n", file, doc.scene.image.width, doc.scene.image.height);
    }
    return 0;
}

}  // namespace j4d::cli
