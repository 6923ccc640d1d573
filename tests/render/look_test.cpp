// The look: antialiasing (image.samples / adaptive / filter), gradient normals, compositing
// passes and dithered 8-bit output, measured against supersampled references.

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>
#include <fmt/format.h>

#include "render/camera.h"
#include "render/renderer.h"
#include "render/sampling.h"
#include "core/error.h"
#include "timeline/scene_doc.h"
#include "timeline/timeline.h"
#include "curve_values.h"
#include "util.h"

using namespace j4d;
using test::sceneFrom;
using test::srgb;

namespace {

/// Box-downsamples linear RGB by k in each direction.
std::vector<double> downsample(const Image& img, int k) {
    int w = img.width / k, h = img.height / k;
    std::vector<double> out(size_t(w) * h * 3, 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                double sum = 0;
                for (int j = 0; j < k; ++j)
                    for (int i = 0; i < k; ++i) sum += img.pixel(x * k + i, y * k + j)[c];
                out[(size_t(y) * w + x) * 3 + c] = sum / (k * k);
            }
    return out;
}

/// PSNR in dB of img against a linear reference, both encoded as sRGB in [0, 1].
double psnr(const Image& img, const std::vector<double>& ref) {
    double se = 0;
    size_t n = size_t(img.width) * img.height;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            double d = srgb(img.rgba[i * 4 + c]) - srgb(ref[i * 3 + c]);
            se += d * d;
        }
    return 10 * std::log10(double(n * 3) / se);
}

/// examples/default.yaml at w x h, in the paper look unless `studio`. (The studio look's shadow
/// offsets are angles, not pixel footprints, so a 4x larger render is a reference for it too.)
Scene defaultScene(int w, int h, bool studio = false) {
    Scene s = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\n");
    if (!studio) s.shading.applyPreset(Preset::Paper);
    s.image.width = w;
    s.image.height = h;
    return s;
}

}  // namespace

TEST_CASE("antialiasing in the paper look: more samples come closer to a supersampled reference, either filter",
          "[look][aa]") {
    // 320x180 against a 1280x720 1-spp render box-downsampled 4x; J4D_AA_FULL=1 makes it the
    // table's 640x360 against 2560x1440 (docs/rendering.md; `-s` prints each row). One sample is
    // the centre ray whatever the filter; 4 and 16 adaptive samples each come closer, refining a
    // minority of the pixels, and the paper's depth-buffer normals stay behind gradient normals.
    const int w = std::getenv("J4D_AA_FULL") ? 640 : 320, h = w * 9 / 16;
    Scene big = defaultScene(4 * w, 4 * h);
    big.image.samples = 1;
    const std::vector<double> ref = downsample(render(big), 4);
    Scene s = defaultScene(w, h);
    s.image.samples = 1;
    RenderStats one;
    const double p1 = psnr(render(s, {}, &one), ref);
    {
        Scene g = s;
        g.shading.normals = Normals::Gradient;
        const double pg = psnr(render(g), ref);
        INFO("1 spp: zbuffer4 " << p1 << " dB, gradient " << pg << " dB");
        CHECK(s.shading.normals == Normals::ZBuffer4);
        CHECK(pg > p1);
    }
    for (Filter f : {Filter::Box, Filter::Gaussian}) {
        s.image.filter = f;
        double last = 0;
        for (int n : {1, 4, 16}) {
            s.image.samples = n;
            RenderStats st;
            const double p = psnr(render(s, {}, &st), ref);
            INFO(n << " spp " << toString(f) << ": PSNR " << p << " dB, iterations " << st.iterations << " ("
                   << double(st.iterations) / one.iterations << "x), samples " << st.samples << ", refined "
                   << 100.0 * st.refined / st.rays << "%");
            if (n == 1) {
                CHECK(p == p1);
                CHECK(st.iterations == one.iterations);
            } else {
                CHECK(p > last + (n == 4 ? 5 : 1.5));  // +8 and +2.5 to +3 dB here
                CHECK(st.refined > 0);
                CHECK(st.refined < st.rays / 2);
                CHECK(st.iterations <= 5.5 * one.iterations);  // 2.8-2.9x at 640x360
            }
            last = p;
        }
    }
}

