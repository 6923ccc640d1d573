#include "render/precision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/clones.h"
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
    const double h = gradientTapDistance(in.t, cam);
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

namespace {

/// The close-up samples' rows (structure of arrays), kept per thread: their points, tap
/// distances and directions in, the normals out.
struct CloseUpRows {
    std::vector<double> p[4], h, d[4], n[4], g;
    PointRows taps;
    void resize(size_t count) {
        for (std::vector<double>* v : {&p[0], &p[1], &p[2], &p[3], &h, &d[0], &d[1], &d[2], &d[3], &n[0], &n[1],
                                       &n[2], &n[3]})
            if (v->size() < count) v->resize(count);  // only grow
        if (g.size() < 6 * count) g.resize(6 * count);
    }
};

/// doubleTaps for `count` samples into tap-major rows: tap 2a + s of sample k at (2a + s) count + k,
/// p + h a (s = 0) and p - h a (s = 1), the operations of doubleTaps' glm expressions.
J4D_VECTOR_CLONES
void tapRows(size_t count, const double* const p[4], const double* h, const Vec4 axes[3], double* const out[4]) {
    for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 4; ++c) {
            const double ac = axes[a][c];
            double* plus = out[c] + size_t(2 * a) * count;
            double* minus = plus + count;
            for (size_t k = 0; k < count; ++k) plus[k] = p[c][k] + h[k] * ac;
            for (size_t k = 0; k < count; ++k) minus[k] = p[c][k] - h[k] * ac;
        }
}

/// normalFromTaps for `count` samples, their potentials g tap-major (tapRows' order), without
/// branches: the glm operations term by term ((0 + d0 a0) + d1 a1) + d2 a2, length
/// sqrt((x^2 + y^2) + (z^2 + w^2)), grad / len, and the choices as selects; glm's -v is 0 - v
/// (+0 where v is +0).
J4D_VECTOR_CLONES
void normalRows(size_t count, const double* __restrict g, const Vec4 axes[3], const double* __restrict dx,
                const double* __restrict dy, const double* __restrict dz, const double* __restrict dw,
                double* __restrict nx, double* __restrict ny, double* __restrict nz, double* __restrict nw) {
    const double *g0 = g, *g1 = g + count, *g2 = g + 2 * count, *g3 = g + 3 * count, *g4 = g + 4 * count,
                 *g5 = g + 5 * count;
    const Vec4 a0 = axes[0], a1 = axes[1], a2 = axes[2];
    for (size_t k = 0; k < count; ++k) {
        const double e0 = g0[k] - g1[k], e1 = g2[k] - g3[k], e2 = g4[k] - g5[k];
        const double x = ((0.0 + e0 * a0.x) + e1 * a1.x) + e2 * a2.x;
        const double y = ((0.0 + e0 * a0.y) + e1 * a1.y) + e2 * a2.y;
        const double z = ((0.0 + e0 * a0.z) + e1 * a1.z) + e2 * a2.z;
        const double w = ((0.0 + e0 * a0.w) + e1 * a1.w) + e2 * a2.w;
        const double len = std::sqrt((x * x + y * y) + (z * z + w * w));
        // Neither !(len > 0) nor !isfinite(len): len in (0, max], as two selects (&& would branch).
        const bool positive = len > 0, finite = len <= std::numeric_limits<double>::max();
        const double ux = x / len, uy = y / len, uz = z / len, uw = w / len;
        const bool away = (ux * dx[k] + uy * dy[k]) + (uz * dz[k] + uw * dw[k]) > 0;
        const double fx = away ? 0.0 - ux : ux, fy = away ? 0.0 - uy : uy;
        const double fz = away ? 0.0 - uz : uz, fw = away ? 0.0 - uw : uw;
        const double bx = 0.0 - dx[k], ox = finite ? fx : bx;
        nx[k] = positive ? ox : bx;
        const double by = 0.0 - dy[k], oy = finite ? fy : by;
        ny[k] = positive ? oy : by;
        const double bz = 0.0 - dz[k], oz = finite ? fz : bz;
        nz[k] = positive ? oz : bz;
        const double bw = 0.0 - dw[k], ow = finite ? fw : bw;
        nw[k] = positive ? ow : bw;
    }
}

}  // namespace

void gradientNormalsDouble(const FractalParams& f, const Camera& cam, ShadeInput* in, const size_t* which, size_t count,
                           uint64_t& iterations) {
    if (!count) return;
    thread_local CloseUpRows rows;
    rows.resize(count);
    rows.taps.resize(6 * count);
    for (size_t k = 0; k < count; ++k) {
        const ShadeInput& s = in[which[k]];
        for (int c = 0; c < 4; ++c) rows.p[c][k] = s.point[c], rows.d[c][k] = s.dir[c];
        rows.h[k] = gradientTapDistance(s.t, cam);
    }
    const Vec4 axes[3] = {cam.right, cam.up, cam.forward};
    const double* const p[4] = {rows.p[0].data(), rows.p[1].data(), rows.p[2].data(), rows.p[3].data()};
    double* const out[4] = {rows.taps.x.data(), rows.taps.y.data(), rows.taps.z.data(), rows.taps.w.data()};
    tapRows(count, p, rows.h.data(), axes, out);
    // Each lane's potential is its own point's (fit_simd.h): the taps' order does not change them.
    potentialLanes(f, rows.taps, rows.g.data(), &iterations);
    const double* const d[4] = {rows.d[0].data(), rows.d[1].data(), rows.d[2].data(), rows.d[3].data()};
    double* const n[4] = {rows.n[0].data(), rows.n[1].data(), rows.n[2].data(), rows.n[3].data()};
    normalRows(count, rows.g.data(), axes, d[0], d[1], d[2], d[3], n[0], n[1], n[2], n[3]);
    for (size_t k = 0; k < count; ++k) in[which[k]].normal = Vec4(n[0][k], n[1][k], n[2][k], n[3][k]);
}

}  // namespace j4d
