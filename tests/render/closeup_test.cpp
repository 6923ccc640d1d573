// Close-ups: secondary rays (shadow rays, AO taps, normals) that hold at any distance from the
// surface, and frames of a flight toward the surface that do not shimmer.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/image.h"
#include "fractal/queries.h"
#include "render/camera.h"
#include "render/precision.h"
#include "render/renderer.h"
#include "render/shading.h"
#include "render/simd_target.h"
#include "scene/scene.h"
#include "timeline/yaml_writer.h"
#include "flicker.h"
#include "util.h"

using namespace j4d;
using j4d::test::flickerShare;
using j4d::test::luma;

namespace {

/// Where the ray from (0, 0, 3, 0) toward the origin first enters the set: a scan of 1e-3 steps
/// and 60 bisections, in double (the depth contract's membership).
double firstCrossingZ(const FractalParams& f) {
    double z = 3;
    while (z > 0 && !insideSet(f, {0, 0, z, 0})) z -= 1e-3;
    double out = z + 1e-3, in = z;
    for (int k = 0; k < 60; ++k) {
        const double m = 0.5 * (out + in);
        (insideSet(f, {0, 0, m, 0}) ? in : out) = m;
    }
    return out;
}

/// The flight: along the centre ray of mu = (-0.125, 0.744, 0, 0), default look,
/// 320x180, the camera `distance` units above the surface it looks at.
Scene flightFrame(double distance) {
    Scene s;
    s.fractal.mu = {-0.125, 0.744, 0, 0};
    s.image.width = 320, s.image.height = 180;
    static const double surface = firstCrossingZ(s.fractal);
    s.camera.position = {0, 0, surface + distance, 0};
    return s;
}

/// Mean absolute second difference of 8-bit luma (no dither) along rows and columns: about 0 on
/// a smooth shading ramp, large where neighbouring pixels disagree (float noise, stripes).
double roughness(const Image& img) {
    const auto px = toSrgb8(img, false);
    const int w = img.width, h = img.height;
    double sum = 0;
    size_t count = 0;
    auto at = [&](int x, int y) { return luma(px, size_t(y) * size_t(w) + size_t(x)); };
    for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
            sum += std::abs(at(x - 1, y) + at(x + 1, y) - 2 * at(x, y)) + std::abs(at(x, y - 1) + at(x, y + 1) - 2 * at(x, y));
            count += 2;
        }
    return sum / double(count);
}

}  // namespace

TEST_CASE("close-up: shadows and AO leave the mu = 0 ball alone from 0.001 units", "[closeup][shadows][ao]") {
    // The ball |p| <= 4^(2^-12) (mu = 0, n = 12) seen from 0.001 units above it: lit by the key
    // light (n . L = 0.58), convex, so no shadow ray is blocked and no AO tap is occluded.
    Scene s;
    s.fractal.mu = {0, 0, 0, 0};
    s.fractal.maxIterations = 12;
    s.camera.position = {0, 0, std::pow(4.0, std::pow(2.0, -12)) + 1e-3, 0};
    s.image.width = 320, s.image.height = 180;
    s.shading.shadows = Shadows::None;
    s.shading.ao = 0;
    const Image plain = render(s);
    const auto base = toSrgb8(plain);
    for (Shadows mode : {Shadows::None, Shadows::Hard, Shadows::Soft})
        for (double ao : {0.0, 0.8}) {
            s.shading.shadows = mode;
            s.shading.ao = ao;
            const Image img = render(s);
            const auto px = toSrgb8(img);
            size_t hits = 0, darker = 0;
            for (size_t i = 0; i < img.depth.size(); ++i) {
                if (!std::isfinite(img.depth[i])) continue;
                ++hits;
                darker += luma(base, i) - luma(px, i) > 1;
            }
            INFO("shadows " << int(mode) << ", ao " << ao << ": " << darker << " of " << hits
                            << " pixels darker by more than 1/255");
            CHECK(hits == img.depth.size());
            CHECK(darker == 0);
        }
}

