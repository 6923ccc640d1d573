// julia4d render: one still (or one pixel's march with --pixel).

#include "cli/commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <optional>

#include "core/error.h"
#include "io/image_io.h"
#include "io/temp_file.h"
#include "render/march.h"
#include "render/precision.h"
#include "render/renderer.h"
#include "scene/params.h"
#include "pipeline/animation.h"
#include "timeline/inert_keys.h"
#include "timeline/scene_doc.h"
#include "timeline/timeline.h"

namespace j4d::cli {

static void printPixelTrace(const Scene& scene, const std::string& spec) {
    int x = -1, y = -1;
    int used = 0;
    if (std::sscanf(spec.c_str(), "%d,%d%n", &x, &y, &used) != 2 || size_t(used) != spec.size() || x < 0 || y < 0 ||
        x >= scene.image.width || y >= scene.image.height)
        throw InputError(CMDLINE, "--pixel", "expected x,y inside the image, got \"" + spec + "\"");
    Camera cam = makeCamera(scene.camera, scene.image.width, scene.image.height);
    MarchSetup setup = makeMarchSetup(scene);
    Vec4 dir = cam.ray(x, y);
    KeptSpan spans[2];
    const int count = rayIntervals(setup, cam.eye, dir, spans);
    RayHit h = marchRay(setup, cam.eye, dir);
    // Close-ups refine the hit as the frame does (render/precision.h).
    uint64_t more = 0;
    const uint64_t marched = h.iterations;
    h = closeUpHit(hitPrecision(scene, cam, setup), setup, cam.eye, dir, h.t, h.cut, more);
    h.iterations = marched + more;
    std::cout << fmt::format("pixel: [{}, {}]\norigin: [{}, {}, {}, {}]\ndirection: [{}, {}, {}, {}]\n", x, y,
                             cam.eye.x, cam.eye.y, cam.eye.z, cam.eye.w, dir.x, dir.y, dir.z, dir.w);
    // The stretches scanned (two where cut.remove: overlap skips the removed region), and what set
    // each one's start: the near clip ("near") or a cut plane ("plane1" ..).
    for (int i = 0; i < count; ++i)
        std::cout << fmt::format("{}: [{}, {}]\nnear end: {}\n", i ? "interval 2" : "interval", spans[i].t0,
                                 spans[i].t1, cutName(spans[i].code));
    if (!count) std::cout << "interval: none (the ray misses the bounding sphere or the kept side)\n";
    // cut: what cut the set open where the hit is the interval's first sample (near, plane1 ..), else none.
    std::cout << fmt::format("hit: {}\ndepth: {}\ncut: {}\niterations: {}\n", h.hit, h.t, cutName(h.cut), h.iterations);
    if (h.hit) {
        Vec4 p = cam.eye + h.t * dir;
        std::cout << fmt::format("point: [{}, {}, {}, {}]\n", p.x, p.y, p.z, p.w);
    }
}

bool wantPasses(const std::string& passes, const std::string& output) {
    if (passes != "all" && passes != "none")
        throw InputError(CMDLINE, "--passes", "expected all or none, got \"" + passes + "\"");
    std::string ext = std::filesystem::path(output).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return passes == "all" && ext == ".exr";
}

int renderCommand(const RenderArgs& a) {
    // A timeline's frame renders as `animate` renders it: the scene at the frame, and the
    // timeline around it for motion blur and motion vectors.
    std::optional<Timeline> tl;
    SceneDoc doc;
    if (a.scene != "-" && looksLikeTimeline(a.scene)) {
        if (a.frame < 0)
            throw InputError({a.scene, 0, 0}, "",
                             "is a timeline (it has scene:, fps:, frames:, duration:, tracks: or audio:), not a scene: "
                             "render frame N with `julia4d render FILE --frame N -o frame.png` or `julia4d animate FILE "
                             "--frames N -o frame_%05d.png`, or print its scene with `julia4d sample FILE --frame N`");
        tl = loadWithSets(a.scene, a.sets);
        const int frame = a.frame;
        if (frame >= tl->frameCount)
            throw InputError(CMDLINE, "--frame",
                             fmt::format("{} is outside the timeline's frames 0-{}", frame, tl->frameCount - 1));
        if (a.width != -1) tl->base.scene.image.width = a.width;
        if (a.height != -1) tl->base.scene.image.height = a.height;
        doc = tl->base;
        doc.scene = tl->frameScene(frame);
    } else {
        if (a.frame >= 0) throw InputError(CMDLINE, "--frame", "needs a timeline; \"" + a.scene + "\" is a scene");
        doc = loadSceneFile(a.scene);
    }
    for (size_t i = 0; i < (tl ? 0 : a.sets.size()); ++i) applyOverride(doc, a.sets[i], int(i + 1));
    if (!tl)
        for (const auto& w : inertKeyWarnings(doc)) std::cerr << w << "\n";
    if (a.width != -1) {
        doc.scene.image.width = a.width;
        doc.locs["image.width"] = {"command line (--width)", 0, 0};
    }
    if (a.height != -1) {
        doc.scene.image.height = a.height;
        doc.locs["image.height"] = {"command line (--height)", 0, 0};
    }
    doc.validate();
    // --pixel prints a trace; -o is needed only without it (and with it, the image is written too).
    if (a.output.empty()) {
        if (a.pixel.empty()) throw InputError(CMDLINE, "--output", "is required");
        if (!a.statsFile.empty()) throw InputError(CMDLINE, "--stats", "needs -o: --pixel alone renders no image");
        printPixelTrace(doc.scene, a.pixel);
        return 0;
    }
    if (!a.pixel.empty() && a.output == "-")
        throw InputError(CMDLINE, "--pixel", "prints its trace on stdout, where -o - sends the image");
    if (!isImagePath(a.output) && a.output != "-")
        throw InputError(
            CMDLINE, "--output",
            "unknown image extension in \"" + a.output + "\" (use .png, .tif, .exr or .jpg, or - for a PNG on stdout)");
    checkOutputPath(a.output, "--output");
    if (!a.statsFile.empty()) checkOutputPath(a.statsFile, "--stats");
    if (a.output == "-" && a.statsFile == "-") throw InputError(CMDLINE, "--stats", "the image already goes to stdout");
    checkDistinctPaths({{"scene", a.scene, NamedPath::Input},
                        {"--output", a.output, NamedPath::Output},
                        {"--stats", a.statsFile, NamedPath::Output}});
    requireImageWriter(a.output);  // before the render, not after it
    if (!a.pixel.empty()) printPixelTrace(doc.scene, a.pixel);
    RenderStats stats;
    RenderOptions opt;
    opt.threads = a.threads;
    opt.passes = wantPasses(a.passes, a.output);
    opt.cancel = &g_interrupted;
    if (tl) opt.sceneAt = animationSceneAt(*tl, std::max(0, a.frame), false);
    Image img = render(doc.scene, opt, &stats);
    writeImage(img, a.output);
    if (!a.statsFile.empty()) writeFileAtomic(a.statsFile, statsJson(stats, doc.scene));
    return 0;
}

}  // namespace j4d::cli
