#pragma once
// Shadow rays: sphere-traced by the field's Newton distance (render/field_simd.h), in float SIMD
// packets with lane refill.


#include <cstddef>
#include <cstdint>

#include "render/field_simd.h"

namespace j4d {

/// A batch of shadow rays toward one light, structure of arrays: ray i starts at (ox, oy, oz,
/// ow)[i] and runs over t in [0, t1[i]] with steps of at least minStep[i] and the penumbra bias
/// bias[i]; vis[i] receives its visibility and iters[i] has its applications of f added.
struct ShadowBatch {
    size_t count = 0;
    const float *ox = nullptr, *oy = nullptr, *oz = nullptr, *ow = nullptr;
    const float *t1 = nullptr, *minStep = nullptr, *bias = nullptr;
    float* vis = nullptr;
    uint32_t* iters = nullptr;
};

/// What the rays of a batch share: the unit direction toward the light and how they step.
struct ShadowLight {
    float dir[4] = {0, 0, 0, 0};
    float tanAngle = 0;  // > 0: soft shadows (the penumbra estimate); 0: hard
    int maxSteps = 0;    // shadowSteps
    float safety = 0;    // shadowSafety
    float relax = 1;     // shadowRelax
};

/// Visibility along `count` shadow rays o + t L, t in [0, t1[i]], for one unit direction L.
/// Sphere-traced by the Newton estimate (steps of at least minStep[i]); a sample inside the set
/// blocks the ray (0). tanAngle > 0 gives soft shadows: the penumbra estimate
/// min(d / (tanAngle (t + bias[i]))) clamped to [0, 1] (d the larger of two Newton steps,
/// field-inl.h: newtonDistances); tanAngle = 0 gives 0 or 1.
/// A safe step is `safety` times the estimate (shadowSafety); steps go `relax` (>= 1) times as
/// far as that where the balls still meet (shadowRelax). Adds each lane's applications of f to
/// iters[i].
void shadowRays(const FieldPacket& f, const ShadowLight& light, const ShadowBatch& rays);

/// Sphere-tracing steps a shadow ray may take before it counts as lit: rays that graze the set take
/// many short steps, and the other algebras need more of them than the quaternions
/// (docs/render-tuning.md: shadow steps).
inline int shadowSteps(Algebra a) {
    return a == Algebra::Quaternion ? 96 : 256;
}

/// The shadow rays' relaxed steps (over-relaxed sphere tracing, Keinert et al. 2014): the fewest
/// iterations of the factors tried (docs/render-tuning.md: shadow relaxation).
constexpr float SHADOW_RELAX = 1.5f;

/// Relaxed steps for the quaternions only, where |ab| = |a||b| backs the estimate; the other
/// algebras' zero divisors break it, and they keep plain steps (docs/render-tuning.md).
inline float shadowRelax(Algebra a) {
    return a == Algebra::Quaternion ? SHADOW_RELAX : 1.0f;
}

/// The share of the Newton estimate a shadow ray's step trusts. Where zero divisors make the
/// estimate overshoot (hypercomplex, complexified quaternions, less so commutative), rays would
/// step over occluders; each algebra's share is the largest that keeps its shadows whole against
/// membership along the rays (tests/shading_test.cpp: ShadowProbe; docs/render-tuning.md).
inline float shadowSafety(Algebra a) {
    switch (a) {
        case Algebra::Hypercomplex: return 0.2f;
        case Algebra::CQuat: return 0.4f;
        case Algebra::Commutative: return 0.6f;
        default: return 0.9f;
    }
}

}  // namespace j4d
