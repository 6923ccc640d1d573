// Camera conventions, membership, post-stepping, distance estimates, method agreement, threads.

#include <catch2/catch.hpp>
#include <utility>
#include <vector>
#include <cmath>
#include <random>
#include <array>
#include <sstream>
#include <cstring>
#include <thread>
#include <algorithm>

#include "fractal/queries.h"
#include "render/camera.h"
#include "render/march.h"
#include "render/cone_simd.h"
#include "render/march_simd.h"
#include "render/renderer.h"
#include "render/simd_target.h"
#include "timeline/scene_doc.h"
#include "util.h"

using namespace j4d;
using test::sceneFrom;

namespace {

/// The figure-5 set seen from (0, 0, 3, 0), small.
Scene fig5(int w = 64, int h = 48) {
    Scene s;
    s.fractal.mu = {-0.803762, -0.40615, 0, 0};
    s.image = {w, h};
    return s;
}

/// Pixels whose hit flag or depth differ between two depth buffers.
int depthDifferences(const Image& a, const Image& b) {
    int differ = 0;
    for (size_t i = 0; i < a.depth.size(); ++i)
        if (!(a.depth[i] == b.depth[i])) ++differ;
    return differ;
}

/// The depth buffers of s marched by poststep and by hybrid (whatever method s names), with
/// their stats.
struct PostAndHybrid {
    Image post, hybrid;
    RenderStats ps, hy;
};
PostAndHybrid poststepAndHybrid(Scene s) {
    PostAndHybrid r;
    s.march.method = Method::PostStep;
    r.post = renderDepth(s, {}, &r.ps);
    s.march.method = Method::Hybrid;
    r.hybrid = renderDepth(s, {}, &r.hy);
    return r;
}

}  // namespace

TEST_CASE("camera: rowRays gives ray(x, y)'s bits", "[camera]") {
    CameraParams p;
    p.position = {0.3, -1.2, 2.7, 0.9};
    p.target = {0.1, 0.2, -0.3, 0.4};
    p.fov = 37;
    for (const auto& [w, h] : {std::pair{1280, 720}, {37, 23}, {1, 1}}) {
        Camera c = makeCamera(p, w, h);
        const size_t len = static_cast<size_t>(w);
        std::vector<double> dx(len), dy(len), dz(len), dw(len);
        for (int y : {0, h / 2, h - 1}) {
            c.rowRays(0, y, w, dx.data(), dy.data(), dz.data(), dw.data());
            for (int x = 0; x < w; ++x) {
                INFO(w << "x" << h << " pixel " << x << "," << y);
                const Vec4 d = c.ray(x, y);
                REQUIRE(d.x == dx[size_t(x)]);
                REQUIRE(d.y == dy[size_t(x)]);
                REQUIRE(d.z == dz[size_t(x)]);
                REQUIRE(d.w == dw[size_t(x)]);
            }
        }
        c.rowRays(w / 2, 0, w - w / 2, dx.data(), dy.data(), dz.data(), dw.data());  // a row starting mid-image
        CHECK(c.ray(w / 2, 0).x == dx[0]);
    }
}

TEST_CASE("march: rowIntervals gives rayIntervals' bits where only the sphere clips", "[march]") {
    Scene sc;
    sc.fractal.mu = {-0.2, 0.8, 0, 0};
    sc.camera.position = {0.3, -1.2, 2.7, 0.9};
    sc.camera.fov = 70;  // wide: some rays miss the bounding sphere
    const MarchSetup setup = makeMarchSetup(sc);
    REQUIRE(sphereClipOnly(setup));
    Camera c = makeCamera(sc.camera, 200, 120);
    std::vector<double> dx(200), dy(200), dz(200), dw(200), t0(200), t1(200);
    std::vector<uint8_t> ok(200);
    int hits = 0, misses = 0;
    for (int y = 0; y < 120; y += 7) {
        c.rowRays(0, y, 200, dx.data(), dy.data(), dz.data(), dw.data());
        rowIntervals(setup, c.eye, 200, dx.data(), dy.data(), dz.data(), dw.data(), t0.data(), t1.data(), ok.data());
        for (int x = 0; x < 200; ++x) {
            INFO("pixel " << x << "," << y);
            KeptSpan spans[2];
            const int count = rayIntervals(setup, c.eye, c.ray(x, y), spans);
            REQUIRE(count == int(ok[size_t(x)]));
            if (!count) {
                ++misses;
                continue;
            }
            ++hits;
            REQUIRE(spans[0].t0 == t0[size_t(x)]);
            REQUIRE(spans[0].t1 == t1[size_t(x)]);
        }
    }
    CHECK(hits > 0);
    CHECK(misses > 0);
    sc.march.nearPlane = 0.5;
    CHECK_FALSE(sphereClipOnly(makeMarchSetup(sc)));
}

TEST_CASE("camera: the default look-at frame", "[camera]") {
    CameraParams p;  // from (0,0,3,0) toward the origin, up +y, limbo +w
    Camera c = makeCamera(p, 64, 48);
    CHECK(c.forward == Vec4(0, 0, -1, 0));
    CHECK(c.right == Vec4(1, 0, 0, 0));
    CHECK(c.up == Vec4(0, 1, 0, 0));
    CHECK(c.limbo == Vec4(0, 0, 0, 1));
    // Pixel (0, 0) is the top-left corner: its ray leans left (-x) and up (+y).
    Vec4 d = c.ray(0, 0);
    CHECK(d.x < 0);
    CHECK(d.y > 0);
    CHECK(d.w == 0);
    // The centre of an even-sized image lies between pixels; the formula is symmetric about it.
    Vec4 a = c.ray(31, 23), b = c.ray(32, 24);
    CHECK(a.x == Approx(-b.x));
    CHECK(a.y == Approx(-b.y));
    // Vertical field of view: the top edge of the image is fov/2 above the axis.
    Vec3 top = c.screen(0, -0.5);
    CHECK(std::atan(top.y) * 360 / M_PI == Approx(40));
}

