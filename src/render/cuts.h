#pragma once
// Cut planes (scene.cut, Quat's signature feature): 4D half-spaces that cut the set open to show
// its inside. A point is rendered only on the kept side of every plane that is on,
// dot(n, p) <= offset with n the unit normal, so each plane removes the side its normal points to.
//
// Rays are clipped to the kept side in ray setup (render/march.h: rayInterval), so the marchers
// need nothing new: where a plane raised a ray's near end and the first sample is inside, the hit
// is the plane's cut face (its cap), shaded with the plane's normal. Shadow rays are clipped the
// same way and ambient occlusion taps take the distance into the removed side into account
// (render/shading.cpp), so the removed part neither shadows nor occludes.

#include <algorithm>
#include <array>
#include <cstdint>

#include "math/vec4.h"
#include "scene/scene.h"

namespace j4d {

/// What cuts the set open where a hit is the first sample of its ray (Image::cut, RayHit::cut):
/// 0 nothing (a surface hit), CUT_NEAR the near clip, cutPlaneCode(k) the plane in slot k (0-based).
inline constexpr uint8_t CUT_NONE = 0;
inline constexpr uint8_t CUT_NEAR = 1;
constexpr uint8_t cutPlaneCode(int slot) { return uint8_t(2 + slot); }

/// The frame's cut planes that are on, with unit normals (scene.cut; zero normals left out).
struct CutSet {
    struct Plane {
        Vec4 normal{0};   // unit, toward the removed side
        double offset = 0;
        int slot = 0;     // 0-based index in scene.cut.planes
    };
    std::array<Plane, CUT_PLANES> planes{};
    int count = 0;

    /// Clips the ray o + t d (t in [t0, t1]) to the kept side of every plane; false if nothing
    /// is left. When a plane raises t0, code becomes its cutPlaneCode.
    bool clip(const Vec4& o, const Vec4& d, double& t0, double& t1, uint8_t& code) const {
        for (int k = 0; k < count; ++k) {
            const Plane& p = planes[size_t(k)];
            // dot(n, o + t d) <= offset  <=>  t dot(n, d) <= offset - dot(n, o).
            const double a = glm::dot(p.normal, d), b = p.offset - glm::dot(p.normal, o);
            if (a > 0) {
                t1 = std::min(t1, b / a);
            } else if (a < 0) {
                if (b / a > t0) t0 = b / a, code = cutPlaneCode(p.slot);
            } else if (b < 0) {
                return false;  // parallel to the plane, on the removed side
            }
        }
        return t1 > t0;
    }

    /// The unit normal of the cap a cut code names (code >= cutPlaneCode(0)).
    const Vec4& capNormal(uint8_t code) const {
        for (int k = 0; k < count; ++k)
            if (cutPlaneCode(planes[size_t(k)].slot) == code) return planes[size_t(k)].normal;
        return planes[0].normal;
    }
};

CutSet makeCutSet(const CutParams& cut);

/// "none", "near" or "plane1" .. "plane3": what a cut code means (for --pixel).
const char* cutName(uint8_t code);

}  // namespace j4d
