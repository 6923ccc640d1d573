// The refinement's samples start from the depth pass's cones and from cones around each quadrant
// of a pixel's later samples (render/refiner.cpp, render/depth_pass.h: DepthCones): skips of
// empty space that must change no bit of the image.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fractal/queries.h"
#include "render/camera.h"
#include "render/cone_simd.h"
#include "render/depth_pass.h"
#include "render/march.h"
#include "render/renderer.h"

using namespace j4d;

namespace {

/// Sets with thin parts, at the defaults' 16 adaptive samples a pixel: figure 5's, and mu =
/// -0.75 + 0.11i at 14 iterations, a stack of slivers a pixel or two thick at this size.
std::vector<Scene> thinScenes(int w, int h) {
    Scene a;
    a.fractal.mu = {-0.803762, -0.40615, 0, 0};
    a.image = {w, h};
    Scene b = a;
    b.fractal.mu = {-0.75, 0.11, 0, 0};
    b.fractal.maxIterations = 14;
    return {a, b};
}

}  // namespace

TEST_CASE("refinement cones: the depth pass's and the quadrants' change no bit, and save iterations",
          "[render][aa][cones]") {
    // Against the refinement's march without them (RenderOptions::refineCones false): every
    // pixel's colour, coverage and depth the same bit for bit. A start past what the cones prove
    // (a depth cone used for samples outside it, a quadrant cone too narrow for its samples)
    // skips the thin parts some samples meet, and changes pixels here.
    int scene = 0;
    for (Scene s : thinScenes(160, 120)) {
        for (Filter f : {Filter::Gaussian, Filter::Box}) {
            s.image.filter = f;
            RenderOptions with, without;
            with.threads = without.threads = 2;
            without.refineCones = false;
            RenderStats sw, so;
            const Image a = render(s, with, &sw), b = render(s, without, &so);
            int rgba = 0, depth = 0;
            for (size_t i = 0; i < a.rgba.size(); ++i) rgba += !(a.rgba[i] == b.rgba[i]);
            for (size_t i = 0; i < a.depth.size(); ++i)
                depth += !(a.depth[i] == b.depth[i]) && !(std::isinf(a.depth[i]) && std::isinf(b.depth[i]));
            INFO("scene " << scene << (f == Filter::Box ? " box" : " gaussian") << ": " << sw.refined
                          << " pixels refined, iterations " << so.iterations << " -> " << sw.iterations);
            CHECK(sw.refined > 300);
            CHECK(rgba == 0);
            CHECK(depth == 0);
            CHECK(sw.samples == so.samples);
            CHECK(sw.iterations < so.iterations);
        }
        ++scene;
    }
}

