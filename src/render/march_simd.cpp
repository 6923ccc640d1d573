// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/march_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <tuple>
#include <vector>

#include "fractal/julia.h"  // CertConst, CERT_GO_ON
#include "render/march_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The algebras again, compiled for this target (see math/algebra-inl.h).
#include "math/algebra-inl.h"
#include "render/lanes-inl.h"

template <class M>
struct Orbit {
    M escaped;  // the orbit passed the bailout (the point is outside)
    int end;    // the last iteration any lane ran (the trace's last row)
};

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
    Q4<V> at(V t, const Q4<V>& d) const {
        return {origin.r + t * d.r, origin.i + t * d.i, origin.j + t * d.j, origin.k + t * d.k};
    }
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
/// multiplications, so a single packet leaves the core waiting on latency (measured: 13.5 ns a
/// packet-iteration alone, 6.1 ns with two chains interleaved). Each packet's lanes still see
/// only their own arithmetic; a packet whose lanes have all stopped merely iterates on, masked,
/// until the others stop too.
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
/// of known error, from fl(sqrt(r2)). A square root costs this machine's divider 4.5 cycles a
/// vector, the estimate and the multiplications a fraction of one; the pass's own roots
/// (backStep) stay exact.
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
template <int K, class D, class V, class M>
HWY_INLINE void certifiedSkips(D df, const OrbitConst<V>& c, const Orbit<M>* o, float* const* trace, const V* tFar,
                               V* out) {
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
                         (c.originSlack + hn::Set(df, 64 * unitRoundoff<float>()) * tFar[h]);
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

/// orbits() and certifiedSkips() for the first k (1 to 4) of the packets: a draining march
/// (drainLanes) runs only the packets that still hold busy lanes. Not inlined: inlining the four
/// loops into each cone chain, per algebra and per target, took the fuzz build (clang, ASan) 565 s
/// and 2.5 GB for this file, against 231 s and 1.2 GB as calls. A call per chain step costs no
/// measurable time (callgrind, the defaults at 640x360: 0.2% more instructions).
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

/// Rays (or cones) with a value each, appended in the order found: ray[i] and t[i], and for
/// the found rays, step[i] (bisect()'s first move is step[i] / 2). Each array holds a whole packet
/// past `n` (the appends store whole packets), and an item is appended at most once, so `items
/// + lanes` entries always suffice.
struct RayList {
    std::vector<int32_t> ray;
    std::vector<float> t, step;
    size_t n = 0;
    void start(size_t items, size_t lanes) {
        if (ray.size() < items + lanes) ray.resize(items + lanes), t.resize(items + lanes), step.resize(items + lanes);
        n = 0;
    }
    /// Appends the lanes of m (their items, t and step), packed in lane order: register
    /// compresses, then whole stores.
    template <class D, class M, class V, class VI>
    HWY_INLINE void add(D df, VI items, M m, V tv, V stepv) {
        const hn::RebindToSigned<D> di;
        hn::StoreU(hn::Compress(tv, m), df, t.data() + n);
        hn::StoreU(hn::Compress(stepv, m), df, step.data() + n);
        hn::StoreU(hn::Compress(items, hn::RebindMask(di, m)), di, ray.data() + n);
        n += hn::CountTrue(df, m);
    }
};

/// Once a march has nothing left to take, it drains: its busy lanes are moved into as few
/// packets as hold them, and only those packets run (an orbit loop costs the same for one busy
/// lane or sixteen). The cone chains use it: their lengths vary widely, and draining, two thirds
/// of their lane-iterations idled (the defaults at 1280x720, AVX-512). The rays' marcher does
/// not: its batches are longer and its drains shorter, and on AVX2 moving lanes cost more
/// instructions than it saved (callgrind, the defaults at 640x360). A lane's state (`fields` of its
/// packet, its relax bit and the item it holds, `ray`) moves whole, so an item's arithmetic is
/// the same in whichever lane it ends. The finished lanes are written out first (`refill`,
/// which takes nothing now). Returns how many packets, from the first, hold busy lanes; the
/// others are left empty.
template <int STREAMS, class D, class Stream, class Refill, class Fields>
HWY_INLINE int drainLanes(D df, Stream* st, const Refill& refill, const Fields& fields) {
    const size_t N = hn::Lanes(df);
    uint64_t bits[STREAMS];
    size_t total = 0;
    int last = 0;
    for (int h = 0; h < STREAMS; ++h) {
        bits[h] = maskBits(df, st[h].active);
        total += size_t(__builtin_popcountll(bits[h]));
        if (bits[h]) last = h + 1;
    }
    const int need = int((total + N - 1) / N);
    if (need >= last) return last;
    for (int h = 0; h < STREAMS; ++h) refill(st[h]);
    constexpr size_t FIELDS = std::tuple_size<decltype(fields(st[0]))>::value;
    alignas(64) float v[STREAMS][FIELDS][64];
    uint64_t relax[STREAMS];
    for (int h = 0; h < last; ++h) {
        const auto f = fields(st[h]);
        for (size_t m = 0; m < FIELDS; ++m) hn::Store(*f[m], df, v[h][m]);
        relax[h] = maskBits(df, st[h].relax);
    }
    const uint64_t all = N >= 64 ? ~0ull : (1ull << N) - 1;
    int g = 0;
    for (int h = need; h < last; ++h)
        for (uint64_t b = bits[h]; b; b &= b - 1) {
            const int i = __builtin_ctzll(b);
            while (!(~bits[g] & all)) ++g;  // the first packet with a free lane (there is one)
            const int j = __builtin_ctzll(~bits[g] & all);
            for (size_t m = 0; m < FIELDS; ++m) v[g][m][j] = v[h][m][i];
            relax[g] = (relax[g] & ~(1ull << j)) | (((relax[h] >> i) & 1) << j);
            st[g].ray[j] = st[h].ray[i], st[h].ray[i] = -1;
            bits[g] |= 1ull << j;
        }
    for (int h = 0; h < last; ++h) {
        const auto f = fields(st[h]);
        for (size_t m = 0; m < FIELDS; ++m) *f[m] = hn::Load(df, v[h][m]);
        st[h].active = bitsMask(df, h < need ? bits[h] : 0);
        st[h].relax = bitsMask(df, relax[h]);
    }
    return need;
}

template <class A, class D>
OrbitConst<hn::Vec<D>> orbitConst(D df, const PacketMarch& p) {
    const ::j4d::Q4<float> mu{p.mu[0], p.mu[1], p.mu[2], p.mu[3]};
    const CertConst<float> k = certConst<float>(A::NORM_MUL_BOUND, p.bailout2, mu);
    const float originNorm = std::sqrt(p.origin[0] * p.origin[0] + p.origin[1] * p.origin[1] +
                                       p.origin[2] * p.origin[2] + p.origin[3] * p.origin[3]);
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
            hn::Set(df, 64 * unitRoundoff<float>() * originNorm * (1 + 1e-6f)),
            hn::Set(df, down(lo * shrink)),
            hn::Set(df, up(double(k.bEsc) * shrink)),
            hn::Set(df, up(hi)),
            hn::Set(df, k.shrink),
            hn::Set(df, down(1 - double(k.twoGamma) / cg)),
            hn::Set(df, up(double(k.twoGamma) * k.muNorm / cg)),
            hn::Set(df, k.invCG),
            hn::Set(df, k.shrink - k.slack)};
}

