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
//   hybrid    poststep's exact grid and bisection, but grid samples inside a ball that the
//             level-set distance estimate proves empty are skipped. Wherever the estimate is a
//             true lower bound the result is poststep's, sample for sample.
//
// near/far "auto" clip each ray to a sphere that provably holds the whole set: every inside
// point satisfies |q_1| <= bailout and |q^2| >= m |q|^2 (m = SQR_NORM_MIN), so
// |q_0| <= sqrt((bailout + |mu|) / m).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "fractal/julia.h"
#include "render/camera.h"
#include "scene/scene.h"

namespace j4d {

struct RayHit {
    double t = std::numeric_limits<double>::infinity();  // +inf = miss
    bool hit = false;
    uint64_t iterations = 0;
};

/// Everything a ray march needs, prepared once per frame.
struct MarchSetup {
    FractalParams fractal;
    MarchParams march;
    double boundRadius = 0;  // radius of the sphere holding the set
    double pixelAngle = 0;   // pixel footprint per unit distance (for de_epsilon)
};

MarchSetup makeMarchSetup(const Scene& scene);

/// Radius of a sphere about the origin that contains the whole n-iteration set.
double boundingRadius(const FractalParams& f);

/// The [near, far] interval a ray scans; false if the ray cannot meet the set.
inline bool rayInterval(const MarchSetup& s, const Vec4& o, const Vec4& d, double& t0, double& t1) {
    bool autoNear = !s.march.nearPlane, autoFar = !s.march.farPlane;
    double sNear = 0, sFar = 0;
    if (autoNear || autoFar) {
        // |o + t d|^2 = R^2 with |d| = 1.
        double b = glm::dot(o, d);
        double c = glm::dot(o, o) - s.boundRadius * s.boundRadius;
        double disc = b * b - c;
        if (disc < 0) return false;
        double sq = std::sqrt(disc);
        sNear = std::max(0.0, -b - sq);
        sFar = -b + sq;
        if (sFar <= 0) return false;
    }
    t0 = autoNear ? sNear : *s.march.nearPlane;
    t1 = autoFar ? sFar : *s.march.farPlane;
    return t1 > t0;
}

/// Marches one ray (any algebra, any method).
RayHit marchRay(const MarchSetup& s, const Vec4& origin, const Vec4& dir);

/// Point queries, for tests and --pixel traces.
bool insideSet(const FractalParams& f, const Vec4& p, uint64_t* iterations = nullptr);
double distanceEstimate(const FractalParams& f, const Vec4& p, DEForm form, uint64_t* iterations = nullptr);
double fieldPotential(const FractalParams& f, const Vec4& p, uint64_t* iterations = nullptr);

inline Q4<double> toQ(const Vec4& v) {
    return {v.x, v.y, v.z, v.w};
}
inline JuliaConst<double> juliaConst(const FractalParams& f) {
    return {toQ(f.mu), f.maxIterations, f.bailout, f.bailout * f.bailout};
}

}  // namespace j4d
