// The set's fits through their SIMD lanes (fractal/fit_simd.h): every query and every fit value
// the same bits as the scalar path, on every instruction set this machine runs.

#include <catch2/catch.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>
#include <vector>
#include <fmt/format.h>

#include "core/parallel.h"
#include "fractal/fit_simd.h"
#include "fractal/light_fit.h"
#include "fractal/palette_fit.h"
#include "fractal/queries.h"
#include "render/simd_target.h"
#include "render/tiles.h"
#include "timeline/scene_doc.h"

using namespace j4d;

namespace {

Scene setCase(const char* algebra, double r, double i, int n) {
    return loadSceneText(fmt::format("fractal: {{algebra: {}, mu: [{}, {}, 0.1, 0], max_iterations: {}}}\n", algebra, r,
                                     i, n),
                         "test")
        .scene;
}

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool sameMap(const QuantileMap& a, const QuantileMap& b) {
    return a.identity == b.identity && std::memcmp(a.from.data(), b.from.data(), sizeof a.from) == 0 &&
           std::memcmp(a.to.data(), b.to.data(), sizeof a.to) == 0;
}

/// The sets: the default, deep folds, a third axis of mu, and the other algebras.
std::vector<Scene> sets() {
    return {setCase("quaternion", -0.2, 0.8, 8), setCase("quaternion", -1, 0.2, 20),
            setCase("hypercomplex", -0.2, 0.8, 8), setCase("cquat", -0.3, 0.6, 10),
            setCase("commutative", -0.2, 0.6, 6)};
}

/// Points a unit in the last place or so from the set's boundary: from each of the fit's first
/// entries, a bisection outward down to neighbouring doubles, then those two ends with each
/// coordinate nudged a unit either way. Their membership hangs on the orbit's last roundings,
/// so an operation done otherwise (another order, a fused multiply-add) flips some of them.
void pushEdgePoints(const FractalParams& f, PointRows& p) {
    for (const BoundarySample& b : boundaryPoints(f, false, 192, FitPath::Scalar)) {
        const Vec4 u = glm::normalize(b.point);
        double lo = 0, hi = 1e-9;
        while (insideSet(f, b.point + hi * u) && hi < 1) hi *= 2;
        if (!insideSet(f, b.point) || insideSet(f, b.point + hi * u)) continue;
        for (int k = 0; k < 200; ++k) {
            const double mid = 0.5 * (lo + hi);
            if (!(b.point + mid * u != b.point + lo * u && b.point + mid * u != b.point + hi * u)) break;
            (insideSet(f, b.point + mid * u) ? lo : hi) = mid;
        }
        for (const Vec4& e : {b.point + lo * u, b.point + hi * u}) {
            p.push(e);
            for (int c = 0; c < 4; ++c)
                for (double to : {-10.0, 10.0}) {
                    Vec4 n = e;
                    n[c] = std::nextafter(n[c], to);
                    p.push(n);
                }
        }
    }
}

}  // namespace

TEST_CASE("fit lanes: membership, distance and field the scalar queries' bits on every target", "[fit][simd]") {
    std::mt19937_64 rng(36);
    std::uniform_real_distribution<double> u(-1.6, 1.6);
    for (const Scene& s : sets()) {
        const FractalParams& f = s.fractal;
        PointRows p;
        for (int k = 0; k < 4099; ++k) p.push(Vec4(u(rng), u(rng), u(rng), u(rng)) * (k % 3 == 0 ? 0.5 : 1.0));
        pushEdgePoints(f, p);
        std::vector<uint8_t> in(p.size());
        std::vector<double> d(p.size()), v(p.size());
        int inside = 0, checked = 0;
        for (int64_t t : simdTargets()) {
            forceSimdTarget(t);
            INFO("algebra " << int(f.algebra) << " on " << simdTargetName(t));
            insideLanes(f, p, in.data());
            distanceLanes(f, p, d.data());
            uint64_t potentialIters = 0, scalarIters = 0;
            potentialLanes(f, p, v.data(), &potentialIters);
            for (size_t k = 0; k < p.size(); ++k) {
                const Vec4 q(p.x[k], p.y[k], p.z[k], p.w[k]);
                REQUIRE(bool(in[k]) == insideSet(f, q));
                REQUIRE(sameBits(d[k], distanceEstimate(f, q, DEForm::Level)));
                REQUIRE(sameBits(v[k], fieldPotential(f, q, &scalarIters)));
                inside += in[k];
                ++checked;
            }
            CHECK(potentialIters == scalarIters);  // the close-up normals' --stats (render/precision.h)
        }
        forceSimdTarget(0);
        CHECK(inside > 0);  // both sides of the boundary are in the batch
        CHECK(inside < checked);
    }
}