namespace {

/// The mu = 0 ball (radius bailout^(2^-n)) with its exact normals, seen by `camera` YAML.
Scene ballScene(const std::string& camera, int size) {
    Scene s = sceneFrom("fractal: {mu: [0, 0, 0, 0], max_iterations: 8}\n" + camera);
    s.image.width = s.image.height = size;
    return s;
}

const char* TILTED = "camera: {position: [0.4, 0.3, 2.4, 1.6], up: [0, 1, 0, 0.3], limbo: [0.2, 0, 0.3, 1]}\n";

struct BallErrors {
    int silhouette = 0;      // hit pixels with a missing 8-neighbour
    double meanNL = 0;       // mean |N.L - exact.L| over them
    double fracOver = 0;     // fraction of them off by more than 0.1
    double worstRadius = 0;  // max ||P| - R| over every covered pixel
    double worstNormal = 0;  // max |N - P/|P|| over every covered pixel
    double worstUnit = 0;    // max ||N| - 1|
    double missNonZero = 0;  // max |N|, |P| where A = 0
};

BallErrors ballErrors(const Scene& s) {
    RenderOptions opt;
    opt.passes = true;
    Image img = render(s, opt);
    REQUIRE(img.auxChannels() >= 8);
    const double radius = std::pow(s.fractal.bailout, std::pow(2.0, -s.fractal.maxIterations));
    const Vec4 light = glm::normalize(s.shading.light.direction);
    BallErrors e;
    double sum = 0;
    int over = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float* a = img.auxPixel(x, y);
            Vec4 n(a[0], a[1], a[2], a[3]), p(a[4], a[5], a[6], a[7]);
            if (img.pixel(x, y)[3] == 0) {
                e.missNonZero = std::max({e.missNonZero, glm::length(n), glm::length(p)});
                continue;
            }
            Vec4 exact = p / glm::length(p);
            e.worstRadius = std::max(e.worstRadius, std::abs(glm::length(p) - radius));
            e.worstNormal = std::max(e.worstNormal, glm::length(n - exact));
            e.worstUnit = std::max(e.worstUnit, std::abs(glm::length(n) - 1));
            bool edge = false;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    int nx = x + dx, ny = y + dy;
                    if (nx >= 0 && ny >= 0 && nx < img.width && ny < img.height && img.pixel(nx, ny)[3] == 0)
                        edge = true;
                }
            if (!edge) continue;
            double err = std::abs(glm::dot(n, light) - glm::dot(exact, light));
            ++e.silhouette;
            sum += err;
            over += err > 0.1;
        }
    e.meanNL = e.silhouette ? sum / e.silhouette : 0;
    e.fracOver = e.silhouette ? double(over) / e.silhouette : 0;
    return e;
}

}  // namespace

TEST_CASE("the ball: default normals are exact on silhouettes, P on the sphere, N = P/|P|", "[look][normals]") {
    for (const std::string& cam : {std::string(), std::string(TILTED)}) {
        Scene s = ballScene(cam, 96);
        BallErrors def = ballErrors(s);  // defaults: gradient normals, 16 samples
        INFO((cam.empty() ? "head-on" : "4D-tilted")
             << " camera: " << def.silhouette << " silhouette pixels, mean n.L error " << def.meanNL
             << ", worst radius error " << def.worstRadius << ", worst normal error " << def.worstNormal);
        CHECK(def.silhouette > 100);
        CHECK(def.meanNL < 0.005);
        CHECK(def.worstRadius < 1e-4);  // the depth contract's precision
        CHECK(def.worstNormal < 1e-4);
        CHECK(def.worstUnit < 1e-5);
        CHECK(def.missNonZero == 0);
        // The paper's depth-buffer normals, one sample: visibly wrong on the silhouette.
        s.shading.normals = Normals::ZBuffer4;
        s.image.samples = 1;
        BallErrors zb = ballErrors(s);
        INFO("zbuffer4: mean n.L error " << zb.meanNL << ", " << 100 * zb.fracOver << "% over 0.1");
        CHECK(zb.meanNL > 5 * def.meanNL);
        CHECK(zb.worstRadius < 1e-4);
    }
}

