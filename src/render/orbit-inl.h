// The orbit kernel of the packet marcher: q <- f(q) for K packets at once, with the escape and
// stop tests and, for the certificate, a trace of the norms.
// Like math/algebra-inl.h and render/lanes-inl.h this file has no include guard on purpose: the
// packet kernels (render/*_simd.cpp) include it inside each Highway target namespace (after
// `namespace hn = hwy::HWY_NAMESPACE;`), so it is compiled once per instruction set. It must
// not include anything itself; it needs math/algebra-inl.h before it.

template <class M>
struct Orbit {
    M escaped;  // the orbit passed the bailout (the point is outside)
    int end;    // the last iteration any lane ran (the trace's last row)
};

/// The point at parameter t along direction d from the eye o: o + t d, lane by lane.
template <class V>
HWY_INLINE Q4<V> pointAt(const Q4<V>& o, V t, const Q4<V>& d) {
    return {o.r + t * d.r, o.i + t * d.i, o.j + t * d.j, o.k + t * d.k};
}

template <class V>
struct OrbitConst {
    Q4<V> mu;
    V bail2;  // the escape test is |q|^2 > bail2 (at most 1e36: PACKET_MAX_BAILOUT)
    V goOn2;  // certificate orbits go on past the escape while |q|^2 <= goOn2
    int maxIterations;
    Q4<V> origin;   // the camera: every ray starts here
    V originSlack;  // 64 u |o|: part of the positional rounding allowance (certSkipRadius)
    // The certificate's recursion (fractal/julia.h: CertConst) as stepTerms and backStep take
    // it, each constant rounded the safe way (orbitConst).
    V loShrink, bEscShrink;  // direct = fl(a' loShrink - bEscShrink): (a_lo - bEsc) shrink
    V hi, shrink;            // a_hi = fl(a' hi), and a_hi shrink
    V keep, lose;            // base = a_hi^2 keep - lose: a_hi^2 - 2 gamma (a_hi^2 + |mu|) / (C + gamma)
    V invCG, shrinkSlack;    // 1 / (C + gamma), rounded down; shrink - slack

    /// The point at parameter t along direction d.
    Q4<V> at(V t, const Q4<V>& d) const { return pointAt(origin, t, d); }
};

/// Iterates f for the lanes in `active` until |q|^2 > stop2 or n iterations; counts them.
/// The escape test (|q|^2 > bail2) is taken with the stop test and stop2 >= bail2, so a lane
/// never stops without its escape being decided. Lanes that have stopped keep iterating
/// (values they no longer need, possibly inf or NaN) rather than being masked every step; their
/// escape was already recorded, and lanes that were never active are masked out at the end.
/// With a trace (TRACE), |q_j|^2 is stored at trace[j * N] for j = 0 .. end, for the
/// certificate's backward pass (stepTerms), clamped to 2^127: then a_hi^2 stays finite there. A
/// clamped norm (the value passed 2^127 > stop2) is only ever a lane's last, where a_lo is still a
/// lower bound and no radius is carried in from a later step. A lane that has stopped (or holds
/// no ray) stores 0 from there on, which the backward pass passes over without a test of its
/// own (certifiedSkips).
///
/// K independent packets go through the loop together: one orbit is a chain of dependent
/// multiplications, so a single packet leaves the core waiting on latency (two chains
/// interleaved halve the time a packet-iteration: docs/render-tuning.md). Each packet's lanes
/// still see only their own arithmetic; a packet whose lanes have all stopped merely iterates
/// on, masked, until the others stop too.
///
/// The loop is turned so that only q_j is carried from one pass to the next: each pass squares
/// the components of q_j, takes the norm's tests for j, then forms q_{j+1} (left unused when
/// the loop ends there). Carrying the squares as well (the form before) kept 9 vectors a packet
/// live, 36 for four packets: more than AVX-512's 32 registers, so they went through the stack.
template <int K, class A, bool TRACE, class D, class V, class M>
HWY_INLINE void orbits(D df, const OrbitConst<V>& c, const Q4<V>* start, const M* active, V stop2, uint64_t& iterations,
                       float* const* trace, Orbit<M>* out) {
    const size_t N = hn::Lanes(df);
    const V big = hn::Set(df, 0x1p127f);  // stop2 <= 2e36 (PACKET_MAX_BAILOUT): see above
    Q4<V> q[K];
    V most[K];    // per lane: the largest |q_j|^2 of j = 1 .. it
    M run[K];     // the lanes still running: active, and no |q_j|^2 so far passed stop2
    for (int h = 0; h < K; ++h) {
        const Q4<V> sq = squares(start[h]);
        if constexpr (TRACE) hn::StoreU(hn::Min(sumSquares(sq), big), df, trace[h]);
        q[h] = A::sqr(start[h], sq) + c.mu;
        most[h] = hn::Zero(df);
        run[h] = active[h];
    }
    // A lane runs while none of its |q_j|^2 so far passed stop2: the mask is carried from one
    // iteration to the next, one masked compare an iteration (it was read off the running
    // maximum twice, before and after the update). It escaped if one passed bail2, which the
    // running maximum gives at the end. (Max(r2, most) keeps most where r2 is NaN; a running
    // lane's r2 is never NaN anyway: it follows |q|^2 <= stop2 <= 2e36, whose square's
    // components and their squares are finite or +inf, so the compare on r2 agrees with one on
    // the maximum.)
    // The iterations are counted as the running lanes' total (a mask's population, off the
    // vector units): per-lane counters took a vector register a packet, and with four packets'
    // orbits the loop had run out of registers.
    size_t taken = 0;
    int it = 1;
    for (;; ++it) {
        M any = hn::FirstN(df, 0);
        for (int h = 0; h < K; ++h) {
            const Q4<V> sq = squares(q[h]);
            const V r2 = sumSquares(sq);
            if constexpr (TRACE)
                hn::StoreU(hn::IfThenElseZero(run[h], hn::Min(r2, big)), df, trace[h] + size_t(it) * N);
            taken += hn::CountTrue(df, run[h]);
            most[h] = hn::Max(r2, most[h]);
            run[h] = hn::And(run[h], r2 <= stop2);
            any = hn::Or(any, run[h]);
            q[h] = A::sqr(q[h], sq) + c.mu;  // q_{it+1}: unused if the loop ends here
        }
        if (it >= c.maxIterations || hn::AllFalse(df, any)) break;
    }
    iterations += taken;
    for (int h = 0; h < K; ++h) out[h] = {hn::And(most[h] > c.bail2, active[h]), it};
}

/// One packet's orbit (orbits with K = 1).
template <class A, bool TRACE, class D, class V, class M>
HWY_INLINE Orbit<M> orbit(D df, const OrbitConst<V>& c, Q4<V> q, M active, V stop2, uint64_t& iterations,
                          float* trace) {
    Orbit<M> o;
    orbits<1, A, TRACE>(df, c, &q, &active, stop2, iterations, &trace, &o);
    return o;
}

/// Scratch for orbit traces: (n + 1) x lanes floats, one buffer per thread.
inline float* traceBuffer(int maxIterations, size_t lanes) {
    thread_local std::vector<float> buf;
    size_t need = (size_t(maxIterations) + 1) * lanes;
    if (buf.size() < need) buf.resize(need);
    return buf.data();
}
