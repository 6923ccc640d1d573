#include "render/precision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fractal/fit_simd.h"
#include "fractal/julia.h"
#include "fractal/queries.h"
#include "render/depth_pass.h"
#include "render/shading.h"

namespace j4d {

int HitPrecision::postStepsAt(double t, double bracket0) const {
    const double w = footprint(t);
    if (!(w > 0)) return MAX_POST_STEPS;
    const double need = std::ceil(std::log2(4 * bracket0 / w));
    if (!(need > postSteps)) return postSteps;  // NaN too
    return need < MAX_POST_STEPS ? int(need) : MAX_POST_STEPS;
}

HitPrecision hitPrecision(const Scene& scene, const Camera& cam, const MarchSetup& setup) {
    HitPrecision hp;
    hp.pixelAngle = setup.pixelAngle;
    hp.eyeNorm = glm::length(cam.eye);
    hp.bisects = scene.march.method == Method::PostStep || scene.march.method == Method::Hybrid;
    hp.postSteps = hp.bisects ? scene.march.postSteps : 0;
    hp.packets = usePackets(scene);
    // The longest interval a ray scans (render/march.h: rayIntervals): the set's sphere clips
    // auto ends, cut planes only shorten it. A lens or motion blur moves the eye by far less
    // than the factor 2 the shadow offset keeps (shading.cpp).
    const MarchParams& m = scene.march;
    const double R = setup.boundRadius;
    double length = 2 * R;
    if (m.nearPlane || m.farPlane) {
        const double far = m.farPlane ? *m.farPlane : hp.eyeNorm + R;
        const double near = m.nearPlane ? *m.nearPlane : 0.0;
        length = std::max(0.0, far - near);
    }
    // de stops by its own epsilon, off the grid: it keeps the shadow offset it had (0.002 t).
    hp.bracket = m.method == Method::DE ? 0.0 : std::ldexp(length / m.zResolution, -hp.postSteps);
    // detail: pixel: the grid's spacing is at most step t (fractal/detail.h); fixed takes no post steps.
    if (setup.detail.on && m.method != Method::DE) hp.relBracket = std::ldexp(setup.detail.step, -hp.postSteps);
    return hp;
}

RayHit closeUpHit(const HitPrecision& hp, const MarchSetup& setup, const Vec4& eye, const Vec4& dir, double packetHit,
                  uint8_t packetCut, uint64_t& iterations) {
    RayHit h;
    if (std::isfinite(packetHit)) h.t = packetHit, h.hit = true, h.cut = packetCut;
    if (!hp.remarch(packetHit)) return h;
    // The ray's own z-step: that of the stretch the hit lies in.
    KeptSpan spans[2];
    const int count = rayIntervals(setup, eye, dir, spans);
    if (!count) return h;
    const KeptSpan& span = count > 1 && packetHit >= spans[1].t0 ? spans[1] : spans[0];
    const double dt = setup.detail.on ? setup.detail.step * packetHit : (span.t1 - span.t0) / setup.march.zResolution;
    const int steps = hp.bisects ? hp.postStepsAt(packetHit, dt) : 0;
    if (hp.packets && hp.footprint(packetHit) < FLOAT_FOOTPRINT * (hp.eyeNorm + packetHit)) {
        // Float coordinates do not resolve the pixel: the whole ray again in double.
        MarchSetup fine = setup;
        if (hp.bisects) fine.march.postSteps = steps;
        RayHit d = marchRay(fine, eye, dir);
        iterations += d.iterations;
        d.iterations = 0;
        return d;
    }
    // Only the depth bracket is too coarse: post-stepping goes on from where it stopped (the
    // last of the postSteps moves is not tested, eq. 11), in double, to `steps` moves. A cut
    // (a first sample inside, at t0 exactly) is not bisected.
    if (h.cut != CUT_NONE || steps <= hp.postSteps) return h;
    const JuliaConst<double> c = juliaConst(setup.fractal);
    double t = packetHit, step = std::ldexp(dt, -hp.postSteps);
    withAlgebra(setup.fractal.algebra, [&](auto alg) {
        using A = decltype(alg);
        const DetailLevel& d = setup.detail;
        auto inside = [&](double at) {
            const Q4<double> q = toQ(eye + at * dir);
            return d.on ? insideAtLevel<A>(q, c, d, d.level(at), iterations) : escapeIteration<A>(q, c, iterations) == 0;
        };
        bool in = inside(t);
        for (int m = hp.postSteps; m < steps; ++m) {
            step *= 0.5;
            t += in ? -step : step;
            if (m + 1 < steps) in = inside(t);
        }
        return 0;
    });
    h.t = t;
    return h;
}

namespace {

/// A sample's six taps, half a footprint along +right, -right, +up, -up, +forward, -forward.
void doubleTaps(const Camera& cam, const ShadeInput& in, Vec4 taps[6]) {
    const Vec4 axes[3] = {cam.right, cam.up, cam.forward};
    const double h = 0.5 * in.t * 2.0 * cam.tanHalfFov / cam.height;
    for (int a = 0; a < 3; ++a) taps[2 * a] = in.point + h * axes[a], taps[2 * a + 1] = in.point - h * axes[a];
}

/// The normal from the six taps' potentials g (doubleTaps' order), facing the ray's origin.
void normalFromTaps(const Camera& cam, ShadeInput& in, const double* g) {
    const Vec4 axes[3] = {cam.right, cam.up, cam.forward};
    Vec4 grad(0);
    for (int a = 0; a < 3; ++a) grad += (g[2 * a] - g[2 * a + 1]) * axes[a];
    const double len = glm::length(grad);
    if (!(len > 0) || !std::isfinite(len)) {
        in.normal = -in.dir;
        return;
    }
    grad /= len;
    in.normal = glm::dot(grad, in.dir) > 0 ? -grad : grad;
}

}  // namespace

void gradientNormalDouble(const FractalParams& f, const Camera& cam, ShadeInput& in, uint64_t& iterations) {
    Vec4 taps[6];
    doubleTaps(cam, in, taps);
    double g[6];
    for (int t = 0; t < 6; ++t) g[t] = fieldPotential(f, taps[t], &iterations);
    normalFromTaps(cam, in, g);
}

void gradientNormalsDouble(const FractalParams& f, const Camera& cam, ShadeInput* in, const size_t* which, size_t count,
                           uint64_t& iterations) {
    if (!count) return;
    thread_local PointRows rows;  // sample k's taps at 6k .. 6k + 5; only grows, kept per thread
    thread_local std::vector<double> g;
    rows.resize(6 * count);
    if (g.size() < 6 * count) g.resize(6 * count);
    for (size_t k = 0; k < count; ++k) {
        Vec4 taps[6];
        doubleTaps(cam, in[which[k]], taps);
        for (int t = 0; t < 6; ++t) rows.set(6 * k + size_t(t), taps[t]);
    }
    potentialLanes(f, rows, g.data(), &iterations);
    for (size_t k = 0; k < count; ++k) normalFromTaps(cam, in[which[k]], g.data() + 6 * k);
}

}  // namespace j4d
