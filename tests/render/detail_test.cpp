// fractal.detail: pixel (docs/detail.md): the level nu(t), membership at a real level, the
// renderer's depths against an independent slow reference, the fast paths' determinism, and the
// flight toward the surface with detail that follows the pixel.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/image.h"
#include "fractal/detail.h"
#include "fractal/queries.h"
#include "render/camera.h"
#include "render/march.h"
#include "render/renderer.h"
#include "render/simd_target.h"
#include "scene/scene.h"
#include "flicker.h"
#include "util.h"

using namespace j4d;
using j4d::test::flickerShare;
using j4d::test::luma;

namespace {

// ---------------------------------------------------------------------------------------------
// The slow reference: docs/detail.md's contract written out again from the page, in double, for
// the quaternions, without the renderer's kernels (its own square, log and level).

/// L(x) = e + (m - 1) for x = m 2^e, 1 <= m < 2 (below 2^-100: 2^-100), and its inverse E.
double pieceLog2(double x) {
    x = std::max(x, std::ldexp(1.0, -100));
    const int e = int(std::floor(std::log2(x)));
    double m = std::ldexp(x, -e);
    int k = e;
    if (m >= 2) m *= 0.5, ++k;  // log2's rounding near a power of two
    if (m < 1) m *= 2, --k;
    return double(k) + (m - 1.0);
}
double pieceExp2(double u) {
    const double e = std::floor(u);
    return (1.0 + (u - e)) * std::pow(2.0, e);
}

struct Reference {
    double mu[4];
    int n;
    double b2, ln, strength, hi, lb, lmax;
    double boundR;
    double tMin;  // the pixel grid starts here: t_k = E(u0 + k du), its samples at most du apart in u
    int samples;

    Reference(const Scene& s, const Camera& cam) {
        const FractalParams& f = s.fractal;
        for (int c = 0; c < 4; ++c) mu[c] = f.mu[c];
        n = f.maxIterations;
        b2 = f.bailout * f.bailout;
        const double pixelAngle = 2.0 * cam.tanHalfFov / cam.height;
        // nu(t) = clamp(n + s (D + 1.4 max(D, 0)), 1, n + 20), D = L(t_n) - L(t), t_n = w_ref /
        // pixelAngle, w_ref the footprint of a 720-row, 40-degree frame 3 units out.
        const double wRef = 3 * 2 * std::tan(20.0 * M_PI / 180) / 720;
        strength = f.detailStrength;
        ln = pieceLog2(wRef / pixelAngle);
        hi = n + 20;
        const double top = b2 + std::sqrt(mu[0] * mu[0] + mu[1] * mu[1] + mu[2] * mu[2] + mu[3] * mu[3]);
        lb = pieceLog2(b2);
        lmax = pieceLog2(top * top * 1.01);
        boundR = boundingRadius(f);
        // The grid: from 2^-20 tFar (tFar = |eye| + R) to tFar, half a footprint apart at z = 1000.
        const double tFar = glm::length(cam.eye) + boundR;
        tMin = std::ldexp(tFar, -20);
        const double range = pieceLog2(tFar * 1.001) - pieceLog2(tMin);
        samples = int(std::ceil(range / (0.5 * pixelAngle * 1000.0 / s.march.zResolution)));
    }

    double level(double t) const {
        const double D = ln - pieceLog2(t);
        return std::clamp(n + strength * (D + 1.4 * std::max(D, 0.0)), 1.0, hi);
    }

    bool inside(const Vec4& p, double t) const {
        const double nu = level(t);
        const int N = int(std::floor(nu));
        const double lambda = lmax + (lb - lmax) * (nu - N);
        double q[4] = {p.x, p.y, p.z, p.w};
        for (int k = 1; k <= N + 1; ++k) {
            const double r = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] - q[3] * q[3] + mu[0];
            const double i = 2 * q[0] * q[1] + mu[1], j = 2 * q[0] * q[2] + mu[2], l = 2 * q[0] * q[3] + mu[3];
            q[0] = r, q[1] = i, q[2] = j, q[3] = l;
            const double r2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
            if (k <= N && r2 > b2) return false;
            if (k == N + 1 && pieceLog2(r2) > lambda) return false;
        }
        return true;
    }

    /// The ray's first crossing: poststep's pixel grid over the sphere clip and its bisection.
    double march(const Vec4& o, const Vec4& d, int post) const {
        const double b = glm::dot(o, d), c = glm::dot(o, o) - boundR * boundR, disc = b * b - c;
        if (disc < 0) return INFINITY;
        const double t0 = std::max(0.0, -b - std::sqrt(disc)), t1 = -b + std::sqrt(disc);
        if (!(t1 > t0)) return INFINITY;
        const double u0 = pieceLog2(std::max(t0, tMin)), du = (pieceLog2(t1) - u0) / samples;
        for (int k = 0; k <= samples; ++k) {
            const double u = u0 + k * du;
            double t = pieceExp2(u);
            if (!inside(o + t * d, t)) continue;
            if (k == 0) return t0;
            double step = t - pieceExp2(u - du);
            bool in = true;
            for (int m = 0; m < post; ++m) {
                step *= 0.5;
                t += in ? -step : step;
                if (m + 1 < post) in = inside(o + t * d, t);
            }
            return t;
        }
        return INFINITY;
    }
};

