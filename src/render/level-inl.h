// fractal.detail: pixel in the packet marcher: membership at each sample's own level
// (fractal/detail.h), in float.
// Like math/algebra-inl.h this file has no include guard on purpose: it is compiled once per
// instruction set inside each Highway target namespace, and must not include anything itself; it
// needs render/orbit-inl.h before it, and the including file needs fractal/detail.h and
// render/packet_march.h.

template <class V>
struct LevelConst {
    V n, ln, s, lo, hi;  // nu(t) = clamp(n + s (D + DETAIL_NEAR max(D, 0)), lo, hi), D = ln - L(t)
    V lb, lmax;          // lambda(f) = lmax + (lb - lmax) f
    V floor;             // DETAIL_LOG2_FLOOR
    int most;            // the most iterations a lane takes (DetailLevel::levelIterations)
};

template <class D>
HWY_INLINE LevelConst<hn::Vec<D>> levelConst(D df, const PacketMarch& p) {
    return {hn::Set(df, p.detailN),  hn::Set(df, p.detailLn), hn::Set(df, p.detailS), hn::Set(df, p.detailLo),
            hn::Set(df, p.detailHi), hn::Set(df, p.detailLb),    hn::Set(df, p.detailLmax),
            hn::Set(df, float(DETAIL_LOG2_FLOOR)), p.levelIterations};
}

/// fractal/detail.h's detailLog2 in float, from the bits: e + (m - 1) for x = m 2^e, the sum
/// rounded once, as the double form's value rounded to float. x >= 0.
template <class D, class V>
HWY_INLINE V detailLog2V(D df, V x, V floor) {
    const hn::RebindToSigned<D> di;
    const auto bits = hn::BitCast(di, hn::Max(x, floor));
    const auto e = hn::Sub(hn::ShiftRight<23>(bits), hn::Set(di, 127));
    const V m = hn::BitCast(df, hn::Or(hn::And(bits, hn::Set(di, 0x7FFFFF)), hn::Set(di, 0x3F800000)));
    return hn::Add(hn::ConvertTo(df, e), hn::Sub(m, hn::Set(df, 1.0f)));
}

/// fractal/detail.h's detailExp2 in float: 2^floor(u) (1 + (u - floor(u))), -126 <= u < 128.
template <class D, class V>
HWY_INLINE V detailExp2V(D df, V u) {
    const hn::RebindToSigned<D> di;
    const V e = hn::Floor(u);
    const V scale = hn::BitCast(df, hn::ShiftLeft<23>(hn::Add(hn::ConvertTo(di, e), hn::Set(di, 127))));
    return hn::Mul(hn::Add(hn::Set(df, 1.0f), hn::Sub(u, e)), scale);
}

/// The level nu(t) in float (fractal/detail.h: DetailLevel::level).
template <class D, class V>
HWY_INLINE V levelAt(D df, const LevelConst<V>& lv, V t) {
    const V d = hn::Sub(lv.ln, detailLog2V(df, t, lv.floor));
    const V nu = hn::Add(lv.n, hn::Mul(lv.s, hn::Add(d, hn::Mul(hn::Set(df, float(DETAIL_NEAR)), hn::Max(d, hn::Zero(df))))));
    return hn::Min(hn::Max(nu, lv.lo), lv.hi);
}

