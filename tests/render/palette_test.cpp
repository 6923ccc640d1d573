// Colour that holds across constants and iteration counts (issue 31): the studio look's tonal
// range and palette, measured on the set's pixels against the default scene's.

#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
#include <fmt/format.h>

#include "fractal/light_fit.h"
#include "fractal/palette_fit.h"
#include "render/renderer.h"
#include "timeline/scene_doc.h"

using namespace j4d;

namespace {

double srgb8(double v) {
    v = std::clamp(v, 0.0, 1.0);
    return 255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055);
}

/// What the look does to a set: the median sRGB luma (Rec. 709 weights, 0..255) of the pixels
/// the set covers whole (alpha 1), and the hue histogram (12 bins of 30 degrees, normalised) of
/// those that are saturated (HSV saturation at least 0.25, value at least 20/255).
struct LookStats {
    double medianLuma = 0;
    std::array<double, 12> hue{};
    size_t setPixels = 0, saturated = 0;
};

LookStats lookStats(const Image& img) {
    LookStats s;
    std::vector<double> lumas;
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        if (img.rgba[i * 4 + 3] < 0.999f) continue;
        const double r = srgb8(img.rgba[i * 4]), g = srgb8(img.rgba[i * 4 + 1]), b = srgb8(img.rgba[i * 4 + 2]);
        lumas.push_back(0.2126 * r + 0.7152 * g + 0.0722 * b);
        const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), c = mx - mn;
        if (mx < 20 || c < 0.25 * mx) continue;
        double h = mx == r ? std::fmod((g - b) / c + 6, 6.0) : mx == g ? (b - r) / c + 2 : (r - g) / c + 4;
        s.hue[std::min(11, int(h * 2))] += 1;  // 60 degrees a unit of h, 30 a bin
        ++s.saturated;
    }
    s.setPixels = lumas.size();
    if (!lumas.empty()) {
        std::nth_element(lumas.begin(), lumas.begin() + lumas.size() / 2, lumas.end());
        s.medianLuma = lumas[lumas.size() / 2];
    }
    if (s.saturated)
        for (double& h : s.hue) h /= double(s.saturated);
    return s;
}

double totalVariation(const LookStats& a, const LookStats& b) {
    double d = 0;
    for (size_t k = 0; k < a.hue.size(); ++k) d += std::abs(a.hue[k] - b.hue[k]);
    return d / 2;
}

/// The default camera and look at 320x180 for mu = (r, i, 0, 0) and n iterations.
Scene sceneCase(double r, double i, int n) {
    return loadSceneText(fmt::format("fractal: {{mu: [{}, {}, 0, 0], max_iterations: {}}}\n"
                                        "image: {{width: 320, height: 180}}\n",
                                        r, i, n),
                         "test")
        .scene;
}

Image renderCase(double r, double i, int n, PaletteFitMode fit = PaletteFitMode::Scene) {
    Scene s = sceneCase(r, i, n);
    s.shading.palette.fit = fit;
    return render(s);
}

struct Case {
    double r, i;
    int n;
};
constexpr Case CASES[] = {{-0.2, 0.8, 8},    {-0.2, 0.8, 12},    {-0.2, 0.8, 20},   {-0.125, 0.744, 8},
                          {-0.125, 0.744, 12}, {-0.125, 0.744, 20}, {-1, 0.2, 8},      {-1, 0.2, 12},
                          {-1, 0.2, 20}};

}  // namespace

TEST_CASE("colour across constants: the 9-case luma and hue table (measurement)", "[.measure][palette]") {
    // J4D_PALETTE_PNG=DIR also writes the nine pictures (and the reference) there.
    const PaletteFitMode fit = std::getenv("J4D_PALETTE_NONE") ? PaletteFitMode::None : PaletteFitMode::Scene;
    const LookStats ref = lookStats(renderCase(-0.2, 0.8, 8, fit));
    int pass = 0;
    std::printf("mu            n   luma  ratio  TV    pass\n");
    for (const Case& c : CASES) {
        Image img = renderCase(c.r, c.i, c.n, fit);
        if (const char* dir = std::getenv("J4D_PALETTE_PNG")) {
            auto name = fmt::format("{}/mu{}_{}_n{}.png", dir, c.r, c.i, c.n);
            std::FILE* f = std::fopen((name + ".rgb").c_str(), "wb");
            for (size_t k = 0; k < size_t(img.width) * img.height; ++k)
                for (int ch = 0; ch < 3; ++ch) std::fputc(int(std::lround(srgb8(img.rgba[k * 4 + ch]))), f);
            std::fclose(f);
        }
        LookStats s = lookStats(img);
        const double ratio = s.medianLuma / ref.medianLuma, tv = totalVariation(s, ref);
        const bool ok = ratio >= 0.7 && ratio <= 1.3 && tv <= 0.3;
        pass += ok;
        std::printf("(%g, %g)%*s %2d  %5.1f  %.2f   %.2f  %s\n", c.r, c.i, int(12 - fmt::format("{}{}", c.r, c.i).size()),
                    "", c.n, s.medianLuma, ratio, tv, ok ? "yes" : "no");
    }
    std::printf("%d of 9 pass\n", pass);
    SUCCEED();
}

