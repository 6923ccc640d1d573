#include "render/march.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/clones.h"

namespace j4d {

J4D_VECTOR_CLONES
void rowIntervals(const MarchSetup& s, const Vec4& o, int n, const double* dx, const double* dy, const double* dz,
                  const double* dw, double* t0, double* t1, uint8_t* ok) {
    const double c = glm::dot(o, o) - s.boundRadius * s.boundRadius;
    // Two loops: the first (doubles only) vectorises; mixed with the byte stores it did not.
    const double ox = o.x, oy = o.y, oz = o.z, ow = o.w;  // t0, t1 might alias o
    for (int i = 0; i < n; ++i) {
        const double b = (ox * dx[i] + oy * dy[i]) + (oz * dz[i] + ow * dw[i]);  // glm::dot's order
        const double disc = b * b - c;
        const double sq = std::sqrt(disc);  // NaN where disc < 0: then t1 is NaN, and not ok
        t0[i] = std::max(0.0, -b - sq), t1[i] = -b + sq;
    }
    for (int i = 0; i < n; ++i) ok[i] = (t1[i] > 0) & (t1[i] > t0[i]);
}

MarchSetup makeMarchSetup(const Scene& scene) {
    MarchSetup s;
    s.fractal = scene.fractal;
    s.march = scene.march;
    s.cuts = makeCutSet(scene.cut);
    s.boundRadius = boundingRadius(scene.fractal);
    Camera cam = makeCamera(scene.camera, scene.image.width, scene.image.height);
    s.pixelAngle = 2.0 * cam.tanHalfFov / scene.image.height;
    s.detail = frameDetail(scene, cam.eye, s.pixelAngle);
    return s;
}

DetailLevel frameDetail(const Scene& scene, const Vec4& eye, double pixelAngle) {
    const double tFar = scene.march.farPlane ? *scene.march.farPlane
                                             : glm::length(eye) + boundingRadius(scene.fractal);
    return detailLevel(scene.fractal, pixelAngle, tFar + scene.camera.aperture, scene.march.zResolution);
}

namespace {

template <class A>
struct Marcher {
    const MarchSetup& s;
    JuliaConst<double> c;
    Vec4 o, d;
    uint64_t iters = 0;
    CertConst<double> cert = certConst(s.fractal);
    // detail: pixel: membership is at each sample's level; certificates as pixelCertificate says.
    std::vector<double> orbit = std::vector<double>(size_t(std::max(s.detail.levelIterations, c.maxIterations)) + 1);

