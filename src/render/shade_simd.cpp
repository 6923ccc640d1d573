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
    V bail2, growth, shadeGrowth, deR2, lnBailout, zero, one;
    int n;
};

/// How much faster than 2|q| a step |q'| typically grows near the set, for AO's distances
/// (newtonDistances' `shade` with AO_GROWTH). Quaternions: 1 (|qh + hq| <= 2|q||h|, and close
/// to it). The other algebras' bound C (NORM_MUL_BOUND, what the march needs) is far above the
/// typical growth, and 1 is below it. Measured against brute-force distances (the smallest ball
/// about the point that holds an inside sample, 3000 samples a radius, radii 1.15x apart) at
/// points 0.005, 0.02 and 0.08 back along the rays of examples/default.yaml's hits, the median
/// of brute force over estimate: quaternions 1.67, 1.63, 1.57; hypercomplex with 1 0.07, 0.12,
/// 0.16 (AO saw the set 6-14 times too far away and changed a frame by 0.1%), with 1.3 1.16,
/// 1.60, 1.56; cquat with 1 0.15, 0.21, 0.31, with 1.2 1.11, 1.39, 1.61 (0.94, 1.16, 1.58 with
/// the larger of the two steps, newtonDistances). The commutative algebra keeps 1 (0.60, 0.69,
/// 0.79; 1.1 gives 1.4-1.8, but its spread is wide: the tenth of its points where the estimate
/// is shortest would go from 1.6-2.7 to 3.6-6.4 times short).
/// The shadow rays keep 2|q|: their steps take a per-algebra share of it (shadowSafety), and
/// their penumbra the least estimate along the ray, which picks out its shortest values. With
/// 1.3 and 1.2 there, 9 and 12 of some 100 lit samples of the default view whose light-ward ray
/// met nothing came out darker than 0.6 (none with 1).
template <class A>
constexpr float shadeGrowth() {
    if constexpr (A::ID == ::j4d::Algebra::Hypercomplex) return 1.3f;
    if constexpr (A::ID == ::j4d::Algebra::CQuat) return 1.2f;
    return 1.0f;
}

template <class A, class D>
FieldConst<hn::Vec<D>> fieldConst(D df, const FieldPacket& f) {
    return {{hn::Set(df, f.mu[0]), hn::Set(df, f.mu[1]), hn::Set(df, f.mu[2]), hn::Set(df, f.mu[3])},
            hn::Set(df, f.bailout * f.bailout),
            // |q'| grows by 2|q| a step: exact for quaternions; the other algebras' bound 2C|q|
            // (what the march needs) would make the shadow rays' steps far too short.
            hn::Set(df, 4.0f),
            hn::Set(df, 4 * shadeGrowth<A>() * shadeGrowth<A>()),
            hn::Set(df, float(DE_RADIUS2)),
            hn::Set(df, std::log(f.bailout)),
            hn::Zero(df),
            hn::Set(df, 1.0f),
            f.maxIterations};
}

/// How far q lies in the removed region of the cut planes (a lower bound on its distance to
/// anything kept; negative outside it). With `each` that is the largest s_k = dot(n_k, q) -
/// offset_k, with `overlap` the smallest.
template <class D, class V>
HWY_INLINE V removedDepth(D df, const FieldPacket& f, const Q4<V>& q) {
    V into = hn::Zero(df);
    for (int k = 0; k < f.cutCount; ++k) {
        const float* n = f.cutNormal[k];
        const V s = hn::Set(df, n[0]) * q.r + hn::Set(df, n[1]) * q.i + hn::Set(df, n[2]) * q.j +
                    hn::Set(df, n[3]) * q.k - hn::Set(df, f.cutOffset[k]);
        // Comparisons, not Max/Min: NaN alike on every target.
        into = k == 0 ? s : hn::IfThenElse(f.cutOverlap ? s < into : s > into, s, into);
    }
    return into;
}

/// d, or more where the point lies in the removed region: the larger of d and its removedDepth.
template <class V>
HWY_INLINE V keptDistance(V into, V d) {
    return hn::IfThenElse(into > d, into, d);
}

