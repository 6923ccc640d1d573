#pragma once
// Packing a depth tile's primary rays for the packet marcher, on the widest SIMD instruction set
// (Highway's runtime dispatch, as in march_simd): the rays that meet the set's sphere are kept,
// square pixel block by block (PACK_BLOCK) so that neighbouring lanes stay coherent, and each
// block gets the cone that covers its kept rays. The operations are the scalar code's, lane by lane and in its order
// (double, no fused multiply-adds), so every instruction set gives the same bits.

#include <cstddef>
#include <cstdint>

namespace j4d {

/// A tile [x0, x1) x [y0, y1) of primary rays, row-major in the tile (ray r = (y - y0) * width + x - x0).
/// Each array holds PACK_SLACK entries past the last ray, which the kernel may read (and ignore).
struct TileRayRows {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    const double *dx = nullptr, *dy = nullptr, *dz = nullptr, *dw = nullptr;  // unit directions
    const double *t0 = nullptr, *t1 = nullptr;  // the first stretch the ray scans, where ok[r]
    const uint8_t* ok = nullptr;                // nonzero: the ray has a stretch
    // Each block's cone axis (a unit vector), blocks row-major: ceil((x1 - x0) / PACK_BLOCK) a row.
    const double *ax = nullptr, *ay = nullptr, *az = nullptr, *aw = nullptr;
};

/// A cone block's side in pixels (blocks are square; at the tile's right and bottom edges they may
/// be cut short). 4 measured fastest: 8 took a paper-look frame 1.16 times as long, 2 1.14 times.
constexpr int PACK_BLOCK = 4;

/// Entries past the last one that TileRayRows' arrays hold, and PackedRays' arrays take.
constexpr size_t PACK_SLACK = 4;

/// The kept rays in block order (within a block, row by row), and the blocks that kept any.
/// Ray arrays hold the tile's ray count plus PACK_SLACK; block arrays one per block, and
/// blockStart one more.
struct PackedRays {
    float *dx, *dy, *dz, *dw, *t0, *t1;  // direction and stretch, rounded to float
    int32_t *px, *py;                    // the ray's pixel
    // Per kept block: its rays are [blockStart[b], blockStart[b + 1]); cone axis (float), the
    // widest lean max |d - axis|^2 of its rays, as 2 - 2 d.axis (0 at least), and the union
    // of their stretches.
    int32_t* blockStart;
    float *cx, *cy, *cz, *cw, *c0, *c1;
    double* wide;
    size_t rays = 0, blocks = 0;  // how many were kept (outputs)
};

/// Packs the rays of `in` into `out`.
void packTileRays(const TileRayRows& in, PackedRays& out);

}  // namespace j4d