TEST_CASE("antialiasing: 16 samples approach a 4x supersampled reference within the iteration budget", "[look][aa]") {
    // The measurement: 640x360 against 2560x1440 at 1 spp, box-downsampled 4x.
    // In the default (studio) look: shadows and AO must not depend on the resolution either.
    Scene big = defaultScene(2560, 1440, true);
    big.image.samples = 1;
    std::vector<double> ref = downsample(render(big), 4);
    Scene s = defaultScene(640, 360, true);
    s.image.filter = Filter::Box;
    s.image.samples = 1;
    RenderStats one, sixteen;
    double p1 = psnr(render(s, {}, &one), ref);
    s.image.samples = 16;
    double p16 = psnr(render(s, {}, &sixteen), ref);
    INFO("1 spp " << p1 << " dB, 16 spp " << p16 << " dB at " << double(sixteen.iterations) / one.iterations
                  << "x the iterations, " << 100.0 * sixteen.refined / sixteen.rays << "% refined");
    CHECK(p16 > p1 + 8);
    CHECK(p16 >= 45);
    CHECK(sixteen.iterations <= 3.5 * one.iterations);
    CHECK(sixteen.refined > 0);
    CHECK(sixteen.refined < sixteen.rays / 2);
    CHECK(sixteen.samples > one.samples);
    CHECK(sixteen.samples <= one.samples + 16 * sixteen.refined);
}

TEST_CASE("antialiasing: image.samples 1 is the centre rays, and unrefined pixels keep them", "[look][aa]") {
    Scene s = defaultScene(96, 54);
    s.image.samples = 1;
    Image one = render(s);
    Image depth = renderDepth(s);
    CHECK(one.depth == depth.depth);
    for (size_t i = 0; i < one.depth.size(); ++i) REQUIRE(one.rgba[i * 4 + 3] == (std::isfinite(one.depth[i]) ? 1 : 0));
    s.image.samples = 16;
    Image aa = render(s);
    size_t same = 0, partial = 0;
    for (size_t i = 0; i < one.depth.size(); ++i) {
        bool kept = std::equal(&aa.rgba[i * 4], &aa.rgba[i * 4 + 4], &one.rgba[i * 4]) && aa.depth[i] == one.depth[i];
        same += kept;
        float a = aa.rgba[i * 4 + 3];
        partial += a > 0 && a < 1;
    }
    CHECK(same > one.depth.size() / 2);  // the smooth inside and the empty outside
    CHECK(partial > 50);                 // coverage on the silhouette
}

TEST_CASE("antialiasing: markRefinement marks each pixel as needsRefinement does", "[look][aa]") {
    // markRefinement finds the neighbourhood's extremes separably; needsRefinement compares the
    // neighbours one by one. Random images put values on both sides of every threshold, and the
    // tiles include the image's borders and corners and odd shapes.
    Camera cam = makeCamera(Scene{}.camera, 37, 23);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0, 1);
    for (int round = 0; round < 20; ++round) {
        INFO("round " << round);
        Image img(37, 23);
        const float hitRate = round % 4 == 0 ? 1.0f : round % 4 == 1 ? 0.0f : 0.9f;
        for (size_t i = 0; i < img.depth.size(); ++i) {
            // Depths a few footprints apart (2.0 +- 0.03), colours a little apart or far apart.
            if (unit(rng) < hitRate) img.depth[i] = 2.0f + 0.03f * (unit(rng) - 0.5f);
            const float spread = round % 2 ? 0.02f : 0.45f;  // 0.45: steps on both sides of REFINE_STRONG
            for (int k = 0; k < 3; ++k) img.rgba[i * 4 + k] = 0.4f + spread * (unit(rng) - 0.5f);
        }
        std::vector<uint8_t> marks(img.depth.size(), 99);
        const int tiles[][4] = {{0, 0, 37, 23}, {0, 0, 1, 1}, {36, 22, 37, 23}, {5, 0, 17, 9}, {30, 10, 37, 23},
                                {1, 1, 2, 22}, {0, 7, 37, 8}, {35, 0, 37, 23}, {0, 2, 3, 21}, {20, 5, 23, 6}};
        int counts[3] = {0, 0, 0};
        for (const auto& t : tiles) {
            markRefinement(img, cam, t[0], t[1], t[2], t[3], marks.data());
            for (int y = t[1]; y < t[3]; ++y)
                for (int x = t[0]; x < t[2]; ++x) {
                    INFO("pixel " << x << "," << y);
                    Refine want = needsRefinement(img, cam, x, y);
                    REQUIRE(int(marks[img.index(x, y)]) == int(want));
                    ++counts[int(want)];
                }
        }
        if (round == 2) CHECK(counts[int(Refine::Edge)] > 0);
        if (round == 0) CHECK(counts[int(Refine::Detail)] > 0);
        if (round == 0) CHECK(counts[int(Refine::Edge)] > 0);  // all hits: only steep steps make edges
        if (round == 1) CHECK(counts[int(Refine::None)] > 0);
    }
    // And a rendered frame, tile by tile as the renderer walks it.
    Scene s = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 90, height: 60, samples: 1}\n");
    Image img = render(s);
    Camera c = makeCamera(s.camera, 90, 60);
    std::vector<uint8_t> marks(img.depth.size(), 99);
    int refined = 0;
    for (int y0 = 0; y0 < 60; y0 += 32)
        for (int x0 = 0; x0 < 90; x0 += 32)
            markRefinement(img, c, x0, y0, std::min(90, x0 + 32), std::min(60, y0 + 32), marks.data());
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 90; ++x) {
            Refine want = needsRefinement(img, c, x, y);
            REQUIRE(int(marks[img.index(x, y)]) == int(want));
            refined += want != Refine::None;
        }
    CHECK(refined > 0);
    CHECK(refined < 90 * 60 / 2);
}

