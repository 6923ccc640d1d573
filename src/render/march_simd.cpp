// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/march_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>
#include <chrono>
#include <limits>

#include "fractal/julia.h"  // DE_RADIUS2
#include "render/march_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The algebras again, compiled for this target (see math/algebra-inl.h).
#include "math/algebra-inl.h"

template <class V, class M>
struct Orbit {
    V r2;       // |q|^2 where the orbit stopped
    V dr2;      // bound on |q'|^2 there
    M escaped;  // the orbit passed the bailout (the point is outside)
};

template <class V>
struct OrbitConst {
    Q4<V> mu;
    V bail2, derivGrowth, one;
    int maxIterations;
    Q4<V> origin;  // the camera: every ray starts here
    V deR2;        // orbits for a distance estimate go on to this |q|^2

    /// The point at parameter t along direction d.
    Q4<V> at(V t, const Q4<V>& d) const {
        return {origin.r + t * d.r, origin.i + t * d.i, origin.j + t * d.j, origin.k + t * d.k};
    }
};

/// Iterates f for the lanes in `active` until |q|^2 > stop2 or n iterations; counts them.
/// Lanes that have stopped keep iterating (values they no longer need, possibly inf or NaN)
/// rather than being masked every step: what they stopped at is recorded once, when they stop.
template <class A, class D, class V, class M, class VI>
HWY_INLINE Orbit<V, M> orbit(D df, const OrbitConst<V>& c, Q4<V> q, M active, V stop2, VI& iterCount) {
    const hn::RebindToSigned<D> di;
    V r2 = norm2(q), dr2 = c.one;
    V r2Stop = r2, dr2Stop = dr2;
    VI stopIter = hn::Set(di, c.maxIterations);
    M running = active, escaped = hn::FirstN(df, 0);
    for (int it = 1; it <= c.maxIterations; ++it) {
        dr2 = dr2 * c.derivGrowth * r2;
        q = A::sqr(q) + c.mu;
        r2 = norm2(q);
        escaped = hn::Or(escaped, hn::And(running, r2 > c.bail2));
        const M stop = hn::And(running, r2 > stop2);
        r2Stop = hn::IfThenElse(stop, r2, r2Stop);
        dr2Stop = hn::IfThenElse(stop, dr2, dr2Stop);
        stopIter = hn::IfThenElse(hn::RebindMask(di, stop), hn::Set(di, it), stopIter);
        running = hn::AndNot(stop, running);
        if (hn::AllFalse(df, running)) break;
    }
    // Lanes that ran all n iterations end where the loop did.
    r2Stop = hn::IfThenElse(running, r2, r2Stop);
    dr2Stop = hn::IfThenElse(running, dr2, dr2Stop);
    iterCount = hn::IfThenElse(hn::RebindMask(di, active), iterCount + stopIter, iterCount);
    return {r2Stop, dr2Stop, escaped};
}

/// The level-set distance estimate from an orbit's end: |q| ln(|q| / bailout) / (2 |q'|).
template <class D, class V>
HWY_INLINE V levelDE(D df, V r2, V dr2, V bail2) {
    return hn::Sqrt(r2 / dr2) * hn::Log(df, r2 / bail2) * hn::Set(df, 0.25f);
}

template <class A, class D>
OrbitConst<hn::Vec<D>> orbitConst(D df, const PacketMarch& p) {
    return {{hn::Set(df, p.mu[0]), hn::Set(df, p.mu[1]), hn::Set(df, p.mu[2]), hn::Set(df, p.mu[3])},
            hn::Set(df, p.bailout2),
            hn::Set(df, float(4 * A::NORM_MUL_BOUND * A::NORM_MUL_BOUND)),  // (2C)^2
            hn::Set(df, 1.0f),
            p.maxIterations,
            {hn::Set(df, p.origin[0]), hn::Set(df, p.origin[1]), hn::Set(df, p.origin[2]), hn::Set(df, p.origin[3])},
            hn::Set(df, float(DE_RADIUS2))};
}

/// Loads lanes [base, base + lanes) of src; lanes past the end read 0.
template <class D>
HWY_INLINE hn::Vec<D> loadLanes(D df, const float* src, size_t base, size_t lanes) {
    if (lanes == hn::Lanes(df)) return hn::LoadU(df, src + base);
    alignas(64) float buf[64] = {};
    for (size_t i = 0; i < lanes; ++i) buf[i] = src[base + i];
    return hn::Load(df, buf);
}

/// Stores the first `lanes` lanes of v to dst + base.
template <class D>
HWY_INLINE void storeLanes(D df, hn::Vec<D> v, float* dst, size_t base, size_t lanes) {
    alignas(64) float buf[64];
    hn::Store(v, df, buf);
    for (size_t i = 0; i < lanes; ++i) dst[base + i] = buf[i];
}

/// Sum of the first `lanes` lanes of an iteration counter.
template <class DI>
HWY_INLINE uint64_t sumLanes(DI di, hn::Vec<DI> v, size_t lanes) {
    alignas(64) int32_t buf[64];
    hn::Store(v, di, buf);
    uint64_t sum = 0;
    for (size_t i = 0; i < lanes; ++i) sum += uint64_t(buf[i]);
    return sum;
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
    const V safety = hn::Set(df, p.safety), zero = hn::Zero(df);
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
            Orbit<V, M> o = orbit<A>(df, c, c.at(t, axis), active, c.deR2, iterCount);
            // Inside points have no empty ball (advance <= 0 ends the cone).
            V d = hn::IfThenElse(o.escaped, safety * levelDE(df, o.r2, o.dr2, c.bail2), zero);
            V width = t * spread;
            V advance = d - width;
            // The ball covers every ray of the block on [t - advance, t + advance].
            const M covered = hn::And(active, advance > zero);
            result = hn::IfThenElse(covered, t + advance, result);
            // Go on while the ball is still at least twice as wide as the cone.
            const M onward = hn::And(covered, advance > width);
            t = hn::IfThenElse(onward, t + advance, t);
            active = hn::And(onward, t < t1);
        }
        storeLanes(df, hn::Min(result, t1), tOut, base, lanes);
        iterations += sumLanes(di, iterCount, lanes);
    }
    return iterations;
}

