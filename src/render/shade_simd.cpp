// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/shade_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <cmath>

#include "fractal/julia.h"  // DE_RADIUS2
#include "render/shade_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"
#include "render/lanes-inl.h"

/// Orbits followed past the bailout stop here at the latest: from |q| just above a bailout of
/// 4, six more squarings pass |q| = 1e4.
constexpr int EXTRA_ITERATIONS = 6;

/// ln x for finite x > 0, from the exponent bits and atanh's series on the mantissa; only
/// +, -, *, / so every target rounds alike (Highway's Log uses fused multiply-adds where it can).
template <class D, class V>
HWY_INLINE V logPositive(D df, V x) {
    const hn::RebindToSigned<D> di;
    auto bits = hn::BitCast(di, x);
    auto e = hn::Sub(hn::ShiftRight<23>(bits), hn::Set(di, 127));
    V m = hn::BitCast(df, hn::Or(hn::And(bits, hn::Set(di, 0x007FFFFF)), hn::Set(di, 0x3F800000)));  // [1, 2)
    const auto big = m > hn::Set(df, 1.41421356f);
    m = hn::IfThenElse(big, m * hn::Set(df, 0.5f), m);
    e = hn::IfThenElse(hn::RebindMask(di, big), hn::Add(e, hn::Set(di, 1)), e);
    const V one = hn::Set(df, 1.0f);
    const V s = (m - one) / (m + one), s2 = s * s;
    V p = s2 * hn::Set(df, 1.0f / 9) + hn::Set(df, 1.0f / 7);
    p = p * s2 + hn::Set(df, 1.0f / 5);
    p = p * s2 + hn::Set(df, 1.0f / 3);
    p = p * s2 + one;
    return hn::ConvertTo(df, e) * hn::Set(df, 0.69314718f) + hn::Set(df, 2.0f) * s * p;
}

template <class V>
struct FieldConst {
    Q4<V> mu;
    V bail2, growth, deR2, lnBailout, zero, one;
    int n;
};

template <class A, class D>
FieldConst<hn::Vec<D>> fieldConst(D df, const FieldPacket& f) {
    return {{hn::Set(df, f.mu[0]), hn::Set(df, f.mu[1]), hn::Set(df, f.mu[2]), hn::Set(df, f.mu[3])},
            hn::Set(df, f.bailout * f.bailout),
            // |q'| grows by 2|q| a step: exact for quaternions, typical for the other algebras,
            // whose bound 2C|q| (what the march needs) makes soft shadows and AO far too dark.
            hn::Set(df, 4.0f),
            hn::Set(df, float(DE_RADIUS2)),
            hn::Set(df, std::log(f.bailout)),
            hn::Zero(df),
            hn::Set(df, 1.0f),
            f.maxIterations};
}

/// d, or more where q lies in the removed region of the cut planes: the larger of d and q's
/// distance into the removed region (a lower bound on its distance to anything kept). With
/// `each` that is the largest s_k = dot(n_k, q) - offset_k, with `overlap` the smallest.
template <class D, class V>
HWY_INLINE V keptDistance(D df, const FieldPacket& f, const Q4<V>& q, V d) {
    V into = hn::Zero(df);
    for (int k = 0; k < f.cutCount; ++k) {
        const float* n = f.cutNormal[k];
        const V s = hn::Set(df, n[0]) * q.r + hn::Set(df, n[1]) * q.i + hn::Set(df, n[2]) * q.j +
                    hn::Set(df, n[3]) * q.k - hn::Set(df, f.cutOffset[k]);
        // Comparisons, not Max/Min: NaN alike on every target.
        into = k == 0 ? s : hn::IfThenElse(f.cutOverlap ? s < into : s > into, s, into);
    }
    return hn::IfThenElse(into > d, into, d);
}