/// Scratch for orbit traces: (n + 1) x lanes floats, one buffer per thread.
inline float* traceBuffer(int maxIterations, size_t lanes) {
    thread_local std::vector<float> buf;
    size_t need = (size_t(maxIterations) + 1) * lanes;
    if (buf.size() < need) buf.resize(need);
    return buf.data();
}

/// A packet of N lanes takes new work once fewer than this many lanes are busy: two idle lanes
/// at 4 lanes or more (a refill costs some 40 vector operations whatever it takes: waiting for
/// a second idle lane measured 6% faster a paper frame), else any idle lane.
inline size_t refillThreshold(size_t N) {
    return N >= 4 ? N - 1 : N;
}

/// Relaxed steps (over-relaxed sphere tracing, Keinert et al. 2014, with certificates for
/// distances), in the cone chains and in hybrid's scan: a step goes RELAX times as far as the
/// ball allows, and the landing counts only if its own ball reaches back over the gap; if not,
/// the lane goes back to the end of what is certified and takes one plain step from there. The
/// certificate is well under the distance to the set, so the jump usually holds. The depths are
/// the same at every setting; the iterations of the depth pass, paper fig. 5 at 1280x720 / the 16
/// spp defaults:
/// - scan only: plain 64.6M / 75.5M, 1.2: 60.8M / 73.6M, 1.5: 57.4M / 71.1M, 1.6: 58.1M / 71.0M,
///   2: 68.2M / 75.3M (relaxing only from 2 or 4 grid steps up, or never again after a miss, less);
/// - cones as well (scan at 1.5): 1.25: 55.4M / 69.1M, 1.5: 54.2M / 67.8M, 2: 59.2M / 72.8M.
constexpr float RELAX = 1.5f;

