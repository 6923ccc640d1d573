#include "render/march.h"

#include <algorithm>
#include <cmath>

namespace j4d {

double boundingRadius(const FractalParams& f) {
    double m = sqrNormMin(f.algebra);
    // A hair of margin so rounding can never put an inside point outside the sphere.
    return std::sqrt((f.bailout + glm::length(f.mu)) / m) * (1 + 1e-9) + 1e-9;
}

MarchSetup makeMarchSetup(const Scene& scene) {
    MarchSetup s;
    s.fractal = scene.fractal;
    s.march = scene.march;
    s.boundRadius = boundingRadius(scene.fractal);
    Camera cam = makeCamera(scene.camera, scene.image.width, scene.image.height);
    s.pixelAngle = 2.0 * cam.tanHalfFov / scene.image.height;
    return s;
}

namespace {

template <class A>
struct Marcher {
    const MarchSetup& s;
    JuliaConst<double> c;
    Vec4 o, d;
    uint64_t iters = 0;

    bool inside(double t) {
        Vec4 p = o + t * d;
        return escapeIteration<A>(toQ(p), c, iters) == 0;
    }

    // Eq. 11: from an inside sample at t, post_steps moves of dt/2, dt/4, ...
    double postStep(double t, double dt) {
        double step = dt;
        bool in = true;
        for (int m = 0; m < s.march.postSteps; ++m) {
            step *= 0.5;
            t += in ? -step : step;
            if (m + 1 < s.march.postSteps) in = inside(t);
        }
        return t;
    }

    RayHit scan(double t0, double t1, bool bisect, bool skipByDE) {
        const int z = s.march.zResolution;
        const double dt = (t1 - t0) / z;
        const double safety = s.march.deSafety;
        for (int k = 0; k <= z;) {
            double t = t0 + k * dt;
            int next = k + 1;
            if (skipByDE) {
                double de = distanceEstimate<A, DEForm::Level>(toQ(o + t * d), c, iters);
                if (de == 0) return hitAt(bisect ? postStep(t, dt) : t);
                double skip = std::ceil(safety * de / dt);
                if (skip > 1) next = skip >= double(z + 1 - k) ? z + 1 : k + int(skip);
            } else if (inside(t)) {
                return hitAt(bisect ? postStep(t, dt) : t);
            }
            k = next;
        }
        return miss();
    }

    RayHit sphereTrace(double t0, double t1) {
        double t = t0;
        for (int step = 0; step < s.march.deMaxSteps && t <= t1; ++step) {
            double eps = s.march.deEpsilon * s.pixelAngle * std::max(t, 1e-6);
            if constexpr (A::NORM_MUL_BOUND == 1.0) {
                double de = distanceEstimate<A, DEForm::Hart>(toQ(o + t * d), c, iters);
                if (de <= eps) return hitAt(t);
                t += s.march.deSafety * de;
            } else {
                // Without a multiplicative norm the derivative is only bounded, so the estimate
                // can be far too small to signal the surface: step by it (at least eps) and
                // let membership decide the hit.
                double de = distanceEstimate<A, DEForm::Level>(toQ(o + t * d), c, iters);
                if (de == 0) return hitAt(t);
                t += std::max(s.march.deSafety * de, eps);
            }
        }
        return miss();
    }

    RayHit hitAt(double t) { return {t, true, iters}; }
    RayHit miss() { return {std::numeric_limits<double>::infinity(), false, iters}; }
};

}  // namespace

RayHit marchRay(const MarchSetup& s, const Vec4& origin, const Vec4& dir) {
    double t0, t1;
    if (!rayInterval(s, origin, dir, t0, t1)) return {};
    return withAlgebra(s.fractal.algebra, [&](auto alg) {
        Marcher<decltype(alg)> m{s, juliaConst(s.fractal), origin, dir};
        switch (s.march.method) {
            case Method::Fixed:
                return m.scan(t0, t1, false, false);
            case Method::PostStep:
                return m.scan(t0, t1, true, false);
            case Method::Hybrid:
                return m.scan(t0, t1, true, true);
            case Method::DE:
                break;
        }
        return m.sphereTrace(t0, t1);
    });
}

bool insideSet(const FractalParams& f, const Vec4& p, uint64_t* iterations) {
    uint64_t it = 0;
    bool in = withAlgebra(f.algebra,
                          [&](auto alg) { return escapeIteration<decltype(alg)>(toQ(p), juliaConst(f), it) == 0; });
    if (iterations) *iterations += it;
    return in;
}

double distanceEstimate(const FractalParams& f, const Vec4& p, DEForm form, uint64_t* iterations) {
    uint64_t it = 0;
    double d = withAlgebra(f.algebra, [&](auto alg) {
        using A = decltype(alg);
        return form == DEForm::Hart ? distanceEstimate<A, DEForm::Hart>(toQ(p), juliaConst(f), it)
                                    : distanceEstimate<A, DEForm::Level>(toQ(p), juliaConst(f), it);
    });
    if (iterations) *iterations += it;
    return d;
}

double fieldPotential(const FractalParams& f, const Vec4& p, uint64_t* iterations) {
    uint64_t it = 0;
    double v = withAlgebra(f.algebra, [&](auto alg) { return potential<decltype(alg)>(toQ(p), juliaConst(f), it); });
    if (iterations) *iterations += it;
    return v;
}

}  // namespace j4d
