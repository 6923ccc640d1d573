// The surface colour's orbits in double (render/color_orbit_simd.h).
// Highway compiles this file once per instruction set (foreach_target re-includes it).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/color_orbit_simd.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/color_orbit_simd.h"

HWY_BEFORE_NAMESPACE();
namespace j4d {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

#include "math/algebra-inl.h"
#include "render/lanes-inl.h"

/// colorOrbits in double: each lane repeats albedoAt's scalar arithmetic (the same +, -, *, /,
/// sqrt, in the same order; lanes that are done keep their values), so the bits are the same.
template <class A>
void ColorOrbitsT(const ColorOrbit& f, size_t count, const double* px, const double* py, const double* pz,
                  const double* pw, double* value, uint32_t* iters) {
    const hn::ScalableTag<double> dd;
    const hn::RebindToSigned<decltype(dd)> di;
    using V = hn::Vec<decltype(dd)>;
    using M = hn::Mask<decltype(dd)>;
    const size_t N = hn::Lanes(dd);
    const Q4<V> mu = {hn::Set(dd, f.mu[0]), hn::Set(dd, f.mu[1]), hn::Set(dd, f.mu[2]), hn::Set(dd, f.mu[3])};
    const auto oneIter = hn::Set(di, 1);
    for (size_t b = 0; b < count; b += N) {
        const size_t lanes = std::min(N, count - b);
        Q4<V> q = {loadLanes(dd, px, b, lanes), loadLanes(dd, py, b, lanes), loadLanes(dd, pz, b, lanes),
                   loadLanes(dd, pw, b, lanes)};
        M running = hn::FirstN(dd, lanes);
        auto counted = hn::Zero(di);
        V out;
        if (!f.trap) {
            const V growth = hn::Set(dd, 2 * A::NORM_MUL_BOUND), radius2 = hn::Set(dd, f.radius2);
            V dr = hn::Set(dd, 1.0), r2 = norm2(q);
            running = hn::And(running, r2 <= radius2);
            for (int k = 1; k <= f.maxIterations + 12 && !hn::AllFalse(dd, running); ++k) {
                dr = hn::IfThenElse(running, dr * (growth * hn::Sqrt(r2)), dr);
                const Q4<V> next = A::sqr(q) + mu;
                q = {hn::IfThenElse(running, next.r, q.r), hn::IfThenElse(running, next.i, q.i),
                     hn::IfThenElse(running, next.j, q.j), hn::IfThenElse(running, next.k, q.k)};
                r2 = hn::IfThenElse(running, norm2(q), r2);
                counted = hn::IfThenElse(hn::RebindMask(di, running), hn::Add(counted, oneIter), counted);
                running = hn::And(running, r2 <= radius2);
            }
            // The logarithm per lane, as the scalar code takes it.
            alignas(64) double r2s[16], drs[16], res[16];
            hn::Store(r2, dd, r2s);
            hn::Store(dr, dd, drs);
            for (size_t i = 0; i < lanes; ++i) {
                const double r = std::sqrt(r2s[i]);
                res[i] = r > 1 ? r * std::log(r) / drs[i] : 0.0;
            }
            out = hn::LoadU(dd, res);
        } else {
            const Q4<V> trap = {hn::Set(dd, f.trap[0]), hn::Set(dd, f.trap[1]), hn::Set(dd, f.trap[2]),
                                hn::Set(dd, f.trap[3])};
            auto dist = [&](const Q4<V>& a) {
                const Q4<V> d = {a.r - trap.r, a.i - trap.i, a.j - trap.j, a.k - trap.k};
                return hn::Sqrt(norm2(d));
            };
            const V b2 = hn::Set(dd, f.bailout * f.bailout);
            V best = dist(q);
            for (int k = 1; k <= f.maxIterations && !hn::AllFalse(dd, running); ++k) {
                q = A::sqr(q) + mu;  // lanes that are done go on, unused
                counted = hn::IfThenElse(hn::RebindMask(di, running), hn::Add(counted, oneIter), counted);
                running = hn::AndNot(norm2(q) > b2, running);
                best = hn::IfThenElse(running, hn::Min(best, dist(q)), best);
            }
            out = best;
        }
        storeLanes(dd, out, value, b, lanes);
        addLanes(di, counted, iters, b, lanes);
    }
}

void ColorOrbits(const ColorOrbit& f, size_t count, const double* px, const double* py, const double* pz,
                 const double* pw, double* value, uint32_t* iters) {
    (withAlgebra)(f.algebra, [&](auto alg) { ColorOrbitsT<decltype(alg)>(f, count, px, py, pz, pw, value, iters); });
}

}  // namespace HWY_NAMESPACE
}  // namespace j4d
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace j4d {

HWY_EXPORT(ColorOrbits);

void colorOrbits(const ColorOrbit& f, size_t count, const double* px, const double* py, const double* pz,
                 const double* pw, double* value, uint32_t* iters) {
    HWY_DYNAMIC_DISPATCH(ColorOrbits)(f, count, px, py, pz, pw, value, iters);
}

}  // namespace j4d
#endif