TEST_CASE("camera: the frame is orthonormal for any 4D placement", "[camera]") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int i = 0; i < 200; ++i) {
        CameraParams p;
        p.position = {u(rng), u(rng), u(rng), u(rng)};
        p.target = {u(rng), u(rng), u(rng), u(rng)};
        p.up = {u(rng), u(rng), u(rng), u(rng)};
        p.limbo = {u(rng), u(rng), u(rng), u(rng)};
        std::string key, why;
        if (cameraProblem(p, key, why)) continue;
        Camera c = makeCamera(p, 10, 10);
        Vec4 v[4] = {c.right, c.up, c.forward, c.limbo};
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) CHECK(glm::dot(v[a], v[b]) == Approx(a == b ? 1.0 : 0.0).margin(1e-12));
        // The up vector keeps its sense.
        CHECK(glm::dot(c.up, p.up) > 0);
    }
}

TEST_CASE("camera: degenerate frames are reported with their key", "[camera]") {
    std::string key, why;
    CameraParams p;
    p.target = p.position;
    CHECK(cameraProblem(p, key, why));
    CHECK(key == "camera.position");
    p = {};
    p.up = {0, 0, 1, 0};  // parallel to forward
    CHECK(cameraProblem(p, key, why));
    CHECK(key == "camera.up");
    p = {};
    p.limbo = {0, 0, -2, 0};
    CHECK(cameraProblem(p, key, why));
    CHECK(key == "camera.limbo");
    p = {};
    p.rotate.zw = 90;  // turns the whole frame, limbo with it: still fine
    CHECK_FALSE(cameraProblem(p, key, why));
}

TEST_CASE("camera.rotate turns the camera about its target", "[camera]") {
    CameraParams p;
    p.target = {0.5, 0, 0, 0.2};
    p.position = {0.5, 0, 3, 0.2};
    for (double deg : {30.0, 90.0, 200.0}) {
        p.rotate = {};
        p.rotate.zw = deg;
        CameraParams r = applyRotation(p);
        CHECK(glm::length(r.position - r.target) == Approx(3));
        CHECK(r.position.w - 0.2 == Approx(3 * std::sin(deg * M_PI / 180)).margin(1e-12));
        std::string key, why;
        CHECK_FALSE(cameraProblem(p, key, why));
    }
}

TEST_CASE("membership of known points", "[fractal]") {
    FractalParams f;
    f.mu = {0, 0, 0, 0};  // the unit 3-sphere, for every algebra whose norm is multiplicative
    f.maxIterations = 20;
    CHECK(insideSet(f, {0, 0, 0, 0}));
    CHECK(insideSet(f, {0.5, 0.5, 0.5, 0.3}));
    CHECK_FALSE(insideSet(f, {0.6, 0.6, 0.6, 0.3}));  // |p| = 1.08
    CHECK_FALSE(insideSet(f, {2, 0, 0, 0}));
    // mu = -1: the orbit of 0 is the 2-cycle 0, -1, 0, ... and stays inside; a far point
    // escapes at the first step. `iterations` counts applications of f.
    f = FractalParams{};
    f.mu = {-1, 0, 0, 0};
    uint64_t it = 0;
    CHECK(insideSet(f, {0, 0, 0, 0}, &it));
    CHECK(it == 8);
    it = 0;
    CHECK_FALSE(insideSet(f, {3, 0, 0, 0}, &it));
    CHECK(it == 1);
    // The figure-5 constant: the origin escapes (that set is dust near it) but later than step 1.
    f.mu = FractalParams{}.mu;
    it = 0;
    CHECK_FALSE(insideSet(f, {0, 0, 0, 0}, &it));
    CHECK(it > 1);
    // Every algebra agrees on the real axis (they all square reals the same way).
    for (auto a : test::ALGEBRAS) {
        f.algebra = a;
        CHECK(insideSet(f, {-0.3, 0, 0, 0}) == insideSet(FractalParams{}, {-0.3, 0, 0, 0}));
    }
}

TEST_CASE("bounding sphere holds every inside point", "[fractal]") {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-3, 3);
    for (auto a : test::ALGEBRAS) {
        FractalParams f;
        f.algebra = a;
        f.mu = {-0.2, 0.8, 0.1, 0};
        double r = boundingRadius(f);
        for (int i = 0; i < 100000; ++i) {
            Vec4 p(u(rng), u(rng), u(rng), u(rng));
            if (insideSet(f, p)) REQUIRE(glm::length(p) <= r);
        }
    }
}

// With mu = 0, |q_k| = |p|^(2^k), so the n-iteration set is the ball of radius bailout^(2^-n).
static double ballRadius(const Scene& s) {
    return std::pow(s.fractal.bailout, std::pow(2.0, -s.fractal.maxIterations));
}

TEST_CASE("post-stepping halves its step and converges on the unit sphere", "[march]") {
    // mu = 0: the centre ray from z = 3 meets the ball at t = 3 - radius.
    Scene s = sceneFrom(
        "fractal: {mu: [0, 0, 0, 0], max_iterations: 10}\n"
        "march: {method: poststep, z_resolution: 7, near: 1, far: 5}\n"
        "image: {width: 1, height: 1}\n");
    MarchSetup setup = makeMarchSetup(s);
    Vec4 o = s.camera.position, d(0, 0, -1, 0);
    double dt = 4.0 / 7;
    double surface = 3 - ballRadius(s);
    for (int steps = 0; steps <= 30; ++steps) {
        setup.march.postSteps = steps;
        RayHit h = marchRay(setup, o, d);
        REQUIRE(h.hit);
        double err = std::abs(h.t - surface);
        INFO("post_steps " << steps);
        // After m steps the surface is known to within dt / 2^m: each step halves the bracket.
        CHECK(err <= dt / std::pow(2.0, steps) + 1e-12);
    }
    setup.march.postSteps = 40;
    CHECK(marchRay(setup, o, d).t == Approx(surface).margin(1e-11));
    // With no post-steps the hit is the first grid sample inside: 1 + 2 * 4/7.
    setup.march.postSteps = 0;
    CHECK(marchRay(setup, o, d).t == Approx(1 + 2 * dt));
}