    bool inside(double t) {
        Vec4 p = o + t * d;
        if (s.detail.on) return insideAtLevel<A>(toQ(p), c, s.detail, s.detail.level(t), iters);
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

    uint8_t cutCode = CUT_NEAR;  // who set t0 (rayInterval)

    RayHit scan(double t0, double t1, bool bisect, bool skipEmpty) {
        // detail: pixel samples at t_k = E(u0 + k du) (fractal/detail.h), else at t0 + k dt.
        const bool pixel = s.detail.on;
        const int z = pixel ? s.detail.samples : s.march.zResolution;
        const double u0 = pixel ? detailLog2(std::max(t0, s.detail.tMin)) : t0;
        const double dt = ((pixel ? detailLog2(t1) : t1) - u0) / z;
        const double originNorm = glm::length(o);
        for (int k = 0; k <= z;) {
            const double u = u0 + k * dt;
            double t = pixel ? detailExp2(u) : u;
            int next = k + 1;
            bool in;
            if (skipEmpty) {
                double r = pixel ? pixelCertificate(t, in) : ballCertificate<A>(toQ(o + t * d), c, cert, orbit.data(), in, iters);
                // Samples k+1 .. k+skip-1 lie within (skip - 1) dt < x dt <= the usable radius. On
                // the pixel grid a radius r covers r / (t + r) of u (E's slope is at most E), less
                // the rounding of u (2^-16 t).
                const double usable = certSkipRadius(r, originNorm, t1);
                double x = pixel ? (usable - 0x1p-16 * t) / ((t + usable) * dt) : usable / dt;
                if (x > 1) next = x >= double(z + 1 - k) ? z + 1 : k + int(std::ceil(x));
            } else {
                in = inside(t);
            }
            if (in) {
                if (k == 0) return cutAt(t0);
                // The bisection starts half the spacing back (eq. 11); on the pixel grid the
                // spacing is t - E(u - du).
                return hitAt(bisect ? postStep(t, pixel ? t - detailExp2(u - dt) : dt) : t);
            }
            k = next;
        }
        return miss();
    }

    // The pixel grid's certificate at t (render/level-inl.h: cutTrace, in double): the orbit to
    // K + 1, K = floor(nu(1.3 t)), step K + 1 scaled by bailout^2 / B; the radius is used out to
    // t / 4. `in` receives the membership at t's level.
    double pixelCertificate(double t, bool& in) {
        const DetailLevel& dl = s.detail;
        const double nu = dl.level(DETAIL_CERT_REACH * t), whole = std::floor(nu);
        const int K = int(whole);
        const double lambda = dl.lmax + (dl.lb - dl.lmax) * (nu - whole);
        const double scale = c.bailout2 / (detailExp2(lambda) * (1 + 0x1p-40)) * (1 - 0x1p-40);
        const double stop2 = c.bailout2 * CERT_GO_ON;
        Q4<double> q = toQ(o + t * d);
        orbit[0] = norm2(q);
        bool escaped = false;
        int last = 0;
        for (int j = 1; j <= K + 1; ++j) {
            q = A::sqr(q) + c.mu;
            const double r2 = std::min(norm2(q), std::numeric_limits<double>::max());
            last = j;
            if (j == K + 1) {
                orbit[j] = r2 * scale;
                break;
            }
            orbit[j] = r2;
            if (r2 > c.bailout2) escaped = true;
            if (escaped && !(r2 <= stop2)) break;
        }
        iters += uint64_t(last);
        in = escaped ? false : inside(t);
        if (in) return 0;
        return std::min(certifiedRadius(cert, orbit.data(), last), 0.25 * t);
    }

    RayHit sphereTrace(double t0, double t1) {
        if (inside(t0)) return cutAt(t0);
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

    RayHit hitAt(double t) { return {t, true, CUT_NONE, iters}; }
    RayHit cutAt(double t) { return {t, true, cutCode, iters}; }
    RayHit miss() { return {std::numeric_limits<double>::infinity(), false, CUT_NONE, iters}; }
};

}  // namespace

FractalParams shadingFractal(const Scene& scene, double pixelAngle, double nearest) {
    FractalParams f = scene.fractal;
    if (f.detail != Detail::Pixel) return f;
    const DetailLevel d = detailLevel(f, pixelAngle, 1.0);
    f.detail = Detail::Fixed;
    const double t = std::isfinite(nearest) ? nearest : 1.0;
    f.maxIterations = std::min(int(std::floor(d.level(t))) + 1, d.levelIterations);
    return f;
}

double nearestDepth(const FloatBuffer& depth) {
    float least = std::numeric_limits<float>::infinity();
    for (float t : depth) least = std::min(least, t);  // NaN-free: depths are finite or +inf
    return least;
}

RayHit marchRay(const MarchSetup& s, const Vec4& origin, const Vec4& dir) {
    KeptSpan spans[2];
    const int count = rayIntervals(s, origin, dir, spans);
    if (!count) return {};
    return withAlgebra(s.fractal.algebra, [&](auto alg) {
        Marcher<decltype(alg)> m{s, juliaConst(s.fractal), origin, dir};
        RayHit h;
        for (int i = 0; i < count; ++i) {  // the second stretch only where the first misses
            m.cutCode = spans[i].code;
            const double t0 = spans[i].t0, t1 = spans[i].t1;
            switch (s.march.method) {
                case Method::Fixed:
                    h = m.scan(t0, t1, false, false);
                    break;
                case Method::PostStep:
                    h = m.scan(t0, t1, true, false);
                    break;
                case Method::Hybrid:
                    h = m.scan(t0, t1, true, true);
                    break;
                case Method::DE:
                    h = m.sphereTrace(t0, t1);
                    break;
            }
            if (h.hit) break;
        }
        return h;
    });
}

}  // namespace j4d
