#pragma once
// Cone chains: empty space proved once for a block of neighbouring rays, so each ray of the
// block starts its own march past it (render/march_simd.h: marchPacket's tStart).

#include <cstddef>
#include <cstdint>

#include "render/packet_march.h"

namespace j4d {

/// Cone marching for blocks of neighbouring rays. Each cone has a unit axis and a spread
/// (2 sin of its half-angle: every ray of the block is within spread * t of the axis point at t).
/// Balls that the certificate proves empty are chained along the axis, each shrunk by the
/// cone's width, from t0 until they become too small; tOut is where the chain ends. Every ray of
/// the block is empty before tOut, so its own march can start there. Returns f's applications.
uint64_t coneStart(const PacketMarch& p, size_t count, const float* ax, const float* ay, const float* az,
                   const float* aw, const float* spread, const float* t0, const float* t1, float* tOut);

}  // namespace j4d
