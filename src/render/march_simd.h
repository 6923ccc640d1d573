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
// src/cli/bench.cpp and the tests still reach the probes and the target control through this header.
#include "render/cert_probe.h"
#include "render/cone_simd.h"
#include "render/kernel_rate.h"
#include "render/simd_target.h"

namespace j4d {

/// Marches `count` rays given as structure-of-arrays directions and [t0, t1] intervals.
/// tStart (may be null) is, per ray, a parameter before which the ray is known to be empty
/// (from coneStart); the scan then begins at the first grid sample at or after it.
/// Writes the hit parameter (or +inf) to tHit and returns the number of applications of f.
/// cut (may be null) receives 1 where the hit is the first sample, at t0 (a cut by the near clip).
uint64_t marchPacket(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                     const float* dw, const float* t0, const float* t1, const float* tStart, float* tHit,
                     uint8_t* cut = nullptr);

}  // namespace j4d