TEST_CASE("colour across constants: the studio look keeps its luma and hues for every mu and n", "[palette]") {
    // The table, in the default look (soft shadows and AO on): each case's median luma
    // within 0.7x-1.3x of the default scene's and its hue histogram within a total-variation
    // distance of 0.3. Without the fits (palette.fit: none) 2 of the 9 pass; with the palette fit
    // alone 8 (mu = (-1, 0.2) at n = 20, whose deep folds shadow each other, gave 0.62x); with the
    // light fit too (fractal/light_fit.h) all 9.
    const LookStats ref = lookStats(renderCase(-0.2, 0.8, 8));
    for (const Case& c : CASES) {
        INFO("mu = (" << c.r << ", " << c.i << "), n = " << c.n);
        const LookStats s = lookStats(renderCase(c.r, c.i, c.n));
        CHECK(totalVariation(s, ref) <= 0.3);
        CHECK(s.medianLuma >= 0.7 * ref.medianLuma);
        CHECK(s.medianLuma <= 1.3 * ref.medianLuma);
    }
}

TEST_CASE("light fit: a set of deep folds gets back the light it loses beyond the default scene's", "[palette]") {
    // The default set is not measured and gets no fill (its frames are as before, bit for bit);
    // mu = (-1, 0.2) at n = 20 keeps less occlusion light than the default set, and the fill
    // brings its mean halfway back to the default set's.
    Scene def = sceneCase(-0.2, 0.8, 8);
    CHECK(sceneLightFill(def).none());
    Scene deep = sceneCase(-1, 0.2, 20);
    const LightKept set = measureLight(deep.fractal, deep.shading), reference = measureLight(def.fractal, def.shading);
    INFO("key " << set.key << " / " << reference.key << ", occlusion " << set.occlusion << " / " << reference.occlusion);
    CHECK(set.occlusion < reference.occlusion - 0.1);
    const LightFill fill = sceneLightFill(deep);
    CHECK(fill.occlusion > 0.05);
    CHECK(fill.occlusion == Approx(lightFill(set, reference).occlusion));
    CHECK(set.occlusion + fill.occlusion * (1 - set.occlusion) == Approx(0.5 * (set.occlusion + reference.occlusion)));
    // A set that keeps more light than the default one is left alone (the fill only gives back).
    CHECK(lightFill(reference, set).occlusion == 0);
    // Measured once per set: again the same bits (and from the cache).
    CHECK(sceneLightFill(deep).occlusion == fill.occlusion);
    CHECK(measureLight(deep.fractal, deep.shading).occlusion == set.occlusion);
    // Off with the palette fit, and where nothing occludes.
    deep.shading.palette.fit = PaletteFitMode::None;
    CHECK(sceneLightFill(deep).none());
    deep.shading.palette.fit = PaletteFitMode::Scene;
    deep.shading.shadows = Shadows::None;
    deep.shading.ao = 0;
    CHECK(sceneLightFill(deep).none());
}

TEST_CASE("palette fit: the default scene maps onto itself", "[palette]") {
    // fractal/palette_reference_*.inc are the default scene's quantiles: its fit is the identity,
    // so its look is what it was before the fit.
    for (Coloring c : {Coloring::OrbitTrap, Coloring::Potential}) {
        const PaletteFit fit = fitPalette(sceneCase(-0.2, 0.8, 8).fractal, c, Vec4(0));
        for (int k = 0; k < QuantileMap::POINTS; ++k) CHECK(fit.surface.from[size_t(k)] == fit.surface.to[size_t(k)]);
        CHECK(fit.surface.identity);
        for (double v : {0.1, 0.5, 0.77, 1.3}) CHECK(fit.surface(v) == v);
    }
    // Another set's map is not: at n = 20 the orbits come closer to the trap, so its values are
    // stretched up onto the default scene's.
    const PaletteFit deep = fitPalette(sceneCase(-0.2, 0.8, 20).fractal, Coloring::OrbitTrap, Vec4(0));
    CHECK(deep.surface(deep.surface.from[8]) == Approx(deep.surface.to[8]));
    CHECK(deep.surface.from[8] < deep.surface.to[8] - 0.05);
    CHECK(!deep.surface.identity);
}

