// Motion blur, depth of field and motion vectors (render/lens.h, render/blur.h), on the unit
// 3-sphere (mu = 0) where the answers are known, and on morphing sets.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "io/image_io.h"
#include "render/camera.h"
#include "render/lens.h"
#include "render/renderer.h"
#include "render/sampling.h"
#include "scene/params.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;
using j4d::test::runJulia;

namespace {

/// The unit ball at the origin, seen from z = 3, at 160x90.
Scene ball() {
    Scene s;
    s.fractal.mu = {0, 0, 0, 0};
    s.image.width = 160;
    s.image.height = 90;
    return s;
}

/// The camera slides along x by `speed` scene units a frame: the ball crosses the frame.
std::function<Scene(double)> sliding(const Scene& s, double speed) {
    return [s, speed](double dt) {
        Scene o = s;
        o.camera.position.x += speed * dt;
        o.camera.target.x += speed * dt;
        return o;
    };
}

/// PSNR of the display-encoded (gamma 2) colours, in dB.
template <class A, class B>
double psnr(const A& a, const B& b) {
    double se = 0;
    size_t n = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = std::sqrt(std::clamp(double(a[i]), 0.0, 1.0)) - std::sqrt(std::clamp(double(b[i]), 0.0, 1.0));
        se += d * d, ++n;
    }
    return 10 * std::log10(1.0 / std::max(se / double(n), 1e-20));
}

/// The spread (standard deviation, pixels) of an edge's line spread function: the derivative
/// of the coverage along rows [y0, y1) between columns [x0, x1) where it rises from 0 to 1.
double edgeSigma(const Image& img, int x0, int x1, int y0, int y1) {
    double sum = 0, m1 = 0, m2 = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x + 1 < x1; ++x) {
            const double d = img.pixel(x + 1, y)[3] - img.pixel(x, y)[3];
            const double c = x + 1.0;  // between the two centres
            sum += d, m1 += d * c, m2 += d * c * c;
        }
    const double mean = m1 / sum;
    return std::sqrt(std::max(0.0, m2 / sum - mean * mean));
}

template <class A, class B>
bool sameBits(const A& a, const B& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("motion blur: a ball crossing the frame with the shutter open is the mean of 64 sub-frame renders",
          "[blur][motion]") {
    Scene s = ball();
    s.camera.shutter = 1;
    const double speed = 0.25;  // some 19 px a frame at 160x90
    RenderOptions opt;
    opt.sceneAt = sliding(s, speed);
    RenderStats st;
    const Image blurred = render(s, opt, &st);
    std::vector<float> mean(blurred.rgba.size(), 0.0f);
    std::vector<double> acc(mean.size(), 0.0);
    for (int k = 0; k < 64; ++k) {
        Scene at = opt.sceneAt((k + 0.5) / 64 - 0.5);
        at.camera.shutter = 0;
        const Image sub = render(at);
        for (size_t i = 0; i < acc.size(); ++i) acc[i] += sub.rgba[i];
    }
    for (size_t i = 0; i < acc.size(); ++i) mean[i] = float(acc[i] / 64);
    Scene closed = s;
    closed.camera.shutter = 0;
    const Image sharp = render(closed);
    const double blurredDb = psnr(blurred.rgba, mean), sharpDb = psnr(sharp.rgba, mean);
    INFO("blurred " << blurredDb << " dB, closed shutter " << sharpDb << " dB against the mean");
    CHECK(blurredDb >= 35);
    CHECK(sharpDb < 30);  // the motion is large enough that a sharp frame is far from the mean
}

TEST_CASE("motion blur: a scene that does not move renders bit-identically with the shutter open or closed",
          "[blur][motion]") {
    // A timeline whose track holds its value: every sub-frame scene is the frame's scene.
    const Timeline tl = loadTimelineText(
        "fps: 30\nduration: 1\ncamera: {shutter: 1}\nimage: {width: 160, height: 90}\n"
        "tracks:\n  camera.fov: [{time: 0, value: 40}, {time: 1, value: 40}]\n",
        "still.yaml");
    RenderOptions opt;
    opt.sceneAt = [&](double dt) { return tl.frameScene(10 + dt); };
    Scene open = tl.frameScene(10), closed = open;
    closed.camera.shutter = 0;
    RenderStats a, b;
    const Image x = render(open, opt, &a), y = render(closed, {}, &b);
    CHECK(sameBits(x.rgba, y.rgba));
    CHECK(a.iterations == b.iterations);
    CHECK(a.samples == b.samples);
}

TEST_CASE("motion blur: a mu morph blurs only where the set moves", "[blur][motion]") {
    const Timeline tl = loadTimelineText(
        "fps: 30\nduration: 1\nfractal: {mu: [-0.7, -0.3, 0, 0]}\ncamera: {shutter: 1}\n"
        "image: {width: 160, height: 90}\n"
        "tracks:\n  fractal.mu: [{time: 0, value: [-0.7, -0.3, 0, 0], interp: linear},"
        " {time: 1, value: [-0.4, -0.6, 0, 0]}]\n",
        "morph.yaml");
    const int frame = 15;
    RenderOptions opt;
    opt.sceneAt = [&](double dt) { return tl.frameScene(frame + dt); };
    const Scene open = tl.frameScene(frame);
    Scene closed = open;
    closed.camera.shutter = 0;
    const Image blurred = render(open, opt), sharp = render(closed);
    // Where the set moves over the shutter: pixels whose closed-shutter colour changes between
    // some pair of 8 instants across it, and their neighbours.
    const int w = sharp.width, h = sharp.height;
    std::vector<Image> instants;
    for (int k = 0; k <= 8; ++k) {
        Scene at = tl.frameScene(frame - 0.5 + k / 8.0);
        at.camera.shutter = 0;
        instants.push_back(render(at));
    }
    std::vector<uint8_t> moving(size_t(w) * h, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (const Image& im : instants)
                if (std::memcmp(im.pixel(x, y), sharp.pixel(x, y), 4 * sizeof(float)) != 0)
                    for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1); ++v)
                        for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1); ++u)
                            moving[size_t(v) * w + u] = 1;
    int differ = 0, differStill = 0, still = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool d = std::memcmp(blurred.pixel(x, y), sharp.pixel(x, y), 4 * sizeof(float)) != 0;
            const bool m = moving[size_t(y) * w + x];
            differ += d, still += !m, differStill += d && !m;
        }
    INFO(differ << " pixels differ, " << differStill << " of them where the set stays; " << still << " stay");
    CHECK(differ > 500);       // the morph blurs
    CHECK(still > w * h / 4);  // much of the frame does not move
    CHECK(differStill == 0);   // and that renders as with the shutter closed
}

