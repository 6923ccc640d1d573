#pragma once
// Packet kernels for the lighting: shadow rays and distance taps (ambient occlusion), in float
// on the widest SIMD instruction set (Highway's runtime dispatch, as in march_simd).
//
// The distance is the Newton estimate of the smooth potential G = 2^-m ln|q_m| (the orbit is
// followed past the bailout, up to |q| = 1e4): d = (G - G_s) / |grad G|, where G_s = 2^-n ln(bailout)
// is G's value on the n-iteration set's surface. Membership (the depth contract's test) decides
// what is inside. Each lane depends on its own inputs only, and only +, -, *, /, sqrt and bit
// operations are used (the logarithm is a polynomial of our own), so results are bit-identical
// on every instruction set and whatever other samples share a packet.

#include <cstddef>
#include <cstdint>

#include "math/algebra.h"

namespace j4d {

struct FieldPacket {
    Algebra algebra = Algebra::Quaternion;
    float mu[4] = {0, 0, 0, 0};
    int maxIterations = 8;
    float bailout = 4;
    // Cut planes (render/cuts.h): distances are at least the distance into the removed region,
    // s_k = dot(normal_k, p) - offset_k: max_k s_k for cut.remove each, min_k s_k (where all are
    // positive) for overlap, so the removed part neither occludes nor darkens a penumbra. Shadow
    // rays are clipped to the kept side by the caller.
    int cutCount = 0;
    bool cutOverlap = false;
    float cutNormal[3][4] = {};  // unit normals, toward the removed side
    float cutOffset[3] = {};
};

/// Newton distance estimate to the n-iteration set at `count` points (structure of arrays), as
/// AO takes it (shade_simd.cpp: shadeGrowth); 0 where a point is inside. Adds each lane's
/// applications of f to iters[i].
void fieldDistance(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                   const float* pw, float* d, uint32_t* iters);

/// The potential ln|q_n| at `count` points (fractal/julia.h: potential, in float; orbits that
/// pass |q| = 1e9 stop early and are rescaled), whose gradient gives the surface normal. Adds
/// each lane's applications of f to iters[i].
void fieldPotential(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                    const float* pw, float* g, uint32_t* iters);

/// What the surface colour of `coloring` potential or orbit_trap takes from each of `count`
/// points (structure of arrays), in double, with the scalar code's operations in its order, so
/// the same bits on every instruction set (shading.cpp: albedoAt is the reference):
/// - potential (trap null): the Newton distance |q_m| ln|q_m| / |q'_m| to J, the orbit followed
///   to |q|^2 = radius2 or n + 12 iterations; 0 where |q_m| <= 1;
/// - orbit trap: the orbit's closest approach to `trap` over q_0 .. q_n, until |q| > bailout.
/// Adds each lane's applications of f to iters[i].
struct ColorOrbit {
    Algebra algebra = Algebra::Quaternion;
    double mu[4] = {0, 0, 0, 0};
    int maxIterations = 8;
    double bailout = 4;
    double radius2 = 0;            // potential: where the orbit stops (fractal/julia.h DE_RADIUS2)
    const double* trap = nullptr;  // orbit trap: the trap point (4 values); null = potential
};
void colorOrbits(const ColorOrbit& f, size_t count, const double* px, const double* py, const double* pz,
                 const double* pw, double* value, uint32_t* iters);

/// Visibility along `count` shadow rays o + t L, t in [0, t1[i]], for one unit direction L.
/// Sphere-traced by the Newton estimate (steps of at least minStep[i]); a sample inside the set
/// blocks the ray (0). tanAngle > 0 gives soft shadows: the penumbra estimate
/// min(d / (tanAngle (t + bias[i]))) clamped to [0, 1] (outside the quaternions d is the larger
/// of two Newton steps: shade_simd.cpp, newtonDistances); tanAngle = 0 gives 0 or 1.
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