/// The flight: mu = (-0.125, 0.744, 0, 0) along its centre ray, `distance` above the surface.
Scene flight(double distance, int w, int h) {
    Scene s;
    s.fractal.mu = {-0.125, 0.744, 0, 0};
    s.fractal.detail = Detail::Pixel;
    s.image.width = w, s.image.height = h;
    static const double surface = [] {
        FractalParams f;
        f.mu = {-0.125, 0.744, 0, 0};
        double z = 3;
        while (z > 0 && !insideSet(f, {0, 0, z, 0})) z -= 1e-3;
        double out = z + 1e-3, in = z;
        for (int k = 0; k < 60; ++k) ((insideSet(f, {0, 0, 0.5 * (out + in), 0})) ? in : out) = 0.5 * (out + in);
        return out;
    }();
    s.camera.position = {0, 0, surface + distance, 0};
    return s;
}

double lumaDeviation(const std::vector<unsigned char>& px) {
    const size_t n = px.size() / 3;
    double sum = 0, sum2 = 0;
    for (size_t i = 0; i < n; ++i) sum += luma(px, i), sum2 += luma(px, i) * luma(px, i);
    const double mean = sum / double(n);
    return std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean));
}

}  // namespace

TEST_CASE("detail: the level is continuous and the sets nest", "[detail][fractal]") {
    // S(nu) = S_n wherever nu = n; it shrinks continuously and monotonically as nu grows.
    FractalParams f;
    f.mu = {-0.125, 0.744, 0, 0};
    f.detail = Detail::Pixel;
    const DetailLevel d = detailLevel(f, 2 * std::tan(20 * M_PI / 180) / 180, 5.0);
    const JuliaConst<double> c = juliaConst(f);
    std::mt19937_64 rng(31);
    int atInteger = 0, nested = 0, jumps = 0, samples = 0, changedAcross = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec4 p = test::inBall(rng, Vec4(0), 1.4);
        uint64_t it = 0;
        for (int n = 2; n <= 14; n += 4) {
            FractalParams g = f;
            g.maxIterations = n;
            const bool fixedIn = escapeIteration<Quaternion>(toQ(p), juliaConst(g), it) == 0;
            atInteger += insideAtLevel<Quaternion>(toQ(p), c, d, double(n), it) != fixedIn;
            // Just below the next integer: S_{n+1}, up to the thin shell the last sliver of f holds.
            const bool below = insideAtLevel<Quaternion>(toQ(p), c, d, n + 1 - 1e-9, it);
            const bool next = insideAtLevel<Quaternion>(toQ(p), c, d, double(n + 1), it);
            jumps += below != next;
            bool last = true;
            for (double nu = n; nu <= n + 1; nu += 0.125) {
                const bool in = insideAtLevel<Quaternion>(toQ(p), c, d, nu, it);
                nested += in && !last;  // inside at a higher level, outside at a lower one
                last = in;
            }
            changedAcross += fixedIn != next;
            ++samples;
        }
    }
    INFO(samples << " samples: " << atInteger << " differ from fixed at integer levels, " << jumps
                 << " jump at the integers, " << nested << " break the nesting; " << changedAcross
                 << " change from S_n to S_n+1");
    CHECK(atInteger == 0);
    CHECK(nested == 0);
    CHECK(changedAcross > 500);         // the levels differ ...
    CHECK(jumps * 1000 <= changedAcross);  // ... and change continuously between them
}

TEST_CASE("detail: the double march is the slow reference's, bit for bit", "[detail][march]") {
    for (double distance : {1.5, 0.2, 0.02}) {
        Scene s = flight(distance, 48, 27);
        s.march.method = Method::PostStep;
        s.march.zResolution = 300;
        const Camera cam = makeCamera(s.camera, 48, 27);
        const MarchSetup setup = makeMarchSetup(s);
        const Reference ref(s, cam);
        int hits = 0, differ = 0;
        for (int y = 0; y < 27; ++y)
            for (int x = 0; x < 48; ++x) {
                const RayHit h = marchRay(setup, cam.eye, cam.ray(x, y));
                const double t = ref.march(cam.eye, cam.ray(x, y), 10);
                hits += std::isfinite(t);
                differ += !(h.t == t);
            }
        INFO("distance " << distance << ": " << differ << " of " << hits << " hits differ");
        CHECK(hits > 300);
        CHECK(differ == 0);
    }
}

