#pragma once
// Shadow rays: sphere-traced by the field's Newton distance (render/field_simd.h), in float SIMD
// packets with lane refill.


#include "render/field_simd.h"

namespace j4d {

/// Visibility along `count` shadow rays o + t L, t in [0, t1[i]], for one unit direction L.
/// Sphere-traced by the Newton estimate (steps of at least minStep[i]); a sample inside the set
/// blocks the ray (0). tanAngle > 0 gives soft shadows: the penumbra estimate
/// min(d / (tanAngle (t + bias[i]))) clamped to [0, 1] (outside the quaternions d is the larger
/// of two Newton steps: field-inl.h: newtonDistances); tanAngle = 0 gives 0 or 1.
/// A safe step is `safety` times the estimate (shadowSafety); steps go `relax` (>= 1) times as
/// far as that where the balls still meet (shadowRelax). Adds each lane's applications of f to
/// iters[i].
void shadowRays(const FieldPacket& f, size_t count, const float* ox, const float* oy, const float* oz, const float* ow,
                const float light[4], const float* t1, const float* minStep, const float* bias, float tanAngle,
                int maxSteps, float safety, float relax, float* vis, uint32_t* iters);

/// Sphere-tracing steps a shadow ray may take before it counts as lit. Rays that graze the set
/// take many short steps, and 96 let some stop short of their occluders: hard shadows toward
/// the default view's key light (-1, 1, 1, 0), 320x180, against membership every 0.001 along
/// each ray, rays wrong at 96 / 256 / 1024 steps: commutative (safety 0.9) 3.2% / 1.7% / 1.7%,
/// at 0.4 6.1% / 0.47% / 0.16% (so that smaller steps, which need more of them, had looked
/// worse); hypercomplex (0.2) 0.06% at each; quaternion 0.02% / 0% / 0%. The quaternions keep
/// 96: 256 cost their studio frames 8% more shadow-ray time (perf, 1 spp defaults: the last long
/// rays of a tile's batch run alone in their packets) for 4 rays in 16,636.
inline int shadowSteps(Algebra a) {
    return a == Algebra::Quaternion ? 96 : 256;
}

/// The shadow rays' relaxed steps (over-relaxed sphere tracing, Keinert et al. 2014). The 16 spp
/// defaults at 1280x720, all iterations: plain 283.9M, 1.25: 271.0M, 1.5: 263.6M (1 thread 5%
/// faster), 1.75: 261.4M, 2: 269.1M; against plain, 1.5 is 71.9 dB PSNR, 0.05% of pixels more
/// than 1/255 off, along penumbra edges (without the gap check 70.7 dB, and at 2 49 dB).
constexpr float SHADOW_RELAX = 1.5f;

/// Relaxed steps for the quaternions only, where |ab| = |a||b| backs the estimate. Hard shadows
/// of 160x120 frames of three sets against membership every 0.001 along each ray: wrong rays,
/// plain / relaxed, quaternion 2 / 0 of 20804, hypercomplex 616 / 1367 of 17738, complexified
/// quaternions 286 / 492 of 20018 (their zero divisors break the estimate), commutative 127 / 102
/// of 20754. The other algebras keep plain steps (relax 1: the same bits as before relaxing).
inline float shadowRelax(Algebra a) {
    return a == Algebra::Quaternion ? SHADOW_RELAX : 1.0f;
}

/// The share of the Newton estimate a shadow ray's step trusts. Where zero divisors make the
/// estimate overshoot (hypercomplex, complexified quaternions), rays step over occluders. Hard
/// shadows toward the default set's key light (-1, 1, 1, 0), 320x180, against membership every
/// 0.001 along each ray (tests/shading_test.cpp: ShadowProbe), wrong rays at 0.9 / 0.4 / 0.3 /
/// 0.2 / 0.15: hypercomplex 7.3% / 2.4% / 1.1% / 0.06% / 0.02% for 1, 1.7, 2.2, 3.1 and 3.9 times
/// the iterations; cquat 1.8% / 0.03% / 0.01% / 0.02%. At 0.4 the hypercomplex studio frames
/// showed lit patches where the set stood between the surface and the light (beside speckled
/// islands of shadow); at 0.2 the shadow is whole, for 3% more iterations a default frame.
/// The commutative algebra's estimate overshoots too, less: with shadowSteps, at 0.9 / 0.75 /
/// 0.6 / 0.5 / 0.4, 1.7% / 1.4% / 0.67% / 0.49% / 0.47% wrong for 1, 1.17, 1.39, 1.61 and 1.9
/// times the iterations: 0.6. Quaternions keep 0.9 (0% wrong).
inline float shadowSafety(Algebra a) {
    switch (a) {
        case Algebra::Hypercomplex: return 0.2f;
        case Algebra::CQuat: return 0.4f;
        case Algebra::Commutative: return 0.6f;
        default: return 0.9f;
    }
}

}  // namespace j4d