TEST_CASE("refinement cones: no ray inside a depth block's cone meets the set on its certified stretch",
          "[render][cones]") {
    // What the refinement takes from the depth pass (DepthCones): every ray from the eye that
    // leans out of block k's axis by at most wide[k] is empty on [lo[k], out[k]]. Checked by
    // membership in double at many points of rays through random points of each block (each
    // kept only if it leans out no more than the block's centre rays did).
    int scene = 0;
    for (const Scene& s : thinScenes(120, 90)) {
        const Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
        Image img;
        std::vector<uint8_t> cut;
        DepthCones cones;
        traceDepth(img, cut, s, cam, RenderOptions{}, &cones);
        REQUIRE(cones.cols == (cam.width + 3) / 4);
        REQUIRE(cones.wide.size() == size_t(cones.cols) * size_t((cam.height + 3) / 4));
        std::mt19937_64 rng(7 + scene);
        std::uniform_real_distribution<double> u(-0.5, 3.5);
        int blocks = 0, rays = 0, inside = 0;
        double covered = 0;
        std::string first;
        for (int by = 0; by < cam.height; by += 4)
            for (int bx = 0; bx < cam.width; bx += 4) {
                const size_t k = cones.block(bx, by);
                if (!(cones.wide[k] >= 0)) continue;
                ++blocks;
                covered += std::max(0.0, double(cones.out[k]) - cones.lo[k]);
                const Vec4 axis = cones.axis(cam, bx, by);
                for (int r = 0; r < 6; ++r) {
                    const Vec4 d = glm::normalize(cam.toWorld(cam.screen(bx + u(rng), by + u(rng))));
                    if (!(coneLean2(d, axis) <= cones.wide[k])) continue;
                    ++rays;
                    constexpr int STEPS = 120;
                    for (int j = 0; j <= STEPS && !inside; ++j) {
                        const double t = cones.lo[k] + (double(cones.out[k]) - cones.lo[k]) * j / STEPS;
                        if (!insideSet(s.fractal, cam.eye + t * d)) continue;
                        std::ostringstream m;
                        m << "block (" << bx << ", " << by << "): inside at t = " << t << " of [" << cones.lo[k]
                          << ", " << cones.out[k] << "]";
                        first = m.str();
                        ++inside;
                    }
                }
            }
        // The blocks' cones, once more from the pixels' rays one at a time (as the refiner finds
        // them by pixel): the same widest lean and stretch, and the same chain's end.
        const MarchSetup setup = makeMarchSetup(s);
        std::vector<float> ax, ay, az, aw, spread, c0, c1, end;
        std::vector<size_t> of;
        int mismatched = 0;
        for (int by = 0; by < cam.height; by += 4)
            for (int bx = 0; bx < cam.width; bx += 4) {
                const Vec4 axis = cones.axis(cam, bx, by);
                double widest = 0, lo = INFINITY, hi = 0;
                for (int y = by; y < std::min(by + 4, cam.height); ++y)
                    for (int x = bx; x < std::min(bx + 4, cam.width); ++x) {
                        double a = 0, b = 0;
                        if (!rayInterval(setup, cam.eye, cam.ray(x, y), a, b)) continue;
                        widest = std::max(widest, coneLean2(cam.ray(x, y), axis));
                        lo = std::min(lo, a), hi = std::max(hi, b);
                    }
                const size_t k = cones.block(bx, by);
                if (!(hi > lo)) {
                    mismatched += cones.wide[k] >= 0;
                    continue;
                }
                mismatched += !(cones.wide[k] == widest) + !(cones.lo[k] == float(lo));
                ax.push_back(float(axis.x)), ay.push_back(float(axis.y)), az.push_back(float(axis.z));
                aw.push_back(float(axis.w)), spread.push_back(coneSpread(widest));
                c0.push_back(float(lo)), c1.push_back(float(hi)), of.push_back(k);
            }
        end.resize(of.size());
        coneStart(makePacketMarch(s, cam), ConeBatch{of.size(), ax.data(), ay.data(), az.data(), aw.data(),
                                                     spread.data(), c0.data(), c1.data(), end.data()});
        for (size_t i = 0; i < of.size(); ++i) mismatched += !(cones.out[of[i]] == end[i]);
        INFO("scene " << scene << ": " << blocks << " cones, " << rays << " rays inside them; " << first);
        CHECK(mismatched == 0);
        CHECK(blocks > 100);
        CHECK(rays > 2 * blocks);
        CHECK(covered > 0.1 * blocks);  // the chains do advance
        CHECK(inside == 0);
        ++scene;
    }
}

TEST_CASE("refinement cones: a depth block's cone starts a pixel's samples only if it holds them all",
          "[render][cones]") {
    // DepthCones::start, as the refiner asks it for a refined pixel's samples: the block's out
    // where all of them lean out of its axis by no more than its centre rays did (the stretch
    // the test above checks), nothing once one ray leans out further, or once a stretch begins
    // before the cone's.
    const Scene s = thinScenes(120, 90)[1];
    const Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
    Image img;
    std::vector<uint8_t> cut;
    DepthCones cones;
    traceDepth(img, cut, s, cam, RenderOptions{}, &cones);
    int held = 0, refused = 0, wrong = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const size_t k = cones.block(x, y);
            if (!(cones.wide[k] >= 0) || !(cones.out[k] > cones.lo[k])) continue;
            // Rays through the pixel's centre and through points a third of a pixel off it.
            Vec4 d[5];
            const double off[5][2] = {{0, 0}, {-0.33, -0.33}, {0.33, -0.33}, {-0.33, 0.33}, {0.33, 0.33}};
            bool all = true;
            for (int i = 0; i < 5; ++i) {
                d[i] = glm::normalize(cam.toWorld(cam.screen(x + off[i][0], y + off[i][1])));
                all = all && coneLean2(d[i], cones.axis(cam, x, y)) <= cones.wide[k];
            }
            const double lo = cones.lo[k];
            const float at = cones.start(cam, x, y, d, 5, lo);
            if (all) {
                ++held;
                wrong += !(at == cones.out[k]);
                wrong += !(cones.start(cam, x, y, d, 5, std::nextafter(lo, -1.0)) == 0.0f);  // begins before
            } else {
                ++refused;
                wrong += !(at == 0.0f);
            }
            // One ray two pixels off the block's far side is outside the cone.
            d[4] = glm::normalize(cam.toWorld(cam.screen(x - x % 4 + 5.5, y - y % 4 + 5.5)));
            wrong += !(cones.start(cam, x, y, d, 5, lo) == 0.0f);
        }
    INFO(held << " pixels' rays in their block's cone, " << refused << " not");
    CHECK(held > 1000);
    CHECK(refused > 100);
    CHECK(wrong == 0);
}
