#include "scene/param_ranges.h"

#include <limits>
#include <string_view>

#include "scene/params.h"

namespace j4d {

std::optional<ParamRange> paramRange(const std::string& path) {
    constexpr double INF = std::numeric_limits<double>::infinity();
    const ParamRange coordinate{-MAX_COORDINATE, MAX_COORDINATE};
    struct Entry {
        std::string_view key;
        ParamRange range;
    };
    static const Entry table[] = {
        {"fractal.max_iterations", {1, 100000}},
        {"fractal.bailout", {0, MAX_BAILOUT, true, false}},
        {"fractal.mu", coordinate},
        {"camera.position", coordinate},
        {"camera.target", coordinate},
        {"camera.fov", {0, 180, true, true}},
        {"march.z_resolution", {1, 10000000}},
        {"march.post_steps", {0, 60}},
        {"march.near", {0, INF}},
        {"march.far", {0, INF, true, false}},
        {"march.de_safety", {0, 1, true, false}},
        {"march.de_max_steps", {1, 1000000}},
        {"march.de_epsilon", {0, INF, true, false}},
        {"cut.plane1.normal", coordinate},
        {"cut.plane1.offset", coordinate},
        {"cut.plane2.normal", coordinate},
        {"cut.plane2.offset", coordinate},
        {"cut.plane3.normal", coordinate},
        {"cut.plane3.offset", coordinate},
        {"shading.ambient", {0, 1}},
        {"shading.specular", {0, 10}},
        {"shading.shininess", {0, 10000}},
        {"shading.metallic", {0, 1}},
        {"shading.light_intensity", {0, 1000}},
        {"shading.fill.intensity", {0, 1000}},
        {"shading.shadow_softness", {0, 45}},
        {"shading.ao", {0, 1}},
        {"shading.ao_radius", {0, INF, true, false}},
        {"shading.fog.density", {0, 1e6}},
        {"shading.fog.start", {0, INF}},
        {"shading.exposure", {-20, 20}},
        {"image.width", {1, 16384}},
        {"image.height", {1, 16384}},
        {"image.samples", {1, 256}},
    };
    for (const auto& e : table)
        if (e.key == path) return e.range;
    // Colours: linear RGB, no negative light.
    for (const auto& p : sceneParams())
        if (p.path == path && p.kind == ParamKind::Vector3) return ParamRange{0, INF};
    return std::nullopt;
}

}  // namespace j4d
