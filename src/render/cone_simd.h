#pragma once
// Cone chains: empty space proved once for a block of neighbouring rays, so each ray of the
// block starts its own march past it (render/march_simd.h: marchPacket's tStart).

#include <cstddef>
#include <cstdint>

#include "render/packet_march.h"

namespace j4d {

/// A batch of cones, structure of arrays: cone i has the unit axis (ax, ay, az, aw)[i], the spread
/// spread[i] and the interval [t0[i], t1[i]]; tOut[i] receives where its chain ends.
struct ConeBatch {
    size_t count = 0;
    const float *ax = nullptr, *ay = nullptr, *az = nullptr, *aw = nullptr;
    const float *spread = nullptr, *t0 = nullptr, *t1 = nullptr;
    float* tOut = nullptr;
};

/// Cone marching for blocks of neighbouring rays. Each cone has a unit axis and a spread
/// (2 sin of its half-angle: every ray of the block is within spread * t of the axis point at t).
/// Balls that the certificate proves empty are chained along the axis, each shrunk by the
/// cone's width, from t0 until they become too small; tOut is where the chain ends. Every ray of
/// the block is empty before tOut, so its own march can start there. Returns f's applications.
uint64_t coneStart(const PacketMarch& p, const ConeBatch& cones);

}  // namespace j4d
