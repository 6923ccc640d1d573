// The potential and the distance taps (render/field_simd.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/field_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fractal/julia.h"  // DE_RADIUS2
#include "render/field_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"
#include "render/lanes-inl.h"
#include "render/field-inl.h"

/// The potential ln|q_n| (fractal/julia.h: potential) in float: an orbit that passes
/// |q|^2 = 1e18 at iteration k stops there and counts as 2^(n - k) ln|q_k| (ln|q|
/// doubles per iteration out there), so nothing overflows; 2^(n - k) is capped at 2^100.
template <class A>
void FieldPotentialT(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                     const float* pw, float* g, uint32_t* iters) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    using VI = hn::Vec<decltype(di)>;
    constexpr int K = 2;  // packets in flight: their orbits interleave (latency, see orbit-inl.h)
    const auto c = fieldConst<A>(df, f);
    const V stop2 = hn::Set(df, 1e18f), tiny = hn::Set(df, 1e-30f), half = hn::Set(df, 0.5f);
    fieldPackets<K>(df, count, px, py, pz, pw, g, iters, [&](Q4<V>* q, const size_t* lanes, V* value, VI* counted) {
        V r2[K], r2Stop[K];
        VI stopIter[K];
        M running[K];
        for (int h = 0; h < K; ++h) {
            r2[h] = r2Stop[h] = c.one;
            stopIter[h] = hn::Set(di, c.n);
            running[h] = hn::FirstN(df, lanes[h]);
        }
        for (int it = 1; it <= c.n; ++it) {
            M any = hn::FirstN(df, 0);
            for (int h = 0; h < K; ++h) {
                q[h] = A::sqr(q[h]) + c.mu;
                r2[h] = norm2(q[h]);
                const M stop = hn::And(running[h], r2[h] > stop2);
                r2Stop[h] = hn::IfThenElse(stop, r2[h], r2Stop[h]);
                stopIter[h] = hn::IfThenElse(hn::RebindMask(di, stop), hn::Set(di, it), stopIter[h]);
                running[h] = hn::AndNot(stop, running[h]);
                any = hn::Or(any, running[h]);
            }
            if (hn::AllFalse(df, any)) break;
        }
        for (int h = 0; h < K; ++h) {
            const V r = hn::Max(hn::IfThenElse(running[h], r2[h], r2Stop[h]), tiny);  // ln 0 would be -inf
            auto e = hn::Min(hn::Sub(hn::Set(di, c.n), stopIter[h]), hn::Set(di, 100));
            const V scale = hn::BitCast(df, hn::ShiftLeft<23>(hn::Add(e, hn::Set(di, 127))));
            value[h] = logPositive(df, r) * half * scale;
            counted[h] = stopIter[h];
        }
    });
}

template <class A>
void FieldDistanceT(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                    const float* pw, float* d, uint32_t* iters) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    using VI = hn::Vec<decltype(di)>;
    constexpr int K = 2;  // packets in flight
    const auto c = fieldConst<A>(df, f);
    fieldPackets<K>(df, count, px, py, pz, pw, d, iters, [&](Q4<V>* q, const size_t* lanes, V* value, VI* counted) {
        M active[K], inside[K];
        for (int h = 0; h < K; ++h) {
            active[h] = hn::FirstN(df, lanes[h]);
            counted[h] = hn::Zero(di);
        }
        V stepDist[K];  // the shadow rays' distances: unused here
        newtonDistances<K, A, true>(df, c, q, active, inside, counted, stepDist, value);
        if (f.cutCount)
            for (int h = 0; h < K; ++h) value[h] = keptDistance(removedDepth(df, f, q[h]), value[h]);
    });
}

void FieldDistance(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                   const float* pw, float* d, uint32_t* iters) {
    (withAlgebra)(f.algebra, [&](auto alg) { FieldDistanceT<decltype(alg)>(f, count, px, py, pz, pw, d, iters); });
}

void FieldPotential(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                    const float* pw, float* g, uint32_t* iters) {
    (withAlgebra)(f.algebra, [&](auto alg) { FieldPotentialT<decltype(alg)>(f, count, px, py, pz, pw, g, iters); });
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(FieldDistance);
HWY_EXPORT(FieldPotential);

void fieldPotential(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                    const float* pw, float* g, uint32_t* iters) {
    HWY_DYNAMIC_DISPATCH(FieldPotential)(f, count, px, py, pz, pw, g, iters);
}

void fieldDistance(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                   const float* pw, float* d, uint32_t* iters) {
    HWY_DYNAMIC_DISPATCH(FieldDistance)(f, count, px, py, pz, pw, d, iters);
}

}  // namespace j4d
#endif
