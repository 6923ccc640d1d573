// The field kernels of the lighting: the potential and its Newton distance for K packets at once,
// and the cut planes' removed region.
// Like math/algebra-inl.h and render/lanes-inl.h this file has no include guard on purpose: the
// packet kernels (render/*_simd.cpp) include it inside each Highway target namespace (after
// `namespace hn = hwy::HWY_NAMESPACE;`), so it is compiled once per instruction set. It must
// not include anything itself; it needs math/algebra-inl.h and render/lanes-inl.h
// before it, and the including file needs render/field_simd.h and fractal/julia.h.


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
/// typical growth, and 1 is below it: their factors were fitted to brute-force distances; the
/// shadow rays keep 2|q| (docs/render-tuning.md: AO growth).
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
/// interleaved (one orbit is a latency-bound chain; see render/orbit-inl.h: orbits); each
/// lane sees only its own arithmetic. `shade` (may be null) receives the distance for shading:
/// the larger of the two level sets' steps (`out` takes the first where it is positive), with
/// |q'| grown by shadeGrowth where AO_GROWTH.
template <int K, class A, bool AO_GROWTH = false, class D, class V, class M, class VI>
HWY_INLINE void newtonDistances(D df, const FieldConst<V>& c, const Q4<V>* start, const M* active, M* inside,
                                VI* iterCount, V* out, V* shade = nullptr) {
    const hn::RebindToSigned<D> di;
    const int total = c.n + EXTRA_ITERATIONS;
    constexpr bool OWN_GROWTH = AO_GROWTH && shadeGrowth<A>() != 1.0f;  // ds2 is not dr2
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
    // One iteration of every packet; returns whether any lane still runs. ESCAPE: the iterations
    // 1 .. n, which also take the escape tests; past n only the stop test is left, and the escape
    // state is not touched (two loops rather than a test an iteration: fewer vectors live in the
    // second, which kept the first's spilled to the stack). The same operations on every lane.
    auto step = [&](auto escapeTag, int it) HWY_ATTR {
        constexpr bool ESCAPE = decltype(escapeTag)::value;
        const VI itv = hn::Set(di, it);
        M any = hn::FirstN(df, 0);
        for (int h = 0; h < K; ++h) {
            dr2[h] = dr2[h] * c.growth * r2[h];
            if constexpr (OWN_GROWTH) ds2[h] = ds2[h] * c.shadeGrowth * r2[h];
            q[h] = A::sqr(q[h]) + c.mu;
            r2[h] = norm2(q[h]);
            M stop = hn::And(running[h], r2[h] > c.deR2);
            if constexpr (ESCAPE) {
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
            stopIter[h] = hn::IfThenElse(hn::RebindMask(di, stop), itv, stopIter[h]);
            running[h] = hn::AndNot(stop, running[h]);
            any = hn::Or(any, running[h]);
        }
        return !hn::AllFalse(df, any);
    };
    bool more = true;
    for (int it = 1; more && it <= std::min(c.n, total); ++it) more = step(std::true_type(), it);
    for (int it = c.n + 1; more && it <= total; ++it) more = step(std::false_type(), it);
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
        // The larger of the two steps: the n-iteration set lies inside the escape iteration's
        // (S_n within S_k for k <= n), so a point is at least as far from S_n as from S_k, and
        // either step estimates a distance to S_n can only exceed. Where squares shrink
        // (cquat, commutative) G after the escape is a poor guide: along the commutative
        // algebra's shadow rays the first step fell to 3e-6 where the second was 3e-3 and no
        // inside sample lay within 0.02, which darkened lit surfaces (1/5 fewer such pixels
        // in the default view with this). The quaternions need it too: G on the surface is not
        // G_s (it differs by the later iterations' ln|1 + mu / q^2|), so the level set G = G_s
        // runs outside the set, and close up soft shadows grazed it (the flight of
        // docs/detail.md: 1.7e-6 where the set lay 4.4e-4 away, 2.4e-4 by the second step, the
        // one toward |q_n| = bailout when k = n, the surface's own equation).
        // Without a growth of its own, the steps are `out`'s two.
        V sEsc = dEsc, sG = d;
        if constexpr (OWN_GROWTH) {
            sEsc = gapEsc * hn::Sqrt(safeEsc / ds2Esc[h]);
            sG = gap * hn::Sqrt(safeR2 / ds2Stop[h]);
        }
        const V s = hn::IfThenElse(hn::And(useD, sG > sEsc), sG, sEsc);
        shade[h] = hn::IfThenElse(hn::And(positive, s > c.zero), s, c.zero);  // NaN: 0, as `out`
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
