// Shading under fractal.detail: pixel (render/shading.h: shadeAtLevels): each hit's secondary
// rays and normal see a fixed set just inside its own level's (docs/detail.md).

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "render/shading.h"

namespace j4d {

void shadeAtLevels(const ShadingContext& ctx, const Camera& cam, ShadeInput* in, size_t n, const uint8_t* need,
                   bool gradient, ShadeResult* out, uint64_t& iters, const ShadowNeighbours* lattice) {
    if (!ctx.detail.on) {
        if (gradient) gradientNormals(ctx.shade, cam, in, n, need, iters);
        shadeHits(ctx, in, n, out, lattice);
        return;
    }
    // floor(nu) + 1 >= nu: the set S_m lies inside S(nu), so no shadow ray, AO tap or normal
    // tap meets the surface it leaves; within a group the packets run as under fixed.
    thread_local std::vector<int> level;
    thread_local std::vector<size_t> order;
    thread_local std::vector<ShadeInput> group;
    thread_local std::vector<uint8_t> groupNeed;
    thread_local std::vector<ShadeResult> groupOut;
    level.resize(n);
    order.resize(n);
    for (size_t i = 0; i < n; ++i)
        level[i] = std::min(int(std::floor(ctx.detail.level(in[i].t))) + 1, ctx.detail.levelIterations);
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return level[a] < level[b]; });
    for (size_t from = 0; from < n;) {
        size_t to = from;
        while (to < n && level[order[to]] == level[order[from]]) ++to;
        group.clear(), groupNeed.clear();
        for (size_t k = from; k < to; ++k) group.push_back(in[order[k]]), groupNeed.push_back(need ? need[order[k]] : 1);
        ShadingContext at = ctx;
        at.shade.maxIterations = level[order[from]];
        if (gradient) gradientNormals(at.shade, cam, group.data(), group.size(), groupNeed.data(), iters);
        groupOut.resize(group.size());
        shadeHits(at, group.data(), group.size(), groupOut.data());
        for (size_t k = from; k < to; ++k) in[order[k]] = group[k - from], out[order[k]] = groupOut[k - from];
        from = to;
    }
}

}  // namespace j4d