/// Cone chains with lane refill and four packets in flight, like MarchPacketT: a lane whose
/// chain has ended takes the next cone once the packet has a second idle lane (refillThreshold),
/// and each lane's arithmetic is its own cone's.
template <class A>
uint64_t ConeStartT(const PacketMarch& p, size_t count, const float* axp, const float* ayp, const float* azp,
                    const float* awp, const float* spreadp, const float* t0p, const float* t1p, float* tOut) {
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
        bool busy = false;
        for (Stream& S : st) {
            if (next < count && hn::CountTrue(df, S.active) < refillBelow) refill(S);
            busy |= !hn::AllFalse(df, S.active);
        }
        if (!busy) break;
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
            // Go on while the ball is at least 1.125 times as wide as the cone (measured on
            // examples/default.yaml, iterations: going on to 2x 89.0M, 1.25x 77.3M, 1.1x 75.8M;
            // again with whole 32x32 tiles, a paper fig. 5 frame at 1.25x 66.4M, 1.125x 64.6M,
            // 1.0625x 64.1M, and 16 spp defaults 304.4M, 301.9M, 302.3M).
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

/// The post-steps of the rays whose scan found the set, K packets of N lanes at a time: post -
/// 1 orbits a ray, each halving the step and moving toward the surface (back where the point is
/// inside, on where it is outside); the hit is where the last move lands. Every lane takes the
/// same number of steps, so a packet's lanes all stay busy, and the scan's packets keep none of
/// this state. Each lane's arithmetic is its own ray's. Returns f's applications.
template <class A, int K, class D, class V>
uint64_t bisect(D df, const OrbitConst<V>& c, int post, const RayList& hits, const float* dx, const float* dy,
                const float* dz, const float* dw, float* tHit) {
    using M = hn::Mask<D>;
    const hn::RebindToSigned<D> di;
    using VI = hn::Vec<decltype(di)>;
    const size_t N = hn::Lanes(df), n = hits.n;
    const V half = hn::Set(df, 0.5f);
    uint64_t iterations = 0;
    for (size_t base = 0; base < n; base += N * K) {
        Q4<V> dir[K];
        V t[K], step[K];
        M active[K];
        float* none[K] = {};
        size_t from[K], lanes[K];  // packet h holds hits[from[h] ..] in its first lanes[h] lanes
        for (int h = 0; h < K; ++h) {
            from[h] = std::min(n, base + size_t(h) * N), lanes[h] = std::min(N, n - from[h]);
            // Lanes past the last hit gather ray 0's direction and bisect it, unused.
            const VI ray = loadLanes(di, hits.ray.data(), from[h], lanes[h]);
            dir[h] = {hn::GatherIndex(df, dx, ray), hn::GatherIndex(df, dy, ray), hn::GatherIndex(df, dz, ray),
                      hn::GatherIndex(df, dw, ray)};
            t[h] = loadLanes(df, hits.t.data(), from[h], lanes[h]);
            step[h] = loadLanes(df, hits.step.data(), from[h], lanes[h]);
            active[h] = hn::FirstN(df, lanes[h]);
        }
        for (int m = 1; m < post; ++m) {
            Q4<V> at[K];
            Orbit<M> o[K];
            for (int h = 0; h < K; ++h) at[h] = c.at(t[h], dir[h]);
            orbits<K, A, false>(df, c, at, active, c.bail2, iterations, none, o);
            for (int h = 0; h < K; ++h) {
                step[h] = step[h] * half;
                t[h] = hn::IfThenElse(o[h].escaped, t[h] + step[h], t[h] - step[h]);
            }
        }
        for (int h = 0; h < K; ++h) {
            alignas(64) float out[64];
            hn::Store(t[h], df, out);
            for (size_t i = 0; i < lanes[h]; ++i) tHit[hits.ray[from[h] + i]] = out[i];
        }
    }
    return iterations;
}

/// The rays' grids, set up in whole packets before the scan rather than at each refill (where a
/// lane or two take new rays, and a packet's three divisions served them alone): per ray the
/// grid step dt = (t1 - t0) / z, hybrid's grid steps per unit of radius (perDt), the first grid
/// index k (0, or where the cone start lets the scan begin) and its position t0 + k dt. The same
/// operations, lane by lane, as a refill took them. Each array holds a whole packet past the last
/// ray.
struct RayGrids {
    std::vector<float> dt, perDt, k, t;
    template <class D>
    void set(D df, size_t count, float zResolution, const float* t0p, const float* t1p, const float* tStartp) {
        const size_t N = hn::Lanes(df);
        if (dt.size() < count + N)
            dt.resize(count + N), perDt.resize(count + N), k.resize(count + N), t.resize(count + N);
        const auto zero = hn::Zero(df), zRes = hn::Set(df, zResolution);
        const auto under = hn::Set(df, float(1 - 1.0 / (1 << 20)));
        for (size_t base = 0; base < count; base += N) {
            const size_t lanes = std::min(N, count - base);
            const auto n0 = loadLanes(df, t0p, base, lanes), n1 = loadLanes(df, t1p, base, lanes);
            const auto ndt = (n1 - n0) / zRes;
            auto nk = zero;
            if (tStartp) nk = hn::Max(zero, hn::Ceil((loadLanes(df, tStartp, base, lanes) - n0) / ndt));
            hn::StoreU(ndt, df, dt.data() + base);
            hn::StoreU(under / ndt, df, perDt.data() + base);
            hn::StoreU(nk, df, k.data() + base);
            hn::StoreU(n0 + nk * ndt, df, t.data() + base);
        }
    }
};

/// The packet marcher with lane refill: the rays stream through STREAMS packets of N lanes, and
/// a lane whose ray is done takes the next ray once its packet has a second idle lane
/// (refillThreshold; instead of the whole packet waiting for its slowest ray); the packets'
/// orbits are interleaved (see orbits()). Each lane's arithmetic is its own ray's, in the same
/// order as in a packet of its own, so which lane or packet a ray runs in never changes its result.
template <class A>
uint64_t MarchPacketT(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                      const float* dw, const float* t0p, const float* t1p, const float* tStartp, float* tHit,
                      uint8_t* cut) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    using VI = hn::Vec<decltype(di)>;
    const size_t N = hn::Lanes(df);
    constexpr int STREAMS = 4;  // packets in flight: 4 measured 5% faster a default frame than 2 (shadow rays: no gain past 2)

    const OrbitConst<V> c = orbitConst<A>(df, p);
    const V one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), zero = hn::Zero(df);
    const V zRes = hn::Set(df, float(p.zResolution));
    float* traces = p.skipEmpty ? traceBuffer(p.maxIterations, N * STREAMS) : nullptr;
    const size_t refillBelow = refillThreshold(N);
    const V relaxBy = hn::Set(df, RELAX);

    // One packet's rays: which ray each lane holds (lanes not active hold none), and per lane the
    // direction, the interval, the grid step, grid index k and position t.
    struct Stream {
        VI ray;
        float* trace;
        Q4<V> dir;
        V t0, t1, dt, k, t;
        V perDt;         // hybrid: (1 - 2^-20) / dt, rounded: grid steps per unit of radius, never over
        V cov;           // hybrid: grid samples 0 .. cov are known outside (cones, certificates)
        M active;        // lanes holding a ray whose scan is not finished
        M relax;         // hybrid: the lane may still step past its certificate (RELAX)
    };
    Stream st[STREAMS];
    for (int h = 0; h < STREAMS; ++h) {
        Stream& S = st[h];
        S.ray = hn::Zero(di);
        S.trace = traces ? traces + size_t(h) * (size_t(p.maxIterations) + 1) * N : nullptr;
        S.dir = {zero, zero, zero, zero};
        S.t0 = S.t1 = S.k = S.t = S.cov = zero;
        S.dt = S.perDt = one;
        S.active = S.relax = hn::FirstN(df, 0);
    }
    size_t next = 0;
    uint64_t iterations = 0;

    // Every ray misses until its scan says otherwise: the hits are written as found (at the near
    // clip, and every hit without post-steps) or by bisect(), so a lane that finishes writes nothing.
    std::fill_n(tHit, count, std::numeric_limits<float>::infinity());
    if (cut) std::fill_n(cut, count, uint8_t(0));
    // The rays whose scan found the set, bisected after the scan (bisect()); and those whose hit
    // is known when found (step: 1 for a cut at the near clip, else 0).
    thread_local RayList found_, known_;
    found_.start(count, N);
    known_.start(count, N);
    thread_local RayGrids grid_;
    grid_.set(df, count, float(p.zResolution), t0p, t1p, tStartp);
    // Gives idle lanes the next rays, in lane order (takeLanes).
    auto refill = [&](Stream& S) {
        const size_t first = next;
        const uint64_t take = takeLanes(idleLanes(df, S.active), next, count);
        if (!take) return;
        const M in = bitsMask(df, take);
        S.ray = expandIota(di, take, int32_t(first), S.ray);
        S.dir = {expandLanes(df, take, dx + first, S.dir.r), expandLanes(df, take, dy + first, S.dir.i),
                 expandLanes(df, take, dz + first, S.dir.j), expandLanes(df, take, dw + first, S.dir.k)};
        S.t0 = expandLanes(df, take, t0p + first, S.t0);
        S.t1 = expandLanes(df, take, t1p + first, S.t1);
        S.dt = expandLanes(df, take, grid_.dt.data() + first, S.dt);
        if (p.skipEmpty) S.perDt = expandLanes(df, take, grid_.perDt.data() + first, S.perDt);
        S.k = expandLanes(df, take, grid_.k.data() + first, S.k);
        S.cov = hn::IfThenElse(in, S.k - one, S.cov);
        S.relax = hn::Or(S.relax, in);
        S.t = expandLanes(df, take, grid_.t.data() + first, S.t);
        S.active = hn::Or(S.active, hn::AndNot(S.k > zRes, in));
    };

    for (;;) {
        bool busy = false;
        for (Stream& S : st) {
            if (next < count && hn::CountTrue(df, S.active) < refillBelow) refill(S);
            busy |= !hn::AllFalse(df, S.active);
        }
        if (!busy) {
            if (next >= count) break;
            continue;  // the rays just taken need no sample (k > z_resolution)
        }
        // One orbit per lane: membership (stop at the bailout) for the plain scan; membership
        // plus the certificate's orbit (on past the escape) for hybrid's.
        Q4<V> at[STREAMS];
        M act[STREAMS];
        V skip[STREAMS], reach[STREAMS];
        float* tr[STREAMS];
        Orbit<M> o[STREAMS];
        for (int h = 0; h < STREAMS; ++h) {
            at[h] = c.at(st[h].t, st[h].dir);
            act[h] = st[h].active;
            tr[h] = st[h].trace;
            skip[h] = reach[h] = one;
        }
        if (p.skipEmpty) {
            orbits<STREAMS, A, true>(df, c, at, act, c.goOn2, iterations, tr, o);
            // Samples k+1 .. k+skip-1 lie within (skip - 1) dt < x dt <= the usable radius.
            // Written so that inf skips everything and NaN nothing.
            bool anyScanOut = false;
            V t1s[STREAMS], radius[STREAMS];
            for (int h = 0; h < STREAMS; ++h) {
                anyScanOut |= !hn::AllFalse(df, hn::And(st[h].active, o[h].escaped));
                t1s[h] = st[h].t1;
            }
            if (anyScanOut) {
                certifiedSkips<STREAMS>(df, c, o, tr, t1s, radius);
                for (int h = 0; h < STREAMS; ++h) {
                    // x: the radius in grid steps. A product with the lane's perDt, not a
                    // division a sample: its rounding (a few u) is inside perDt's 2^-20.
                    const V x = radius[h] * st[h].perDt;
                    skip[h] = hn::IfThenElse(x < zRes, hn::Max(one, hn::Ceil(x)),
                                             hn::IfThenElse(x >= zRes, zRes + one, one));
                    // The relaxed step: RELAX times the certified one, where that is a whole
                    // grid step or more and it stays on the grid.
                    const V far = hn::Ceil(x * relaxBy);
                    const M can = hn::And(hn::And(st[h].relax, x >= one),
                                          hn::And(x < zRes, st[h].k + far <= zRes));
                    reach[h] = hn::IfThenElse(can, far, skip[h]);
                }
            }
        } else {
            orbits<STREAMS, A, false>(df, c, at, act, c.bail2, iterations, tr, o);
        }
        for (int h = 0; h < STREAMS; ++h) {
            Stream& S = st[h];
            const M scan = S.active;
            const M inside = hn::AndNot(o[h].escaped, S.active);

            // Hybrid's relaxed steps: a sample reached past the last certified one counts only if
            // its own ball reaches back over the gap (samples cov+1 .. k-1); if not, or if it is
            // inside the set, the lane goes back to sample cov+1 and takes one plain step from there.
            M back = hn::FirstN(df, 0);
            if (p.skipEmpty)
                back = hn::And(scan, hn::Or(hn::And(inside, S.k > S.cov + one),
                                            hn::AndNot(inside, S.k - skip[h] > S.cov)));

            // Scanning lanes that found the set: their bisection starts half a step back (and
            // is bisect()'s, below). At the first sample (k = 0, t = near) the near clip cuts
            // the set: the hit is there, a cut.
            const M hit = hn::AndNot(back, hn::And(scan, inside));
            const M atNear = hn::And(hit, S.k == zero);
            if (!hn::AllFalse(df, atNear)) known_.add(df, S.ray, atNear, S.t0, one);
            S.active = hn::AndNot(atNear, S.active);
            const M found = hn::AndNot(atNear, hit);
            if (!hn::AllFalse(df, found)) {
                if (p.postSteps == 0)
                    known_.add(df, S.ray, found, S.t, zero);
                else
                    found_.add(df, S.ray, found, S.t - S.dt * half, S.dt * half);
            }
            S.active = hn::AndNot(found, S.active);

            // Scanning lanes still outside: the next grid sample, or further by the certificate.
            const M miss = hn::AndNot(back, hn::AndNot(inside, scan));
            if (p.skipEmpty) {
                S.cov = hn::IfThenElse(miss, S.k + skip[h] - one, S.cov);
                S.k = hn::IfThenElse(miss, S.k + reach[h], hn::IfThenElse(back, S.cov + one, S.k));
                S.relax = hn::AndNot(back, hn::Or(S.relax, miss));
            } else {
                S.k = hn::IfThenElse(miss, S.k + skip[h], S.k);
            }
            S.t = hn::IfThenElse(hn::Or(miss, back), S.t0 + S.k * S.dt, S.t);
            const M beyond = hn::And(miss, S.k > zRes);
            S.active = hn::AndNot(beyond, S.active);
        }
    }
    for (size_t i = 0; i < known_.n; ++i) {
        const size_t r = size_t(known_.ray[i]);
        tHit[r] = known_.t[i];
        if (cut) cut[r] = known_.step[i] != 0;
    }
    if (found_.n) iterations += bisect<A, STREAMS>(df, c, p.postSteps, found_, dx, dy, dz, dw, tHit);
    return iterations;
}

