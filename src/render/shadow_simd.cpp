// Shadow rays with lane refill (render/shadow_simd.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/shadow_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fractal/julia.h"  // DE_RADIUS2
#include "render/shadow_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"
#include "render/lanes-inl.h"
#include "render/field-inl.h"
#include "render/lane_refill-inl.h"

/// Shadow rays with lane refill and two packets in flight (as the packet marcher,
/// render/march_simd.cpp, render/lane_refill-inl.h): a lane whose ray is done takes the next one as soon as it idles;
/// each lane's arithmetic is its own ray's.
template <class A>
void ShadowRaysT(const FieldPacket& f, const ShadowLight& sl, const ShadowBatch& rays) {
    const size_t count = rays.count;
    const float *ox = rays.ox, *oy = rays.oy, *oz = rays.oz, *ow = rays.ow;
    const float *t1p = rays.t1, *minStepp = rays.minStep, *biasp = rays.bias;
    float* vis = rays.vis;
    uint32_t* iters = rays.iters;
    const float* light = sl.dir;
    const float tanAngle = sl.tanAngle, safeShare = sl.safety, relax = sl.relax;
    const int maxSteps = sl.maxSteps;
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    using VI = hn::Vec<decltype(di)>;
    const size_t N = hn::Lanes(df);
    constexpr int STREAMS = 2;
    const auto c = fieldConst<A>(df, f);
    const Q4<V> L{hn::Set(df, light[0]), hn::Set(df, light[1]), hn::Set(df, light[2]), hn::Set(df, light[3])};
    const V zero = c.zero, one = c.one, safety = hn::Set(df, safeShare), tanA = hn::Set(df, tanAngle),
            dark = hn::Set(df, 1e-3f), stepCap = hn::Set(df, float(maxSteps)), relaxBy = hn::Set(df, relax);
    const bool soft = tanAngle > 0;

    struct Stream {
        int ray[64];
        Q4<V> o;
        V t1, minStep, bias, t, v, steps;
        V prev, last;  // the previous sample's safe radius and the step that left it
        M active, relax;
        VI iterCount;
    };
    Stream st[STREAMS];
    for (Stream& S : st) {
        for (size_t i = 0; i < N; ++i) S.ray[i] = -1;
        S.o = {zero, zero, zero, zero};
        S.t1 = S.minStep = S.bias = S.t = S.steps = S.prev = S.last = zero;
        S.v = one;
        S.active = S.relax = hn::FirstN(df, 0);
        S.iterCount = hn::Zero(di);
    }
    size_t next = 0;

    auto refill = [&](Stream& S) {
        alignas(64) float res[64];
        alignas(64) int32_t its[64];
        hn::Store(S.v, df, res);
        hn::Store(S.iterCount, di, its);
        const size_t first = next;
        const uint64_t take = refillLanes(idleLanes(df, S.active), S.ray, next, count, [&](int i, size_t r) {
            vis[r] = res[i];
            iters[r] += uint32_t(its[i]);
        });
        if (!take) return;
        const M in = bitsMask(df, take);
        S.o = {expandLanes(df, take, ox + first, S.o.r), expandLanes(df, take, oy + first, S.o.i),
               expandLanes(df, take, oz + first, S.o.j), expandLanes(df, take, ow + first, S.o.k)};
        S.t1 = expandLanes(df, take, t1p + first, S.t1);
        S.minStep = expandLanes(df, take, minStepp + first, S.minStep);
        S.bias = expandLanes(df, take, biasp + first, S.bias);
        S.t = hn::IfThenElse(in, zero, S.t);
        S.v = hn::IfThenElse(in, one, S.v);
        S.steps = hn::IfThenElse(in, zero, S.steps);
        S.prev = hn::IfThenElse(in, zero, S.prev);
        S.last = hn::IfThenElse(in, zero, S.last);
        S.relax = hn::AndNot(in, S.relax);
        S.iterCount = hn::IfThenElse(hn::RebindMask(di, in), hn::Zero(di), S.iterCount);
        S.active = hn::Or(S.active, hn::And(in, hn::And(S.t < S.t1, S.steps < stepCap)));
    };

    for (;;) {
        if (!refillStreams(df, st, next, count, N, refill)) {
            if (next >= count) break;
            continue;  // the rays just taken need no step (t1 <= 0 or no steps allowed)
        }
        Q4<V> p[STREAMS];
        M act[STREAMS], inside[STREAMS];
        VI counts[STREAMS];
        V d[STREAMS], ds[STREAMS];  // the distance for the steps, and for the penumbra
        for (int h = 0; h < STREAMS; ++h) {
            const Stream& S = st[h];
            p[h] = {S.o.r + S.t * L.r, S.o.i + S.t * L.i, S.o.j + S.t * L.j, S.o.k + S.t * L.k};
            act[h] = S.active;
            counts[h] = S.iterCount;
        }
        newtonDistances<STREAMS, A>(df, c, p, act, inside, counts, d, soft ? ds : nullptr);
        if (f.cutCount)  // the penumbra ignores the removed part
            for (int h = 0; h < STREAMS; ++h) {
                const V into = removedDepth(df, f, p[h]);
                d[h] = keptDistance(into, d[h]);
                if (soft) ds[h] = keptDistance(into, ds[h]);
            }
        for (int h = 0; h < STREAMS; ++h) {
            Stream& S = st[h];
            S.iterCount = counts[h];
            S.v = hn::IfThenElse(inside[h], zero, S.v);
            S.active = hn::AndNot(inside[h], S.active);
            if (soft) {
                // Written with comparisons, not Min, so NaN is handled alike on every target.
                const V pen = ds[h] / (tanA * (S.t + S.bias));
                S.v = hn::IfThenElse(hn::And(S.active, pen < S.v), pen, S.v);
                const auto black = hn::And(S.active, S.v < dark);
                S.v = hn::IfThenElse(black, zero, S.v);
                S.active = hn::AndNot(black, S.active);
            }
            const V safe = safety * d[h];
            // Relaxed steps (as the cone chains', render/cone_simd.cpp): `relax` times the safe
            // step, where that is more than the least step and lands before t1 (so no stretch
            // before t1 goes unsampled). A relaxed step that left a gap (the landing's ball and
            // the last one's do not meet) goes back: one plain step from the last sample, then
            // relaxed ones again. The landing still counts in the penumbra and as a blocker.
            const M gap = hn::And(S.relax, S.prev + safe < S.last);
            const V from = hn::IfThenElse(gap, S.t - S.last, S.t);
            const V r = hn::IfThenElse(gap, S.prev, safe);
            const V plain = hn::IfThenElse(r > S.minStep, r, S.minStep);
            const V far = r * relaxBy;
            const M go = hn::AndNot(gap, hn::And(far > S.minStep, from + far < S.t1));
            const V step = hn::IfThenElse(go, far, plain);
            S.t = hn::IfThenElse(S.active, from + step, S.t);
            S.prev = hn::IfThenElse(S.active, r, S.prev);
            S.last = hn::IfThenElse(S.active, step, S.last);
            S.relax = hn::Or(hn::And(S.active, go), hn::AndNot(S.active, S.relax));
            S.steps = S.steps + one;
            S.active = hn::And(hn::And(S.active, S.t < S.t1), S.steps < stepCap);
        }
    }
    for (Stream& S : st) refill(S);  // writes the last rays out
}

void ShadowRays(const FieldPacket& f, const ShadowLight& light, const ShadowBatch& rays) {
    (withAlgebra)(f.algebra, [&](auto alg) { ShadowRaysT<decltype(alg)>(f, light, rays); });
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(ShadowRays);

void shadowRays(const FieldPacket& f, const ShadowLight& light, const ShadowBatch& rays) {
    HWY_DYNAMIC_DISPATCH(ShadowRays)(f, light, rays);
}

}  // namespace j4d
#endif