TEST_CASE("close-up: a flight toward the surface does not shimmer", "[closeup][shadows]") {
    // Two stretches of the flight, 2 units to 0.008 units in 120 frames (4.5% closer
    // each), where every frame nearer than 0.03 used to fill with rings and speckles: no more
    // than 0.1% of the pixels flip the sign of their frame-to-frame change three times over 5
    // consecutive frames (changes above 6/255). Before: 5.9% and 2.3% at worst. The far frames
    // (0-37) flicker in the picture itself, stacked sheets moving half their spacing a frame (a
    // supersampled reference flickers as much): docs/flight-flicker.md.
    const int frames = 120;
    for (int from : {88, 111}) {  // frames 88 .. 96: 0.035 .. 0.024 units; 111 .. 119: 0.0117 .. 0.008
        std::vector<std::vector<unsigned char>> shots;
        for (int k = from; k < from + 9; ++k) {
            const double distance = 2.0 * std::pow(0.008 / 2.0, double(k) / (frames - 1));
            shots.push_back(toSrgb8(render(flightFrame(distance))));
        }
        double worst = 0;
        for (size_t first = 0; first + 5 <= shots.size(); ++first) worst = std::max(worst, flickerShare(shots, first));
        INFO("frames " << from << " to " << from + 8 << ": worst share of flickering pixels over 5 frames " << worst);
        CHECK(worst <= 0.001);
    }
}

TEST_CASE("close-up: the whole flight, 2 to 0.008 units in 180 frames, holds still", "[closeup][flight]") {
    // The flicker bound over every 5-frame window of the flight, at 3% closer a frame:
    // the pace at which its far frames' stacked sheets move under half their spacing a frame
    // (docs/flight-flicker.md; at 4.5% a frame a supersampled reference flickers as much as we
    // do). This also holds the close frames' rings and speckles (2-6% of the pixels) out.
    const int frames = 180;
    std::vector<std::vector<unsigned char>> shots;
    for (int k = 0; k < frames; ++k)
        shots.push_back(toSrgb8(render(flightFrame(2.0 * std::pow(0.008 / 2.0, double(k) / (frames - 1))))));
    double worst = 0;
    size_t worstAt = 0, over = 0;
    for (size_t first = 0; first + 5 <= shots.size(); ++first) {
        const double share = flickerShare(shots, first);
        over += share > 0.001;
        if (share > worst) worst = share, worstAt = first;
    }
    INFO("worst window: frames " << worstAt << " to " << worstAt + 4 << ", " << worst * 100 << "% of the pixels; "
                                 << over << " windows over 0.1%");
    CHECK(over == 0);
}

TEST_CASE("close-up: a 720-degree shutter stills the flight's far frames at 4.5% closer a frame", "[closeup][flight][blur]") {
    // At 120 frames the far frames' stacked sheets move half their spacing a frame and flicker in
    // the picture itself (docs/flight-flicker.md); a one-frame shutter keeps 2/pi of that swing,
    // one two frame intervals wide (camera.shutter: 2) has a zero there.
    const int frames = 120;
    auto distanceAt = [&](double k) { return 2.0 * std::pow(0.008 / 2.0, k / (frames - 1)); };
    auto worstOver = [&](double shutter) {
        std::vector<std::vector<unsigned char>> shots;
        for (int k = 9; k < 18; ++k) {  // frames 9 .. 17 hold the sharp flight's worst windows
            Scene s = flightFrame(distanceAt(k));
            s.camera.shutter = shutter;
            const double z = s.camera.position.z - distanceAt(k);
            RenderOptions opt;
            opt.sceneAt = [&, s, k, z](double dt) {
                Scene at = s;
                at.camera.position.z = z + distanceAt(k + dt);
                return at;
            };
            shots.push_back(toSrgb8(render(s, opt)));
        }
        double worst = 0;
        for (size_t first = 0; first + 5 <= shots.size(); ++first) worst = std::max(worst, flickerShare(shots, first));
        return worst;
    };
    const double sharp = worstOver(0), still = worstOver(2);
    INFO("worst share of flickering pixels over 5 of frames 9-17: sharp " << sharp * 100 << "%, shutter 2 " << still * 100 << "%");
    CHECK(sharp > 0.002);
    CHECK(still <= 0.001);
}

