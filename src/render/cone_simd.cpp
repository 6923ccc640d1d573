// Cone chains for blocks of neighbouring rays (render/cone_simd.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/cone_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <vector>

#include "fractal/julia.h"
#include "render/cone_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"
#include "render/lanes-inl.h"
#include "render/orbit-inl.h"
#include "render/certificate-inl.h"
#include "render/lane_refill-inl.h"

/// orbits() and certifiedSkips() for the first k (1 to 4) of the packets: a draining march
/// (drainLanes) runs only the packets that still hold busy lanes. Not inlined: inlined into each
/// cone chain, per algebra and per target, they took the sanitizer builds twice the time and
/// memory, and a call per chain step costs nothing measurable (docs/render-tuning.md).
template <class A, bool TRACE, class D, class V, class M>
HWY_NOINLINE void orbitsOf(int k, D df, const OrbitConst<V>& c, const Q4<V>* start, const M* active, V stop2,
                           uint64_t& iterations, float* const* trace, Orbit<M>* out) {
    switch (k) {
        case 1:
            return orbits<1, A, TRACE>(df, c, start, active, stop2, iterations, trace, out);
        case 2:
            return orbits<2, A, TRACE>(df, c, start, active, stop2, iterations, trace, out);
        case 3:
            return orbits<3, A, TRACE>(df, c, start, active, stop2, iterations, trace, out);
        default:
            return orbits<4, A, TRACE>(df, c, start, active, stop2, iterations, trace, out);
    }
}
template <class D, class V, class M>
HWY_NOINLINE void certifiedSkipsOf(int k, D df, const OrbitConst<V>& c, const Orbit<M>* o, float* const* trace,
                                   const V* tFar, V* out) {
    switch (k) {
        case 1: return certifiedSkips<1>(df, c, o, trace, tFar, out);
        case 2: return certifiedSkips<2>(df, c, o, trace, tFar, out);
        case 3: return certifiedSkips<3>(df, c, o, trace, tFar, out);
        default: return certifiedSkips<4>(df, c, o, trace, tFar, out);
    }
}