TEST_CASE("antialiasing: bit-identical across thread counts for every filter and method", "[look][aa]") {
    Scene s = defaultScene(80, 45, true);
    for (Method m : {Method::Hybrid, Method::DE})
        for (Filter f : {Filter::Box, Filter::Gaussian})
            for (Toggle adaptive : {Toggle::On, Toggle::Off}) {
                s.march.method = m;
                s.image.filter = f;
                s.image.adaptive = adaptive;
                s.image.samples = adaptive == Toggle::On ? 16 : 4;
                RenderOptions o1, o2;
                o1.threads = 1, o2.threads = 2;
                o1.passes = o2.passes = true;
                Image a = render(s, o1), b = render(s, o2);
                INFO(toString(m) << " " << toString(f));
                CHECK(a.rgba == b.rgba);
                CHECK(a.depth == b.depth);
                CHECK(a.aux == b.aux);
            }
}

TEST_CASE("sample patterns: stratified, stage-ordered, and a pure function of the pixel", "[look][aa]") {
    SampleOffset a[16], b[16];
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 6; ++x) {
            pixelSamples(x, y, 16, Filter::Box, a);
            pixelSamples(x, y, 16, Filter::Box, b);
            int cells[16] = {};
            for (int s = 0; s < 16; ++s) {
                REQUIRE(a[s].dx == b[s].dx);
                REQUIRE(std::abs(a[s].dx) <= 0.5);
                REQUIRE(std::abs(a[s].dy) <= 0.5);
                int cx = std::min(3, int((a[s].dx + 0.5) * 4)), cy = std::min(3, int((a[s].dy + 0.5) * 4));
                ++cells[cy * 4 + cx];
            }
            for (int c : cells) CHECK(c == 1);  // one sample in each of the 4x4 strata
            // The first stage (4 samples) covers the four quadrants.
            int quadrants = 0;
            for (int s = 0; s < 4; ++s) quadrants |= 1 << ((a[s].dx >= 0) + 2 * (a[s].dy >= 0));
            CHECK(quadrants == 15);
        }
    CHECK(firstStage(16) == 4);
    CHECK(firstStage(9) == 9);
    // A first stage alone (a blurred pixel's) has the same bits as the whole pattern's first samples.
    for (Filter f : {Filter::Box, Filter::Gaussian})
        for (int k : {2, 4, 8})
            for (int p = 0; p < 50; ++p) {
                SampleOffset part[16];
                pixelSamples(p, 2 * p + 5, 16, f, a);
                pixelSamples(p, 2 * p + 5, 16, f, part, k);
                for (int s = 0; s < k; ++s) {
                    REQUIRE(part[s].dx == a[s].dx);
                    REQUIRE(part[s].dy == a[s].dy);
                }
                // Its second stage (from k) writes the rest of the whole pattern's, and nothing below k.
                SampleOffset rest[16];
                for (auto& o : rest) o = {-7, -7};
                pixelSamples(p, 2 * p + 5, 16, f, rest, 16, k);
                for (int s = 0; s < 16; ++s) {
                    REQUIRE(rest[s].dx == (s < k ? -7 : a[s].dx));
                    REQUIRE(rest[s].dy == (s < k ? -7 : a[s].dy));
                }
            }
    // The Gaussian warp: offsets spread with sigma GAUSSIAN_SIGMA.
    double sum2 = 0;
    int n = 0;
    for (int p = 0; p < 400; ++p) {
        pixelSamples(p, 7, 16, Filter::Gaussian, a);
        for (auto& o : a) sum2 += o.dx * o.dx + o.dy * o.dy, n += 2;
    }
    CHECK(std::sqrt(sum2 / n) == Approx(GAUSSIAN_SIGMA).epsilon(0.03));
    CHECK(normalQuantile(0.975) == Approx(1.959964).margin(1e-6));
    // ... and each Gaussian offset is the box offset's coordinate through normalQuantile
    // (pixelSamples takes the central quantiles in a vectorised loop, the tails one by one), for
    // patterns of every size up to 256. The box offset u - 0.5 gives u back exactly for u >= 0.25
    // (Sterbenz), so there the bits must be the same; below, to within u's rounding.
    std::vector<SampleOffset> box(256), gauss(256);
    int upperTail = 0, exact = 0;
    for (int count : {1, 4, 9, 16, 36, 100, 256})
        for (int p = 0; p < 60; ++p) {
            pixelSamples(p, 3 * p + 1, count, Filter::Box, box.data());
            pixelSamples(p, 3 * p + 1, count, Filter::Gaussian, gauss.data());
            for (int s = 0; s < count; ++s)
                for (auto [off, g] : {std::pair{box[s].dx, gauss[s].dx}, std::pair{box[s].dy, gauss[s].dy}}) {
                    const double u = std::clamp(off + 0.5, 1e-4, 1 - 1e-4);
                    if (u >= 0.25) {
                        ++exact;
                        upperTail += u > 1 - 0.02425;
                        REQUIRE(g == GAUSSIAN_SIGMA * normalQuantile(u));
                    } else {
                        REQUIRE(g == Approx(GAUSSIAN_SIGMA * normalQuantile(u)).margin(1e-12));
                    }
                }
        }
    CHECK(upperTail > exact / 100);  // the tail's branch too
}

