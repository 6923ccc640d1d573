// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/march_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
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

template <class V, class M, class VI>
struct Orbit {
    M escaped;  // the orbit passed the bailout (the point is outside)
    VI last;    // per lane: the last iteration whose |q|^2 is in the trace
    int end;    // the last iteration any lane ran
};

template <class V>
struct OrbitConst {
    Q4<V> mu;
    V bail2;  // the escape test is |q|^2 > bail2 (at most 1e36: PACKET_MAX_BAILOUT)
    V goOn2;  // certificate orbits go on past the escape while |q|^2 <= goOn2
    int maxIterations;
    Q4<V> origin;   // the camera: every ray starts here
    V originSlack;  // 64 u |o|: part of the positional rounding allowance (certSkipRadius)
    // The certificate's recursion constants (fractal/julia.h: CertConst).
    V bEsc, twoGamma, invCG, muNorm, lo, hi, shrink, slack;

    /// The point at parameter t along direction d.
    Q4<V> at(V t, const Q4<V>& d) const {
        return {origin.r + t * d.r, origin.i + t * d.i, origin.j + t * d.j, origin.k + t * d.k};
    }
};

/// Iterates f for the lanes in `active` until |q|^2 > stop2 or n iterations; counts them.
/// The escape test (|q|^2 > bail2) comes before the stop test and stop2 >= bail2, so a lane
/// never stops without its escape being decided. Lanes that have stopped keep iterating
/// (values they no longer need, possibly inf or NaN) rather than being masked every step.
/// With a trace (TRACE), |q_j|^2 (clamped to the largest float) is stored at trace[j * N] for
/// j = 0 .. end, for the certificate's backward pass.
template <class A, bool TRACE, class D, class V, class M, class VI>
HWY_INLINE Orbit<V, M, VI> orbit(D df, const OrbitConst<V>& c, Q4<V> q, M active, V stop2, VI& iterCount,
                                 float* trace) {
    const hn::RebindToSigned<D> di;
    const size_t N = hn::Lanes(df);
    const V big = hn::Set(df, std::numeric_limits<float>::max());
    V r2 = norm2(q);
    if constexpr (TRACE) hn::StoreU(r2, df, trace);
    VI stopIter = hn::Set(di, c.maxIterations);
    M running = active, escaped = hn::FirstN(df, 0);
    int it = 1;
    for (; it <= c.maxIterations; ++it) {
        q = A::sqr(q) + c.mu;
        r2 = norm2(q);
        if constexpr (TRACE) hn::StoreU(hn::Min(r2, big), df, trace + size_t(it) * N);
        escaped = hn::Or(escaped, hn::And(running, r2 > c.bail2));
        const M stop = hn::And(running, r2 > stop2);
        stopIter = hn::IfThenElse(hn::RebindMask(di, stop), hn::Set(di, it), stopIter);
        running = hn::AndNot(stop, running);
        if (hn::AllFalse(df, running)) break;
    }
    iterCount = hn::IfThenElse(hn::RebindMask(di, active), iterCount + stopIter, iterCount);
    return {escaped, stopIter, it > c.maxIterations ? c.maxIterations : it};
}

/// The certificate's backward step (fractal/julia.h: certBack), lane by lane, given a0 = sqrt(r2).
template <class V>
HWY_INLINE V certBack(const OrbitConst<V>& c, V rNext, V a0) {
    const V zero = hn::Zero(hn::DFromV<V>());
    const V a = a0 * c.hi;
    const V num = rNext - c.twoGamma * (a * a + c.muNorm);
    const V root = hn::Sqrt(a * a + hn::Max(num, zero) * c.invCG);
    return hn::IfThenElse(num > zero, (root - a) * c.shrink - c.slack * root, zero);
}

