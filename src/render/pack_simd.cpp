// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/pack_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <cmath>

#include "render/pack_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

/// A block row's rays, N (up to 4) at a time: the kept ones are compressed to the front
/// and stored whole (the arrays' PACK_SLACK takes the lanes past them), and the block's lean and
/// stretch are reduced lane-wise. The reductions are exact (max and min), so their order is free;
/// each new value is Max's or Min's first operand, so a NaN there would be passed over as the
/// scalar std::max(widest, lean) does.
void PackTileRays(const TileRayRows& in, PackedRays& out) {
    const hn::CappedTag<double, 4> dd;
    const hn::Rebind<float, decltype(dd)> df;
    const hn::Rebind<int32_t, decltype(dd)> di;
    const hn::Rebind<uint8_t, decltype(dd)> d8;
    const size_t N = hn::Lanes(dd);
    const size_t tw = size_t(in.x1 - in.x0);
    const auto zero = hn::Zero(dd), two = hn::Set(dd, 2.0), inf = hn::Set(dd, INFINITY);
    const auto lane = hn::Iota(dd, 0.0);
    size_t n = 0, blocks = 0, blk = 0;
    for (int by = in.y0; by < in.y1; by += PACK_BLOCK)
        for (int bx = in.x0; bx < in.x1; bx += PACK_BLOCK, ++blk) {
            const int ex = std::min(bx + PACK_BLOCK, in.x1), ey = std::min(by + PACK_BLOCK, in.y1);
            const auto ax = hn::Set(dd, in.ax[blk]), ay = hn::Set(dd, in.ay[blk]), az = hn::Set(dd, in.az[blk]),
                       aw = hn::Set(dd, in.aw[blk]);
            auto wide = zero, lo = inf, hi = zero;
            const size_t first = n;
            for (int y = by; y < ey; ++y)
                for (int x = bx; x < ex; x += int(N)) {
                    const size_t r = size_t(y - in.y0) * tw + size_t(x - in.x0);
                    const auto ok = hn::PromoteTo(dd, hn::PromoteTo(di, hn::LoadU(d8, in.ok + r)));
                    const auto keep = hn::And(hn::FirstN(dd, size_t(ex - x)), hn::Ne(ok, zero));
                    const auto vx = hn::LoadU(dd, in.dx + r), vy = hn::LoadU(dd, in.dy + r),
                               vz = hn::LoadU(dd, in.dz + r), vw = hn::LoadU(dd, in.dw + r);
                    const auto a = hn::LoadU(dd, in.t0 + r), b = hn::LoadU(dd, in.t1 + r);
                    // depth_pass.h's coneLean2: 2 - 2 glm::dot(d, axis), glm's order.
                    const auto lean = two - two * ((vx * ax + vy * ay) + (vz * az + vw * aw));
                    wide = hn::Max(hn::IfThenElse(keep, lean, zero), wide);
                    lo = hn::Min(hn::IfThenElse(keep, a, inf), lo);
                    hi = hn::Max(hn::IfThenElse(keep, b, zero), hi);
                    hn::StoreU(hn::DemoteTo(df, hn::Compress(vx, keep)), df, out.dx + n);
                    hn::StoreU(hn::DemoteTo(df, hn::Compress(vy, keep)), df, out.dy + n);
                    hn::StoreU(hn::DemoteTo(df, hn::Compress(vz, keep)), df, out.dz + n);
                    hn::StoreU(hn::DemoteTo(df, hn::Compress(vw, keep)), df, out.dw + n);
                    hn::StoreU(hn::DemoteTo(df, hn::Compress(a, keep)), df, out.t0 + n);
                    hn::StoreU(hn::DemoteTo(df, hn::Compress(b, keep)), df, out.t1 + n);
                    const auto xs = hn::Set(dd, double(x)) + lane;
                    hn::StoreU(hn::DemoteTo(di, hn::Compress(xs, keep)), di, out.px + n);
                    hn::StoreU(hn::Set(di, y), di, out.py + n);
                    n += hn::CountTrue(dd, keep);
                }
            if (n == first) continue;
            out.blockStart[blocks] = int32_t(first);
            out.cx[blocks] = float(in.ax[blk]), out.cy[blocks] = float(in.ay[blk]);
            out.cz[blocks] = float(in.az[blk]), out.cw[blocks] = float(in.aw[blk]);
            out.wide[blocks] = hn::GetLane(hn::MaxOfLanes(dd, wide));
            out.c0[blocks] = float(hn::GetLane(hn::MinOfLanes(dd, lo)));
            out.c1[blocks] = float(hn::GetLane(hn::MaxOfLanes(dd, hi)));
            ++blocks;
        }
    out.blockStart[blocks] = int32_t(n);
    out.rays = n;
    out.blocks = blocks;
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(PackTileRays);

void packTileRays(const TileRayRows& in, PackedRays& out) {
    HWY_DYNAMIC_DISPATCH(PackTileRays)(in, out);
}

}  // namespace j4d
#endif