TEST_CASE("palette fit: a set whose values barely vary keeps them as they are", "[palette]") {
    // mu = 0 is the unit ball: every boundary orbit stays on |q| = 1, so its trap values are 1 up
    // to rounding. A plain quantile map would spread that rounding over the whole palette (the
    // ball came out speckled); the map turns into the identity instead, so the ball renders as
    // it did without the fit.
    const PaletteFit fit = fitPalette(sceneCase(0, 0, 8).fractal, Coloring::OrbitTrap, Vec4(0));
    for (double v : {0.999999, 1.0, 1.000001}) CHECK(fit.surface(v) == Approx(v).margin(1e-6));
    Scene ball = sceneCase(0, 0, 8);
    ball.image.width = 96, ball.image.height = 54;
    Image a = render(ball);
    ball.shading.palette.fit = PaletteFitMode::None;
    Image b = render(ball);
    size_t differ = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) differ += std::abs(a.rgba[i] - b.rgba[i]) > 1e-4f;
    CHECK(differ == 0);
}

TEST_CASE("interior colour: a view from inside the set is lit and shows structure", "[palette][cut]") {
    // The eye inside mu = (-0.125, 0.744): every ray starts inside (a near-clip cut). Before, every
    // pixel was the same near-black (18, 3, 1): the colour of the eye point, in its own shadow.
    Scene s = sceneCase(-0.125, 0.744, 8);
    s.camera.position = {0.2, 0.1, 0.5, 0};
    s.camera.target = {0.2, -0.6, 0, 0};
    s.image.width = 160, s.image.height = 90;
    Image img = render(s);
    ByteBuffer cuts;
    renderDepth(s, {}, nullptr, &cuts);
    REQUIRE(cuts.size() == size_t(img.width) * img.height);
    std::vector<double> lumas;
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        REQUIRE(cuts[i] != 0);  // the eye is inside: every pixel is a near-clip cut
        lumas.push_back(0.2126 * srgb8(img.rgba[i * 4]) + 0.7152 * srgb8(img.rgba[i * 4 + 1]) +
                        0.0722 * srgb8(img.rgba[i * 4 + 2]));
    }
    std::sort(lumas.begin(), lumas.end());
    const double median = lumas[lumas.size() / 2], p5 = lumas[lumas.size() / 20], p95 = lumas[lumas.size() * 19 / 20];
    INFO("luma p5 " << p5 << ", median " << median << ", p95 " << p95);
    CHECK(median > 40);       // lit, not in its own shadow
    CHECK(p95 - p5 > 20);     // and not one flat colour: the interior's orbits vary across the view
}

TEST_CASE("palette fit: the default scene's quantiles (measurement)", "[.measure][palette]") {
    // What fractal/palette_reference_*.inc hold.
    for (Coloring c : {Coloring::OrbitTrap, Coloring::Potential}) {
        PaletteFit fit = fitPalette(sceneCase(-0.2, 0.8, 8).fractal, c, Vec4(0));
        for (double q : fit.surface.from) std::printf("%.17g,\n", q);
        std::printf("--\n");
    }
    SUCCEED();
}

TEST_CASE("palette fit: the map changes smoothly along a morph of mu", "[palette]") {
    // The map is the set's (per distinct mu), so it must follow the set smoothly: along 30 steps
    // of mu from (-0.2, 0.8) to (-1, 0.2) at n = 12, its second difference at three palette values
    // stays small. With lines all through the origin (the fit before) the map stepped where the
    // set's centre pinched off (the orbit of 0 escaping within n): second differences of 0.13
    // (a 26-level step of the frame's median luma between two frames).
    const std::array<double, 3> values = {0.3, 0.5, 0.7};
    std::vector<std::array<double, 3>> maps;
    for (int k = 0; k < 30; ++k) {
        const double u = k / 29.0;
        const PaletteFit fit = fitPalette(sceneCase(-0.2 - 0.8 * u, 0.8 - 0.6 * u, 12).fractal, Coloring::OrbitTrap, Vec4(0));
        maps.push_back({fit.surface(values[0]), fit.surface(values[1]), fit.surface(values[2])});
    }
    double worst = 0;
    for (size_t k = 1; k + 1 < maps.size(); ++k)
        for (size_t v = 0; v < values.size(); ++v)
            worst = std::max(worst, std::abs(maps[k + 1][v] - 2 * maps[k][v] + maps[k - 1][v]));
    INFO("largest second difference " << worst);
    CHECK(worst < 0.08);
}
