// The bare kernel's rate, for julia4d bench (render/kernel_rate.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernel_rate.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <chrono>
#include <cstdint>

#include "math/algebra.h"
#include "render/kernel_rate.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"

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

HWY_EXPORT(KernelRate);

double kernelRate(double seconds) {
    return HWY_DYNAMIC_DISPATCH(KernelRate)(seconds);
}

}  // namespace j4d
#endif