uint64_t MarchPacket(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                     const float* dw, const float* t0, const float* t1, const float* tStart, float* tHit,
                     uint8_t* cut) {
    return (withAlgebra)(p.algebra, [&](auto alg) {  // parenthesised: this target's types, not ADL's
        return MarchPacketT<decltype(alg)>(p, count, dx, dy, dz, dw, t0, t1, tStart, tHit, cut);
    });
}

uint64_t ConeStart(const PacketMarch& p, size_t count, const float* ax, const float* ay, const float* az,
                   const float* aw, const float* spread, const float* t0, const float* t1, float* tOut) {
    return (withAlgebra)(p.algebra, [&](auto alg) {  // parenthesised: this target's types, not ADL's
        return ConeStartT<decltype(alg)>(p, count, ax, ay, az, aw, spread, t0, t1, tOut);
    });
}

template <class A>
void CertifyPointsT(const PacketMarch& pin, size_t count, const float* xp, const float* yp, const float* zp,
                    const float* wp, float* radius) {
    const hn::ScalableTag<float> df;
    using V = hn::Vec<decltype(df)>;
    const size_t N = hn::Lanes(df);
    PacketMarch p = pin;
    for (float& o : p.origin) o = 0;  // the point is then 0 + 1 * (x, y, z, w), exactly
    const OrbitConst<V> c = orbitConst<A>(df, p);
    float* trace = traceBuffer(p.maxIterations, N);
    for (size_t base = 0; base < count; base += N) {
        const size_t lanes = count - base < N ? count - base : N;
        auto load = [&](const float* src) { return loadLanes(df, src, base, lanes); };
        const Q4<V> pt{load(xp), load(yp), load(zp), load(wp)};
        uint64_t iterations = 0;  // not reported
        const V one = hn::Set(df, 1.0f);
        auto o = orbit<A, true>(df, c, c.at(one, pt), hn::FirstN(df, lanes), c.goOn2, iterations, trace);
        storeLanes(df, certifiedSkip(df, c, o, trace, one), radius, base, lanes);
    }
}

