#pragma once
// The centres' shadow rays at a coarser rate where the surface is smooth: a shading tile's centres
// with even x and even y (image coordinates) trace their shadow rays; a centre between them takes
// its lattice neighbours' mean visibility where they agree and lie on its own smooth surface, and
// traces its own rays elsewhere (creases, silhouettes, shadow edges). Everything a centre reads is
// in its own tile, so frames stay bit-identical across thread counts and shards.
// docs/performance.md, "The centres' shadow rays at a coarser rate".

#include <cstddef>
#include <cstdint>
#include <utility>

namespace j4d {

struct ShadeInput;  // render/shading.h

/// Where a centre sample sits on its tile's shadow lattice: the batch indices of its 2 (between
/// two lattice points of a row or a column) or 4 (diagonal) lattice neighbours, all hits of its own
/// tile; count 0 for a lattice point and for a centre whose neighbours are not all there (the tile's
/// edge, a miss), which traces its own shadow rays.
struct ShadowNeighbours {
    int32_t index[4] = {-1, -1, -1, -1};
    int count = 0;
};

/// The shadow lattice of one tile's centre samples: where[i] is sample i's pixel, every one in the
/// tile [x0, x1) x [y0, y1) (at most SHADE_TILE a side, no pixel twice); out[i] its neighbours.
void shadowLattice(const std::pair<int, int>* where, size_t n, int x0, int y0, int x1, int y1, ShadowNeighbours* out);

/// How close a centre's lattice neighbours must be for it to take their mean visibility: their
/// visibilities (after the soft shadows' smoothstep) within AGREE of each other, their mean depth
/// within DEPTH footprints of its own, each normal within BEND degrees of its own.
struct ShadowSettle {
    static constexpr double AGREE = 2.0 / 255;
    static constexpr double DEPTH = 1.0;
    static constexpr double BEND = 5.0;
};

/// Whether centre i settles between its neighbours nb toward one light: each traced its own
/// shadow rays (tracedOwn), is no cut sample, and ShadowSettle holds (footprint: a pixel's angle,
/// so that t * footprint is a footprint at depth t). Then v = their mean visibility vis[].
bool settleBetween(const ShadeInput* in, size_t i, const ShadowNeighbours& nb, const double* vis,
                   const uint8_t* tracedOwn, double footprint, double& v);

}  // namespace j4d
