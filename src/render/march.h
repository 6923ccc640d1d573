#pragma once
// Finding where a ray first enters the n-iteration Julia set (paper sections 3 and 7).
//
//   fixed     samples t_k = near + k (far - near) / z_resolution, k = 0..z_resolution;
//             the first inside sample is the hit.
//   poststep  then bisects (eq. 11): post_steps moves of half the previous distance, the first
//             half a z-step back, backward while inside and forward while outside.
//   de        Hart, Sandin & Kauffman's unbounding volumes: step by the distance estimate until
//             it falls below de_epsilon pixel footprints. It finds the limit set J, which lies
//             inside the n-iteration set the other methods show.
//   hybrid    poststep's exact grid and bisection, but grid samples inside a ball that a
//             ball-arithmetic certificate (fractal/julia.h) proves empty are skipped. The
//             certificate is a proof, so the result is poststep's, sample for sample.
//
// Every method: when a ray's first sample (at near) is already inside, the hit is at t = near
// exactly and flagged as a cut (the near clip cuts the set open; shading uses the clip's normal).
// Depth is never below near.
//
// Cut planes (scene.cut) clip each ray's interval further to the kept side of every plane; the
// grid (and the depth contract's samples) then spans the clipped interval. When a plane raised
// near, a first-sample hit is that plane's cut face (its cap), flagged with the plane's code.
// Without planes nothing changes.
//
// near/far "auto" clip each ray to a sphere that provably holds the whole set: every inside
// point satisfies |q_1| <= bailout and |q^2| >= m |q|^2 (m = SQR_NORM_MIN), so
// |q_0| <= sqrt((bailout + |mu|) / m).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "fractal/detail.h"
#include "core/image.h"
#include "fractal/queries.h"
#include "render/camera.h"
#include "render/cuts.h"
#include "scene/scene.h"

namespace j4d {

struct RayHit {
    double t = std::numeric_limits<double>::infinity();  // +inf = miss
    bool hit = false;
    uint8_t cut = CUT_NONE;  // the first sample (at near) is inside: who cut the set there
    uint64_t iterations = 0;
};

/// Everything a ray march needs, prepared once per frame.
struct MarchSetup {
    FractalParams fractal;
    MarchParams march;
    CutSet cuts;             // the cut planes that are on
    double boundRadius = 0;  // radius of the sphere holding the set
    double pixelAngle = 0;   // pixel footprint per unit distance (for de_epsilon)
    DetailLevel detail;      // fractal.detail: pixel: the level along the rays (off: fixed)
};

MarchSetup makeMarchSetup(const Scene& scene);

/// fractal.detail's level for a frame seen from `eye` (fractal/detail.h: detailLevel): the
/// farthest t any of its rays reaches is far, or |eye| + the set's radius, plus the lens.
DetailLevel frameDetail(const Scene& scene, const Vec4& eye, double pixelAngle);

/// The set that shadow rays, AO taps and gradient normals see: the scene's own under fixed; under
/// pixel the fixed set of floor(nu(nearest)) + 2 iterations, inside every hit's set at or past
/// `nearest` (the frame's nearest hit), so no secondary ray meets its own surface
/// (docs/detail.md).
FractalParams shadingFractal(const Scene& scene, double pixelAngle, double nearest);

/// The least finite depth of a depth buffer (+inf if none).
double nearestDepth(const FloatBuffer& depth);

/// The stretches of [near, far] a ray scans, in order, after the cut planes (none: one; `each`:
/// at most one; `overlap`: at most two, the second scanned only where the first misses). Returns
/// how many (0 if the ray cannot meet the kept part of the set). Each span's grid is its own:
/// t_k = t0 + k (t1 - t0) / z_resolution.
inline int rayIntervals(const MarchSetup& s, const Vec4& o, const Vec4& d, KeptSpan out[2]) {
    bool autoNear = !s.march.nearPlane, autoFar = !s.march.farPlane;
    double sNear = 0, sFar = 0;
    if (autoNear || autoFar) {
        // |o + t d|^2 = R^2 with |d| = 1.
        double b = glm::dot(o, d);
        double c = glm::dot(o, o) - s.boundRadius * s.boundRadius;
        double disc = b * b - c;
        if (disc < 0) return 0;
        double sq = std::sqrt(disc);
        sNear = std::max(0.0, -b - sq);
        sFar = -b + sq;
        if (sFar <= 0) return 0;
    }
    const double t0 = autoNear ? sNear : *s.march.nearPlane;
    const double t1 = autoFar ? sFar : *s.march.farPlane;
    if (!(t1 > t0)) return 0;
    if (s.cuts.count) return s.cuts.keptSpans(o, d, t0, t1, CUT_NEAR, out);
    out[0] = {t0, t1, CUT_NEAR};
    return 1;
}

/// Whether rayIntervals is only the sphere clip (near and far auto, no cut planes), which
/// rowIntervals computes for many rays at once.
inline bool sphereClipOnly(const MarchSetup& s) { return !s.march.nearPlane && !s.march.farPlane && !s.cuts.count; }

/// rayIntervals for n rays from o (components in dx .. dw) where sphereClipOnly(s): ok[i] says
/// whether ray i has a stretch, [t0[i], t1[i]] (code CUT_NEAR). The same operations as
/// rayIntervals, so the same bits, in a loop the compiler vectorises.
void rowIntervals(const MarchSetup& s, const Vec4& o, int n, const double* dx, const double* dy, const double* dz,
                  const double* dw, double* t0, double* t1, uint8_t* ok);

/// The first stretch a ray scans (rayIntervals); false if there is none.
inline bool rayInterval(const MarchSetup& s, const Vec4& o, const Vec4& d, double& t0, double& t1) {
    KeptSpan spans[2];
    if (!rayIntervals(s, o, d, spans)) return false;
    t0 = spans[0].t0, t1 = spans[0].t1;
    return true;
}

/// Marches one ray (any algebra, any method).
RayHit marchRay(const MarchSetup& s, const Vec4& origin, const Vec4& dir);

}  // namespace j4d