TEST_CASE("compositing passes recombine to the beauty image", "[look][passes]") {
    // The passes are scene-referred (before exposure, tone curve and fog), so they add up to the
    // beauty exactly where those are off: the paper preset, here on a grey-blue background.
    Scene s = defaultScene(96, 54);
    // The paper look: beauty is then diffuse + specular (studio's tone curve and fog come after
    // the passes, which are scene-referred).
    s.shading.applyPreset(Preset::Paper);
    s.shading.normals = Normals::Gradient;
    s.shading.background = {{0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}};
    // Then through a lens and over an open shutter: the out-of-focus pixels that take the mean
    // of the centre image over their circle, or along their path, take their passes' mean too,
    // and those pulled toward their neighbours (render/lens_grain.h) their passes alike.
    struct Case {
        int samples;
        double aperture, shutter;
        const char* what;
    };
    for (const Case& k : {Case{1, 0, 0, "1 sample"}, Case{16, 0, 0, "16 samples"},
                          Case{16, 0.3, 0, "16 samples through a lens"}, Case{16, 0, 0.5, "16 samples, shutter 0.5"}}) {
        s.image.samples = k.samples;
        // The blurred frames larger: enough tiles that TBB's workers take some of every pass.
        s.image.width = k.aperture > 0 || k.shutter > 0 ? 320 : 96;
        s.image.height = k.aperture > 0 || k.shutter > 0 ? 180 : 54;
        s.camera.aperture = k.aperture;  // 0.3: circles of 1-5 px at 96x54
        s.camera.focusDistance = 2.0;
        s.camera.shutter = k.shutter;
        RenderOptions opt;
        opt.passes = true;
        if (k.shutter > 0)
            opt.sceneAt = [s](double dt) {
                Scene o = s;
                o.camera.rotate.xz += 12 * dt;  // the camera alone moves: paths over even stretches
                return o;
            };
        Image img = render(s, opt);
        REQUIRE(img.auxNames.size() >= passChannels().size());
        REQUIRE(std::equal(passChannels().begin(), passChannels().end(), img.auxNames.begin()));
        REQUIRE(img.auxNames[0] == "N.x");
        REQUIRE(img.auxNames[7] == "P.w");
        const auto& names = img.auxNames;
        // Beauty = the sum of the pass layers + (1 - A) x background.
        double worst = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) {
                const float* px = img.pixel(x, y);
                const float* aux = img.auxPixel(x, y);
                for (int c = 0; c < 3; ++c) {
                    double sum = (1 - px[3]) * s.shading.background.top[c];
                    for (size_t j = 8; j < names.size(); ++j)
                        if (names[j].back() == "RGB"[c]) sum += aux[j];
                    worst = std::max(worst, std::abs(sum - px[c]));
                }
            }
        INFO(k.what << ": worst recombination error " << worst);
        CHECK(worst < 1e-5);
    }
    // Without passes there are no extra channels.
    s.camera.aperture = 0, s.camera.shutter = 0;
    Image plain = render(s);
    CHECK(plain.auxChannels() == 0);
    CHECK(plain.aux.empty());
}

