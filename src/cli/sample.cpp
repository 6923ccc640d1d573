// julia4d sample: one frame's interpolated scene as YAML.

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

int sampleCommand(const std::string& file, int frame, bool preview) {
    Timeline tl = loadWithSets(file, {});
    if (frame < 0 || frame >= tl.frameCount)
        throw InputError(CMDLINE, "--frame",
                         fmt::format("{} is outside the timeline's frames 0-{}", frame, tl.frameCount - 1));
    Scene s = tl.frameScene(frame);
    if (preview) s = previewScene(s);
    std::cout << fmt::format("# {} frame {} (t = {} s)\n", file, frame, frame / tl.fps) << sceneToYaml(s);
    return 0;
}

}  // namespace j4d::cli