/// The backward pass over a traced orbit (fractal/julia.h: certifiedRadius), then the share
/// other samples may use (certSkipRadius): 64 u (|o| + tFar) and 2^-16 relative less.
/// 0 (or less) for lanes without a certificate.
template <class D, class V, class M, class VI>
HWY_INLINE V certifiedSkip(D df, const OrbitConst<V>& c, const Orbit<V, M, VI>& o, const float* trace, V tFar) {
    const hn::RebindToSigned<D> di;
    const size_t N = hn::Lanes(df);
    const V zero = hn::Zero(df);
    V r = zero;
    for (int j = o.end; j >= 1; --j) {
        const V a = hn::Sqrt(hn::LoadU(df, trace + size_t(j) * N));
        const V direct = (a * c.lo - c.bEsc) * c.shrink;
        const M valid = hn::RebindMask(df, o.last > hn::Set(di, j - 1));
        r = hn::IfThenElse(valid, hn::Max(direct, certBack(c, r, a)), r);
    }
    r = certBack(c, r, hn::Sqrt(hn::LoadU(df, trace)));
    const V usable =
        r * hn::Set(df, float(1 - 1.0 / 65536)) - (c.originSlack + hn::Set(df, 64 * unitRoundoff<float>()) * tFar);
    return hn::IfThenElse(o.escaped, usable, zero);
}

template <class A, class D>
OrbitConst<hn::Vec<D>> orbitConst(D df, const PacketMarch& p) {
    const ::j4d::Q4<float> mu{p.mu[0], p.mu[1], p.mu[2], p.mu[3]};
    const CertConst<float> k = certConst<float>(A::NORM_MUL_BOUND, p.bailout2, mu);
    const float originNorm = std::sqrt(p.origin[0] * p.origin[0] + p.origin[1] * p.origin[1] +
                                       p.origin[2] * p.origin[2] + p.origin[3] * p.origin[3]);
    const double goOn2 = std::min(double(p.bailout2) * CERT_GO_ON, double(std::numeric_limits<float>::max()));
    return {{hn::Set(df, p.mu[0]), hn::Set(df, p.mu[1]), hn::Set(df, p.mu[2]), hn::Set(df, p.mu[3])},
            hn::Set(df, p.bailout2),
            hn::Set(df, float(goOn2)),
            p.maxIterations,
            {hn::Set(df, p.origin[0]), hn::Set(df, p.origin[1]), hn::Set(df, p.origin[2]), hn::Set(df, p.origin[3])},
            hn::Set(df, 64 * unitRoundoff<float>() * originNorm * (1 + 1e-6f)),
            hn::Set(df, k.bEsc),
            hn::Set(df, k.twoGamma),
            hn::Set(df, k.invCG),
            hn::Set(df, k.muNorm),
            hn::Set(df, k.lo),
            hn::Set(df, k.hi),
            hn::Set(df, k.shrink),
            hn::Set(df, k.slack)};
}

/// Scratch for orbit traces: (n + 1) x lanes floats, one buffer per thread.
inline float* traceBuffer(int maxIterations, size_t lanes) {
    thread_local std::vector<float> buf;
    size_t need = (size_t(maxIterations) + 1) * lanes;
    if (buf.size() < need) buf.resize(need);
    return buf.data();
}

template <class A>
uint64_t ConeStartT(const PacketMarch& p, size_t count, const float* axp, const float* ayp, const float* azp,
                    const float* awp, const float* spreadp, const float* t0p, const float* t1p, float* tOut) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    const size_t N = hn::Lanes(df);
    const OrbitConst<V> c = orbitConst<A>(df, p);
    const V zero = hn::Zero(df);
    float* trace = traceBuffer(p.maxIterations, N);
    uint64_t iterations = 0;
    for (size_t base = 0; base < count; base += N) {
        const size_t lanes = count - base < N ? count - base : N;
        auto load = [&](const float* src) { return loadLanes(df, src, base, lanes); };
        const Q4<V> axis{load(axp), load(ayp), load(azp), load(awp)};
        const V spread = load(spreadp);
        const V t1 = load(t1p);
        V t = load(t0p), result = t;
        M active = hn::FirstN(df, lanes);
        auto iterCount = hn::Zero(di);
        for (int step = 0; step < 256 && !hn::AllFalse(df, active); ++step) {
            auto o = orbit<A, true>(df, c, c.at(t, axis), active, c.goOn2, iterCount, trace);
            // Inside points have no empty ball (advance <= 0 ends the cone).
            V d = certifiedSkip(df, c, o, trace, t1);
            V width = t * spread;
            V advance = d - width;
            // The ball covers every ray of the block on [t - advance, t + advance].
            const M covered = hn::And(active, advance > zero);
            result = hn::IfThenElse(covered, t + advance, result);
            // Go on while the ball is at least 1.25 times as wide as the cone (measured on
            // examples/default.yaml, iterations: going on to 2x 89.0M, 1.25x 77.3M, 1.1x 75.8M).
            const M onward = hn::And(covered, advance > width * hn::Set(df, 0.25f));
            t = hn::IfThenElse(onward, t + advance, t);
            active = hn::And(onward, t < t1);
        }
        storeLanes(df, hn::Min(result, t1), tOut, base, lanes);
        iterations += sumLanes(di, iterCount, lanes);
    }
    return iterations;
}