template <class A>
uint64_t MarchPacketT(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                      const float* dw, const float* t0p, const float* t1p, const float* tStartp, float* tHit) {
    const hn::ScalableTag<float> df;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    const size_t N = hn::Lanes(df);

    const OrbitConst<V> c = orbitConst<A>(df, p);
    const V bail2 = c.bail2, deR2 = c.deR2;
    const V one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), zero = hn::Zero(df);
    const V zRes = hn::Set(df, float(p.zResolution));
    const V safety = hn::Set(df, p.safety);
    const V inf = hn::Set(df, std::numeric_limits<float>::infinity());
    const V postSteps = hn::Set(df, float(p.postSteps));
    uint64_t iterations = 0;

    for (size_t base = 0; base < count; base += N) {
        const size_t lanes = count - base < N ? count - base : N;
        auto load = [&](const float* src) { return loadLanes(df, src, base, lanes); };
        const Q4<V> dir{load(dx), load(dy), load(dz), load(dw)};
        const V t0 = load(t0p), t1 = load(t1p);
        const V dt = (t1 - t0) / zRes;
        // Per-lane state: grid index k, position t, post-step count m and step size.
        V k = zero;
        if (tStartp) k = hn::Max(zero, hn::Ceil((load(tStartp) - t0) / dt));
        V t = t0 + k * dt, m = zero, step = zero, result = inf;
        M post = hn::FirstN(df, 0);                              // lanes bisecting
        M active = hn::AndNot(k > zRes, hn::FirstN(df, lanes));  // lanes not finished
        hn::Vec<hn::RebindToSigned<decltype(df)>> iterCount = hn::Zero(hn::RebindToSigned<decltype(df)>());
        const hn::RebindToSigned<decltype(df)> di;

        while (!hn::AllFalse(df, active)) {
            // One orbit per lane: membership (stop at the bailout) for bisecting lanes and for
            // the plain scan; membership plus distance estimate (go on to DE_RADIUS) for hybrid.
            const V stop2 = p.skipByDE ? hn::IfThenElse(post, bail2, deR2) : bail2;
            Orbit<V, M> o = orbit<A>(df, c, c.at(t, dir), active, stop2, iterCount);
            const V r2 = o.r2, dr2 = o.dr2;
            const M escaped = o.escaped;
            const M inside = hn::AndNot(escaped, active);

            // Scanning lanes that found the set: start bisecting half a step back.
            const M scan = hn::AndNot(post, active);
            const M hit = hn::And(scan, inside);
            if (p.postSteps == 0) {
                result = hn::IfThenElse(hit, t, result);
                active = hn::AndNot(hit, active);
            } else {
                step = hn::IfThenElse(hit, dt * half, step);
                t = hn::IfThenElse(hit, t - dt * half, t);
                m = hn::IfThenElse(hit, one, m);
                post = hn::Or(post, hit);
            }

            // Scanning lanes still outside: the next grid sample, or further by the estimate.
            const M miss = hn::AndNot(inside, scan);
            V skip = one;
            if (p.skipByDE) {
                // d = |q| ln(|q| / bailout) / (2 |q'|) = sqrt(r2 / dr2) ln(r2 / bailout^2) / 4
                V de = levelDE(df, r2, dr2, bail2);
                // Written so that inf skips everything and NaN (0/0 at a critical point) nothing.
                const V x = safety * de / dt;
                skip = hn::IfThenElse(x < zRes, hn::Max(one, hn::Ceil(x)), hn::IfThenElse(x >= zRes, zRes + one, one));
            }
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
        storeLanes(df, result, tHit, base, lanes);
        iterations += sumLanes(di, iterCount, lanes);
    }
    return iterations;
}

uint64_t MarchPacket(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                     const float* dw, const float* t0, const float* t1, const float* tStart, float* tHit) {
    return (withAlgebra)(p.algebra, [&](auto alg) {  // parenthesised: this target's types, not ADL's
        return MarchPacketT<decltype(alg)>(p, count, dx, dy, dz, dw, t0, t1, tStart, tHit);
    });
}

uint64_t ConeStart(const PacketMarch& p, size_t count, const float* ax, const float* ay, const float* az,
                   const float* aw, const float* spread, const float* t0, const float* t1, float* tOut) {
    return (withAlgebra)(p.algebra, [&](auto alg) {  // parenthesised: this target's types, not ADL's
        return ConeStartT<decltype(alg)>(p, count, ax, ay, az, aw, spread, t0, t1, tOut);
    });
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
HWY_EXPORT(KernelRate);

double kernelRate(double seconds) {
    return HWY_DYNAMIC_DISPATCH(KernelRate)(seconds);
}

uint64_t marchPacket(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                     const float* dw, const float* t0, const float* t1, const float* tStart, float* tHit) {
    return HWY_DYNAMIC_DISPATCH(MarchPacket)(p, count, dx, dy, dz, dw, t0, t1, tStart, tHit);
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