TEST_CASE("fit lanes: the palette and light fits the scalar path's bits on every target", "[fit][simd][palette]") {
    for (const Scene& s : sets()) {
        const FractalParams& f = s.fractal;
        ShadingParams hard = s.shading;
        hard.shadows = Shadows::Hard;
        const Coloring coloring = f.maxIterations == 20 ? Coloring::Potential : Coloring::OrbitTrap;
        const PaletteFit scalar = fitPalette(f, coloring, Vec4(0.1, 0, 0, 0), FitPath::Scalar);
        const std::vector<BoundarySample> points = boundaryPoints(f, true, 2048, FitPath::Scalar);
        const LightKept soft = measureLight(f, s.shading, FitPath::Scalar), sharp = measureLight(f, hard, FitPath::Scalar);
        REQUIRE(points.size() > 100);
        CHECK(soft.occlusion < 1);
        for (int64_t t : simdTargets()) {
            forceSimdTarget(t);
            INFO("algebra " << int(f.algebra) << " mu " << f.mu.x << " " << f.mu.y << " on " << simdTargetName(t));
            const PaletteFit lanes = fitPalette(f, coloring, Vec4(0.1, 0, 0, 0), FitPath::Lanes);
            CHECK(sameMap(lanes.surface, scalar.surface));
            CHECK(sameMap(lanes.interior, scalar.interior));
            const std::vector<BoundarySample> lp = boundaryPoints(f, true, 2048, FitPath::Lanes);
            REQUIRE(lp.size() == points.size());
            CHECK(std::memcmp(lp.data(), points.data(), points.size() * sizeof(BoundarySample)) == 0);
            const LightKept ls = measureLight(f, s.shading, FitPath::Lanes), lh = measureLight(f, hard, FitPath::Lanes);
            CHECK(sameBits(ls.key, soft.key));
            CHECK(sameBits(ls.occlusion, soft.occlusion));
            CHECK(sameBits(lh.key, sharp.key));
            CHECK(sameBits(lh.occlusion, sharp.occlusion));
        }
        forceSimdTarget(0);
    }
}

TEST_CASE("fit lanes: the fits' time, scalar and in lanes (measurement)", "[.measure][fit]") {
    // The default set and a morph's next one (the fill is measured for every set but the
    // default), best of 5, on the threads the process has.
    for (const Scene& s : std::vector<Scene>{setCase("quaternion", -0.2, 0.8, 8), setCase("quaternion", -0.21, 0.78, 8)}) {
        for (FitPath path : {FitPath::Scalar, FitPath::Lanes}) {
            double palette = 1e9, light = 1e9;
            for (int r = 0; r < 5; ++r) {
                const auto t0 = std::chrono::steady_clock::now();
                const PaletteFit fit = fitPalette(s.fractal, Coloring::OrbitTrap, Vec4(0), path);
                const auto t1 = std::chrono::steady_clock::now();
                const LightKept kept = measureLight(s.fractal, s.shading, path);
                const auto t2 = std::chrono::steady_clock::now();
                palette = std::min(palette, std::chrono::duration<double>(t1 - t0).count());
                light = std::min(light, std::chrono::duration<double>(t2 - t1).count());
                CHECK(kept.key > 0);
                CHECK(fit.surface.to[0] <= fit.surface.to[16]);
            }
            std::printf("mu (%g, %g) %s: palette fit %.2f ms, light fit %.2f ms\n", s.fractal.mu.x, s.fractal.mu.y,
                        path == FitPath::Scalar ? "scalar" : "lanes ", 1e3 * palette, 1e3 * light);
        }
    }
}

TEST_CASE("fit lanes: a render's thread count bounds the fits' threads but not their bits",
          "[fit][threads]") {
    // parallelRanges under onThreads(1) (render/tiles.h, as the renderer runs the light fill's
    // fit): every piece on the calling thread.
    const std::thread::id caller = std::this_thread::get_id();
    std::vector<std::thread::id> ran(256);
    onThreads(1, [&] {
        parallelRanges(0, ran.size(), 1, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                volatile double x = 0;
                for (int k = 0; k < 20000; ++k) x = x + 1;  // long enough that a free worker would steal
                ran[i] = std::this_thread::get_id();
            }
        });
    });
    CHECK(std::count(ran.begin(), ran.end(), caller) == long(ran.size()));
    // The fits on one thread and on all: the same bits.
    const Scene s = setCase("quaternion", -0.21, 0.78, 8);
    const LightKept all = measureLight(s.fractal, s.shading);
    const PaletteFit fitAll = fitPalette(s.fractal, Coloring::OrbitTrap, Vec4(0));
    LightKept one;
    PaletteFit fitOne;
    onThreads(1, [&] {
        one = measureLight(s.fractal, s.shading);
        fitOne = fitPalette(s.fractal, Coloring::OrbitTrap, Vec4(0));
    });
    CHECK(sameBits(one.key, all.key));
    CHECK(sameBits(one.occlusion, all.occlusion));
    CHECK(sameMap(fitOne.surface, fitAll.surface));
    CHECK(sameMap(fitOne.interior, fitAll.interior));
}

TEST_CASE("fit lanes: tiles that ask at once for a new set's palette fit share one fit", "[fit][threads]") {
    // The fit used to be computed outside the cache's lock, so two tiles arriving together each
    // computed it (fractal.detail: pixel did so on most frames of the flight).
    const Scene s = setCase("quaternion", -0.2137, 0.7731, 9);  // a set no other case fits
    std::vector<std::shared_ptr<const PaletteFit>> got(16);
    parallelRanges(0, got.size(), 1, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) got[i] = scenePaletteFit(s);
    });
    REQUIRE(got[0]);
    for (const auto& f : got) CHECK(f == got[0]);
}