TEST_CASE("close-up: a footprint of 7e-8 units shades smoothly", "[closeup][precision]") {
    // A point of the default scene's surface (the hit of pixel (250, 150) of its 640x360 view),
    // seen from 0.0003 units back toward that view's eye through a 1.25-degree lens at 160x90:
    // a pixel spans 7e-8 units, about the float spacing of coordinates near 0.7. The surface
    // is smooth at this scale, so neighbouring pixels shade alike; float normals and hits
    // filled the frame with noise and diagonal bands.
    Scene s;
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    const Vec4 target(-0.32376622012555584, 0.13742594954969636, 0.6961544141599263, 0);
    s.camera.target = target;
    s.camera.position = target + 3e-4 * glm::normalize(Vec4(0, 0, 3, 0) - target);
    s.camera.fov = 1.25;
    s.image.width = 160, s.image.height = 90;
    const double footprint = 3e-4 * 2 * std::tan(1.25 / 2 * M_PI / 180) / 90;
    REQUIRE(footprint < 1e-7);
    for (bool lit : {false, true}) {
        if (!lit) s.shading.shadows = Shadows::None, s.shading.ao = 0;
        else s.shading.shadows = Shadows::Soft, s.shading.ao = 0.8;
        const Image img = render(s);
        size_t hits = 0;
        for (float t : img.depth) hits += std::isfinite(t);
        const double r = roughness(img);
        INFO((lit ? "shadows and AO" : "no shadows, no AO") << ": roughness " << r << " (8-bit luma), " << hits << " hits");
        CHECK(hits == img.depth.size());
        CHECK(r < 0.5);
    }
}

TEST_CASE("close-up: hits lie within a quarter of their footprint, hybrid still poststep's", "[closeup][precision]") {
    // The close-up above (footprint 7e-8, where a z-step of 1000 and 10 post steps bracket a hit
    // to 4.4e-6 along its ray): every hit has the surface within a quarter of its footprint,
    // outside before and inside after (membership in double, the depth contract's), and hybrid's
    // depth buffer is poststep's bit for bit.
    Scene s;
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    const Vec4 target(-0.32376622012555584, 0.13742594954969636, 0.6961544141599263, 0);
    s.camera.target = target;
    s.camera.position = target + 3e-4 * glm::normalize(Vec4(0, 0, 3, 0) - target);
    s.camera.fov = 1.25;
    s.image.width = 48, s.image.height = 27;
    s.march.method = Method::Hybrid;
    const Image hybrid = renderDepth(s);
    s.march.method = Method::PostStep;
    const Image poststep = renderDepth(s);
    const Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
    size_t hits = 0, bracketed = 0, same = 0;
    for (int y = 0; y < s.image.height; ++y)
        for (int x = 0; x < s.image.width; ++x) {
            const size_t i = hybrid.index(x, y);
            same += std::memcmp(&hybrid.depth[i], &poststep.depth[i], sizeof(float)) == 0;
            const double t = hybrid.depth[i];
            if (!std::isfinite(t)) continue;
            ++hits;
            const double quarter = 0.25 * t * 2 * cam.tanHalfFov / s.image.height;
            const Vec4 d = cam.ray(x, y);
            bracketed += !insideSet(s.fractal, cam.eye + (t - quarter) * d) && insideSet(s.fractal, cam.eye + (t + quarter) * d);
        }
    INFO(hits << " hits, " << bracketed << " with the surface within a quarter footprint, " << same
              << " of " << hybrid.depth.size() << " depths the same in hybrid and poststep");
    CHECK(hits == hybrid.depth.size());
    CHECK(bracketed == hits);
    CHECK(same == hybrid.depth.size());
    // `render --pixel` reports the depth the frame has.
    test::TempDir dir("closeup");
    {
        std::ofstream(dir / "c.yaml") << sceneToYaml(s);
    }
    const test::RunResult r = test::runJulia("render " + dir / "c.yaml" + " --pixel 24,13 -o " + dir / "x.png");
    INFO(r.output);
    REQUIRE(r.status == 0);
    const size_t at = r.output.find("depth: ");
    REQUIRE(at != std::string::npos);
    CHECK(float(std::stod(r.output.substr(at + 7))) == poststep.depth[poststep.index(24, 13)]);
    // The refinement is the ray's own: the same frame, shaded, on every instruction set and
    // thread count.
    s.march.method = Method::Hybrid;
    RenderOptions one;
    one.threads = 1;
    const Image reference = render(s, one);
    for (int64_t isa : simdTargets()) {
        forceSimdTarget(isa);
        const Image img = render(s);
        forceSimdTarget(0);
        INFO("target " << simdTargetName(isa));
        CHECK(img.rgba == reference.rgba);
        CHECK(std::memcmp(img.depth.data(), reference.depth.data(), img.depth.size() * sizeof(float)) == 0);
    }
}