TEST_CASE("motion blur and depth of field: frames are bit-identical for any thread count", "[blur]") {
    Scene s = ball();
    s.fractal.mu = {-0.2, 0.7, 0, 0};
    s.camera.shutter = 0.5;
    s.camera.aperture = 0.08;
    s.camera.focusDistance = 2.5;
    s.camera.bokehBlades = 6;
    RenderOptions one, two;
    one.threads = 1, two.threads = 2;
    one.sceneAt = two.sceneAt = sliding(s, 0.2);
    RenderStats a, b;
    const Image x = render(s, one, &a), y = render(s, two, &b);
    CHECK(sameBits(x.rgba, y.rgba));
    CHECK(sameBits(x.depth, y.depth));
    CHECK(a.iterations == b.iterations);
    Scene closed = s;
    closed.camera.shutter = 0, closed.camera.aperture = 0;
    CHECK_FALSE(sameBits(x.rgba, render(closed).rgba));
}

TEST_CASE("motion blur: shards and reruns and a still of the frame give the same bits", "[blur][cli]") {
    test::TempDir dir("blur-shards");
    test::writeText(dir / "tl.yaml",
                    "fps: 30\nduration: 0.2\nfractal: {mu: [-0.2, 0.7, 0, 0]}\n"
                    "camera: {shutter: 0.5, aperture: 0.05, focus_pixel: [80, 45]}\n"
                    "image: {width: 96, height: 54}\n"
                    "tracks:\n  camera.rotate.xz: [{time: 0, value: 0, interp: linear}, {time: 0.2, value: 20}]\n");
    REQUIRE(runJulia("animate " + dir / "tl.yaml" + " -o " + dir / "all/f_%03d.png").status == 0);
    REQUIRE(runJulia("animate " + dir / "tl.yaml" + " -o " + dir / "s1/f_%03d.png --shard 1/2 --threads 1").status ==
            0);
    REQUIRE(runJulia("render " + dir / "tl.yaml" + " --frame 3 -o " + dir / "still.png --threads 2").status == 0);
    for (const char* f : {"f_001.png", "f_003.png", "f_005.png"}) {
        INFO(f);
        CHECK(test::readText(dir / (std::string("all/") + f)) == test::readText(dir / (std::string("s1/") + f)));
    }
    CHECK(test::readText(dir / "all/f_003.png") == test::readText(dir / "still.png"));
    CHECK(test::readText(dir / "all/f_003.png") != test::readText(dir / "all/f_004.png"));
    // --frame is a timeline's; a scene file has no frames.
    test::writeText(dir / "scene.yaml", "image: {width: 8, height: 8}\n");
    auto r = runJulia("render " + dir / "scene.yaml" + " --frame 1 -o " + dir / "x.png");
    CHECK(r.status == 2);
    CHECK(r.output.find("--frame") != std::string::npos);
}