/// The Newton distance at q for the lanes in `active` (0 where q is inside the set, which
/// `inside` reports); adds the applications of f to iterCount. K packets at once, their orbits
/// interleaved (one orbit is a latency-bound chain; see render/march_simd.cpp: orbits); each
/// lane sees only its own arithmetic. `shade` (may be null) receives the distance for shading:
/// the larger of the two level sets' steps, with |q'| grown by shadeGrowth where AO_GROWTH (the
/// same as `out` for quaternions).
template <int K, class A, bool AO_GROWTH = false, class D, class V, class M, class VI>
HWY_INLINE void newtonDistances(D df, const FieldConst<V>& c, const Q4<V>* start, const M* active, M* inside,
                                VI* iterCount, V* out, V* shade = nullptr) {
    const hn::RebindToSigned<D> di;
    const int total = c.n + EXTRA_ITERATIONS;
    constexpr bool OWN_SHADE = A::ID != ::j4d::Algebra::Quaternion;  // `shade` differs from `out`
    constexpr bool OWN_GROWTH = OWN_SHADE && AO_GROWTH && shadeGrowth<A>() != 1.0f;  // ds2 is not dr2
    Q4<V> q[K];
    V r2[K], dr2[K], r2Stop[K], dr2Stop[K], r2Esc[K], dr2Esc[K];
    V ds2[K], ds2Stop[K], ds2Esc[K];  // OWN_GROWTH: |q'|^2 grown by shadeGrowth
    VI stopIter[K];
    M running[K], escaped[K];
    for (int h = 0; h < K; ++h) {
        q[h] = start[h];
        r2[h] = norm2(q[h]), dr2[h] = c.one;
        r2Stop[h] = r2[h], dr2Stop[h] = dr2[h], r2Esc[h] = c.one, dr2Esc[h] = c.one;
        ds2[h] = ds2Stop[h] = ds2Esc[h] = c.one;
        stopIter[h] = hn::Set(di, total);
        running[h] = active[h], escaped[h] = hn::FirstN(df, 0);
    }
    for (int it = 1; it <= total; ++it) {
        M any = hn::FirstN(df, 0);
        for (int h = 0; h < K; ++h) {
            dr2[h] = dr2[h] * c.growth * r2[h];
            if constexpr (OWN_GROWTH) ds2[h] = ds2[h] * c.shadeGrowth * r2[h];
            q[h] = A::sqr(q[h]) + c.mu;
            r2[h] = norm2(q[h]);
            M stop = hn::And(running[h], r2[h] > c.deR2);
            if (it <= c.n) {
                const M now = hn::AndNot(escaped[h], hn::And(running[h], r2[h] > c.bail2));
                r2Esc[h] = hn::IfThenElse(now, r2[h], r2Esc[h]);
                dr2Esc[h] = hn::IfThenElse(now, dr2[h], dr2Esc[h]);
                if constexpr (OWN_GROWTH) ds2Esc[h] = hn::IfThenElse(now, ds2[h], ds2Esc[h]);
                escaped[h] = hn::Or(escaped[h], now);
                // Membership is decided at n: lanes still bounded are inside and stop there.
                if (it == c.n) stop = hn::Or(stop, hn::AndNot(escaped[h], running[h]));
            }
            r2Stop[h] = hn::IfThenElse(stop, r2[h], r2Stop[h]);
            dr2Stop[h] = hn::IfThenElse(stop, dr2[h], dr2Stop[h]);
            if constexpr (OWN_GROWTH) ds2Stop[h] = hn::IfThenElse(stop, ds2[h], ds2Stop[h]);
            stopIter[h] = hn::IfThenElse(hn::RebindMask(di, stop), hn::Set(di, it), stopIter[h]);
            running[h] = hn::AndNot(stop, running[h]);
            any = hn::Or(any, running[h]);
        }
        if (hn::AllFalse(df, any)) break;
    }
    for (int h = 0; h < K; ++h) {
        r2Stop[h] = hn::IfThenElse(running[h], r2[h], r2Stop[h]);
        dr2Stop[h] = hn::IfThenElse(running[h], dr2[h], dr2Stop[h]);
        if constexpr (OWN_GROWTH) ds2Stop[h] = hn::IfThenElse(running[h], ds2[h], ds2Stop[h]);
        iterCount[h] = hn::IfThenElse(hn::RebindMask(di, active[h]), hn::Add(iterCount[h], stopIter[h]), iterCount[h]);
        inside[h] = hn::AndNot(escaped[h], active[h]);
        // G_s / 2^-m = 2^(m - n) ln(bailout), with 2^(m - n) built from its exponent bits.
        auto e = hn::Sub(stopIter[h], hn::Set(di, c.n));
        e = hn::Max(e, hn::Set(di, -126));
        const V pow2 = hn::BitCast(df, hn::ShiftLeft<23>(hn::Add(e, hn::Set(di, 127))));
        const V safeR2 = hn::IfThenElse(escaped[h], r2Stop[h], c.one);  // keeps the logarithm's input positive
        const V lnR = logPositive(df, safeR2) * hn::Set(df, 0.5f);
        const V gap = lnR - pow2 * c.lnBailout;
        const V d = gap * hn::Sqrt(safeR2 / dr2Stop[h]);
        // Where |q^2| < |q|^2 (the algebras with zero divisors) G can fall below G_s outside the
        // set; there the Newton step toward the escape iteration's level set |q_k| = bailout stands in.
        const V safeEsc = hn::IfThenElse(escaped[h], r2Esc[h], c.bail2);
        const V gapEsc = logPositive(df, safeEsc / c.bail2) * hn::Set(df, 0.5f);
        const V dEsc = gapEsc * hn::Sqrt(safeEsc / dr2Esc[h]);
        const M useD = d > c.zero;
        const V best = hn::IfThenElse(useD, d, dEsc);
        // NaN (0/0 at a critical point) and negative estimates count as 0: never a step forward.
        const M positive = hn::And(escaped[h], best > c.zero);
        out[h] = hn::IfThenElse(positive, best, c.zero);
        if (!shade) continue;
        if constexpr (OWN_SHADE) {
            // The larger of the two steps: the n-iteration set lies inside the escape iteration's
            // (S_n within S_k for k <= n), so a point is at least as far from S_n as from S_k, and
            // either step estimates a distance to S_n can only exceed. Where squares shrink
            // (cquat, commutative) G after the escape is a poor guide: along the commutative
            // algebra's shadow rays the first step fell to 3e-6 where the second was 3e-3 and no
            // inside sample lay within 0.02, which darkened lit surfaces (1/5 fewer such pixels
            // in the default view with this).
            // Without a growth of its own, the steps are `out`'s two.
            V sEsc = dEsc, sG = d;
            if constexpr (OWN_GROWTH) {
                sEsc = gapEsc * hn::Sqrt(safeEsc / ds2Esc[h]);
                sG = gap * hn::Sqrt(safeR2 / ds2Stop[h]);
            }
            const V s = hn::IfThenElse(hn::And(useD, sG > sEsc), sG, sEsc);
            shade[h] = hn::IfThenElse(hn::And(positive, s > c.zero), s, c.zero);  // NaN: 0, as `out`
        } else {
            shade[h] = out[h];
        }
    }
}