TEST_CASE("distance estimates never exceed the distance along the ray", "[march]") {
    // Brute force: the first inside point along each ray at a very fine step; every estimate at
    // a point before it must stay below the remaining distance.
    for (auto alg : test::ALGEBRAS) {
        Scene s = fig5(24, 18);
        s.fractal.algebra = alg;
        if (alg != Algebra::Quaternion) s.fractal.mu = {-0.2, 0.8, 0, 0};
        Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
        int violations = 0, samples = 0;
        for (int y = 0; y < s.image.height; ++y)
            for (int x = 0; x < s.image.width; ++x) {
                Vec4 d = cam.ray(x, y);
                const double step = 2e-4;
                double hit = INFINITY;
                for (double t = 1.0; t < 5.0; t += step)
                    if (insideSet(s.fractal, cam.eye + t * d)) {
                        hit = t;
                        break;
                    }
                if (!std::isfinite(hit)) continue;
                for (double t = 1.0; t < hit - step; t += (hit - 1.0) / 40) {
                    double de = distanceEstimate(s.fractal, cam.eye + t * d, DEForm::Level);
                    ++samples;
                    if (s.march.deSafety * de > hit - t + step) ++violations;
                }
            }
        INFO("algebra " << toString(alg) << ": " << violations << " of " << samples);
        CHECK(samples > 1000);
        CHECK(violations == 0);
    }
}

TEST_CASE("hybrid finds poststep's surface at a fine z-resolution with far fewer iterations", "[march]") {
    for (auto alg : test::ALGEBRAS) {
        Scene s = fig5(80, 60);
        s.fractal.algebra = alg;
        s.march.zResolution = 2000;
        const auto [a, b, ps, hy] = poststepAndHybrid(s);
        int differ = 0;
        for (size_t i = 0; i < a.depth.size(); ++i)
            if (!(a.depth[i] == b.depth[i] || std::abs(a.depth[i] - b.depth[i]) < 1e-5)) ++differ;
        INFO("algebra " << toString(alg) << ": " << differ << " pixels differ; iterations " << ps.iterations << " vs "
                        << hy.iterations);
        CHECK(ps.hits > 100);
        CHECK(differ <= 1);
        // Quaternions have an exact derivative bound; the other algebras' bound is looser.
        if (alg == Algebra::Quaternion)
            CHECK(hy.iterations * 4 < ps.iterations);
        else
            CHECK(hy.iterations < ps.iterations);
    }
}

TEST_CASE("every method renders every algebra", "[march]") {
    for (auto alg : test::ALGEBRAS)
        for (auto m : {Method::Fixed, Method::PostStep, Method::DE, Method::Hybrid}) {
            Scene s = fig5(48, 36);
            s.fractal.algebra = alg;
            s.march.method = m;
            s.march.zResolution = 300;
            s.image.samples = 1;  // the brightest pixel, not one averaged with the background
            RenderStats st;
            Image img = render(s, {}, &st);
            INFO(toString(alg) << " / " << toString(m));
            CHECK(st.hits > 50);
            CHECK(st.hits < st.rays);
            // Lit pixels: some diffuse light reaches the surface.
            float maxR = 0;
            for (size_t i = 0; i < img.depth.size(); ++i) maxR = std::max(maxR, img.rgba[i * 4]);
            CHECK(maxR > 0.3f);
        }
}

TEST_CASE("de agrees with poststep to within its epsilon on a sphere", "[march]") {
    Scene s = sceneFrom("fractal: {mu: [0, 0, 0, 0], max_iterations: 12}\nimage: {width: 32, height: 24}\n");
    for (auto m : {Method::DE, Method::PostStep, Method::Hybrid, Method::Fixed}) {
        s.march.method = m;
        Image img = renderDepth(s);
        // The centre pixel sees the n-iteration ball; de converges on the limit set J, the
        // unit sphere, and stops within de_epsilon footprints of it (Hart's estimate is about
        // half the distance there, hence the factor 2).
        double t = img.depth[img.index(16, 12)];
        double footprint = 2 * std::tan(20 * M_PI / 180) / 24 * 2;
        Camera cam = makeCamera(s.camera, 32, 24);
        Vec4 d = cam.ray(16, 12);
        auto sphereHit = [&](double radius) {
            double b = glm::dot(cam.eye, d), c = glm::dot(cam.eye, cam.eye) - radius * radius;
            return -b - std::sqrt(b * b - c);
        };
        INFO(toString(m) << ": t = " << t);
        if (m == Method::DE)
            CHECK(t == Approx(sphereHit(1.0)).margin(2 * s.march.deEpsilon * footprint));
        else if (m == Method::Fixed)
            CHECK(t == Approx(sphereHit(ballRadius(s))).margin(2.0 * std::sqrt(3.0) / 1000));
        else
            CHECK(t == Approx(sphereHit(ballRadius(s))).margin(1e-5));
    }
}

TEST_CASE("output is bit-identical for any thread count", "[render]") {
    Scene s = fig5(96, 72);
    for (auto n : {Normals::ZBuffer4, Normals::Gradient}) {
        s.shading.normals = n;
        Image one = render(s, {1});
        Image two = render(s, {2});
        CHECK(one.rgba == two.rgba);
        CHECK(one.depth == two.depth);
    }
}

TEST_CASE("a frame after another on the same thread is the frame rendered on a fresh one", "[render]") {
    // The refinement marks and the cut codes are kept per calling thread and resized without
    // clearing (core/image.h: ByteBuffer), so every entry must be written each frame: a frame
    // after one that marked every pixel (adaptive off) and cut the set gives the bits a fresh
    // thread gives, whose buffers start as the kernel's zero pages.
    Scene before = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 64, height: 48, samples: 4, adaptive: false}\n"
                             "cut: {plane1: {normal: [0, 0, 1, 0], offset: -0.2}}\n");
    Scene plain = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 64, height: 48, samples: 4}\n");
    Scene cut = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 64, height: 48, samples: 4}\n"
                          "cut: {plane1: {normal: [-0.1, 0.15, 1, 0], offset: 0.5}}\n");
    for (const Scene& after : {plain, cut}) {
        Image fresh, reused;
        std::thread([&] { renderInto(fresh, after, {}); }).join();
        std::thread([&] {
            Image first;
            renderInto(first, before, {});
            renderInto(reused, after, {});
        }).join();
        REQUIRE(fresh.rgba.size() == 64 * 48 * 4);
        CHECK(std::memcmp(reused.rgba.data(), fresh.rgba.data(), fresh.rgba.size() * sizeof(float)) == 0);
        CHECK(std::memcmp(reused.depth.data(), fresh.depth.data(), fresh.depth.size() * sizeof(float)) == 0);
    }
}