/// The packet marcher with lane refill: the rays stream through one packet of N lanes, and a
/// lane whose ray is done takes the next ray as soon as a quarter of the lanes idle (instead of
/// the whole packet waiting for its slowest ray). Each lane's arithmetic is its own ray's, in
/// the same order as in a packet of its own, so which lane or packet a ray runs in never
/// changes its result.
template <class A>
uint64_t MarchPacketT(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                      const float* dw, const float* t0p, const float* t1p, const float* tStartp, float* tHit,
                      uint8_t* cut) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    const size_t N = hn::Lanes(df);

    const OrbitConst<V> c = orbitConst<A>(df, p);
    const V bail2 = c.bail2;
    const V one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), zero = hn::Zero(df);
    const V zRes = hn::Set(df, float(p.zResolution));
    const V inf = hn::Set(df, std::numeric_limits<float>::infinity());
    const V postSteps = hn::Set(df, float(p.postSteps));
    float* trace = p.skipEmpty ? traceBuffer(p.maxIterations, N) : nullptr;

    // The rays in the lanes: their inputs (lane arrays), and which ray each lane holds (-1: none).
    alignas(64) float lx[64], ly[64], lz[64], lw[64], l0[64], l1[64], ls[64], buf[64], live[64];
    int ray[64];
    size_t next = 0;
    // Per-lane state: direction, interval, grid step, grid index k, position t, post-step count m
    // and step size, the result so far and the cut flag.
    Q4<V> dir{zero, zero, zero, zero};
    V t0 = zero, t1 = zero, dt = one, k = zero, t = zero, m = zero, step = zero, result = inf, cutLanes = zero;
    M post = hn::FirstN(df, 0);    // lanes bisecting
    M active = hn::FirstN(df, 0);  // lanes holding a ray that is not finished
    auto iterCount = hn::Zero(di);
    uint64_t iterations = 0;
    for (size_t i = 0; i < N; ++i) ray[i] = -1;

    // Writes the finished lanes' results and gives idle lanes the next rays.
    auto refill = [&] {
        iterations += sumLanes(di, iterCount, N);  // keeps the 32-bit lane counters small
        iterCount = hn::Zero(di);
        hn::Store(hn::IfThenElseZero(active, one), df, live);
        alignas(64) float res[64], cutv[64];
        hn::Store(result, df, res);
        hn::Store(cutLanes, df, cutv);
        bool fresh = false;
        for (size_t i = 0; i < N; ++i) {
            buf[i] = 0;
            if (live[i] != 0) continue;
            if (ray[i] >= 0) {
                tHit[ray[i]] = res[i];
                if (cut) cut[ray[i]] = cutv[i] != 0;
                ray[i] = -1;
            }
            if (next < count) {
                const size_t r = next++;
                ray[i] = int(r);
                lx[i] = dx[r], ly[i] = dy[r], lz[i] = dz[r], lw[i] = dw[r];
                l0[i] = t0p[r], l1[i] = t1p[r], ls[i] = tStartp ? tStartp[r] : 0.0f;
                buf[i] = 1;
                fresh = true;
            }
        }
        if (!fresh) return;
        const M take = hn::Load(df, buf) != zero;
        dir = {hn::IfThenElse(take, hn::Load(df, lx), dir.r), hn::IfThenElse(take, hn::Load(df, ly), dir.i),
               hn::IfThenElse(take, hn::Load(df, lz), dir.j), hn::IfThenElse(take, hn::Load(df, lw), dir.k)};
        const V n0 = hn::Load(df, l0), n1 = hn::Load(df, l1);
        const V ndt = (n1 - n0) / zRes;
        V nk = zero;
        if (tStartp) nk = hn::Max(zero, hn::Ceil((hn::Load(df, ls) - n0) / ndt));
        t0 = hn::IfThenElse(take, n0, t0);
        t1 = hn::IfThenElse(take, n1, t1);
        dt = hn::IfThenElse(take, ndt, dt);
        k = hn::IfThenElse(take, nk, k);
        t = hn::IfThenElse(take, n0 + nk * ndt, t);
        m = hn::IfThenElse(take, zero, m);
        step = hn::IfThenElse(take, zero, step);
        result = hn::IfThenElse(take, inf, result);
        cutLanes = hn::IfThenElse(take, zero, cutLanes);
        post = hn::AndNot(take, post);
        active = hn::Or(active, hn::AndNot(nk > zRes, take));
    };

    const size_t refillAt = N - 1;  // refill as soon as a lane idles (measured: 87-90% of lane-steps busy, from 68-78%)
    for (;;) {
        if (next < count && hn::CountTrue(df, active) <= refillAt) refill();
        if (hn::AllFalse(df, active)) {
            if (next >= count) break;
            continue;  // every lane just took a ray that needs no sample (k > z_resolution)
        }
        // One orbit per lane: membership (stop at the bailout) for bisecting lanes and for
        // the plain scan; membership plus the certificate's orbit (on past the escape) for
        // hybrid's scanning lanes.
        M escaped;
        V skip = one;
        const M scan = hn::AndNot(post, active);
        if (p.skipEmpty) {
            auto o = orbit<A, true>(df, c, c.at(t, dir), active, hn::IfThenElse(post, bail2, c.goOn2), iterCount, trace);
            escaped = o.escaped;
            // Samples k+1 .. k+skip-1 lie within (skip - 1) dt < x dt <= the usable radius.
            // Written so that inf skips everything and NaN nothing.
            const V x = hn::AllFalse(df, hn::And(scan, escaped)) ? zero : certifiedSkip(df, c, o, trace, t1) / dt;
            skip = hn::IfThenElse(x < zRes, hn::Max(one, hn::Ceil(x)), hn::IfThenElse(x >= zRes, zRes + one, one));
        } else {
            escaped = orbit<A, false>(df, c, c.at(t, dir), active, bail2, iterCount, nullptr).escaped;
        }
        const M inside = hn::AndNot(escaped, active);

        // Scanning lanes that found the set: start bisecting half a step back. At the first
        // sample (k = 0, t = near) the near clip cuts the set: the hit is there, a cut.
        const M hit = hn::And(scan, inside);
        const M atNear = hn::And(hit, k == zero);
        result = hn::IfThenElse(atNear, t0, result);
        cutLanes = hn::IfThenElse(atNear, one, cutLanes);
        active = hn::AndNot(atNear, active);
        const M found = hn::AndNot(atNear, hit);
        if (p.postSteps == 0) {
            result = hn::IfThenElse(found, t, result);
            active = hn::AndNot(found, active);
        } else {
            step = hn::IfThenElse(found, dt * half, step);
            t = hn::IfThenElse(found, t - dt * half, t);
            m = hn::IfThenElse(found, one, m);
            post = hn::Or(post, found);
        }

        // Scanning lanes still outside: the next grid sample, or further by the certificate.
        const M miss = hn::AndNot(inside, scan);
        k = hn::IfThenElse(miss, k + skip, k);
        t = hn::IfThenElse(miss, t0 + k * dt, t);
        const M beyond = hn::And(miss, k > zRes);
        active = hn::AndNot(beyond, active);

        // Bisecting lanes (not the ones that just started): move by half the last step.
        const M bisect = hn::AndNot(hit, hn::And(post, active));
        step = hn::IfThenElse(bisect, step * half, step);
        t = hn::IfThenElse(bisect, hn::IfThenElse(inside, t - step, t + step), t);
        m = hn::IfThenElse(bisect, m + one, m);
        const M finished = hn::And(hn::And(post, active), m >= postSteps);
        result = hn::IfThenElse(finished, t, result);
        active = hn::AndNot(finished, active);
    }
    refill();  // writes the last rays out (nothing is left to take)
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
    const hn::RebindToSigned<decltype(df)> di;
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
        auto iterCount = hn::Zero(di);
        const V one = hn::Set(df, 1.0f);
        auto o = orbit<A, true>(df, c, c.at(one, pt), hn::FirstN(df, lanes), c.goOn2, iterCount, trace);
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