TEST_CASE("depth of field: an edge out of focus spreads by the thin lens's circle of confusion", "[blur][lens]") {
    Scene s = ball();
    s.camera.position = {0, 0, 6, 0};
    s.image.width = 160, s.image.height = 160;
    s.image.samples = 64;
    const Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
    // The silhouette of the unit ball seen from distance 6: at asin(1/6) from forward, depth
    // sqrt(35) along the ray, so z = sqrt(35) cos(asin(1/6)) = 35/6 along forward; its left edge
    // near column 80 - tan(asin(1/6)) / tan(fov/2) * 80 on the centre row.
    const double z = 35.0 / 6.0;
    const int row = s.image.height / 2;
    const int edge = int(80 - (1 / std::sqrt(35.0)) / cam.tanHalfFov * 80);
    auto sigmaOf = [&](const Scene& sc) { return edgeSigma(render(sc), edge - 16, edge + 16, row - 6, row + 6); };
    const double sharp = sigmaOf(s);
    Scene near = s;
    near.camera.aperture = 0.2;
    near.camera.focusDistance = 3;  // in front of the ball: its edge blurs
    const double r = cocPixels(0.2, 3, z, cam.tanHalfFov, s.image.height);
    // A uniform disc of radius r spreads a straight edge's profile with deviation r / 2; the
    // pixel filter adds its own (sharp) in quadrature.
    const double blurred = sigmaOf(near);
    const double measured = std::sqrt(std::max(0.0, blurred * blurred - sharp * sharp)) * 2;
    INFO("circle of confusion " << r << " px, measured " << measured << " px; sharp edge sigma " << sharp);
    CHECK(sharp > 0.2);
    CHECK(r > 5);
    CHECK(measured == Approx(r).epsilon(0.10));
    Scene focused = near;
    focused.camera.focusDistance = z;  // on the edge: as sharp as a pinhole's
    const double inFocus = sigmaOf(focused);
    INFO("in focus: sigma " << inFocus);
    CHECK(inFocus <= sharp * 1.1);
    // focus_pixel: the ball's centre pixel has depth 5, nearer the edge's 35/6 than 3 is.
    Scene pixel = near;
    pixel.camera.focusPixel = {80, 80};
    CHECK(sigmaOf(pixel) < blurred * 0.5);
}