TEST_CASE("a slow orbit flickers less on silhouettes with antialiasing", "[look][flicker]") {
    // 30 frames, 3 degrees of camera.rotate.xz; the mean |f(t+1) - 2 f(t) + f(t-1)| of the
    // sRGB-encoded colour on silhouette pixels (those whose 1-sample coverage differs from a
    // neighbour's in some frame).
    const int W = 320, H = 180, FRAMES = 30;
    auto frames = [&](int samples, Filter f) {
        std::vector<Image> v;
        for (int i = 0; i < FRAMES; ++i) {
            Scene s = defaultScene(W, H);
            s.camera.rotate.xz = 3.0 * i / (FRAMES - 1);
            s.image.samples = samples;
            s.image.filter = f;
            v.push_back(render(s));
        }
        return v;
    };
    std::vector<Image> one = frames(1, Filter::Box);
    std::vector<uint8_t> silhouette(size_t(W) * H, 0);
    for (const Image& img : one)
        for (int y = 1; y < H - 1; ++y)
            for (int x = 1; x < W - 1; ++x) {
                bool hit = img.pixel(x, y)[3] > 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        if ((img.pixel(x + dx, y + dy)[3] > 0) != hit) silhouette[img.index(x, y)] = 1;
            }
    auto flicker = [&](const std::vector<Image>& v) {
        double sum = 0;
        size_t n = 0;
        for (int t = 1; t + 1 < FRAMES; ++t)
            for (size_t i = 0; i < silhouette.size(); ++i) {
                if (!silhouette[i]) continue;
                for (int c = 0; c < 3; ++c) {
                    double d = srgb(v[t + 1].rgba[i * 4 + c]) - 2 * srgb(v[t].rgba[i * 4 + c]) +
                               srgb(v[t - 1].rgba[i * 4 + c]);
                    sum += std::abs(d);
                    ++n;
                }
            }
        return sum / n;
    };
    double f1 = flicker(one);
    double box = flicker(frames(16, Filter::Box)), gauss = flicker(frames(16, Filter::Gaussian));
    INFO("second difference: 1 spp " << f1 << ", 16 spp box " << box << " (" << box / f1 << "x), gaussian " << gauss
                                     << " (" << gauss / f1 << "x)");
    CHECK(std::count(silhouette.begin(), silhouette.end(), 1) > 300);
    CHECK(gauss <= 0.7 * f1);
    CHECK(box <= 0.7 * f1);
}

