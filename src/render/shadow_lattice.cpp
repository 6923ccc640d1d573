// The shadow lattice of a shading tile's centres (render/shadow_lattice.h).
#include "render/shadow_lattice.h"

#include <algorithm>
#include <cmath>

#include "render/shading.h"
#include "render/tiles.h"

namespace j4d {

void shadowLattice(const std::pair<int, int>* where, size_t n, int x0, int y0, int x1, int y1, ShadowNeighbours* out) {
    // The tile's hits by pixel: -1 where the centre missed.
    int32_t at[SHADE_TILE * SHADE_TILE];
    const int w = x1 - x0;
    std::fill_n(at, w * (y1 - y0), -1);
    for (size_t i = 0; i < n; ++i) at[(where[i].second - y0) * w + (where[i].first - x0)] = int32_t(i);
    auto index = [&](int x, int y) {
        return x < x0 || x >= x1 || y < y0 || y >= y1 ? -1 : at[(y - y0) * w + (x - x0)];
    };
    for (size_t i = 0; i < n; ++i) {
        const auto [x, y] = where[i];
        ShadowNeighbours& nb = out[i];
        nb = ShadowNeighbours{};
        const bool oddX = x & 1, oddY = y & 1;
        if (!oddX && !oddY) continue;  // a lattice point
        // The neighbours in scalars, stored one by one: copying a local array of them out read
        // four 4-byte stores back as wider loads, which stalled on store forwarding (perf annotate).
        int32_t i0, i1, i2 = 0, i3 = 0;
        int count = 2;
        if (oddX && oddY) {
            i0 = index(x - 1, y - 1), i1 = index(x + 1, y - 1);
            i2 = index(x - 1, y + 1), i3 = index(x + 1, y + 1);
            count = 4;
        } else if (oddX) {
            i0 = index(x - 1, y), i1 = index(x + 1, y);
        } else {
            i0 = index(x, y - 1), i1 = index(x, y + 1);
        }
        if ((i0 | i1 | i2 | i3) < 0) continue;  // traces its own
        nb.index[0] = i0, nb.index[1] = i1;
        if (count == 4) nb.index[2] = i2, nb.index[3] = i3;
        nb.count = count;
    }
}

bool settleBetween(const ShadeInput* in, size_t i, const ShadowNeighbours& nb, const double* vis,
                   const uint8_t* tracedOwn, double footprint, double& v) {
    static const double bendCos = std::cos(ShadowSettle::BEND * M_PI / 180);
    double lo = 1, hi = 0, sum = 0, depth = 0;
    for (int k = 0; k < nb.count; ++k) {
        const size_t j = size_t(nb.index[k]);
        if (!tracedOwn[j] || in[j].cut != CUT_NONE) return false;
        if (glm::dot(in[i].normal, in[j].normal) < bendCos) return false;  // a crease
        lo = std::min(lo, vis[j]), hi = std::max(hi, vis[j]);
        sum += vis[j], depth += in[j].t;
    }
    if (hi - lo > ShadowSettle::AGREE) return false;  // a shadow's edge
    if (std::abs(depth / nb.count - in[i].t) > ShadowSettle::DEPTH * footprint * in[i].t) return false;  // a silhouette
    v = sum / nb.count;
    return true;
}

}  // namespace j4d
