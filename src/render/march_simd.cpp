// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/march_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>
#include <limits>

#include "fractal/julia.h"  // DE_RADIUS2
#include "render/march_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The algebras again, compiled for this target (see math/algebra-inl.h).
#include "math/algebra-inl.h"

template <class A>
uint64_t MarchPacketT(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                      const float* dw, const float* t0p, const float* t1p, float* tHit) {
    const hn::ScalableTag<float> df;
    using V = hn::Vec<decltype(df)>;
    using M = hn::Mask<decltype(df)>;
    const size_t N = hn::Lanes(df);

    const Q4<V> mu{hn::Set(df, p.mu[0]), hn::Set(df, p.mu[1]), hn::Set(df, p.mu[2]), hn::Set(df, p.mu[3])};
    const V ox = hn::Set(df, p.origin[0]), oy = hn::Set(df, p.origin[1]), oz = hn::Set(df, p.origin[2]),
            ow = hn::Set(df, p.origin[3]);
    const V bail2 = hn::Set(df, p.bailout2);
    const V deR2 = hn::Set(df, float(DE_RADIUS2));
    const V derivGrowth = hn::Set(df, float(4 * A::NORM_MUL_BOUND * A::NORM_MUL_BOUND));  // (2C)^2
    const V one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), zero = hn::Zero(df);
    const V zRes = hn::Set(df, float(p.zResolution));
    const V safety = hn::Set(df, p.safety);
    const V inf = hn::Set(df, std::numeric_limits<float>::infinity());
    const V postSteps = hn::Set(df, float(p.postSteps));
    uint64_t iterations = 0;

    alignas(64) float buf[4][64];
    for (size_t base = 0; base < count; base += N) {
        const size_t lanes = count - base < N ? count - base : N;
        auto load = [&](const float* src, float fill) {
            if (lanes == N) return hn::LoadU(df, src + base);
            for (size_t i = 0; i < N; ++i) buf[0][i] = i < lanes ? src[base + i] : fill;
            return hn::Load(df, buf[0]);
        };
        const V ddx = load(dx, 0), ddy = load(dy, 0), ddz = load(dz, 0), ddw = load(dw, 0);
        const V t0 = load(t0p, 0), t1 = load(t1p, 0);
        const V dt = (t1 - t0) / zRes;
        // Per-lane state: grid index k, position t, post-step count m and step size.
        V k = zero, t = t0, m = zero, step = zero, result = inf;
        M post = hn::FirstN(df, 0);                     // lanes bisecting
        M active = hn::FirstN(df, lanes);               // lanes not finished
        hn::Vec<hn::RebindToSigned<decltype(df)>> iterCount = hn::Zero(hn::RebindToSigned<decltype(df)>());
        const hn::RebindToSigned<decltype(df)> di;

        while (!hn::AllFalse(df, active)) {
            // One orbit per lane: membership (stop at the bailout) for bisecting lanes and for
            // the plain scan; membership plus distance estimate (go on to DE_RADIUS) for hybrid.
            const V stop2 = p.skipByDE ? hn::IfThenElse(post, bail2, deR2) : bail2;
            Q4<V> q{ox + t * ddx, oy + t * ddy, oz + t * ddz, ow + t * ddw};
            V r2 = norm2(q), dr2 = one;
            M running = active, escaped = hn::FirstN(df, 0);
            for (int it = 1; it <= p.maxIterations; ++it) {
                dr2 = hn::IfThenElse(running, dr2 * derivGrowth * r2, dr2);
                Q4<V> nq = A::sqr(q) + mu;
                q.r = hn::IfThenElse(running, nq.r, q.r);
                q.i = hn::IfThenElse(running, nq.i, q.i);
                q.j = hn::IfThenElse(running, nq.j, q.j);
                q.k = hn::IfThenElse(running, nq.k, q.k);
                iterCount = hn::IfThenElse(hn::RebindMask(di, running), iterCount + hn::Set(di, 1), iterCount);
                r2 = norm2(q);
                escaped = hn::Or(escaped, hn::And(running, r2 > bail2));
                running = hn::AndNot(r2 > stop2, running);
                if (hn::AllFalse(df, running)) break;
            }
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
                V de = hn::Sqrt(r2 / dr2) * hn::Log(df, r2 / bail2) * hn::Set(df, 0.25f);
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
        hn::Store(result, df, buf[1]);
        for (size_t i = 0; i < lanes; ++i) tHit[base + i] = buf[1][i];
        alignas(64) int32_t counts[64];
        hn::Store(iterCount, di, counts);
        for (size_t i = 0; i < lanes; ++i) iterations += uint64_t(counts[i]);
    }
    return iterations;
}

uint64_t MarchPacket(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                     const float* dw, const float* t0, const float* t1, float* tHit) {
    switch (p.algebra) {
        case Algebra::Hypercomplex: return MarchPacketT<Hypercomplex>(p, count, dx, dy, dz, dw, t0, t1, tHit);
        case Algebra::CQuat: return MarchPacketT<CQuat>(p, count, dx, dy, dz, dw, t0, t1, tHit);
        case Algebra::Commutative: return MarchPacketT<Commutative>(p, count, dx, dy, dz, dw, t0, t1, tHit);
        case Algebra::Quaternion: break;
    }
    return MarchPacketT<Quaternion>(p, count, dx, dy, dz, dw, t0, t1, tHit);
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(MarchPacket);
HWY_EXPORT(TargetName);

uint64_t marchPacket(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                     const float* dw, const float* t0, const float* t1, float* tHit) {
    return HWY_DYNAMIC_DISPATCH(MarchPacket)(p, count, dx, dy, dz, dw, t0, t1, tHit);
}

const char* simdTarget() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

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

std::string simdTargetName(int64_t target) { return hwy::TargetName(target); }

}  // namespace j4d
#endif