TEST_CASE("detail: the packets' depths match the slow reference", "[detail][march][simd]") {
    // Float packets against the double reference: the same hits but where float and double orbits
    // disagree on a sample (a few pixels on thin edges), and depths within 2^-12 t: float's grid
    // positions (u to 2^-19) and the bracket (half a footprint / 2^10).
    for (double distance : {1.5, 0.02})
        for (Method m : {Method::PostStep, Method::Hybrid}) {
            Scene s = flight(distance, 96, 54);
            s.march.method = m;
            s.march.zResolution = 400;
            const Image img = renderDepth(s);
            const Camera cam = makeCamera(s.camera, 96, 54);
            const Reference ref(s, cam);
            int hits = 0, hitDiff = 0, depthDiff = 0;
            for (int y = 0; y < 54; ++y)
                for (int x = 0; x < 96; ++x) {
                    const double t = ref.march(cam.eye, cam.ray(x, y), 10);
                    const double got = img.depth[img.index(x, y)];
                    hits += std::isfinite(t);
                    if (std::isfinite(t) != std::isfinite(got))
                        ++hitDiff;
                    else if (std::isfinite(t) && std::abs(got - t) > 0x1p-12 * t)
                        ++depthDiff;
                }
            INFO("distance " << distance << ", " << toString(m) << ": " << hitDiff << " hit and " << depthDiff
                             << " depth differences among " << hits << " hits");
            CHECK(hits > 2000);
            CHECK(hitDiff <= hits / 500);
            CHECK(depthDiff <= hits / 200);
        }
}

TEST_CASE("detail: hybrid is poststep sample for sample at every level", "[detail][hybrid]") {
    // The certificates iterate the frame's least level: sound at every level a skip passes.
    for (auto alg : test::ALGEBRAS)
        for (int n : {8, 20}) {
            Scene s = flight(n == 8 ? 1.5 : 0.05, 96, 54);
            s.fractal.algebra = alg;
            s.fractal.maxIterations = n;
            s.march.method = Method::PostStep;
            const Image post = renderDepth(s);
            s.march.method = Method::Hybrid;
            RenderStats hy;
            const Image hybrid = renderDepth(s, {}, &hy);
            size_t hits = 0;
            for (float t : post.depth) hits += std::isfinite(t);
            INFO(toString(alg) << ", n = " << n << ": " << hits << " hits");
            CHECK(hits > 500);
            CHECK(hybrid.depth == post.depth);
            // The double march too (close-ups below float's footprint, --pixel), on a few rows.
            const Camera cam = makeCamera(s.camera, 96, 54);
            MarchSetup hs = makeMarchSetup(s), ps = hs;
            ps.march.method = Method::PostStep;
            int differ = 0;
            for (int y = 20; y < 34; y += 2)
                for (int x = 0; x < 96; x += 2) differ += !(marchRay(hs, cam.eye, cam.ray(x, y)).t == marchRay(ps, cam.eye, cam.ray(x, y)).t);
            CHECK(differ == 0);
        }
}

TEST_CASE("detail: every SIMD target and thread count gives the same frame", "[detail][simd][render]") {
    Scene s = flight(0.05, 96, 54);
    s.march.zResolution = 600;
    const auto targets = simdTargets();
    REQUIRE(targets.size() >= 2);
    for (Method m : {Method::PostStep, Method::Hybrid}) {
        s.march.method = m;
        const Image best = renderDepth(s);
        for (int64_t t : targets) {
            forceSimdTarget(t);
            INFO(toString(m) << " on " << simdTargetName(t));
            CHECK(renderDepth(s).depth == best.depth);
        }
        forceSimdTarget(0);
    }
    s.march.method = Method::Hybrid;
    s.image.samples = 4;
    RenderOptions one, three;
    one.threads = 1, three.threads = 3;
    CHECK(render(s, one).rgba == render(s, three).rgba);
}

TEST_CASE("detail: the flight reveals structure and does not flicker", "[detail][closeup]") {
    // The flight, 2 units to 0.008 units from the surface in 120 frames, at 320x180 with
    // detail: pixel: the last frames resolve finer structure (fixed's are one flat field, luma
    // deviation 1.2; the bound is over 3x that, with room for the light fit's fill, which took
    // pixel's 8.3 to 6.2 on the merge) and it holds still from frame to frame: under 0.1% flickering pixels
    // (docs/detail.md has the whole flight's figures).
    const int frames = 120;
    auto frame = [&](int k) {
        const double distance = 2.0 * std::pow(0.008 / 2.0, double(k) / (frames - 1));
        return toSrgb8(render(flight(distance, 320, 180)));
    };
    for (int from : {111}) {
        std::vector<std::vector<unsigned char>> shots;
        for (int k = from; k < from + 9; ++k) shots.push_back(frame(k));
        double worst = 0;
        for (size_t first = 0; first + 5 <= shots.size(); ++first) worst = std::max(worst, flickerShare(shots, first));
        INFO("frames " << from << " to " << from + 8 << ": worst flickering share " << worst);
        CHECK(worst <= 0.001);
        if (from == 111) {
            const double dev = lumaDeviation(shots.back());
            INFO("luma deviation of frame 119: " << dev);
            CHECK(dev > 4);
        }
    }
}