/// Cone chains with lane refill and four packets in flight, like MarchPacketT: a lane whose
/// chain has ended takes the next cone once the packet has a second idle lane (refillThreshold),
/// and each lane's arithmetic is its own cone's.
template <class A>
uint64_t ConeStartT(const PacketMarch& p, const ConeBatch& cones) {
    const size_t count = cones.count;
    const float *axp = cones.ax, *ayp = cones.ay, *azp = cones.az, *awp = cones.aw;
    const float *spreadp = cones.spread, *t0p = cones.t0, *t1p = cones.t1;
    float* tOut = cones.tOut;
    const hn::ScalableTag<float> df;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    const size_t N = hn::Lanes(df);
    constexpr int STREAMS = 4;  // with 16 lanes, a depth tile's 64 cones at once (2 measured 1-3% slower once tiles were whole)
    static_assert(STREAMS <= 4, "orbitsOf and certifiedSkipsOf dispatch up to 4 packets");
    const OrbitConst<V> c = orbitConst<A>(df, p);
    const V zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const V maxSteps = hn::Set(df, 256.0f);  // at most this many balls per chain
    const V relaxBy = hn::Set(df, RELAX);
    float* traces = traceBuffer(p.maxIterations, N * STREAMS);
    const size_t refillBelow = refillThreshold(N);

    struct Stream {
        int ray[64];  // the cone each lane holds (-1: none)
        float* trace;
        Q4<V> axis;
        V spread, t1, t, result, steps;
        M active, relax;  // relax: the next step may be a relaxed one (RELAX)
    };
    Stream st[STREAMS];
    for (int h = 0; h < STREAMS; ++h) {
        Stream& S = st[h];
        for (size_t i = 0; i < N; ++i) S.ray[i] = -1;
        S.trace = traces + size_t(h) * (size_t(p.maxIterations) + 1) * N;
        S.axis = {zero, zero, zero, zero};
        S.spread = S.t1 = S.t = S.result = S.steps = zero;
        S.active = S.relax = hn::FirstN(df, 0);
    }
    size_t next = 0;
    uint64_t iterations = 0;

    auto refill = [&](Stream& S) {
        alignas(64) float res[64];
        hn::Store(hn::Min(S.result, S.t1), df, res);
        const size_t first = next;
        const uint64_t take =
            refillLanes(idleLanes(df, S.active), S.ray, next, count, [&](int i, size_t r) { tOut[r] = res[i]; });
        if (!take) return;
        const M in = bitsMask(df, take);
        S.axis = {expandLanes(df, take, axp + first, S.axis.r), expandLanes(df, take, ayp + first, S.axis.i),
                  expandLanes(df, take, azp + first, S.axis.j), expandLanes(df, take, awp + first, S.axis.k)};
        S.spread = expandLanes(df, take, spreadp + first, S.spread);
        S.t1 = expandLanes(df, take, t1p + first, S.t1);
        S.t = expandLanes(df, take, t0p + first, S.t);
        S.result = hn::IfThenElse(in, S.t, S.result);
        S.steps = hn::IfThenElse(in, zero, S.steps);
        S.active = hn::Or(S.active, in);
        S.relax = hn::Or(S.relax, in);
    };

    for (;;) {
        if (!refillStreams(df, st, next, count, refillBelow, refill)) break;
        // Packets 0 .. used - 1 hold busy lanes (drainLanes, once no cone is left to take).
        const int used = next < count ? STREAMS : drainLanes<STREAMS>(df, st, refill, [](Stream& S) {
            return std::array<V*, 9>{&S.axis.r, &S.axis.i, &S.axis.j, &S.axis.k, &S.spread,
                                     &S.t1, &S.t, &S.result, &S.steps};
        });
        Q4<V> at[STREAMS];
        M act[STREAMS];
        V t1s[STREAMS], d[STREAMS];
        float* tr[STREAMS];
        Orbit<M> o[STREAMS];
        for (int h = 0; h < used; ++h) {
            at[h] = c.at(st[h].t, st[h].axis);
            act[h] = st[h].active;
            tr[h] = st[h].trace;
            t1s[h] = st[h].t1;
        }
        orbitsOf<A, true>(used, df, c, at, act, c.goOn2, iterations, tr, o);
        // Inside points have no empty ball (advance <= 0 ends the cone).
        certifiedSkipsOf(used, df, c, o, tr, t1s, d);
        for (int h = 0; h < used; ++h) {
            Stream& S = st[h];
            const V width = S.t * S.spread;
            const V advance = d[h] - width;
            // The ball covers every ray of the block on [t - advance, t + advance]. A relaxed
            // step landed past the chain's end (result): it counts only if its ball reaches back
            // to there; if not, the chain goes back to its end and takes one plain step.
            const M landed = hn::And(S.active, S.t > S.result);
            const M back = hn::AndNot(hn::And(advance > zero, S.t - advance <= S.result), landed);
            const M covered = hn::AndNot(back, hn::And(S.active, advance > zero));
            S.result = hn::IfThenElse(covered, S.t + advance, S.result);
            // Go on while the ball is at least 1.125 times as wide as the cone (docs/render-tuning.md).
            const M onward = hn::And(covered, advance > width * hn::Set(df, 0.125f));
            const V far = S.t + advance * relaxBy;
            const V to = hn::IfThenElse(hn::And(S.relax, far < S.t1), far, S.t + advance);
            S.t = hn::IfThenElse(onward, to, hn::IfThenElse(back, S.result, S.t));
            S.relax = hn::AndNot(back, hn::Or(S.relax, onward));
            S.steps = S.steps + one;
            S.active = hn::And(hn::And(hn::Or(onward, back), S.t < S.t1), S.steps < maxSteps);
        }
    }
    for (Stream& S : st) refill(S);  // writes the last cones out
    return iterations;
}

uint64_t ConeStart(const PacketMarch& p, const ConeBatch& cones) {
    return (withAlgebra)(p.algebra, [&](auto alg) {  // parenthesised: this target's types, not ADL's
        return ConeStartT<decltype(alg)>(p, cones);
    });
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(ConeStart);

uint64_t coneStart(const PacketMarch& p, const ConeBatch& cones) {
    return HWY_DYNAMIC_DISPATCH(ConeStart)(p, cones);
}

}  // namespace j4d
#endif