TEST_CASE("depth of field: a pixel over an even circle takes the centre image's mean over it", "[blur][lens]") {
    // The ball's lit face out of focus (circles of some 3-4 px): away from its silhouette (whose
    // growth brings samples) the shading is smooth, so the centre image over each pixel's circle
    // is on its surface and even, and the pixel is that image's mean over the circle: a ninth
    // each to the pixel itself and 8 points at 3/4 of the circle's radius, read bilinearly
    // (render/blur.cpp: evenDisc), not its centre.
    Scene s = ball();
    s.camera.aperture = 0.08;
    s.camera.focusDistance = 1.2;  // in front of the face (its front point at depth 2)
    const Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
    Image centre;
    RenderOptions opt;
    opt.onCentre = [&](const Image& c) { centre = c; };
    const Image img = render(s, opt);
    REQUIRE(centre.width == img.width);
    int checked = 0, moved = 0, far = 0, wrong = 0;
    std::string first;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const double t = centre.depth[centre.index(x, y)];
            if (!std::isfinite(t)) continue;
            const double z = t * glm::dot(cam.ray(x, y), cam.forward);
            const double coc = cocPixels(0.08, 1.2, z, cam.tanHalfFov, img.height);
            // Only pixels whose whole window of 2 coc + 6 px is on the ball (no silhouette growth).
            const int g = int(std::ceil(coc)) + 3;
            bool inside = coc >= 0.5 && x - g >= 0 && y - g >= 0 && x + g < img.width && y + g < img.height;
            for (int v = y - g; inside && v <= y + g; ++v)
                for (int u = x - g; inside && u <= x + g; ++u) inside = std::isfinite(centre.depth[centre.index(u, v)]);
            if (!inside) continue;
            ++far;
            const double r = 0.75 * coc, d = r * std::sqrt(0.5);
            const double ring[8][2] = {{r, 0}, {-r, 0}, {0, r}, {0, -r}, {d, d}, {-d, d}, {d, -d}, {-d, -d}};
            const float* own = centre.pixel(x, y);
            // Even: the ring (its nearest pixels and the 4 around each point) on the pixel's surface
            // (its depth within BLUR_DEPTH_FOOTPRINTS footprints a pixel of the circle) and its
            // nearest pixels within 0.1 of its colour in gamma 2 (the rule's is wider).
            const double jump = BLUR_DEPTH_FOOTPRINTS * t * 2.0 * cam.tanHalfFov / cam.height * std::max(1.0, coc);
            auto near = [&](int u, int v) { return std::abs(centre.depth[centre.index(u, v)] - t) <= 0.5 * jump; };
            bool even = true;
            double mean[3] = {own[0] / 9.0, own[1] / 9.0, own[2] / 9.0};
            for (const auto& o : ring) {
                const double fx = x + o[0], fy = y + o[1];
                const int u = int(std::lround(fx)), v = int(std::lround(fy));
                const int u0 = int(std::floor(fx)), v0 = int(std::floor(fy));
                even =
                    even && near(u, v) && near(u0, v0) && near(u0 + 1, v0) && near(u0, v0 + 1) && near(u0 + 1, v0 + 1);
                const double ax = fx - u0, ay = fy - v0;
                const float* c = centre.pixel(u, v);
                auto at = [&](int du, int dv, int ch) { return double(centre.pixel(u0 + du, v0 + dv)[ch]); };
                for (int ch = 0; ch < 3; ++ch) {
                    const double b = (1 - ay) * ((1 - ax) * at(0, 0, ch) + ax * at(1, 0, ch)) +
                                     ay * ((1 - ax) * at(0, 1, ch) + ax * at(1, 1, ch));
                    mean[ch] += b / 9.0;
                    even = even && std::abs(std::sqrt(std::clamp(c[ch], 0.0f, 1.0f)) -
                                            std::sqrt(std::clamp(own[ch], 0.0f, 1.0f))) <= 0.1f;
                }
            }
            if (!even) continue;
            ++checked;
            const float* got = img.pixel(x, y);
            bool same = true;
            for (int ch = 0; ch < 3; ++ch) same = same && std::abs(got[ch] - mean[ch]) <= 1e-5 * std::abs(mean[ch]) + 1e-7;
            if (!same && wrong++ == 0)
                first = std::to_string(x) + "," + std::to_string(y) + ": " + std::to_string(got[0]) + " against the mean " +
                        std::to_string(mean[0]) + ", its centre " + std::to_string(own[0]);
            moved += std::abs(mean[0] - own[0]) > 1e-4 * own[0];
        }
    INFO(far << " pixels away from the silhouette, " << checked << " over an even circle, " << moved
             << " whose mean differs from the centre; " << wrong << " not the mean, the first " << first);
    CHECK(wrong == 0);
    CHECK(checked > far / 2);
    CHECK(moved > checked / 2);
}

TEST_CASE("motion vectors: the EXR's Vector pass is the camera's motion in pixels", "[blur][passes]") {
    Scene s = ball();
    const double speed = 0.1;
    RenderOptions opt;
    opt.passes = true;
    opt.sceneAt = sliding(s, speed);
    Image img = render(s, opt);
    const auto& names = img.auxNames;
    auto channel = [&](const std::string& n) {
        return size_t(std::find(names.begin(), names.end(), n) - names.begin());
    };
    REQUIRE(channel("Vector.W") < names.size());
    REQUIRE(channel("Vector.X") + 3 == channel("Vector.W"));
    // The ball's front point (depth 2) moves left as the camera moves right: by speed / 2 in
    // screen units, (speed / 2) / tan(fov/2) * height / 2 pixels a frame, either way.
    const Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
    const double px = speed / 2 / cam.tanHalfFov * s.image.height / 2;
    const float* aux = img.auxPixel(80, 45);
    const size_t v = channel("Vector.X");
    CHECK(aux[v] == Approx(-px).epsilon(0.02));      // here minus the previous frame
    CHECK(aux[v + 2] == Approx(-px).epsilon(0.02));  // the next frame minus here
    CHECK(std::abs(aux[v + 1]) < 0.01);
    CHECK(std::abs(aux[v + 3]) < 0.01);
    CHECK(img.auxPixel(2, 2)[v] == 0.0f);  // a miss
    // And into the EXR, channels named as Blender's Vector pass.
    test::TempDir dir("vectors");
    writeImage(img, dir / "v.exr");
    const LoadedImage back = readImage(dir / "v.exr");
    CHECK(std::find(back.names.begin(), back.names.end(), "Vector.Z") != back.names.end());
    // Without a timeline (a still) there is no motion and no Vector pass.
    RenderOptions still;
    still.passes = true;
    CHECK(render(s, still).auxNames == passChannels());
}