TEST_CASE("a frame rendered into a used buffer is the frame rendered into a fresh one", "[render]") {
    // renderInto resizes without clearing (core/image.h: FloatBuffer's new elements are left
    // uninitialised), so every pixel of every channel must be written: a buffer full of NaN, of
    // the same size and of a larger one, gives the fresh frame's bits. The defaults (antialiasing)
    // with the compositing passes and the motion vectors, and the paper's look.
    Scene s = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 64, height: 48}\n");
    Scene paper = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 64, height: 48, samples: 1}\n"
                            "shading: {preset: paper, normals: zbuffer4}\n");
    RenderOptions withPasses;
    withPasses.passes = true;
    withPasses.sceneAt = [&](double offset) {
        Scene t = s;
        t.camera.rotate.xz = 2 * offset;
        return t;
    };
    // Bit for bit (NaN and -0 included); an empty buffer's data() may be null, which memcmp must not see.
    auto sameBits = [](const FloatBuffer& a, const FloatBuffer& b) {
        return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
    };
    for (const auto& [scene, opt] : {std::pair{s, withPasses}, std::pair{paper, RenderOptions{}}}) {
        Image fresh;
        renderInto(fresh, scene, opt);
        REQUIRE(fresh.rgba.size() == 64 * 48 * 4);
        for (int w : {64, 96}) {
            Image used;
            used.setAux(fresh.auxNames);
            used.resize(w, 48);
            std::fill(used.rgba.begin(), used.rgba.end(), NAN);
            std::fill(used.depth.begin(), used.depth.end(), NAN);
            std::fill(used.aux.begin(), used.aux.end(), NAN);
            renderInto(used, scene, opt);
            INFO(w << " wide before");
            CHECK(used.width == 64);
            CHECK(used.auxNames == fresh.auxNames);
            CHECK(sameBits(used.rgba, fresh.rgba));
            CHECK(sameBits(used.depth, fresh.depth));
            CHECK(sameBits(used.aux, fresh.aux));  // the paper look has none: both empty
        }
    }
}

TEST_CASE("every normal method lights the surface plausibly", "[render]") {
    // On the unit ball seen head-on, the brightest pixel faces the light (-1, 1, 1): upper left.
    Scene s = sceneFrom(
        "fractal: {mu: [0, 0, 0, 0], max_iterations: 12}\n"
        "shading: {preset: paper, specular: 0}\nimage: {width: 48, height: 48}\n");
    for (auto n : {Normals::ZBuffer2, Normals::ZBuffer4, Normals::ZBuffer8, Normals::Gradient}) {
        s.shading.normals = n;
        Image img = render(s);
        int bx = 0, by = 0;
        float best = -1;
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 48; ++x)
                if (img.pixel(x, y)[0] > best) best = img.pixel(x, y)[0], bx = x, by = y;
        INFO(toString(n) << ": brightest at " << bx << "," << by);
        CHECK(bx < 24);
        CHECK(by < 24);
        CHECK(best > 0.8f);
    }
}

TEST_CASE("the SIMD packet marcher agrees with the scalar double-precision reference", "[march][simd]") {
    for (auto alg : test::ALGEBRAS)
        for (auto m : {Method::Fixed, Method::PostStep, Method::Hybrid}) {
            Scene s = fig5(64, 48);
            s.fractal.algebra = alg;
            s.march.method = m;
            s.march.zResolution = 400;
            Image img = renderDepth(s);
            Camera cam = makeCamera(s.camera, 64, 48);
            MarchSetup setup = makeMarchSetup(s);
            int hitDiff = 0, depthDiff = 0, hits = 0;
            for (int y = 0; y < 48; ++y)
                for (int x = 0; x < 64; ++x) {
                    RayHit ref = marchRay(setup, cam.eye, cam.ray(x, y));
                    double t = img.depth[img.index(x, y)];
                    if (ref.hit != std::isfinite(t))
                        ++hitDiff;
                    else if (ref.hit && std::abs(ref.t - t) > 1e-4)
                        ++depthDiff;
                    hits += ref.hit;
                }
            INFO(toString(alg) << " / " << toString(m) << ": " << hitDiff << " hit and " << depthDiff
                               << " depth differences among " << hits << " hits");
            CHECK(hits > 100);
            CHECK(hitDiff <= 2);
            CHECK(depthDiff <= hits / 100);
        }
}

TEST_CASE("every SIMD instruction set gives bit-identical depths", "[march][simd]") {
    // Membership uses only +, - and * (no FMA contraction), and the distance estimate only
    // decides which samples to skip, so each target must give the same depths bit for bit.
    Scene s = fig5(64, 48);
    s.march.zResolution = 600;
    auto targets = simdTargets();
    REQUIRE(targets.size() >= 2);  // Release: every SIMD target and Highway's scalar fallback;
                                   // the sanitizer builds (-march=x86-64-v2): SSE4 and up
    for (auto m : {Method::PostStep, Method::Hybrid}) {
        s.march.method = m;
        Image best = renderDepth(s);
        for (int64_t t : targets) {
            forceSimdTarget(t);
            INFO(toString(m) << " on " << simdTargetName(t));
            CHECK(std::string(simdTarget()) == simdTargetName(t));
            CHECK(renderDepth(s).depth == best.depth);
        }
        forceSimdTarget(0);
    }
}


TEST_CASE("hybrid is poststep sample for sample at high iteration depth", "[march][hybrid]") {
    // The level-set distance estimate hybrid used to skip by is not a lower bound at n = 20-32
    // (dust grains missed, hits too deep); the ball certificate is a proof, so hybrid's depth
    // buffer must equal poststep's bit for bit, through the float packets.
    const Vec4 mus[] = {{-0.803762, -0.40615, 0, 0}, {-0.2, 0.8, 0, 0}, {-0.12, 0.74, 0.1, 0}};
    for (Algebra alg : test::ALGEBRAS)
        for (const Vec4& mu : mus)
            for (int n : {20, 24, 32}) {
                Scene s = fig5(48, 36);
                s.fractal.algebra = alg;
                s.fractal.mu = mu;
                s.fractal.maxIterations = n;
                s.march.zResolution = 1000;
                const auto [a, b, ps, hy] = poststepAndHybrid(s);
                INFO(toString(alg) << " mu " << mu.x << "," << mu.y << " n " << n << ": hits " << ps.hits << " vs "
                                   << hy.hits << ", iterations " << ps.iterations << " vs " << hy.iterations);
                CHECK(depthDifferences(a, b) == 0);
                CHECK(hy.iterations < ps.iterations);
            }
}