void CertifyPoints(const PacketMarch& p, size_t count, const float* x, const float* y, const float* z, const float* w,
                   float* radius) {
    (withAlgebra)(p.algebra, [&](auto alg) { CertifyPointsT<decltype(alg)>(p, count, x, y, z, w, radius); });
}

const char* TargetName() {
    return hwy::TargetName(HWY_TARGET);
}

RootEstimate MeasureRootEstimate() {
    const hn::ScalableTag<float> df;
    const size_t N = hn::Lanes(df);
    RootEstimate r{rootEstimateError(), 0};
    if (!(r.assumed > 0)) return r;
    // Every float in [1, 4): the estimate depends only on the mantissa and the exponent's parity,
    // so these are all its cases for normal inputs (stepTerms never gives it another kind).
    alignas(64) float x[64], y[64];
    for (uint32_t bits = 0x3f800000u; bits < 0x40800000u; bits += uint32_t(N)) {
        for (size_t i = 0; i < N; ++i) {
            const uint32_t b = bits + uint32_t(i);
            std::memcpy(&x[i], &b, sizeof b);
        }
        hn::Store(hn::ApproximateReciprocalSqrt(hn::Load(df, x)), df, y);
        for (size_t i = 0; i < N; ++i)
            r.measured = std::max(r.measured, std::abs(double(y[i]) * std::sqrt(double(x[i])) - 1));
    }
    return r;
}