TEST_CASE("close-up: the double gradient normals in lanes are the scalar ones bit for bit, on every target",
          "[closeup][normals][precision][simd]") {
    // Samples 0.001 to 0.02 units along the rays of a 1280x720 close-up (double taps) mixed with
    // samples 1 to 2 units along (float taps), some not asked for: each asked-for close-up normal
    // must be gradientNormalDouble's, one sample at a time, and the iterations its sum.
    Scene s = flightFrame(0.02);
    const Camera cam = makeCamera(s.camera, 1280, 720);
    const Algebra algebras[] = {Algebra::Quaternion, Algebra::Hypercomplex, Algebra::CQuat, Algebra::Commutative};
    std::vector<ShadeInput> samples;
    std::vector<uint8_t> need;
    uint32_t seed = 12345;
    auto next = [&] { return (seed = seed * 1664525u + 1013904223u) >> 8; };
    for (int k = 0; k < 301; ++k) {
        ShadeInput in;
        in.dir = cam.ray(int(next() % 1280), int(next() % 720));
        const double u = double(next() % 4096) / 4096;
        in.t = k % 5 == 4 ? 1 + u : 0.001 + 0.019 * u;
        in.point = cam.eye + in.t * in.dir;
        in.normal = Vec4(7);
        samples.push_back(in);
        need.push_back(k % 7 != 3);
    }
    std::vector<uint8_t> onlyCloseUps(need.size());
    size_t closeUps = 0;
    for (size_t i = 0; i < need.size(); ++i) {
        onlyCloseUps[i] = need[i] && doubleGradient(samples[i].t, samples[i].point, cam);
        closeUps += onlyCloseUps[i];
    }
    REQUIRE(closeUps > 200);
    REQUIRE(closeUps % 4 != 0);  // a partial packet at the end on every lane count
    const std::vector<int64_t> targets = simdTargets();
    for (Algebra a : algebras) {
        FractalParams f = s.fractal;
        f.algebra = a;
        std::vector<ShadeInput> want = samples;
        uint64_t wantIters = 0;
        for (size_t i = 0; i < want.size(); ++i)
            if (onlyCloseUps[i]) gradientNormalDouble(f, cam, want[i], wantIters);
        for (int64_t t : targets) {
            forceSimdTarget(t);
            INFO("algebra " << int(a) << " on " << simdTargetName(t));
            std::vector<ShadeInput> got = samples;
            uint64_t iters = 0;
            gradientNormals(f, cam, got.data(), got.size(), need.data(), iters);
            size_t checked = 0;
            for (size_t i = 0; i < got.size(); ++i) {
                INFO("sample " << i);
                if (!need[i]) REQUIRE(got[i].normal == Vec4(7));
                if (!onlyCloseUps[i]) continue;
                REQUIRE(std::memcmp(&got[i].normal, &want[i].normal, sizeof(Vec4)) == 0);  // bits: -0 too
                ++checked;
            }
            CHECK(checked == closeUps);
            std::vector<ShadeInput> again = samples;
            uint64_t closeIters = 0;
            gradientNormals(f, cam, again.data(), again.size(), onlyCloseUps.data(), closeIters);
            CHECK(closeIters == wantIters);
        }
        forceSimdTarget(0);
    }
}
