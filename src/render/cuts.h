#pragma once
// Cut planes (scene.cut, Quat's signature feature): 4D half-spaces that cut the set open to show
// its inside. Plane k's removed side is dot(n, p) > offset, n its unit normal (the side the normal
// points to). cut.remove: each (the default) removes every plane's removed side, so two planes
// leave a wedge; overlap removes only the points on every plane's removed side, so three planes
// through the centre take out one octant.
//
// Rays are clipped to their kept stretches in ray setup (render/march.h: rayInterval; with
// overlap a ray may have two, the second marched only where the first misses), so the marchers
// need nothing new: where a cut plane set a stretch's start and its first sample is inside, the
// hit is the plane's cut face (its cap), shaded with the plane's normal. Shadow rays are clipped
// the same way and ambient occlusion taps and penumbrae take the distance into the removed region
// into account (render/lighting.cpp, render/field_simd.h), so the removed part neither shadows nor
// occludes.

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

#include "math/vec4.h"
#include "scene/scene.h"

namespace j4d {

/// What cuts the set open where a hit is the first sample of its ray (Image::cut, RayHit::cut):
/// 0 nothing (a surface hit), CUT_NEAR the near clip, cutPlaneCode(k) the plane in slot k (0-based).
inline constexpr uint8_t CUT_NONE = 0;
inline constexpr uint8_t CUT_NEAR = 1;
constexpr uint8_t cutPlaneCode(int slot) {
    return uint8_t(2 + slot);
}

/// One stretch [t0, t1] of a ray that lies on the kept side; code: what set t0 (CUT_NEAR or a
/// plane's cutPlaneCode), i.e. what cuts the set open where the stretch's first sample is inside.
struct KeptSpan {
    double t0 = 0, t1 = 0;
    uint8_t code = CUT_NEAR;
};

/// The frame's cut planes that are on, with unit normals (scene.cut; zero normals left out).
struct CutSet {
    struct Plane {
        Vec4 normal{0};  // unit, toward the removed side
        double offset = 0;
        int slot = 0;  // 0-based index in scene.cut.planes
    };
    std::array<Plane, CUT_PLANES> planes{};
    int count = 0;
    bool overlap = false;  // cut.remove: overlap (only the common removed region goes) or each

    /// The kept stretches of the ray o + t d, t in [t0, t1] (whose start `code` names): with
    /// `each` at most one, with `overlap` at most two (before and after the removed region).
    /// Writes them to out in order and returns how many.
    int keptSpans(const Vec4& o, const Vec4& d, double t0, double t1, uint8_t code, KeptSpan out[2]) const {
        if (!overlap) {
            for (int k = 0; k < count; ++k) {
                const Plane& p = planes[size_t(k)];
                // dot(n, o + t d) <= offset  <=>  t dot(n, d) <= offset - dot(n, o).
                const double a = glm::dot(p.normal, d), b = p.offset - glm::dot(p.normal, o);
                if (a > 0) {
                    t1 = std::min(t1, b / a);
                } else if (a < 0) {
                    if (b / a > t0) t0 = b / a, code = cutPlaneCode(p.slot);
                } else if (b < 0) {
                    return 0;  // parallel to the plane, on the removed side
                }
            }
            if (!(t1 > t0)) return 0;
            out[0] = {t0, t1, code};
            return 1;
        }
        // The removed region is the intersection of the removed sides: the ray is in it on
        // (enter, leave); the plane it leaves through is the cut face there.
        double enter = -std::numeric_limits<double>::infinity(), leave = std::numeric_limits<double>::infinity();
        uint8_t leaveCode = CUT_NEAR;
        bool removes = count > 0;
        for (int k = 0; k < count && removes; ++k) {
            const Plane& p = planes[size_t(k)];
            // On the removed side: t dot(n, d) > offset - dot(n, o).
            const double a = glm::dot(p.normal, d), b = p.offset - glm::dot(p.normal, o);
            if (a > 0) {
                enter = std::max(enter, b / a);
            } else if (a < 0) {
                if (b / a < leave) leave = b / a, leaveCode = cutPlaneCode(p.slot);
            } else if (b >= 0) {
                removes = false;  // parallel, never on this plane's removed side
            }
        }
        if (!removes || !(leave > enter) || leave <= t0 || enter >= t1) {
            out[0] = {t0, t1, code};
            return 1;
        }
        int n = 0;
        if (enter > t0) out[n++] = {t0, enter, code};
        if (leave < t1) out[n++] = {std::max(t0, leave), t1, leave > t0 ? leaveCode : code};
        return n;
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