double KernelRate(double seconds) {
    const hn::ScalableTag<float> df;
    using V = hn::Vec<decltype(df)>;
    const size_t N = hn::Lanes(df);
    // Four independent packets hide the latency of the dependent chain q -> q^2 + mu. The
    // orbit of a point near 0 for mu = (-0.2, 0.8) stays bounded, so nothing overflows.
    const Q4<V> mu{hn::Set(df, -0.2f), hn::Set(df, 0.8f), hn::Zero(df), hn::Zero(df)};
    Q4<V> q[4];
    for (int i = 0; i < 4; ++i) q[i] = {hn::Set(df, 0.01f * i), hn::Set(df, 0.02f), hn::Zero(df), hn::Set(df, 0.001f)};
    uint64_t iterations = 0;
    auto start = std::chrono::steady_clock::now();
    double elapsed = 0;
    while (elapsed < seconds) {
        for (int rep = 0; rep < 4096; ++rep)
            for (int i = 0; i < 4; ++i) q[i] = Quaternion::sqr(q[i]) + mu;
        iterations += 4096 * 4 * N;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    alignas(64) float sink[64];
    hn::Store(q[0].r + q[1].r + q[2].r + q[3].r, df, sink);
    if (sink[0] == 12345.0f) iterations++;  // keeps the loop alive
    return double(iterations) / elapsed;
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(MarchPacket);
HWY_EXPORT(ConeStart);
HWY_EXPORT(TargetName);
HWY_EXPORT(CertifyPoints);

void certifyPoints(const PacketMarch& p, size_t count, const float* x, const float* y, const float* z, const float* w,
                   float* radius) {
    HWY_DYNAMIC_DISPATCH(CertifyPoints)(p, count, x, y, z, w, radius);
}
HWY_EXPORT(KernelRate);
HWY_EXPORT(MeasureRootEstimate);

RootEstimate rootEstimate() {
    return HWY_DYNAMIC_DISPATCH(MeasureRootEstimate)();
}

double kernelRate(double seconds) {
    return HWY_DYNAMIC_DISPATCH(KernelRate)(seconds);
}

uint64_t marchPacket(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                     const float* dw, const float* t0, const float* t1, const float* tStart, float* tHit,
                     uint8_t* cut) {
    return HWY_DYNAMIC_DISPATCH(MarchPacket)(p, count, dx, dy, dz, dw, t0, t1, tStart, tHit, cut);
}

uint64_t coneStart(const PacketMarch& p, size_t count, const float* ax, const float* ay, const float* az,
                   const float* aw, const float* spread, const float* t0, const float* t1, float* tOut) {
    return HWY_DYNAMIC_DISPATCH(ConeStart)(p, count, ax, ay, az, aw, spread, t0, t1, tOut);
}

const char* simdTarget() {
    return HWY_DYNAMIC_DISPATCH(TargetName)();
}

std::vector<int64_t> simdTargets() {
    std::vector<int64_t> out;
    int64_t supported = hwy::SupportedTargets() & HWY_TARGETS;
    for (int64_t bit = 1; bit != 0 && bit <= supported; bit <<= 1)
        if (supported & bit) out.push_back(bit);  // lower bits are better targets
    return out;
}

void forceSimdTarget(int64_t target) {
    hwy::SetSupportedTargetsForTest(target);
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
}

std::string simdTargetName(int64_t target) {
    return hwy::TargetName(target);
}

}  // namespace j4d
#endif
