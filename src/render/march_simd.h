#pragma once
// The packet marcher: fixed, poststep and hybrid over many rays at once, in float, on the
// widest SIMD instruction set the processor has (Highway's runtime dispatch: SSE4, AVX2,
// AVX-512 ...). Lanes run the same state machine as the scalar reference in march.cpp:
// grid samples, certified skips (hybrid) and post-steps, masked per lane.
//
// Results are the same on every instruction set: membership uses only +, - and *, and the
// empty-space certificate (fractal/julia.h, computed here in float with its rounding
// allowances) only decides which grid samples are skipped, never where the hit is.

#include <cstddef>
#include <cstdint>

#include "render/packet_march.h"

namespace j4d {

/// A batch of rays for the marcher, structure of arrays: ray i has the direction (dx, dy, dz,
/// dw)[i] from the eye and the interval [t0[i], t1[i]]; tStart (may be null) and the outputs
/// tHit and cut (may be null) are as marchPacket says. The eye is PacketMarch::origin, or where
/// ox is not null ray i's own (ox, oy, oz, ow)[i]: rays of several eyes (a blurred frame's
/// views) in one call, each marched as it would be with its eye as the origin.
struct RayBatch {
    size_t count = 0;
    const float *dx = nullptr, *dy = nullptr, *dz = nullptr, *dw = nullptr;
    const float *t0 = nullptr, *t1 = nullptr, *tStart = nullptr;
    float* tHit = nullptr;
    uint8_t* cut = nullptr;
    const float *ox = nullptr, *oy = nullptr, *oz = nullptr, *ow = nullptr;
};

/// Marches `count` rays given as structure-of-arrays directions and [t0, t1] intervals.
/// tStart (may be null) is, per ray, a parameter before which the ray is known to be empty
/// (from coneStart); the scan then begins at the first grid sample at or after it.
/// Writes the hit parameter (or +inf) to tHit and returns the number of applications of f.
/// cut (may be null) receives 1 where the hit is the first sample, at t0 (a cut by the near clip).
uint64_t marchPacket(const PacketMarch& p, const RayBatch& rays);

}  // namespace j4d