TEST_CASE("hybrid's relaxed steps keep poststep's depths at the paper's z-resolution", "[march][hybrid]") {
    // Relaxed steps land past the certified samples and must step back wherever the landing
    // sample's ball does not reach over the gap. At 320x180 and z = 2000 thousands of rays take
    // such steps; a marcher that kept every landing sample put 2 of the 13710 quaternion hits
    // too deep here (one grid step is enough to fail).
    for (Algebra alg : {Algebra::Quaternion, Algebra::Hypercomplex}) {
        Scene s = fig5(320, 180);
        s.fractal.algebra = alg;
        s.march.zResolution = 2000;
        const auto [a, b, ps, hy] = poststepAndHybrid(s);
        INFO(toString(alg) << ": hits " << ps.hits << " vs " << hy.hits);
        CHECK(ps.hits > 10000);
        CHECK(depthDifferences(a, b) == 0);
    }
}

TEST_CASE("hybrid is poststep sample for sample in the double reference", "[march][hybrid]") {
    for (Algebra alg : test::ALGEBRAS)
        for (int n : {8, 24}) {
            Scene s = fig5(24, 18);
            s.fractal.algebra = alg;
            s.fractal.mu = {-0.12, 0.74, 0.1, 0};
            s.fractal.maxIterations = n;
            s.march.zResolution = 600;
            Camera cam = makeCamera(s.camera, 24, 18);
            s.march.method = Method::PostStep;
            MarchSetup ps = makeMarchSetup(s);
            s.march.method = Method::Hybrid;
            MarchSetup hy = makeMarchSetup(s);
            int differ = 0, hits = 0;
            uint64_t psIters = 0, hyIters = 0;
            for (int y = 0; y < 18; ++y)
                for (int x = 0; x < 24; ++x) {
                    RayHit a = marchRay(ps, cam.eye, cam.ray(x, y)), b = marchRay(hy, cam.eye, cam.ray(x, y));
                    differ += a.hit != b.hit || a.t != b.t;
                    hits += a.hit;
                    psIters += a.iterations, hyIters += b.iterations;
                }
            INFO(toString(alg) << " n " << n << ": " << differ << " differ among " << hits << " hits; iterations "
                               << psIters << " vs " << hyIters);
            CHECK(hits > 20);
            CHECK(differ == 0);
            CHECK(hyIters < psIters);
        }
}

TEST_CASE("large bailouts: the image equals the double reference and --pixel's march", "[march][simd][bailout]") {
    // The packets used to stop orbits at |q|^2 > 1e8 before the bailout test, so with a bailout
    // above 1e4 nearly every pixel was a hit. Above PACKET_MAX_BAILOUT the double path renders.
    for (double bailout : {1e5, 1e12, 1e20})
        for (auto m : {Method::Hybrid, Method::PostStep}) {
            Scene s = fig5(48, 36);
            s.fractal.bailout = bailout;
            s.march.method = m;
            s.march.zResolution = 500;
            s.march.nearPlane = 1;  // auto would scan the huge bounding sphere of such a bailout
            s.march.farPlane = 5;
            Image img = renderDepth(s);
            Camera cam = makeCamera(s.camera, 48, 36);
            MarchSetup setup = makeMarchSetup(s);
            int hitDiff = 0, depthDiff = 0, hits = 0;
            for (int y = 0; y < 36; ++y)
                for (int x = 0; x < 48; ++x) {
                    RayHit ref = marchRay(setup, cam.eye, cam.ray(x, y));  // what --pixel prints
                    double t = img.depth[img.index(x, y)];
                    if (ref.hit != std::isfinite(t))
                        ++hitDiff;
                    else if (ref.hit && std::abs(ref.t - t) > 1e-4)
                        ++depthDiff;
                    hits += ref.hit;
                }
            INFO("bailout " << bailout << " " << toString(m) << ": " << hitDiff << " hit and " << depthDiff
                            << " depth differences among " << hits << " hits");
            CHECK(hits > 100);
            CHECK(hits < 48 * 36 * 9 / 10);
            CHECK(hitDiff <= 2);
            CHECK(depthDiff <= hits / 100);
        }
}

TEST_CASE("the eye inside the set: hits at near, flagged as cuts, shaded with the clip's normal", "[march][cut]") {
    // mu = 0, n = 8: the set is the ball of radius 4^(1/256) = 1.0054; the eye sits inside it.
    Scene s = sceneFrom(
        "fractal: {mu: [0, 0, 0, 0]}\n"
        "camera: {position: [0, 0, 0.5, 0]}\n"
        "shading: {preset: paper, specular: 0}\n"
        "image: {width: 20, height: 16}\n");
    CHECK(eyeInsideSet(s));
    CHECK_FALSE(eyeInsideSet(fig5()));
    Camera cam = makeCamera(s.camera, 20, 16);
    for (auto m : {Method::Fixed, Method::PostStep, Method::Hybrid, Method::DE})
        for (double nearPlane : {-1.0, 0.25}) {  // -1: auto (the eye itself, t = 0)
            s.march.method = m;
            s.march.nearPlane.reset();
            if (nearPlane >= 0) s.march.nearPlane = nearPlane;
            const float expectNear = nearPlane >= 0 ? float(nearPlane) : 0.0f;
            INFO(toString(m) << ", near " << expectNear);
            Image img = render(s);
            ByteBuffer cutCodes;
            renderDepth(s, {}, nullptr, &cutCodes);
            int wrong = 0, notCut = 0;
            for (size_t i = 0; i < img.depth.size(); ++i) {
                wrong += img.depth[i] != expectNear;
                notCut += !cutCodes[i];
            }
            CHECK(wrong == 0);
            CHECK(notCut == 0);
            RayHit h = marchRay(makeMarchSetup(s), cam.eye, cam.ray(3, 5));
            CHECK(h.hit);
            CHECK(h.cut);
            CHECK(h.t == expectNear);
            // The clip's normal is -forward = +z; light (-1, 1, 1, 0) gives diffuse 1/sqrt(3).
            const double lit = s.shading.ambient + (1 - s.shading.ambient) / std::sqrt(3.0);
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 20; ++x) {
                    INFO("pixel " << x << "," << y);
                    REQUIRE(img.pixel(x, y)[0] == Approx(s.shading.color.r * lit).epsilon(1e-6));
                    REQUIRE(img.pixel(x, y)[2] == Approx(s.shading.color.b * lit).epsilon(1e-6));
                }
        }
    // Outside the set nothing is cut, though the set fills most of the picture.
    Scene out = fig5(32, 24);
    ByteBuffer cutCodes;
    renderDepth(out, {}, nullptr, &cutCodes);
    int cuts = 0;
    for (auto c : cutCodes) cuts += c;
    CHECK(cuts == 0);
}

