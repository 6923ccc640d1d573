#include "timeline/inert_keys.h"

#include <algorithm>
#include <fmt/format.h>
#include <tuple>
#include <functional>

#include "timeline/timeline.h"

namespace j4d {

namespace {

/// Keys that do nothing while `inert` holds; `conditions` are the keys `inert` reads, `why` says
/// what to change.
struct Rule {
    std::vector<std::string> keys;
    std::vector<std::string> conditions;
    std::function<bool(const Scene&)> inert;
    std::function<std::string(const Scene&)> why;
};

const char* coloringName(Coloring c) {
    return COLORING_NAMES[size_t(c)].data();
}

const std::vector<Rule>& rules() {
    static const std::vector<Rule> table = {
        {{"shading.color"},
         {"shading.coloring"},
         [](const Scene& s) { return s.shading.coloring != Coloring::Flat; },
         [](const Scene& s) {
             return fmt::format("shading.coloring is {}, which takes its colours from shading.palette (set "
                                "coloring: flat to use it)",
                                coloringName(s.shading.coloring));
         }},
        {{"shading.palette.low", "shading.palette.mid", "shading.palette.high", "shading.palette.offset",
          "shading.palette.scale"},
         {"shading.coloring"},
         [](const Scene& s) { return s.shading.coloring == Coloring::Flat; },
         [](const Scene&) { return std::string("shading.coloring is flat, which uses shading.color"); }},
        {{"shading.trap"},
         {"shading.coloring"},
         [](const Scene& s) { return s.shading.coloring != Coloring::OrbitTrap; },
         [](const Scene& s) {
             return fmt::format("shading.coloring is {}, not orbit_trap", coloringName(s.shading.coloring));
         }},
        {{"shading.shadow_softness"},
         {"shading.shadows"},
         [](const Scene& s) { return s.shading.shadows != Shadows::Soft; },
         [](const Scene& s) {
             return fmt::format("shading.shadows is {}, not soft", SHADOWS_NAMES[size_t(s.shading.shadows)]);
         }},
        {{"shading.light_shadows", "shading.fill.shadows"},
         {"shading.shadows"},
         [](const Scene& s) { return s.shading.shadows == Shadows::None; },
         [](const Scene&) { return std::string("shading.shadows is none"); }},
        {{"shading.fog.start", "shading.fog.color"},
         {"shading.fog.density"},
         [](const Scene& s) { return s.shading.fog.density == 0; },
         [](const Scene&) { return std::string("shading.fog.density is 0 (no fog)"); }},
        {{"shading.ao_radius"},
         {"shading.ao"},
         [](const Scene& s) { return s.shading.ao == 0; },
         [](const Scene&) { return std::string("shading.ao is 0 (no occlusion)"); }},
        {{"shading.fill.direction", "shading.fill.color", "shading.fill.shadows"},
         {"shading.fill.intensity"},
         [](const Scene& s) { return s.shading.fill.intensity == 0; },
         [](const Scene&) { return std::string("shading.fill.intensity is 0 (no fill light)"); }},
        {{"shading.shininess", "shading.specular_color", "shading.metallic"},
         {"shading.specular"},
         [](const Scene& s) { return s.shading.specular == 0; },
         [](const Scene&) { return std::string("shading.specular is 0 (no highlight)"); }},
        {{"march.de_safety", "march.de_max_steps", "march.de_epsilon"},
         {"march.method"},
         [](const Scene& s) { return s.march.method != Method::DE; },
         [](const Scene& s) {
             return fmt::format("march.method is {}; only de steps by the distance estimate",
                                METHOD_NAMES[size_t(s.march.method)]);
         }},
        {{"march.post_steps"},
         {"march.method"},
         [](const Scene& s) { return s.march.method == Method::Fixed || s.march.method == Method::DE; },
         [](const Scene& s) {
             return fmt::format("march.method is {}; only poststep and hybrid bisect",
                                METHOD_NAMES[size_t(s.march.method)]);
         }},
        {{"image.adaptive", "image.filter"},
         {"image.samples"},
         [](const Scene& s) { return s.image.samples == 1; },
         [](const Scene&) { return std::string("image.samples is 1 (one ray per pixel)"); }},
    };
    return table;
}

}  // namespace

std::vector<std::string> inertKeyWarnings(const SceneDoc& doc, const std::vector<Track>& tracks) {
    auto driven = [&](const std::string& key) -> const Track* {
        for (const Track& t : tracks)
            if (t.target.param->path == key) return &t;
        return nullptr;
    };
    std::vector<std::pair<SourceLoc, std::string>> found;
    for (const Rule& r : rules()) {
        bool animated = false;
        for (const auto& c : r.conditions) animated = animated || driven(c);
        if (animated || !r.inert(doc.scene)) continue;
        for (const auto& key : r.keys) {
            SourceLoc loc;
            if (const Track* t = driven(key))
                loc = t->loc;
            else if (auto it = doc.locs.find(key); it != doc.locs.end())
                loc = it->second;
            else
                continue;  // left at its default: nothing to say
            found.emplace_back(loc, fmt::format("{}: warning: {}: has no effect: {}", loc.str(), key, r.why(doc.scene)));
        }
    }
    // camera.path flies along the camera.position track: without one it does nothing
    // (timeline/camera_path.h). A path key counts where it is on (non-default) or a track drives it.
    if (!driven("camera.position")) {
        const CameraPathParams& path = doc.scene.camera.path;
        for (const auto& [key, on] : {std::pair<std::string, bool>{"camera.path.look_ahead", path.lookAhead != 0},
                                      std::pair<std::string, bool>{"camera.path.bank", path.bank != 0}}) {
            SourceLoc loc;
            if (const Track* t = driven(key))
                loc = t->loc;
            else if (auto it = doc.locs.find(key); on && it != doc.locs.end())
                loc = it->second;
            else
                continue;
            found.emplace_back(loc, fmt::format("{}: warning: {}: has no effect: there is no camera.position track "
                                                "(the path is that track's keys)",
                                                loc.str(), key));
        }
    }
    // In the order of the file.
    std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
        return std::tie(a.first.file, a.first.line, a.first.column) < std::tie(b.first.file, b.first.line, b.first.column);
    });
    std::vector<std::string> out;
    for (auto& f : found) out.push_back(std::move(f.second));
    return out;
}

}  // namespace j4d