/// The Newton distance at q for the lanes in `active` (0 where q is inside the set, which
/// `inside` reports); adds the applications of f to iterCount.
template <class A, class D, class V, class M, class VI>
HWY_INLINE V newtonDistance(D df, const FieldConst<V>& c, Q4<V> q, M active, M& inside, VI& iterCount) {
    const hn::RebindToSigned<D> di;
    const int total = c.n + EXTRA_ITERATIONS;
    V r2 = norm2(q), dr2 = c.one;
    V r2Stop = r2, dr2Stop = dr2, r2Esc = c.one, dr2Esc = c.one;
    VI stopIter = hn::Set(di, total);
    M running = active, escaped = hn::FirstN(df, 0);
    for (int it = 1; it <= total; ++it) {
        dr2 = dr2 * c.growth * r2;
        q = A::sqr(q) + c.mu;
        r2 = norm2(q);
        M stop = hn::And(running, r2 > c.deR2);
        if (it <= c.n) {
            const M now = hn::AndNot(escaped, hn::And(running, r2 > c.bail2));
            r2Esc = hn::IfThenElse(now, r2, r2Esc);
            dr2Esc = hn::IfThenElse(now, dr2, dr2Esc);
            escaped = hn::Or(escaped, now);
            // Membership is decided at n: lanes still bounded are inside and stop there.
            if (it == c.n) stop = hn::Or(stop, hn::AndNot(escaped, running));
        }
        r2Stop = hn::IfThenElse(stop, r2, r2Stop);
        dr2Stop = hn::IfThenElse(stop, dr2, dr2Stop);
        stopIter = hn::IfThenElse(hn::RebindMask(di, stop), hn::Set(di, it), stopIter);
        running = hn::AndNot(stop, running);
        if (hn::AllFalse(df, running)) break;
    }
    r2Stop = hn::IfThenElse(running, r2, r2Stop);
    dr2Stop = hn::IfThenElse(running, dr2, dr2Stop);
    iterCount = hn::IfThenElse(hn::RebindMask(di, active), hn::Add(iterCount, stopIter), iterCount);
    inside = hn::AndNot(escaped, active);
    // G_s / 2^-m = 2^(m - n) ln(bailout), with 2^(m - n) built from its exponent bits.
    auto e = hn::Sub(stopIter, hn::Set(di, c.n));
    e = hn::Max(e, hn::Set(di, -126));
    const V pow2 = hn::BitCast(df, hn::ShiftLeft<23>(hn::Add(e, hn::Set(di, 127))));
    const V safeR2 = hn::IfThenElse(escaped, r2Stop, c.one);  // keeps the logarithm's input positive
    const V lnR = logPositive(df, safeR2) * hn::Set(df, 0.5f);
    const V d = (lnR - pow2 * c.lnBailout) * hn::Sqrt(safeR2 / dr2Stop);
    // Where |q^2| < |q|^2 (the algebras with zero divisors) G can fall below G_s outside the
    // set; there the Newton step toward the escape iteration's level set |q_k| = bailout stands in.
    const V safeEsc = hn::IfThenElse(escaped, r2Esc, c.bail2);
    const V dEsc = logPositive(df, safeEsc / c.bail2) * hn::Set(df, 0.5f) * hn::Sqrt(safeEsc / dr2Esc);
    const V best = hn::IfThenElse(d > c.zero, d, dEsc);
    // NaN (0/0 at a critical point) and negative estimates count as 0: never a step forward.
    return hn::IfThenElse(hn::And(escaped, best > c.zero), best, c.zero);
}

/// The potential ln|q_n| (fractal/julia.h: potential) in float: an orbit that passes
/// |q|^2 = 1e18 at iteration k stops there and counts as 2^(n - k) ln|q_k| (ln|q|
/// doubles per iteration out there), so nothing overflows; 2^(n - k) is capped at 2^100.
template <class A>
void FieldPotentialT(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                     const float* pw, float* g, uint32_t* iters) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    const size_t N = hn::Lanes(df);
    const auto c = fieldConst<A>(df, f);
    const V stop2 = hn::Set(df, 1e18f), tiny = hn::Set(df, 1e-30f), half = hn::Set(df, 0.5f);
    for (size_t base = 0; base < count; base += N) {
        const size_t lanes = count - base < N ? count - base : N;
        auto load = [&](const float* src) { return loadLanes(df, src, base, lanes); };
        Q4<V> q{load(px), load(py), load(pz), load(pw)};
        V r2 = c.one, r2Stop = c.one;
        auto stopIter = hn::Set(di, c.n);
        auto running = hn::FirstN(df, lanes);
        for (int it = 1; it <= c.n; ++it) {
            q = A::sqr(q) + c.mu;
            r2 = norm2(q);
            const auto stop = hn::And(running, r2 > stop2);
            r2Stop = hn::IfThenElse(stop, r2, r2Stop);
            stopIter = hn::IfThenElse(hn::RebindMask(di, stop), hn::Set(di, it), stopIter);
            running = hn::AndNot(stop, running);
            if (hn::AllFalse(df, running)) break;
        }
        r2Stop = hn::Max(hn::IfThenElse(running, r2, r2Stop), tiny);  // ln 0 would be -inf
        auto e = hn::Min(hn::Sub(hn::Set(di, c.n), stopIter), hn::Set(di, 100));
        const V scale = hn::BitCast(df, hn::ShiftLeft<23>(hn::Add(e, hn::Set(di, 127))));
        storeLanes(df, logPositive(df, r2Stop) * half * scale, g, base, lanes);
        addLanes(di, hn::IfThenElseZero(hn::RebindMask(di, hn::FirstN(df, lanes)), stopIter), iters, base, lanes);
    }
}

template <class A>
void FieldDistanceT(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                    const float* pw, float* d, uint32_t* iters) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const size_t N = hn::Lanes(df);
    const auto c = fieldConst<A>(df, f);
    for (size_t base = 0; base < count; base += N) {
        const size_t lanes = count - base < N ? count - base : N;
        auto load = [&](const float* src) { return loadLanes(df, src, base, lanes); };
        Q4<hn::Vec<decltype(df)>> q{load(px), load(py), load(pz), load(pw)};
        auto iterCount = hn::Zero(di);
        hn::Mask<decltype(df)> inside;
        auto dist = newtonDistance<A>(df, c, q, hn::FirstN(df, lanes), inside, iterCount);
        if (f.cutCount) dist = keptDistance(df, f, q, dist);
        storeLanes(df, dist, d, base, lanes);
        addLanes(di, iterCount, iters, base, lanes);
    }
}