TEST_CASE("lens: the slots' pattern", "[blur][lens]") {
    Scene s;
    s.camera.shutter = 0.5;
    s.camera.aperture = 1;
    // Centred, opening and closing shutters: the slot times fill their interval evenly.
    for (auto [pos, lo] : {std::pair{ShutterPosition::Centred, -0.25},
                           {ShutterPosition::Opening, 0.0},
                           {ShutterPosition::Closing, -0.5}}) {
        s.camera.shutterPosition = pos;
        const auto slots = blurSlots(s.camera, true, true);
        REQUIRE(slots.size() == size_t(BLUR_SLOTS));
        double mn = 1, mx = -1, mean = 0;
        for (const auto& sl : slots) mn = std::min(mn, sl.time), mx = std::max(mx, sl.time), mean += sl.time;
        CHECK(mn == Approx(lo + 0.5 / (2 * BLUR_SLOTS)));
        CHECK(mx == Approx(lo + 0.5 - 0.5 / (2 * BLUR_SLOTS)));
        CHECK(mean / BLUR_SLOTS == Approx(lo + 0.25));
    }
    // A pixel's 16 samples take 16 different slots, its first four one in each quarter of the shutter.
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 20; ++x) {
            std::vector<int> k;
            for (int i = 0; i < 16; ++i) k.push_back(blurSlot(x, y, i, 16));
            std::vector<int> q;
            for (int i = 0; i < 4; ++i) q.push_back(k[size_t(i)] * 4 / BLUR_SLOTS);
            std::sort(k.begin(), k.end());
            std::sort(q.begin(), q.end());
            CHECK(std::unique(k.begin(), k.end()) == k.end());
            CHECK(q == std::vector<int>{0, 1, 2, 3});
        }
    // A pixel's slots as the divisions give them (PixelBlurSlots takes shifts where S is a power of two).
    for (int S : {1, 2, 3, 4, 8, 12, 16, 32, 36, 64, 256})
        for (int y = 0; y < 130; y += 3)
            for (int x = 0; x < 130; x += 7) {
                const uint32_t h = hashMix(uint32_t(x) * 0x2c1b3c6du ^ uint32_t(y) * 0x297a2d39u ^ 0x9e3779b9u);
                const uint32_t off =
                    hashMix(uint32_t(x / 64) * 0x9e3779b1u ^ uint32_t(y / 64) * 0x85ebca77u ^ 0x27d4eb2fu) % 64u;
                const PixelBlurSlots px(x, y);
                for (int i = 0; i < S; ++i) {
                    const uint32_t q = uint32_t(std::max(1, S / 4));
                    constexpr uint32_t ORDER[4] = {0, 2, 1, 3};
                    const int j = S % 4 == 0
                                      ? int((ORDER[i % 4] + h) % 4u) * int(q) + int((uint32_t(i / 4) + (h >> 8)) % q)
                                      : int((uint32_t(i) + h) % uint32_t(S));
                    REQUIRE(px.slot(i, S) == int((uint64_t(j) * BLUR_SLOTS + off) / uint64_t(S)) % BLUR_SLOTS);
                }
            }
    // Lens points: inside the unit disc, or inside the hexagon for 6 blades.
    for (int i = 0; i < 200; ++i) {
        const double u = (i % 20 + 0.5) / 20, v = (i / 20 + 0.5) / 10;
        CHECK(glm::length(lensPoint(u, v, 0, 0)) <= 1 + 1e-12);
        const Vec2 p = lensPoint(u, v, 6, 30);
        CHECK(glm::length(p) <= 1 + 1e-12);
    }
}