namespace {

/// The packet marcher's parameters for scene s seen by cam (quaternions).
PacketMarch packetMarchOf(const Scene& s, const Camera& cam) {
    PacketMarch pm;
    for (int c = 0; c < 4; ++c) pm.mu[c] = float(s.fractal.mu[c]), pm.origin[c] = float(cam.eye[c]);
    pm.maxIterations = s.fractal.maxIterations;
    pm.zResolution = s.march.zResolution;
    pm.bailout2 = float(s.fractal.bailout * s.fractal.bailout);
    return pm;
}

/// Cones of block x block pixel blocks over cam's whole image, as coneStart takes them: the axis
/// through the block's centre, the spread of its rays about it and the union of their intervals;
/// blocks whose rays all miss the set's sphere are left out.
struct BlockCones {
    std::vector<float> ax, ay, az, aw, spread, c0, c1;
    std::vector<std::array<int, 2>> corner;  // each cone's block: its top-left pixel
    size_t size() const { return ax.size(); }
};

BlockCones blockCones(const Camera& cam, const MarchSetup& setup, int block) {
    BlockCones c;
    for (int by = 0; by < cam.height; by += block)
        for (int bx = 0; bx < cam.width; bx += block) {
            const double mid = (block - 1) / 2.0;
            Vec4 axis = glm::normalize(cam.toWorld(cam.screen(bx + mid, by + mid)));
            double widest = 0, lo = INFINITY, hi = 0;
            for (int y = by; y < by + block; ++y)
                for (int x = bx; x < bx + block; ++x) {
                    Vec4 d = cam.ray(x, y);
                    double a = 0, b = 0;
                    if (!rayInterval(setup, cam.eye, d, a, b)) continue;
                    widest = std::max(widest, 2.0 - 2.0 * glm::dot(d, axis));
                    lo = std::min(lo, a), hi = std::max(hi, b);
                }
            if (!(hi > lo)) continue;
            c.ax.push_back(float(axis.x)), c.ay.push_back(float(axis.y)), c.az.push_back(float(axis.z));
            c.aw.push_back(float(axis.w)), c.spread.push_back(float(std::sqrt(widest) * (1 + 1e-6)));
            c.c0.push_back(float(lo)), c.c1.push_back(float(hi));
            c.corner.push_back({bx, by});
        }
    return c;
}

}  // namespace

TEST_CASE("the packet marcher's lane refill: a ray's result does not depend on its neighbours", "[march][simd]") {
    // Lanes take the next ray as soon as theirs is done, so rays meet different lane-mates in a
    // different order; each ray's hit and cut flag must stay bit for bit what it is alone.
    Scene s = fig5(48, 32);
    s.march.zResolution = 500;
    s.march.nearPlane = 3.0;  // through the set's middle: some rays start inside it (cuts at near)
    Camera cam = makeCamera(s.camera, 48, 32);
    MarchSetup setup = makeMarchSetup(s);
    PacketMarch pm = packetMarchOf(s, cam);
    std::vector<float> dx, dy, dz, dw, t0, t1;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 48; ++x) {
            Vec4 d = cam.ray(x, y);
            double a = 0, b = 0;
            if (!rayInterval(setup, cam.eye, d, a, b)) continue;
            dx.push_back(float(d.x)), dy.push_back(float(d.y)), dz.push_back(float(d.z)), dw.push_back(float(d.w));
            t0.push_back(float(a)), t1.push_back(float(b));
        }
    const size_t n = dx.size();
    REQUIRE(n > 500);
    // Some rays are known to be empty up to part of their interval (as the cone pass says).
    std::vector<float> ts(n);
    for (size_t i = 0; i < n; ++i) ts[i] = i % 3 ? t0[i] : t0[i] + 0.2f * float(i % 5) * (t1[i] - t0[i]) / 5;
    for (bool hybrid : {false, true}) {
        pm.skipEmpty = hybrid;
        std::vector<float> all(n), one(1);
        std::vector<uint8_t> cutAll(n), cutOne(1);
        const uint64_t itAll =
            marchPacket(pm, RayBatch{n, dx.data(), dy.data(), dz.data(), dw.data(), t0.data(), t1.data(), ts.data(), all.data(),
                        cutAll.data()});
        uint64_t itOne = 0;
        int differ = 0, hits = 0, cuts = 0;
        for (size_t i = 0; i < n; ++i) {
            itOne += marchPacket(pm, RayBatch{1, &dx[i], &dy[i], &dz[i], &dw[i], &t0[i], &t1[i], &ts[i], one.data(),
                                 cutOne.data()});
            if (!(one[0] == all[i]) && !(std::isinf(one[0]) && std::isinf(all[i]))) ++differ;
            if (cutOne[0] != cutAll[i]) ++differ;
            hits += std::isfinite(all[i]);
            cuts += cutAll[i];
        }
        INFO((hybrid ? "hybrid" : "poststep") << ": " << hits << " hits, " << cuts << " cuts");
        CHECK(hits > 100);
        CHECK(cuts > 10);
        CHECK(differ == 0);
        CHECK(itOne == itAll);  // iterations are counted per ray, so they add up alike
    }
}

