#include "scene/validate.h"

#include <cmath>
#include <fmt/format.h>

#include "core/error.h"
#include "scene/camera_frame.h"
#include "scene/params.h"

namespace j4d {

namespace {

bool outside(const ParamRange& r, double v) {
    return v < r.lo || v > r.hi || (r.loOpen && v == r.lo) || (r.hiOpen && v == r.hi);
}

std::string rangeMessage(const ParamRange& r, double v) {
    if (r.message) return fmt::format(fmt::runtime(r.message), v);
    if (r.lo == 0 && std::isinf(r.hi)) return r.loOpen ? "must be positive" : "must not be negative";
    if (r.lo == 0 && r.loOpen && v <= 0) return "must be positive";
    return fmt::format("{} is out of range [{}, {}]", v, r.lo, r.hi);
}

}  // namespace

void validateScene(const Scene& s, const std::function<SourceLoc(const std::string&)>& locOf) {
    auto fail = [&](const std::string& key, const std::string& msg) { throw InputError(locOf(key), key, msg); };
    for (const auto& p : sceneParams()) {
        if (p.kind == ParamKind::Enum || isAuto(s, p)) continue;
        for (double x : getNumeric(s, ParamTarget{&p, -1, p.path}))
            if (!std::isfinite(x)) fail(p.path, "must be a finite number");
    }
    // Ahead of the ranges: near: 3, far: -2 is reported as this, not as far below its range.
    if (s.march.nearPlane && s.march.farPlane && *s.march.farPlane <= *s.march.nearPlane)
        fail("march.far", "must be greater than march.near");
    for (const auto& p : sceneParams()) {
        if (!p.range || isAuto(s, p)) continue;
        for (double x : getNumeric(s, ParamTarget{&p, -1, p.path}))
            if (outside(*p.range, x)) fail(p.path, rangeMessage(*p.range, x));
    }
    // Rules that are not one key's interval.
    if (s.camera.bokehBlades != 0 && (s.camera.bokehBlades < 3 || s.camera.bokehBlades > 16))
        fail("camera.bokeh_blades", fmt::format("{} is out of range [3, 16]", double(s.camera.bokehBlades)));
    const ShadingParams& sh = s.shading;
    if (glm::length(sh.light.direction) == 0) fail("shading.light", "must not be the zero vector");
    if (glm::length(sh.fill.direction) == 0) fail("shading.fill.direction", "must not be the zero vector");
    if (double(s.image.width) * s.image.height > 100e6) fail("image.width", "the image has more than 100 megapixels");
    if (const Vec2 f = s.camera.focusPixel;
        (f.x >= 0 || f.y >= 0) && !(f.x >= 0 && f.x < s.image.width && f.y >= 0 && f.y < s.image.height))
        fail("camera.focus_pixel", fmt::format("[{}, {}] is outside the {}x{} image (negative = off)", f.x, f.y,
                                               s.image.width, s.image.height));
    std::string key, why;
    if (!cameraProblem(s.camera, key, why)) return;
    fail(key, why);
}

}  // namespace j4d
