// The empty-space certificate in float (fractal/julia.h: certifiedRadius) over a traced orbit:
// the constants rounded the safe way, the backward pass, and the relaxed steps it allows.
// Like math/algebra-inl.h and render/lanes-inl.h this file has no include guard on purpose: the
// packet kernels (render/*_simd.cpp) include it inside each Highway target namespace (after
// `namespace hn = hwy::HWY_NAMESPACE;`), so it is compiled once per instruction set. It must
// not include anything itself; it needs render/orbit-inl.h (and what that needs) before
// it, and the including file needs render/march_simd.h (PacketMarch) and fractal/julia.h.

/// The relative error bound of this target's reciprocal square root estimate
/// (hn::ApproximateReciprocalSqrt) where its instruction documents one: vrsqrt14ps (AVX-512)
/// is within 2^-14, rsqrtps (SSSE3 to AVX2) within 1.5 2^-12. 0 elsewhere, where the roots are
/// taken exactly.
constexpr double rootEstimateError() {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
    return 1.0 / 16384;
#elif HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_SSE4 || HWY_TARGET == HWY_SSSE3
    return 1.5 / 4096;
#else
    return 0;
#endif
}

/// What a backward step takes from the trace at j, r2 = fl(|c_j|^2) >= 0: nothing in it depends
/// on the radius carried from step j + 1, so it is all off the pass's chain of dependent
/// operations. The recursion (fractal/julia.h) wants a_lo <= sqrt(r2) (1 - 8u) and a_hi >=
/// sqrt(r2) (1 + 8u). They come from the estimate y of 1 / sqrt(x), x = fl(r2 + 2^-120) >= r2
/// (never 0 nor subnormal), within e relatively: fl(r2 y) <= sqrt(r2) (1 + e) (1 + u) and fl(x y)
/// >= sqrt(x) (1 - e) (1 - u), widened by orbitConst's factors; on targets without an estimate
/// of known error, from fl(sqrt(r2)). The estimate costs a fraction of a square root
/// (docs/render-tuning.md); the pass's own roots (backStep) stay exact.
template <class V>
struct StepTerms {
    V direct;  // the certificate at j alone: (a_lo - bEsc) shrink, rounded down (certDirect)
    V base;    // a_hi^2 - 2 gamma (a_hi^2 + |mu|) / (C + gamma), rounded up by at most 2u a_hi^2
    V as;      // a_hi shrink
};

template <class V>
HWY_INLINE StepTerms<V> stepTerms(const OrbitConst<V>& c, V r2) {
    V aLo, aHi;
    if constexpr (rootEstimateError() > 0) {
        const V x = r2 + hn::Set(hn::DFromV<V>(), 0x1p-120f);
        const V y = hn::ApproximateReciprocalSqrt(x);
        aLo = r2 * y;
        aHi = x * y * c.hi;
    } else {
        aLo = hn::Sqrt(r2);
        aHi = aLo * c.hi;
    }
    return {hn::MulSub(aLo, c.loShrink, c.bEscShrink), hn::MulSub(aHi * aHi, c.keep, c.lose), aHi * c.shrink};
}

/// The certificate's backward step (fractal/julia.h: certBack) with the best of the later
/// escapes so far in `otherwise`: max(otherwise, r) where the step has a radius r, else
/// otherwise. r = sqrt(a^2 + s) - a, s = (rNext - 2 gamma (a^2 + |mu|)) / (C + gamma), is taken
/// as fl(root (shrink - slack) - fl(a shrink)), root = sqrt(fl(rNext / (C + gamma) + base)): one
/// operation before the root and one after it, where certBack's form took two and three on the
/// pass's chain. Besides what julia.h's analysis allows for, base's and fl(a shrink)'s own
/// roundings are off by at most 2u a^2 and u a <= u root, inside the slack. Where the root's
/// argument is not positive there is no radius; and where it is but rNext was too small for one,
/// the result is negative: a lower bound all the same, as `otherwise` may be.
template <class V>
HWY_INLINE V backStep(const OrbitConst<V>& c, const StepTerms<V>& t, V rNext, V otherwise) {
    const V x = hn::MulAdd(rNext, c.invCG, t.base);
    const V r = hn::MulSub(hn::Sqrt(x), c.shrinkSlack, t.as);
    return hn::IfThenElse(x > hn::Zero(hn::DFromV<V>()), hn::Max(otherwise, r), otherwise);
}