TEST_CASE("the packet marcher's per-ray eyes: rays of several eyes in one call march as in their eye's own",
          "[march][simd]") {
    // A blurred frame's views march together, each ray from its own eye (RayBatch::ox): every
    // ray's hit, cut flag and iterations must be those of a call from its eye alone, on every
    // instruction set. The eyes differ in direction and in distance (the certificate's slack).
    Scene s = fig5(40, 30);
    s.march.zResolution = 500;
    s.march.nearPlane = 2.6;  // some rays start inside the set: cuts at near
    const Vec4 eyes[] = {{0, 0, 3, 0}, {0.4, -0.3, 2.7, 0.2}, {-0.5, 0.35, 3.6, -0.3}};
    constexpr int EYES = 3;
    std::vector<float> dx, dy, dz, dw, t0, t1, ts, ox, oy, oz, ow;
    std::vector<int> eyeOf;
    std::vector<PacketMarch> pms;
    for (int e = 0; e < EYES; ++e) {
        Scene v = s;
        v.camera.position = eyes[e];
        const Camera cam = makeCamera(v.camera, 40, 30);
        const MarchSetup setup = makeMarchSetup(v);
        pms.push_back(packetMarchOf(v, cam));
        for (int y = 0; y < 30; ++y)
            for (int x = 0; x < 40; ++x) {
                const Vec4 d = cam.ray(x, y);
                double a = 0, b = 0;
                if (!rayInterval(setup, cam.eye, d, a, b)) continue;
                dx.push_back(float(d.x)), dy.push_back(float(d.y)), dz.push_back(float(d.z)), dw.push_back(float(d.w));
                t0.push_back(float(a)), t1.push_back(float(b));
                const size_t i = ts.size();
                ts.push_back(i % 3 ? t0.back() : t0.back() + 0.04f * float(i % 5) * (t1.back() - t0.back()));
                ox.push_back(pms[e].origin[0]), oy.push_back(pms[e].origin[1]), oz.push_back(pms[e].origin[2]);
                ow.push_back(pms[e].origin[3]);
                eyeOf.push_back(e);
            }
    }
    // The eyes' rays shuffled together (deterministically), so packets hold lanes of every eye.
    const size_t n = dx.size();
    REQUIRE(n > 1500);
    std::vector<size_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = (i * 7919) % n;  // 7919 is prime, n is not a multiple
    REQUIRE(n % 7919 != 0);
    auto shuffled = [&](const std::vector<float>& v) {
        std::vector<float> o(n);
        for (size_t i = 0; i < n; ++i) o[i] = v[order[i]];
        return o;
    };
    const auto sx = shuffled(dx), sy = shuffled(dy), sz = shuffled(dz), sw = shuffled(dw), s0 = shuffled(t0),
               s1 = shuffled(t1), sts = shuffled(ts), sox = shuffled(ox), soy = shuffled(oy), soz = shuffled(oz),
               sow = shuffled(ow);
    std::vector<int64_t> targets = simdTargets();
    for (Method m : {Method::Fixed, Method::PostStep, Method::Hybrid})
        for (int64_t target : targets) {
            forceSimdTarget(target);
            std::vector<float> alone(n), all(n);
            std::vector<uint8_t> cutAlone(n), cutAll(n);
            uint64_t itAlone = 0;
            for (int e = 0; e < EYES; ++e) {
                PacketMarch pm = pms[size_t(e)];
                pm.postSteps = m == Method::Fixed ? 0 : 10, pm.skipEmpty = m == Method::Hybrid;
                // This eye's rays (in the shuffled order), one call from its origin.
                std::vector<float> ex, ey, ez, ew, e0, e1, ets, th;
                std::vector<uint8_t> ec;
                std::vector<size_t> at;
                for (size_t i = 0; i < n; ++i) {
                    if (eyeOf[order[i]] != e) continue;
                    ex.push_back(sx[i]), ey.push_back(sy[i]), ez.push_back(sz[i]), ew.push_back(sw[i]);
                    e0.push_back(s0[i]), e1.push_back(s1[i]), ets.push_back(sts[i]), at.push_back(i);
                }
                th.resize(at.size()), ec.resize(at.size());
                itAlone += marchPacket(pm, RayBatch{at.size(), ex.data(), ey.data(), ez.data(), ew.data(), e0.data(),
                                                    e1.data(), ets.data(), th.data(), ec.data()});
                for (size_t k = 0; k < at.size(); ++k) alone[at[k]] = th[k], cutAlone[at[k]] = ec[k];
            }
            PacketMarch pm = pms[1];  // its origin is not used: every ray has its own
            pm.postSteps = m == Method::Fixed ? 0 : 10, pm.skipEmpty = m == Method::Hybrid;
            const uint64_t itAll = marchPacket(
                pm, RayBatch{n, sx.data(), sy.data(), sz.data(), sw.data(), s0.data(), s1.data(), sts.data(),
                             all.data(), cutAll.data(), sox.data(), soy.data(), soz.data(), sow.data()});
            int differ = 0, hits = 0, cuts = 0;
            for (size_t i = 0; i < n; ++i) {
                if (!(alone[i] == all[i]) && !(std::isinf(alone[i]) && std::isinf(all[i]))) ++differ;
                if (cutAlone[i] != cutAll[i]) ++differ;
                hits += std::isfinite(all[i]);
                cuts += cutAll[i];
            }
            INFO(toString(m) << " on " << simdTargetName(target) << ": " << hits << " hits, " << cuts << " cuts, "
                             << differ << " differ; iterations " << itAll << " against " << itAlone);
            CHECK(hits > 300);
            CHECK(cuts > 10);
            CHECK(differ == 0);
            CHECK(itAll == itAlone);
        }
    forceSimdTarget(0);
}