/// Field queries at `count` points (structure of arrays), K packets of N lanes at a time:
/// eval(q, lanes, value, counted) takes q[h], the points base + h N .. (lanes[h] of them; the
/// lanes past the end read 0) and gives each lane's value and applications of f, which are
/// stored to out and added to iters.
template <int K, class D, class Eval>
HWY_INLINE void fieldPackets(D df, size_t count, const float* px, const float* py, const float* pz, const float* pw,
                             float* out, uint32_t* iters, const Eval& eval) {
    const hn::RebindToSigned<D> di;
    const size_t N = hn::Lanes(df);
    for (size_t base = 0; base < count; base += K * N) {
        Q4<hn::Vec<D>> q[K];
        size_t lanes[K];
        for (int h = 0; h < K; ++h) {
            const size_t b = base + size_t(h) * N;
            lanes[h] = b >= count ? 0 : std::min(N, count - b);
            auto load = [&](const float* src) { return loadLanes(df, src, std::min(b, count), lanes[h]); };
            q[h] = {load(px), load(py), load(pz), load(pw)};
        }
        hn::Vec<D> value[K];
        hn::Vec<decltype(di)> counted[K];
        eval(q, lanes, value, counted);
        for (int h = 0; h < K; ++h) {
            if (!lanes[h]) continue;
            storeLanes(df, value[h], out, base + size_t(h) * N, lanes[h]);
            addLanes(di, counted[h], iters, base + size_t(h) * N, lanes[h]);
        }
    }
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
    using M = hn::Mask<decltype(df)>;
    using VI = hn::Vec<decltype(di)>;
    constexpr int K = 2;  // packets in flight: their orbits interleave (latency, see march_simd.cpp)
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

/// Shadow rays with lane refill and two packets in flight (as the packet marcher,
/// render/march_simd.cpp): a lane whose ray is done takes the next one as soon as it idles;
/// each lane's arithmetic is its own ray's.
template <class A>
void ShadowRaysT(const FieldPacket& f, size_t count, const float* ox, const float* oy, const float* oz, const float* ow,
                 const float light[4], const float* t1p, const float* minStepp, const float* biasp, float tanAngle,
                 int maxSteps, float safeShare, float relax, float* vis, uint32_t* iters) {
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
        bool busy = false;
        for (Stream& S : st) {
            if (next < count && hn::CountTrue(df, S.active) < N) refill(S);
            busy |= !hn::AllFalse(df, S.active);
        }
        if (!busy) {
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
            // Relaxed steps (as the cone chains', render/march_simd.cpp): `relax` times the safe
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

/// colorOrbits in double: each lane repeats albedoAt's scalar arithmetic (the same +, -, *, /,
/// sqrt, in the same order; lanes that are done keep their values), so the bits are the same.
template <class A>
void ColorOrbitsT(const ColorOrbit& f, size_t count, const double* px, const double* py, const double* pz,
                  const double* pw, double* value, uint32_t* iters) {
    const hn::ScalableTag<double> dd;
    const hn::RebindToSigned<decltype(dd)> di;
    using V = hn::Vec<decltype(dd)>;
    using M = hn::Mask<decltype(dd)>;
    const size_t N = hn::Lanes(dd);
    const Q4<V> mu = {hn::Set(dd, f.mu[0]), hn::Set(dd, f.mu[1]), hn::Set(dd, f.mu[2]), hn::Set(dd, f.mu[3])};
    const auto oneIter = hn::Set(di, 1);
    for (size_t b = 0; b < count; b += N) {
        const size_t lanes = std::min(N, count - b);
        Q4<V> q = {loadLanes(dd, px, b, lanes), loadLanes(dd, py, b, lanes), loadLanes(dd, pz, b, lanes),
                   loadLanes(dd, pw, b, lanes)};
        M running = hn::FirstN(dd, lanes);
        auto counted = hn::Zero(di);
        V out;
        if (!f.trap) {
            const V growth = hn::Set(dd, 2 * A::NORM_MUL_BOUND), radius2 = hn::Set(dd, f.radius2);
            V dr = hn::Set(dd, 1.0), r2 = norm2(q);
            running = hn::And(running, r2 <= radius2);
            for (int k = 1; k <= f.maxIterations + 12 && !hn::AllFalse(dd, running); ++k) {
                dr = hn::IfThenElse(running, dr * (growth * hn::Sqrt(r2)), dr);
                const Q4<V> next = A::sqr(q) + mu;
                q = {hn::IfThenElse(running, next.r, q.r), hn::IfThenElse(running, next.i, q.i),
                     hn::IfThenElse(running, next.j, q.j), hn::IfThenElse(running, next.k, q.k)};
                r2 = hn::IfThenElse(running, norm2(q), r2);
                counted = hn::IfThenElse(hn::RebindMask(di, running), hn::Add(counted, oneIter), counted);
                running = hn::And(running, r2 <= radius2);
            }
            // The logarithm per lane, as the scalar code takes it.
            alignas(64) double r2s[16], drs[16], res[16];
            hn::Store(r2, dd, r2s);
            hn::Store(dr, dd, drs);
            for (size_t i = 0; i < lanes; ++i) {
                const double r = std::sqrt(r2s[i]);
                res[i] = r > 1 ? r * std::log(r) / drs[i] : 0.0;
            }
            out = hn::LoadU(dd, res);
        } else {
            const Q4<V> trap = {hn::Set(dd, f.trap[0]), hn::Set(dd, f.trap[1]), hn::Set(dd, f.trap[2]),
                                hn::Set(dd, f.trap[3])};
            auto dist = [&](const Q4<V>& a) {
                const Q4<V> d = {a.r - trap.r, a.i - trap.i, a.j - trap.j, a.k - trap.k};
                return hn::Sqrt(norm2(d));
            };
            const V b2 = hn::Set(dd, f.bailout * f.bailout);
            V best = dist(q);
            for (int k = 1; k <= f.maxIterations && !hn::AllFalse(dd, running); ++k) {
                q = A::sqr(q) + mu;  // lanes that are done go on, unused
                counted = hn::IfThenElse(hn::RebindMask(di, running), hn::Add(counted, oneIter), counted);
                running = hn::AndNot(norm2(q) > b2, running);
                best = hn::IfThenElse(running, hn::Min(best, dist(q)), best);
            }
            out = best;
        }
        storeLanes(dd, out, value, b, lanes);
        addLanes(di, counted, iters, b, lanes);
    }
}

void ColorOrbits(const ColorOrbit& f, size_t count, const double* px, const double* py, const double* pz,
                 const double* pw, double* value, uint32_t* iters) {
    (withAlgebra)(f.algebra, [&](auto alg) { ColorOrbitsT<decltype(alg)>(f, count, px, py, pz, pw, value, iters); });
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
                int maxSteps, float safety, float relax, float* vis, uint32_t* iters) {
    (withAlgebra)(f.algebra, [&](auto alg) {
        ShadowRaysT<decltype(alg)>(f, count, ox, oy, oz, ow, light, t1, minStep, bias, tanAngle, maxSteps, safety,
                                   relax, vis, iters);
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
HWY_EXPORT(ColorOrbits);

void colorOrbits(const ColorOrbit& f, size_t count, const double* px, const double* py, const double* pz,
                 const double* pw, double* value, uint32_t* iters) {
    HWY_DYNAMIC_DISPATCH(ColorOrbits)(f, count, px, py, pz, pw, value, iters);
}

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
                int maxSteps, float safety, float relax, float* vis, uint32_t* iters) {
    HWY_DYNAMIC_DISPATCH(ShadowRays)
    (f, count, ox, oy, oz, ow, light, t1, minStep, bias, tanAngle, maxSteps, safety, relax, vis, iters);
}

}  // namespace j4d
#endif