/// The backward pass over a traced orbit of norms (fractal/julia.h: certifiedRadius), then the share
/// other samples may use (certSkipRadius): 64 u (|o| + tFar) and 2^-16 relative less.
/// 0 (or less) for lanes without a certificate. K packets interleaved, as in orbits().
/// slack (may be null) is, per packet, each lane's own 64 u |o| (originSlackOf: rays of
/// several eyes), else c.originSlack.
template <int K, class D, class V, class M>
HWY_INLINE void certifiedSkips(D df, const OrbitConst<V>& c, const Orbit<M>* o, float* const* trace, const V* tFar,
                               V* out, const V* slack = nullptr) {
    const size_t N = hn::Lanes(df);
    const V zero = hn::Zero(df);
    V r[K];
    int end = 0;
    for (int h = 0; h < K; ++h) r[h] = zero, end = std::max(end, o[h].end);
    for (int j = end; j >= 1; --j)
        for (int h = 0; h < K; ++h) {
            // Past a lane's own end (it stopped, or holds no ray) the trace is 0, which keeps r
            // below 0: direct is negative, and a step from r <= 0 gives r < 0 (backStep).
            const StepTerms<V> t = stepTerms(c, hn::LoadU(df, trace[h] + size_t(j) * N));
            r[h] = backStep(c, t, r[h], t.direct);
        }
    for (int h = 0; h < K; ++h) {
        const V rh = backStep(c, stepTerms(c, hn::LoadU(df, trace[h])), r[h], zero);
        const V usable = rh * hn::Set(df, float(1 - 1.0 / 65536)) -
                         ((slack ? slack[h] : c.originSlack) + hn::Set(df, 64 * unitRoundoff<float>()) * tFar[h]);
        out[h] = hn::IfThenElse(o[h].escaped, usable, zero);
    }
}

/// One packet's certificate (certifiedSkips with K = 1).
template <class D, class V, class M>
HWY_INLINE V certifiedSkip(D df, const OrbitConst<V>& c, const Orbit<M>& o, const float* trace, V tFar) {
    float* tr = const_cast<float*>(trace);
    V out;
    certifiedSkips<1>(df, c, &o, &tr, &tFar, &out);
    return out;
}

/// The positional rounding allowance's part from the eye (x, y, z, w): 64 u |o|, rounded up a
/// little (OrbitConst::originSlack); the same float operations for a frame's eye and a ray's.
inline float originSlackOf(float x, float y, float z, float w) {
    const float originNorm = std::sqrt(x * x + y * y + z * z + w * w);
    return 64 * unitRoundoff<float>() * originNorm * (1 + 1e-6f);
}

template <class A, class D>
OrbitConst<hn::Vec<D>> orbitConst(D df, const PacketMarch& p) {
    const ::j4d::Q4<float> mu{p.mu[0], p.mu[1], p.mu[2], p.mu[3]};
    const CertConst<float> k = certConst<float>(A::NORM_MUL_BOUND, p.bailout2, mu);
    const double goOn2 = std::min(double(p.bailout2) * CERT_GO_ON, double(std::numeric_limits<float>::max()));
    // stepTerms' factors, rounded the safe way: with the estimate's error e, a_hi = fl(fl(x y)
    // hi) for hi >= (1 + 8u) / ((1 - e) (1 - u)^3), and a_lo's (1 - 8u) / ((1 + e) (1 + u)^3)
    // (more than their roundings need); exact roots: 1 -+ 8u.
    const double u = unitRoundoff<float>(), e = rootEstimateError();
    const double lo = e > 0 ? (1 - 8 * u) / ((1 + e) * std::pow(1 + u, 3)) : 1 - 8 * u;
    const double hi = e > 0 ? (1 + 8 * u) / ((1 - e) * std::pow(1 - u, 3)) : 1 + 8 * u;
    const double cg = A::NORM_MUL_BOUND + 32 * u;  // C + gamma
    const double shrink = k.shrink;
    auto down = [](double x) {
        const float f = float(x);
        return double(f) > x ? std::nextafter(f, -HUGE_VALF) : f;
    };
    auto up = [](double x) {
        const float f = float(x);
        return double(f) < x ? std::nextafter(f, HUGE_VALF) : f;
    };
    return {{hn::Set(df, p.mu[0]), hn::Set(df, p.mu[1]), hn::Set(df, p.mu[2]), hn::Set(df, p.mu[3])},
            hn::Set(df, p.bailout2),
            hn::Set(df, float(goOn2)),
            p.maxIterations,
            {hn::Set(df, p.origin[0]), hn::Set(df, p.origin[1]), hn::Set(df, p.origin[2]), hn::Set(df, p.origin[3])},
            hn::Set(df, originSlackOf(p.origin[0], p.origin[1], p.origin[2], p.origin[3])),
            hn::Set(df, down(lo * shrink)),
            hn::Set(df, up(double(k.bEsc) * shrink)),
            hn::Set(df, up(hi)),
            hn::Set(df, k.shrink),
            hn::Set(df, down(1 - double(k.twoGamma) / cg)),
            hn::Set(df, up(double(k.twoGamma) * k.muNorm / cg)),
            hn::Set(df, k.invCG),
            hn::Set(df, k.shrink - k.slack)};
}

/// Relaxed steps (over-relaxed sphere tracing, Keinert et al. 2014, with certificates for
/// distances), in the cone chains and in hybrid's scan: a step goes RELAX times as far as the
/// ball allows, and the landing counts only if its own ball reaches back over the gap; if not,
/// the lane goes back to the end of what is certified and takes one plain step from there. The
/// certificate is well under the distance to the set, so the jump usually holds. The depths are
/// the same at every setting; 1.5 takes the fewest iterations (docs/render-tuning.md: RELAX).
constexpr float RELAX = 1.5f;