/// Hybrid's certificates on the pixel grid: a traced orbit (render/orbit-inl.h, run to
/// levelIterations) cut per lane after iteration K + 1, K = floor(nu(1.3 t)), so that the
/// backward pass proves what holds at every sample a skip of t / 4 or less passes (the skips are
/// capped there), whose levels are at least nu(1.3 t): an escape past the bailout within K
/// iterations, or past sqrt(B) at K + 1, B = E(lambda(f)) for nu(1.3 t)'s fraction f (the level
/// test's threshold there, which no nearer sample's exceeds). The backward pass takes the
/// bailout everywhere, so |q_{K+1}|^2 goes in scaled by bailout^2 / B (rounded down, B up): its
/// direct certificate is then sqrt(bailout^2 / B) times the one the threshold allows, smaller
/// and so sound. Returns the active lanes that escape past the bailout within K (outside at
/// their own level, whatever it is).
template <class D, class V, class M>
HWY_INLINE M cutTrace(D df, const OrbitConst<V>& c, const LevelConst<V>& lv, V t, M active, int end, float* trace) {
    const size_t N = hn::Lanes(df);
    const V nu = levelAt(df, lv, hn::Mul(t, hn::Set(df, float(DETAIL_CERT_REACH))));
    const V depth = hn::Floor(nu);
    const V lambda = hn::Add(lv.lmax, hn::Mul(hn::Sub(lv.lb, lv.lmax), hn::Sub(nu, depth)));
    const V threshold = hn::Mul(detailExp2V(df, lambda), hn::Set(df, float(1 + 0x1p-16)));
    const V scale = hn::Mul(hn::Div(c.bail2, threshold), hn::Set(df, float(1 - 0x1p-20)));
    const V last = hn::Add(depth, hn::Set(df, 1.0f));
    M early = hn::FirstN(df, 0);
    for (int j = 1; j <= end; ++j) {
        const V at = hn::Set(df, float(j));
        const V r2 = hn::LoadU(df, trace + size_t(j) * N);
        const M keep = hn::Le(at, depth);
        early = hn::Or(early, hn::And(keep, hn::Gt(r2, c.bail2)));
        const V kept = hn::IfThenElse(hn::Eq(at, last), hn::Mul(r2, scale), hn::IfThenElseZero(keep, r2));
        hn::StoreU(kept, df, trace + size_t(j) * N);
    }
    return hn::And(early, active);
}

/// Membership at level nu(t) for K packets of points start[h] at parameters t[h]: out[h] receives
/// the active lanes that are outside (fractal/detail.h: insideAtLevel, in float). Each lane's
/// arithmetic is its own: the loop's length (the packets' deepest level) only decides how long
/// lanes that have stopped iterate on, masked. Adds the applications of f.
template <int K, class A, class D, class V, class M>
HWY_INLINE void levelOrbits(D df, const OrbitConst<V>& c, const LevelConst<V>& lv, const Q4<V>* start, const V* t,
                            const M* active, uint64_t& iterations, M* out) {
    const V one = hn::Set(df, 1.0f);
    Q4<V> q[K], sq[K];
    V last[K], lambda[K];  // per lane: N + 1, and lambda(f)
    M run[K], esc[K];
    float deepest = 0;
    for (int h = 0; h < K; ++h) {
        const V nu = levelAt(df, lv, t[h]);
        const V whole = hn::Floor(nu);
        lambda[h] = hn::Add(lv.lmax, hn::Mul(hn::Sub(lv.lb, lv.lmax), hn::Sub(nu, whole)));
        last[h] = hn::Add(whole, one);
        q[h] = start[h];
        sq[h] = squares(start[h]);
        run[h] = active[h];
        esc[h] = hn::FirstN(df, 0);
        if (!hn::AllFalse(df, active[h]))
            deepest = std::max(deepest, hn::GetLane(hn::MaxOfLanes(df, hn::IfThenElseZero(active[h], last[h]))));
    }
    const int most = std::min(lv.most, int(deepest));
    size_t taken = 0;
    for (int it = 1; it <= most; ++it) {
        const V at = hn::Set(df, float(it));
        M any = hn::FirstN(df, 0);
        for (int h = 0; h < K; ++h) {
            q[h] = A::sqr(q[h], sq[h]) + c.mu;
            sq[h] = squares(q[h]);
            const V r2 = sumSquares(sq[h]);
            taken += hn::CountTrue(df, run[h]);
            const M within = hn::Lt(at, last[h]);  // k <= N
            const M isLast = hn::Eq(at, last[h]);  // k = N + 1
            const M outside = hn::Or(hn::And(within, hn::Gt(r2, c.bail2)),
                                     hn::And(isLast, hn::Gt(detailLog2V(df, r2, lv.floor), lambda[h])));
            esc[h] = hn::Or(esc[h], hn::And(run[h], outside));
            run[h] = hn::And(hn::AndNot(outside, run[h]), within);
            any = hn::Or(any, run[h]);
        }
        if (hn::AllFalse(df, any)) break;
    }
    iterations += taken;
    for (int h = 0; h < K; ++h) out[h] = esc[h];
}