TEST_CASE("cone chains: a cone's end does not depend on the other cones in the call", "[march][simd]") {
    // Cones of 4x4 pixel blocks over the whole image, chained all at once and one at a time.
    Scene s = fig5(64, 48);
    Camera cam = makeCamera(s.camera, 64, 48);
    MarchSetup setup = makeMarchSetup(s);
    PacketMarch pm = packetMarchOf(s, cam);
    pm.skipEmpty = true;
    BlockCones cones = blockCones(cam, setup, 4);
    auto& [ax, ay, az, aw, spread, c0, c1, corner] = cones;
    const size_t n = ax.size();
    REQUIRE(n > 40);
    std::vector<float> all(n), one(1);
    const uint64_t itAll = coneStart(pm, ConeBatch{n, ax.data(), ay.data(), az.data(), aw.data(), spread.data(), c0.data(),
                                     c1.data(), all.data()});
    uint64_t itOne = 0;
    int differ = 0, advanced = 0;
    for (size_t i = 0; i < n; ++i) {
        itOne += coneStart(pm, ConeBatch{1, &ax[i], &ay[i], &az[i], &aw[i], &spread[i], &c0[i], &c1[i], one.data()});
        differ += !(one[0] == all[i]);
        advanced += all[i] > c0[i];
    }
    CHECK(advanced > int(n) / 2);
    CHECK(differ == 0);
    CHECK(itOne == itAll);
}

TEST_CASE("cone chains: no ray of a block meets the set before the chain's end", "[march][simd]") {
    // What the depth pass relies on: every ray of a block is empty on [t0, tOut), so its own march
    // may start at tOut. Checked directly, by membership in double at many points of the block's
    // corner rays and the axis, for single rays and 4x4 blocks of the figure-5 set. Balls not
    // shrunk by the cone's width fail it (the 4x4 blocks' corner rays meet the set).
    for (int block : {1, 4}) {
        Scene s = fig5(160, 120);
        Camera cam = makeCamera(s.camera, 160, 120);
        MarchSetup setup = makeMarchSetup(s);
        PacketMarch pm = packetMarchOf(s, cam);
        pm.skipEmpty = true;
        const BlockCones cones = blockCones(cam, setup, block);
        const auto& [ax, ay, az, aw, spread, c0, c1, corner] = cones;
        std::vector<std::array<Vec4, 5>> rays;  // each block's four corner rays and its axis
        for (size_t i = 0; i < cones.size(); ++i) {
            const auto [bx, by] = corner[i];
            const int e = block - 1;
            rays.push_back({cam.ray(bx, by), cam.ray(bx + e, by), cam.ray(bx, by + e), cam.ray(bx + e, by + e),
                            Vec4(ax[i], ay[i], az[i], aw[i])});
        }
        const size_t n = ax.size();
        REQUIRE(n > 500 / (block * block));
        std::vector<float> out(n);
        coneStart(pm, ConeBatch{n, ax.data(), ay.data(), az.data(), aw.data(), spread.data(), c0.data(), c1.data(), out.data()});
        int advanced = 0, inside = 0;
        double covered = 0, span = 0;
        std::string firstInside;
        for (size_t i = 0; i < n; ++i) {
            advanced += out[i] > c0[i];
            covered += double(out[i]) - c0[i];
            span += double(c1[i]) - c0[i];
            constexpr int STEPS = 400;
            for (int k = 0; k < STEPS && !inside; ++k) {
                const double t = c0[i] + (double(out[i]) - c0[i]) * k / STEPS;
                for (const Vec4& d : rays[i])
                    if (insideSet(s.fractal, cam.eye + t * d)) {
                        std::ostringstream m;
                        m << "cone " << i << ": inside at t = " << t << " of [" << c0[i] << ", " << out[i] << ")";
                        firstInside = m.str();
                        ++inside;
                        break;
                    }
            }
        }
        INFO(block << "x" << block << ": " << n << " cones, " << advanced << " advanced, " << covered / span
                   << " of their intervals covered; " << firstInside);
        CHECK(advanced > int(n) / 2);
        CHECK(covered > 0.3 * span);
        CHECK(inside == 0);
    }
}

TEST_CASE("cone chains end before the ball of mu = 0, ray by ray", "[march][simd]") {
    // For mu = 0 the n-iteration set is the ball |q| <= bailout^(2^-n), so where each ray enters
    // it is known exactly. Near the surface the certificate is nearly tight (0.79 of the distance
    // at 0.001, 0.2-0.3 further out), so balls 1.3 times too large fail this. Removing the relaxed
    // steps' back-check does not: a 1.5x step past a ball of under 0.8 of the distance cannot
    // cross a convex set, and no scene here has slivers thin enough.
    Scene s;
    s.fractal.mu = {0, 0, 0, 0};
    s.image = {200, 150};
    Camera cam = makeCamera(s.camera, 200, 150);
    MarchSetup setup = makeMarchSetup(s);
    PacketMarch pm = packetMarchOf(s, cam);
    pm.skipEmpty = true;
    const double R = std::pow(s.fractal.bailout, std::ldexp(1.0, -s.fractal.maxIterations));
    std::vector<float> ax, ay, az, aw, spread, c0, c1;
    std::vector<double> entry;  // where the ray meets the ball (+inf: never)
    for (int y = 0; y < 150; ++y)
        for (int x = 0; x < 200; ++x) {
            const Vec4 d = cam.ray(x, y);
            double a = 0, b = 0;
            if (!rayInterval(setup, cam.eye, d, a, b)) continue;
            const Vec4 f(float(d.x), float(d.y), float(d.z), float(d.w));
            ax.push_back(f.x), ay.push_back(f.y), az.push_back(f.z), aw.push_back(f.w);
            spread.push_back(0), c0.push_back(float(a)), c1.push_back(float(b));
            const double half = glm::dot(cam.eye, f) / glm::dot(f, f);  // |eye + t f|^2 = R^2
            const double disc = half * half - (glm::dot(cam.eye, cam.eye) - R * R) / glm::dot(f, f);
            entry.push_back(disc >= 0 ? -half - std::sqrt(disc) : INFINITY);
        }
    const size_t n = ax.size();
    REQUIRE(n > 10000);
    std::vector<float> out(n);
    coneStart(pm, ConeBatch{n, ax.data(), ay.data(), az.data(), aw.data(), spread.data(), c0.data(), c1.data(), out.data()});
    int hitting = 0, close = 0, past = 0;
    for (size_t i = 0; i < n; ++i) {
        if (std::isfinite(entry[i])) {
            ++hitting;
            close += out[i] > entry[i] - 0.05;
        }
        past += double(out[i]) > std::min(entry[i], double(c1[i])) * (1 + 1e-6);
    }
    INFO(n << " rays, " << hitting << " meet the ball, " << close << " chains end within 0.05 of it");
    CHECK(hitting > 3000);
    CHECK(close > hitting / 2);
    CHECK(past == 0);
}
