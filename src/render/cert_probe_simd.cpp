// The certificate's probes for the tests (render/cert_probe.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/cert_probe_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "fractal/julia.h"
#include "render/cert_probe.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"
#include "render/lanes-inl.h"
#include "render/orbit-inl.h"
#include "render/certificate-inl.h"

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

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(CertifyPoints);
HWY_EXPORT(MeasureRootEstimate);

void certifyPoints(const PacketMarch& p, size_t count, const float* x, const float* y, const float* z, const float* w,
                   float* radius) {
    HWY_DYNAMIC_DISPATCH(CertifyPoints)(p, count, x, y, z, w, radius);
}

RootEstimate rootEstimate() {
    return HWY_DYNAMIC_DISPATCH(MeasureRootEstimate)();
}

}  // namespace j4d
#endif