TEST_CASE("motion blur and depth of field keys are validated", "[blur][cli]") {
    test::TempDir dir("blur-keys");
    auto fails = [&](const std::string& yaml, const std::string& key) {
        test::writeText(dir / "s.yaml", yaml);
        auto r = runJulia("render " + dir / "s.yaml" + " -o " + dir / "x.png");
        INFO(r.output);
        CHECK(r.status == 2);
        CHECK(r.output.find(key) != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(dir / "x.png"));
    };
    fails("camera: {shutter: 2.5}\n", "s.yaml:1:");
    fails("camera: {shutter: 2.5}\n", "camera.shutter");
    fails("camera: {aperture: -1}\n", "camera.aperture");
    fails("camera: {focus_distance: 0}\n", "camera.focus_distance");
    fails("camera: {bokeh_blades: 2}\n", "camera.bokeh_blades");
    fails("camera: {focus_pixel: [700, 10]}\n", "camera.focus_pixel");
    fails("camera: {shutter_position: middle}\n", "camera.shutter_position");
}

TEST_CASE("motion blur and depth of field: the adaptive frame is close to every pixel at all its samples",
          "[blur][adaptive]") {
    // The default set at 320x180: an orbit (the camera alone moves, so the even-path marks take
    // the centre image's mean along the paths) and a lens blurring its far half (the even-circle marks), each against the same
    // frame with image.adaptive off (every pixel all 16 samples through the blur slots).
    Scene s;
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    s.image.width = 320;
    s.image.height = 180;
    auto compare = [](const Scene& scene, const RenderOptions& opt, double minDb) {
        Scene all = scene;
        all.image.adaptive = Toggle::Off;
        RenderStats a, b;
        const Image adaptive = render(scene, opt, &a), full = render(all, opt, &b);
        const double db = psnr(adaptive.rgba, full.rgba);
        INFO(db << " dB; samples " << a.samples << " against " << b.samples);
        CHECK(db >= minDb);
        CHECK(a.samples * 3 < b.samples);  // and far fewer samples
    };
    SECTION("orbit, shutter 0.5") {
        Scene m = s;
        m.camera.shutter = 0.5;
        RenderOptions opt;
        opt.sceneAt = [m](double dt) {
            Scene o = m;
            o.camera.rotate.xz += 12 * dt;  // some 3-12 px a frame, as 3 degrees at 1280x720
            return o;
        };
        // 44.2 dB measured (gamma 2); 39.9 while a detail pixel over an uneven stretch of the
        // image (a shading edge, a fold) stopped after two samples agreeing with its centre.
        compare(m, opt, 42.5);
    }
    SECTION("depth of field, far half") {
        Scene l = s;
        l.camera.aperture = 0.12;  // circles of 2-6 px over the far half, as 0.03 at 1280x720
        l.camera.focusDistance = 2.3;
        compare(l, RenderOptions{}, 45);  // 49.3 dB measured
    }
}

TEST_CASE("depth of field: a detailed set's out-of-focus grain is pulled toward its neighbours' mean",
          "[blur][lens]") {
    // The grain of round eight (render/lens_grain.h): mu (-1, 0.2) at 20 iterations, whose
    // surface has detail finer than a pixel, through a lens focused on its near side (circles of
    // 1-4 px over its far lobes), against the same frame at 64 samples a pixel with adaptive off.
    // Each out-of-focus pixel's 16 samples scatter about its circle's mean; pulling a pixel
    // toward its neighbours by the share of the difference its samples' spread explains takes
    // that scatter, not the detail.
    Scene s;
    s.fractal.mu = {-1, 0.2, 0, 0};
    s.fractal.maxIterations = 20;
    s.image.width = 320;
    s.image.height = 180;
    s.camera.aperture = 0.08;  // as 0.04 at 640x360
    s.camera.focusDistance = 2.4;
    Scene ref = s;
    ref.image.samples = 64;
    ref.image.adaptive = Toggle::Off;
    RenderOptions one, two;
    one.threads = 1, two.threads = 2;
    const Image frame = render(s, two), reference = render(ref);
    const double db = psnr(frame.rgba, reference.rgba);
    INFO(db << " dB against 64 samples a pixel");
    CHECK(db >= 36.0);  // 36.34 measured; 35.58 while each pixel kept its samples' mean
    // The pull reads only the frame's own samples: the same bits on any number of threads.
    CHECK(sameBits(frame.rgba, render(s, one).rgba));
}
