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
#include "timeline/yaml_writer.h"

namespace j4d::cli {

namespace fs = std::filesystem;

int sampleCommand(const std::string& file, int frame, bool preview) {
    Timeline tl = loadWithSets(file, {});
    if (frame < 0 || frame >= tl.frameCount)
        throw InputError(CMDLINE, "--frame",
                         fmt::format("{} is outside the timeline's frames 0-{}", frame, tl.frameCount - 1));
    Scene s = tl.frameScene(frame);
    if (preview) s = previewScene(s);
    std::cout << fmt::format("# {} frame {} (t = {} s)\n", file, frame, frame / tl.fps);
    // Formula and audio tracks, as comments: what each contributed at this frame.
    for (const Track& t : tl.tracks) {
        if (t.expr.empty() && !t.isAudio && t.add.empty()) continue;
        std::string form = !t.expr.empty() ? "expr"
                           : t.isAudio     ? fmt::format("audio {:g}-{:g} Hz", t.band.lo, t.band.hi)
                                           : "keys";
        if (t.isAudio && size_t(frame) < t.envelope.size())
            form += fmt::format(", level {:.4f}", t.envelope[size_t(frame)]);
        if (!t.add.empty()) form += " + add";
        std::string values;
        for (double v : t.valueAt(frame, tl.varsAt(frame)))
            values += (values.empty() ? "" : ", ") + fmt::format("{}", v);
        std::cout << fmt::format("# tracks.{}: {} ({})\n", t.target.path, values, form);
    }
    std::cout << sceneToYaml(s);
    return 0;
}

}  // namespace j4d::cli