TEST_CASE("8-bit output is dithered: unbiased, within one step, deterministic, exact at black and white",
          "[look][dither]") {
    // A flat field between two 8-bit levels: rounding gives one level (a band); the dither mixes
    // the two neighbours so that the mean is the exact value.
    const int W = 256, H = 64;
    for (double level : {12.3, 100.5, 200.8}) {
        double target = level / 255.0;
        double linear = target <= 0.04045 ? target / 12.92 : std::pow((target + 0.055) / 1.055, 2.4);
        Image img(W, H);
        for (size_t i = 0; i < size_t(W) * H; ++i) std::fill_n(&img.rgba[i * 4], 3, float(linear));
        auto d = toSrgb8(img), again = toSrgb8(img), plain = toSrgb8(img, false);
        CHECK(d == again);
        double sum = 0;
        int lo = 255, hi = 0;
        for (unsigned char v : d) sum += v, lo = std::min<int>(lo, v), hi = std::max<int>(hi, v);
        double mean = sum / d.size();
        INFO("level " << level << ": mean " << mean << ", range " << lo << ".." << hi);
        CHECK(mean == Approx(level).margin(0.02));
        CHECK(std::abs(double(plain[0]) - level) <= 0.5);
        CHECK(hi - lo >= 1);
        CHECK(lo >= std::floor(level) - 1);
        CHECK(hi <= std::ceil(level) + 1);
    }
    Image bw(8, 8);
    for (size_t i = 0; i < 64; ++i) std::fill_n(&bw.rgba[i * 4], 3, i % 2 ? 1.0f : 0.0f);
    auto d = toSrgb8(bw);
    for (size_t i = 0; i < 64; ++i) CHECK(int(d[i * 3]) == (i % 2 ? 255 : 0));
    // The offset depends on the pixel and channel only, and is triangular on (-1, 1).
    double m = 0, m2 = 0;
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 200; ++x) {
            float o = ditherOffset(x, y, 1);
            REQUIRE(std::abs(o) < 1);
            m += o, m2 += o * o;
        }
    m /= 40000, m2 /= 40000;
    CHECK(m == Approx(0).margin(0.01));
    CHECK(m2 == Approx(1.0 / 6).margin(0.01));  // the variance of a triangular distribution on (-1, 1)
}

TEST_CASE("8-bit output: toSrgb8's SIMD rows give the one-value-at-a-time bytes", "[look][dither]") {
    // Widths that leave every remainder of a packet, values across the curve, on the table's bin
    // edges and past both ends, and the odd ones (NaN, infinities, -0).
    std::mt19937 rng(3);
    size_t checked = 0;
    for (int w : {1, 3, 7, 15, 16, 17, 31, 33, 64, 1280}) {
        const Image img = j4d::test::curveValuesImage(w, 5, rng);
        const auto bytes = toSrgb8(img);
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c) {
                    const size_t i = img.index(x, y);
                    INFO("width " << w << ", pixel " << x << "," << y << " channel " << c << ": " << img.rgba[i * 4 + c]);
                    REQUIRE(int(bytes[i * 3 + c]) == int(ditheredSrgb8(img.rgba[i * 4 + c], x, y, c)));
                    ++checked;
                }
    }
    CHECK(checked > 20000);
}

TEST_CASE("AA keys: validated, keyframeable, and --preview stays at one sample", "[look][keys]") {
    auto bad = [](const std::string& yaml) {
        try {
            loadSceneText(yaml, "k.yaml").validate();
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK(bad("image: {samples: 0}\n").find("image.samples") != std::string::npos);
    CHECK(bad("image: {samples: 300}\n").find("out of range") != std::string::npos);
    CHECK(bad("image: {filter: lanczos}\n").find("image.filter") != std::string::npos);
    CHECK(bad("image: {adaptive: maybe}\n").find("image.adaptive") != std::string::npos);
    Scene s = sceneFrom("image: {samples: 4, adaptive: false, filter: box}\n");
    CHECK(s.image.samples == 4);
    CHECK(s.image.adaptive == Toggle::Off);
    CHECK(s.image.filter == Filter::Box);
    CHECK(Scene{}.image.samples == 16);
    CHECK(Scene{}.image.filter == Filter::Gaussian);
    CHECK(Scene{}.shading.normals == Normals::Gradient);
    CHECK(previewScene(Scene{}).image.samples == 1);
}