template <class A>
void ShadowRaysT(const FieldPacket& f, size_t count, const float* ox, const float* oy, const float* oz, const float* ow,
                 const float light[4], const float* t1p, const float* minStepp, const float* biasp, float tanAngle,
                 int maxSteps, float* vis, uint32_t* iters) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    const size_t N = hn::Lanes(df);
    const auto c = fieldConst<A>(df, f);
    const Q4<V> L{hn::Set(df, light[0]), hn::Set(df, light[1]), hn::Set(df, light[2]), hn::Set(df, light[3])};
    const V zero = c.zero, one = c.one, safety = hn::Set(df, 0.9f), tanA = hn::Set(df, tanAngle),
            dark = hn::Set(df, 1e-3f);
    const bool soft = tanAngle > 0;
    for (size_t base = 0; base < count; base += N) {
        const size_t lanes = count - base < N ? count - base : N;
        auto load = [&](const float* src) { return loadLanes(df, src, base, lanes); };
        const Q4<V> o{load(ox), load(oy), load(oz), load(ow)};
        const V t1 = load(t1p), minStep = load(minStepp), bias = load(biasp);
        V t = zero, v = one;
        auto active = hn::And(hn::FirstN(df, lanes), t < t1);
        auto iterCount = hn::Zero(di);
        for (int step = 0; step < maxSteps && !hn::AllFalse(df, active); ++step) {
            const Q4<V> p{o.r + t * L.r, o.i + t * L.i, o.j + t * L.j, o.k + t * L.k};
            hn::Mask<decltype(df)> inside;
            V d = newtonDistance<A>(df, c, p, active, inside, iterCount);
            if (f.cutCount) d = keptDistance(df, f, p, d);  // the penumbra ignores the removed part
            v = hn::IfThenElse(inside, zero, v);
            active = hn::AndNot(inside, active);
            if (soft) {
                // Written with comparisons, not Min, so NaN is handled alike on every target.
                const V pen = d / (tanA * (t + bias));
                v = hn::IfThenElse(hn::And(active, pen < v), pen, v);
                const auto black = hn::And(active, v < dark);
                v = hn::IfThenElse(black, zero, v);
                active = hn::AndNot(black, active);
            }
            const V stepLen = safety * d;
            t = hn::IfThenElse(active, t + hn::IfThenElse(stepLen > minStep, stepLen, minStep), t);
            active = hn::And(active, t < t1);
        }
        storeLanes(df, v, vis, base, lanes);
        addLanes(di, iterCount, iters, base, lanes);
    }
}

void FieldDistance(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                   const float* pw, float* d, uint32_t* iters) {
    (withAlgebra)(f.algebra, [&](auto alg) { FieldDistanceT<decltype(alg)>(f, count, px, py, pz, pw, d, iters); });
}

void FieldPotential(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                    const float* pw, float* g, uint32_t* iters) {
    (withAlgebra)(f.algebra, [&](auto alg) { FieldPotentialT<decltype(alg)>(f, count, px, py, pz, pw, g, iters); });
}

void ShadowRays(const FieldPacket& f, size_t count, const float* ox, const float* oy, const float* oz, const float* ow,
                const float light[4], const float* t1, const float* minStep, const float* bias, float tanAngle,
                int maxSteps, float* vis, uint32_t* iters) {
    (withAlgebra)(f.algebra, [&](auto alg) {
        ShadowRaysT<decltype(alg)>(f, count, ox, oy, oz, ow, light, t1, minStep, bias, tanAngle, maxSteps, vis, iters);
    });
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(FieldDistance);
HWY_EXPORT(ShadowRays);
HWY_EXPORT(FieldPotential);

void fieldPotential(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                    const float* pw, float* g, uint32_t* iters) {
    HWY_DYNAMIC_DISPATCH(FieldPotential)(f, count, px, py, pz, pw, g, iters);
}

void fieldDistance(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                   const float* pw, float* d, uint32_t* iters) {
    HWY_DYNAMIC_DISPATCH(FieldDistance)(f, count, px, py, pz, pw, d, iters);
}

void shadowRays(const FieldPacket& f, size_t count, const float* ox, const float* oy, const float* oz, const float* ow,
                const float light[4], const float* t1, const float* minStep, const float* bias, float tanAngle,
                int maxSteps, float* vis, uint32_t* iters) {
    HWY_DYNAMIC_DISPATCH(ShadowRays)
    (f, count, ox, oy, oz, ow, light, t1, minStep, bias, tanAngle, maxSteps, vis, iters);
}

}  // namespace j4d
#endif
