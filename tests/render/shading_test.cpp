// Light and material: presets, 4D cast shadows, ambient occlusion, background, fog, colouring.
// The physics checks compare real renders of the same scene with one feature on and off.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/error.h"
#include "fractal/queries.h"
#include "render/camera.h"
#include "render/field_simd.h"
#include "render/march_simd.h"
#include "render/renderer.h"
#include "render/shading.h"
#include "render/shadow_simd.h"
#include "render/simd_target.h"
#include "timeline/scene_doc.h"
#include "util.h"

using namespace j4d;
using test::sceneFrom;

namespace {

/// The default scene's set (mu = -0.2 + 0.8i) from (0, 0, 3, 0).
Scene dusty(int w = 200, int h = 150) {
    Scene s;
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    s.image.width = w, s.image.height = h;
    s.image.samples = 1;  // pixel centres: the comparisons below are per pixel
    return s;
}

double luma(const std::vector<unsigned char>& px, size_t i) {
    return 0.2126 * px[i * 3] + 0.7152 * px[i * 3 + 1] + 0.0722 * px[i * 3 + 2];
}

struct Darkening {
    size_t hits = 0;
    size_t darker = 0;     // hit pixels darker by more than the threshold
    double meanDelta = 0;  // mean (a - b) over hits, in 8-bit sRGB steps
};

/// How much image b is darker than a (same scene, one feature added), in 8-bit sRGB luminance.
Darkening darkening(const Image& a, const Image& b, double threshold) {
    auto pa = toSrgb8(a), pb = toSrgb8(b);
    Darkening d;
    for (size_t i = 0; i < a.depth.size(); ++i) {
        if (!std::isfinite(a.depth[i])) continue;
        ++d.hits;
        double delta = luma(pa, i) - luma(pb, i);
        d.meanDelta += delta;
        if (delta > threshold) ++d.darker;
    }
    if (d.hits) d.meanDelta /= double(d.hits);
    return d;
}

}  // namespace

TEST_CASE("colouring: surfaceColors in packets gives albedoAt's bits", "[shading][color]") {
    // Points near and on the set (where orbits run long) and far out, for every algebra and
    // every colouring; batch sizes that leave partial packets.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.4, 1.4);
    for (Algebra alg : test::ALGEBRAS)
        for (Coloring col : {Coloring::Potential, Coloring::OrbitTrap, Coloring::W, Coloring::Flat}) {
            Scene s;
            s.fractal.algebra = alg;
            s.fractal.mu = {-0.2, 0.8, 0.1, 0.05};
            s.shading.coloring = col;
            s.shading.trap = {0.1, -0.2, 0.3, 0};
            // Hit points of a real render, then random points.
            s.image = {48, 32};
            s.image.samples = 1;
            RenderOptions opt;
            opt.passes = true;
            Image img = render(s, opt);
            std::vector<ShadeInput> in;
            for (int y = 0; y < img.height; ++y)
                for (int x = 0; x < img.width; ++x)
                    if (img.pixel(x, y)[3] > 0) {
                        const float* a = img.auxPixel(x, y);
                        ShadeInput si;
                        si.point = {a[4], a[5], a[6], a[7]};
                        in.push_back(si);
                    }
            const size_t hits = in.size();
            for (int k = 0; k < 61; ++k) {
                ShadeInput si;
                si.point = {u(rng), u(rng), u(rng), u(rng)};
                in.push_back(si);
            }
            INFO("algebra " << int(alg) << " coloring " << int(col) << ", " << hits << " hit points");
            CHECK(hits > 20);
            std::vector<Vec3> got(in.size());
            std::vector<uint64_t> iters(in.size(), 5);
            surfaceColors(s, in.data(), in.size(), got.data(), iters.data());
            uint64_t total = 0;
            for (size_t i = 0; i < in.size(); ++i) {
                uint64_t want = 5;
                const Vec3 ref = albedoAt(s, in[i].point, want);
                INFO("point " << i);
                REQUIRE(got[i].r == ref.r);
                REQUIRE(got[i].g == ref.g);
                REQUIRE(got[i].b == ref.b);
                REQUIRE(iters[i] == want);
                total += want - 5;
            }
            if (col == Coloring::Potential || col == Coloring::OrbitTrap) CHECK(total > in.size());
        }
}

TEST_CASE("shading: depthNormalsRow gives depthNormal's ZBuffer4 normals bit for bit", "[shading]") {
    // Figure 5 small and off-centre, so the set meets the image's edges and has silhouettes,
    // shelves and lone pixels; tiles of every shape (the last column and row are partial).
    SceneDoc doc = loadSceneFile(test::sourcePath("examples/fig5.yaml"));
    Scene s = doc.scene;
    s.image.width = 101, s.image.height = 77;
    s.image.samples = 1;
    s.camera.target = {0.4, 0.3, 0, 0};
    Image img = renderDepth(s);
    Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
    int hits = 0, same = 0, edges = 0;
    forTiles(img.width, img.height, 1, nullptr, [&](int x0, int y0, int x1, int y1) {
        TileRays rays(cam, x0, y0, x1, y1);
        for (int y = y0; y < y1; ++y) {
            Vec3 row[SHADE_TILE];
            depthNormalsRow(img, cam, rays, y, x0, x1, row);
            for (int x = x0; x < x1; ++x) {
                if (!std::isfinite(img.depth[img.index(x, y)])) continue;
                ++hits;
                const Vec3 want = depthNormal(img, cam, rays, x, y, Normals::ZBuffer4);
                const Vec3& got = row[x - x0];
                INFO("pixel " << x << ", " << y);
                CHECK(got.x == want.x);
                CHECK(got.y == want.y);
                CHECK(got.z == want.z);
                same += got == want;
                // A neighbour off the image or missed: the one-sided and flat cases.
                edges += x == 0 || y == 0 || x == img.width - 1 || y == img.height - 1 ||
                         !std::isfinite(img.depth[img.index(std::min(x + 1, img.width - 1), y)]) ||
                         !std::isfinite(img.depth[img.index(x, std::min(y + 1, img.height - 1))]);
            }
        }
    });
    CHECK(hits > 2000);
    CHECK(edges > 50);
    CHECK(same == hits);
}

TEST_CASE("shading: the paper preset is the paper's Lambert + Phong, bit for bit", "[shading]") {
    // Figure 5 as examples/fig5.yaml gives it, recomputed here from the depth buffer with the
    // formula of section 5.2 as julia4d had it before the presets (in float since issue 36).
    SceneDoc doc = loadSceneFile(test::sourcePath("examples/fig5.yaml"));
    Scene s = doc.scene;
    s.image.width = 96, s.image.height = 72;
    s.image.samples = 1;  // the depth contract's rays only
    REQUIRE(s.shading.preset == Preset::Paper);
    Image img = render(s);
    Camera cam = makeCamera(s.camera, 96, 72);
    const Vec4 light = glm::normalize(Vec4(-1, 1, 1, 0));
    int hits = 0, same = 0;
    forTiles(96, 72, 1, nullptr, [&](int x0, int y0, int x1, int y1) {
        TileRays rays(cam, x0, y0, x1, y1);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const float* px = img.pixel(x, y);
                if (!std::isfinite(img.depth[img.index(x, y)])) {
                    same += px[0] == 0 && px[1] == 0 && px[2] == 0 && px[3] == 0;
                    continue;
                }
                ++hits;
                // In float, as the lighting computes since issue 36 (render/light_simd.h), with
                // its dot product's order ((x x' + y y') + (z z' + w w')) and x^32 by squaring.
                const glm::vec4 n(cam.toWorld(depthNormal(img, cam, rays, x, y, Normals::ZBuffer4)));
                const glm::vec4 back = -glm::vec4(cam.toWorld(rays(x, y))), l(light);
                auto dot = [](const glm::vec4& a, const glm::vec4& b) {
                    return (a.x * b.x + a.y * b.y) + (a.z * b.z + a.w * b.w);
                };
                const float d = dot(n, l), diffuse = std::max(0.0f, d);
                float shine = std::max(0.0f, dot((d + d) * n - l, back));
                for (int k = 0; k < 5; ++k) shine = shine * shine;  // ^32
                const float spec = diffuse > 0 ? shine : 0.0f;
                const glm::vec3 c = glm::vec3(0.85, 0.55, 0.3) * (0.1f + float(1.0 - 0.1) * diffuse) + 0.5f * spec;
                same += px[0] == c.r && px[1] == c.g && px[2] == c.b && px[3] == 1.0f;
            }
    });
    CHECK(hits > 1000);
    CHECK(same == 96 * 72);
}

TEST_CASE("shading: phongPower is std::pow to 1.5e-14, for whole and fractional exponents", "[shading]") {
    int checked = 0;
    for (double e : {1.0, 2.0, 7.0, 32.0, 40.0, 63.0, 64.0, 65.0, 1000.0, 0.5, 31.7})
        for (double x : {0.0, 1e-300, 1e-5, 0.1, 0.5, 0.9, 0.999, 0.999999, 1.0}) {
            const double want = std::pow(x, e), got = phongPower(x, e);
            INFO("x = " << x << ", shininess = " << e << ": " << got << " vs " << want);
            CHECK(std::abs(got - want) <= 1.5e-14 * want + 1e-300);
            ++checked;
        }
    CHECK(checked == 99);
    CHECK(phongPower(0.0, 32) == 0.0);
    CHECK(phongPower(1.0, 32) == 1.0);
}

TEST_CASE("shadows: a light from the camera's direction casts almost none", "[shading][shadows]") {
    Scene s = dusty();
    s.shading.ao = 0;
    s.shading.light.direction = {0, 0, 1, 0};  // toward the camera
    s.shading.shadows = Shadows::None;
    Image open = render(s);
    s.shading.shadows = Shadows::Hard;
    Image shadowed = render(s);
    Darkening d = darkening(open, shadowed, 0.5);
    INFO(d.darker << " of " << d.hits << " hit pixels darker");
    CHECK(d.hits > 3000);
    CHECK(d.darker <= d.hits / 100);
}

namespace {

/// Shadow rays from just before each visible hit of s (160x120) toward a side light, with the
/// shading pass's least step and penumbra bias, and whether membership every 0.001 along each
/// ray finds the set (the ground truth for hard shadows).
struct ShadowProbe {
    FieldPacket fp;
    Vec4 L;
    std::vector<float> x, y, z, w, t1, minStep, bias;
    std::vector<bool> blockedTruly;

    explicit ShadowProbe(const Scene& s, const Vec4& light = {-1, 1, 1, 0.25})
        : fp(fieldPacket(s.fractal)), L(glm::normalize(light)) {
        const Image depth = renderDepth(s);
        const Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
        for (int py = 0; py < s.image.height; ++py)
            for (int px = 0; px < s.image.width; ++px) {
                const double t = depth.depth[depth.index(px, py)];
                if (!std::isfinite(t)) continue;
                const Vec4 o = cam.eye + (t * (1 - 2e-3)) * cam.ray(px, py);  // a little before the hit
                if (insideSet(s.fractal, o)) continue;
                const double b = glm::dot(o, L), c = glm::dot(o, o) - 4.0;  // out to |p| = 2
                x.push_back(float(o.x)), y.push_back(float(o.y)), z.push_back(float(o.z)), w.push_back(float(o.w));
                t1.push_back(float(-b + std::sqrt(b * b - c)));
                minStep.push_back(float(5e-4 * t)), bias.push_back(float(2e-3 * t));
            }
        blockedTruly.resize(size());
        for (size_t i = 0; i < size(); ++i) {
            const Vec4 o(x[i], y[i], z[i], w[i]);
            bool blocked = false;
            for (double t = 1e-4; t < t1[i] && !blocked; t += 1e-3) blocked = insideSet(s.fractal, o + t * L);
            blockedTruly[i] = blocked;
        }
    }
    size_t size() const { return x.size(); }

    /// Each ray's visibility (shadowRays), and their applications of f added to `iterations`.
    /// maxSteps 0: the shading's (shadowSteps).
    std::vector<float> visibility(float tanAngle, float safety, float relax, uint64_t& iterations,
                                  int maxSteps = 0) const {
        const ShadowLight light{{float(L.x), float(L.y), float(L.z), float(L.w)}, tanAngle,
                                maxSteps ? maxSteps : shadowSteps(fp.algebra), safety, relax};
        std::vector<float> vis(size());
        std::vector<uint32_t> iters(size(), 0);
        shadowRays(fp, light, ShadowBatch{size(), x.data(), y.data(), z.data(), w.data(), t1.data(), minStep.data(),
                                          bias.data(), vis.data(), iters.data()});
        for (uint32_t k : iters) iterations += k;
        return vis;
    }

    /// How many hard shadow rays (visibility 0 or not) disagree with membership along the ray.
    size_t wrongRays(float safety, float relax, int maxSteps = 0) const {
        uint64_t iterations = 0;
        const std::vector<float> vis = visibility(0.0f, safety, relax, iterations, maxSteps);
        size_t wrong = 0;
        for (size_t i = 0; i < size(); ++i) wrong += (vis[i] == 0) != blockedTruly[i];
        return wrong;
    }
};

}  // namespace

TEST_CASE("shadows: relaxed steps shadow the rays that plain steps shadow", "[shading][shadows]") {
    // Shadow rays from just before the default set's visible surface toward a side light, marched
    // with plain steps (relax 1) and with SHADOW_RELAX: the same rays blocked for hard shadows as
    // membership every 0.001 along the ray finds, the same penumbra to within a few thousandths,
    // in fewer iterations.
    const ShadowProbe probe(dusty(160, 120));
    const size_t n = probe.size();
    REQUIRE(n > 3000);
    for (float tanAngle : {0.0f, float(std::tan(3 * M_PI / 180))}) {
        uint64_t itPlain = 0, itRelaxed = 0;
        const std::vector<float> plain = probe.visibility(tanAngle, 0.9f, 1.0f, itPlain);
        const std::vector<float> relaxed =
            probe.visibility(tanAngle, shadowSafety(Algebra::Quaternion), SHADOW_RELAX, itRelaxed);
        size_t blocked = 0, lit = 0, differ = 0, wrong = 0;
        double diff = 0;
        for (size_t i = 0; i < n; ++i) {
            blocked += plain[i] == 0, lit += plain[i] == 1;
            differ += (plain[i] == 0) != (relaxed[i] == 0);
            wrong += (relaxed[i] == 0) != probe.blockedTruly[i];
            diff += std::abs(double(plain[i]) - relaxed[i]);
        }
        INFO("tan " << tanAngle << ": " << n << " rays, " << blocked << " blocked, " << lit << " lit, " << differ
                    << " blocked by one only, " << wrong << " relaxed against membership; mean difference " << diff / n
                    << "; iterations " << itPlain << " -> " << itRelaxed);
        CHECK(blocked > n / 10);
        CHECK(differ <= n / 500);
        CHECK(diff / n < 0.003);
        CHECK(double(itRelaxed) < 0.9 * double(itPlain));
        if (tanAngle == 0) {
            CHECK(lit > n / 10);
            CHECK(wrong <= n / 1000);
        }
    }
}

TEST_CASE("shadows: shorter steps keep the occluders where zero divisors break the estimate", "[shading][shadows]") {
    // Hard shadows of the hypercomplex and cquat sets against membership every 0.001 along each
    // ray, toward a side light and toward the presets' key light: with the quaternions' 0.9 of
    // the estimate, rays step over occluders (5.9% and 3.7% of them toward the side light, 7% and
    // 2% toward the key light); with shadowSafety's share under 1% do (hypercomplex at 0.4 missed
    // 1.6% and 2.3%: the lit patches inside its studio frames' shadows).
    const Vec4 lights[2] = {{-1, 1, 1, 0.25}, {-1, 1, 1, 0}};
    for (Algebra alg : {Algebra::Hypercomplex, Algebra::CQuat})
        for (const Vec4& light : lights) {
            Scene s = dusty(160, 120);
            s.fractal.algebra = alg;
            const ShadowProbe probe(s, light);
            const size_t n = probe.size();
            REQUIRE(n > 3000);
            const size_t before = probe.wrongRays(0.9f, shadowRelax(alg)),
                         now = probe.wrongRays(shadowSafety(alg), shadowRelax(alg));
            INFO(int(alg) << ", light w " << light.w << ": " << n << " rays, wrong at 0.9: " << before << ", at "
                          << shadowSafety(alg) << ": " << now);
            CHECK(before > n / 70);
            CHECK(now <= n / 100);
            CHECK(now * 3 < before);
        }
}

TEST_CASE("shadows: grazing rays get the steps to reach their occluders", "[shading][shadows]") {
    // The commutative set's shadow rays against membership every 0.001 along each ray, toward a
    // side light and toward the presets' key light: with its steps (shadowSteps) and its share of
    // the estimate, under 1% wrong; with the 96 steps of before, a ray that grazes the set runs out
    // of steps before its occluder and counts as lit (4.2% wrong toward the key light).
    const Vec4 lights[2] = {{-1, 1, 1, 0.25}, {-1, 1, 1, 0}};
    for (const Vec4& light : lights) {
        Scene s = dusty(160, 120);
        s.fractal.algebra = Algebra::Commutative;
        const ShadowProbe probe(s, light);
        const size_t n = probe.size();
        REQUIRE(n > 3000);
        const Algebra alg = Algebra::Commutative;
        const int steps = shadowSteps(alg);
        const size_t few = probe.wrongRays(shadowSafety(alg), shadowRelax(alg), 96),
                     now = probe.wrongRays(shadowSafety(alg), shadowRelax(alg), steps);
        INFO("light w " << light.w << ": " << n << " rays, wrong with 96 steps: " << few << ", with " << steps << ": "
                        << now);
        CHECK(now <= n / 100);
        CHECK(now * 3 < few);
    }
}

TEST_CASE("shadows: soft shadows leave the light to rays that pass clear of the set", "[shading][shadows]") {
    // Soft shadows (2 degrees, the presets') toward the key light of the default view: of the
    // rays that membership every 0.001 along them finds clear, few come out darker than 0.6 (some
    // pass within the penumbra of the set). Quaternions 4.6%, hypercomplex 2.4%, cquat 2.1%; with
    // AO's distances (shadeGrowth) the penumbra would take the estimate's shortest values: 28%
    // and 11%. The commutative algebra's estimate is too often short: 15% (kept from growing).
    const float tan2 = float(std::tan(2 * M_PI / 180));
    for (Algebra a : test::ALGEBRAS) {
        Scene s = dusty(160, 120);
        s.fractal.algebra = a;
        const ShadowProbe probe(s, {-1, 1, 1, 0});
        uint64_t iterations = 0;
        const std::vector<float> vis = probe.visibility(tan2, shadowSafety(a), shadowRelax(a), iterations);
        size_t clear = 0, dark = 0;
        for (size_t i = 0; i < probe.size(); ++i) {
            if (probe.blockedTruly[i]) continue;
            ++clear;
            dark += vis[i] < 0.6f;
        }
        INFO(toString(a) << ": " << dark << " of " << clear << " clear rays darker than 0.6");
        CHECK(clear > 3000);
        CHECK(dark <= clear / (a == Algebra::Commutative ? 5 : 16));
    }
}

TEST_CASE("shadows: a side light darkens a share of the set", "[shading][shadows]") {
    Scene s = dusty();
    s.shading.ao = 0;
    s.shading.light.direction = {-1, 1, 1, 0};
    s.shading.shadows = Shadows::None;
    Image open = render(s);
    s.shading.shadows = Shadows::Hard;
    Image hard = render(s);
    Darkening d = darkening(open, hard, 20);
    INFO(d.darker << " of " << d.hits << " hit pixels darker by more than 20/255");
    CHECK(d.darker >= d.hits * 3 / 100);

    // Soft shadows are not hard ones: their penumbra lightens some shadow and darkens some light.
    s.shading.shadows = Shadows::Soft;
    Image soft = render(s);
    size_t differ = 0;
    auto ph = toSrgb8(hard), ps = toSrgb8(soft);
    for (size_t i = 0; i < ph.size(); ++i) differ += ph[i] != ps[i];
    INFO(differ << " channel values differ between hard and soft");
    CHECK(differ > ph.size() / 200);
}

TEST_CASE("shadows and AO leave a convex ball alone", "[shading][shadows][ao]") {
    // mu = 0: the set is a ball, which shadows nothing but itself beyond its terminator and
    // occludes nothing (the Newton estimate there is the distance itself, not half of it).
    Scene s = dusty(160, 120);
    s.fractal.mu = {0, 0, 0, 0};
    s.fractal.maxIterations = 12;
    s.shading.shadows = Shadows::None;
    s.shading.ao = 0;
    Image plain = render(s);
    s.shading.shadows = Shadows::Hard;
    Darkening sh = darkening(plain, render(s), 0.5);
    INFO("shadows: " << sh.darker << " of " << sh.hits);
    CHECK(sh.hits > 3000);
    CHECK(sh.darker <= sh.hits / 200);
    s.shading.shadows = Shadows::None;
    s.shading.ao = 1;
    Darkening ao = darkening(plain, render(s), 0.5);
    INFO("AO: mean change " << ao.meanDelta);
    CHECK(std::abs(ao.meanDelta) <= 4);
}

TEST_CASE("AO darkens the creases of the default scene", "[shading][ao]") {
    for (Algebra a : test::ALGEBRAS) {
        Scene s = dusty();
        s.fractal.algebra = a;
        s.shading.shadows = Shadows::None;
        s.shading.ao = 0;
        Image open = render(s);
        s.shading.ao = 0.8;
        Darkening d = darkening(open, render(s), 4);
        INFO(toString(a) << ": " << d.darker << " of " << d.hits << " hit pixels darker by more than 4/255");
        CHECK(d.darker >= d.hits / 10);
    }
}

TEST_CASE("AO takes the set's distance in every algebra", "[shading][ao]") {
    // AO's distance (fieldDistance) at points 0.02 before the visible hits, against the smallest
    // ball about each point that holds an inside sample (radii 1.2 times apart, 1500 samples
    // each): an upper bound on the distance. The median of bound / estimate must lie between 0.5
    // and 3: quaternions 1.7, hypercomplex 1.6, cquat 1.2, commutative 0.66. With |q'| grown by
    // 2|q| a step in every algebra it was 0.12 for hypercomplex numbers and 0.22 for cquat (AO
    // saw their set 5-8 times too far off and changed their frames by 0.1%).
    std::mt19937_64 rng(7);
    for (Algebra a : test::ALGEBRAS) {
        Scene s = dusty(96, 54);
        s.fractal.algebra = a;
        const Image depth = renderDepth(s);
        const Camera cam = makeCamera(s.camera, s.image.width, s.image.height);
        std::vector<float> x, y, z, w;
        for (int py = 1; py < s.image.height; py += 2)
            for (int px = 1; px < s.image.width; px += 2) {
                const double t = depth.depth[depth.index(px, py)];
                if (!std::isfinite(t) || x.size() >= 60) continue;
                const Vec4 p = cam.eye + (t - 0.02) * cam.ray(px, py);
                x.push_back(float(p.x)), y.push_back(float(p.y)), z.push_back(float(p.z)), w.push_back(float(p.w));
            }
        REQUIRE(x.size() == 60);
        std::vector<float> d(x.size());
        std::vector<uint32_t> iters(x.size(), 0);
        fieldDistance(fieldPacket(s.fractal), x.size(), x.data(), y.data(), z.data(), w.data(), d.data(), iters.data());
        std::vector<double> ratio;
        for (size_t i = 0; i < x.size(); ++i) {
            if (!(d[i] > 0)) continue;
            const Vec4 p(x[i], y[i], z[i], w[i]);
            double ball = 0;
            for (double r = 1e-4; r < 0.5 && !ball; r *= 1.2)
                for (int k = 0; k < 1500 && !ball; ++k)
                    if (insideSet(s.fractal, test::inBall(rng, p, r))) ball = r;
            if (ball) ratio.push_back(ball / d[i]);
        }
        std::sort(ratio.begin(), ratio.end());
        INFO(toString(a) << ": " << ratio.size() << " points");
        REQUIRE(ratio.size() >= 50);
        INFO("median of ball / estimate " << ratio[ratio.size() / 2]);
        CHECK(ratio[ratio.size() / 2] > 0.5);
        CHECK(ratio[ratio.size() / 2] < 3.0);
    }
}

TEST_CASE("the studio look is the same on every SIMD target and for any batch", "[shading][simd]") {
    Scene s = dusty(64, 48);
    Image best = render(s);
    // Every algebra: outside the quaternions AO and penumbrae take distances of their own.
    for (Algebra a : test::ALGEBRAS) {
        Scene sa = s;
        sa.fractal.algebra = a;
        const Image ref = a == Algebra::Quaternion ? best : render(sa);
        for (int64_t t : simdTargets()) {
            forceSimdTarget(t);
            INFO(toString(a) << " on " << simdTargetName(t));
            CHECK(render(sa).rgba == ref.rgba);
        }
        forceSimdTarget(0);
    }

    // One sample alone or among others: the same result, bit for bit.
    Camera cam = makeCamera(s.camera, 64, 48);
    ShadingContext ctx(s, cam);
    std::vector<ShadeInput> batch;
    for (int y = 0; y < 48; y += 3)
        for (int x = 0; x < 64; x += 3) {
            double t = best.depth[best.index(x, y)];
            if (!std::isfinite(t)) continue;
            ShadeInput in;
            in.dir = glm::normalize(cam.ray(x, y));
            in.point = cam.eye + t * in.dir;
            in.t = t;
            in.normal = -in.dir;
            batch.push_back(in);
        }
    // More than one chunk of the surface lighting (64 samples), and AO taps in other lanes.
    REQUIRE(batch.size() > 64);
    std::vector<ShadeResult> together(batch.size());
    shadeHits(ctx, batch.data(), batch.size(), together.data());
    for (size_t i = 0; i < batch.size(); i += 7) {
        ShadeResult alone = shadeHit(ctx, batch[i]);
        CHECK(alone.color == together[i].color);
        CHECK(alone.diffuse == together[i].diffuse);
        CHECK(alone.specular == together[i].specular);
        CHECK(alone.shadow == together[i].shadow);
        CHECK(alone.ao == together[i].ao);
        CHECK(alone.iterations == together[i].iterations);
    }
}

TEST_CASE("misses show the background gradient exactly, fog fades hits to its colour", "[shading]") {
    Scene s = dusty(40, 30);
    s.shading.background = {{0.2, 0.3, 0.4}, {0.0, 0.05, 0.1}};
    Image img = render(s);
    Camera cam = makeCamera(s.camera, 40, 30);
    ShadingContext ctx(s, cam);
    // Corners miss: top rows near the top colour, bottom rows near the bottom one.
    const float* top = img.pixel(0, 0);
    const float* bottom = img.pixel(0, 29);
    Vec3 want = missColor(ctx, glm::normalize(cam.ray(0, 0)));
    CHECK(top[0] == float(want.r));
    CHECK(top[2] == float(want.b));
    CHECK(top[3] == 0.0f);
    CHECK(top[2] > bottom[2]);
    CHECK(top[2] == Approx(0.4).margin(0.03));
    CHECK(bottom[2] == Approx(0.1).margin(0.03));

    s.shading.fog = {1000, 0, {0.7, 0.1, 0.9}};
    Image foggy = render(s);
    int hits = 0;
    for (size_t i = 0; i < foggy.depth.size(); ++i)
        if (foggy.rgba[i * 4 + 3] == 1.0f) {  // fully covered (silhouette pixels mix in the background)
            ++hits;
            CHECK(foggy.rgba[i * 4] == Approx(0.7));
            CHECK(foggy.rgba[i * 4 + 2] == Approx(0.9));
        }
    CHECK(hits > 50);
}

TEST_CASE("presets: explicit keys override the preset wherever they stand", "[shading][preset]") {
    Scene a = sceneFrom("shading: {ao: 0.3, preset: paper, shininess: 7}\n");
    CHECK(a.shading.preset == Preset::Paper);
    CHECK(a.shading.ao == 0.3);
    CHECK(a.shading.shininess == 7);
    CHECK(a.shading.shadows == Shadows::None);  // from paper
    CHECK(a.shading.tone == Tone::None);

    Scene d = sceneFrom("fractal: {max_iterations: 9}\n");  // no preset: studio
    CHECK(d.shading.preset == Preset::Studio);
    CHECK(d.shading.shadows == Shadows::Soft);
    CHECK(d.shading.ao > 0);

    // --set shading.preset keeps what the file set explicitly.
    SceneDoc doc = loadSceneText("shading:\n  fog: {density: 0.5}\n  background: [0.1, 0.2, 0.3]\n", "f");
    CHECK(doc.scene.shading.background.top == Vec3(0.1, 0.2, 0.3));
    CHECK(doc.scene.shading.background.bottom == Vec3(0.1, 0.2, 0.3));
    applyOverride(doc, "shading.preset=paper", 1);
    CHECK(doc.scene.shading.preset == Preset::Paper);
    CHECK(doc.scene.shading.fog.density == 0.5);
    CHECK(doc.scene.shading.background.top == Vec3(0.1, 0.2, 0.3));
    CHECK(doc.scene.shading.ao == 0);
    CHECK(doc.scene.shading.tone == Tone::None);
}

TEST_CASE("shading keys are validated with their location", "[shading][errors]") {
    auto message = [](const std::string& yaml) {
        try {
            loadSceneText(yaml, "s.yaml");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(message("shading:\n  ao: 2\n") == "s.yaml:2:7: error: shading.ao: 2 is out of range [0, 1]");
    CHECK(message("shading:\n  preset: glossy\n")
              .find("s.yaml:2:11: error: shading.preset: expected one of studio paper") == 0);
    CHECK(message("shading:\n  fog: {color: [0, -1, 0]}\n")
              .find("s.yaml:2:16: error: shading.fog.color: -1 is negative") == 0);
    CHECK(message("shading:\n  shadows: sharp\n").find("error: shading.shadows: expected one of none hard soft") !=
          std::string::npos);
    CHECK(message("shading:\n  ao_radius: 0\n").find("error: shading.ao_radius: must be positive") !=
          std::string::npos);
    CHECK(
        message("shading:\n  fill: {direction: [0, 0, 0, 0]}\n").find("shading.fill.direction: must not be the zero") !=
        std::string::npos);
}

TEST_CASE("colourings are functions of the hit point", "[shading]") {
    // Each colouring gives a point its colour whatever else is rendered: one thread walking the
    // tiles in order and three taking them as they come give the same bytes (state kept across
    // pixels or per thread would differ), and each non-flat colouring differs from flat (w's with the camera
    // tilted, so its frame is another one).
    Scene s = dusty(48, 36);
    s.shading.coloring = Coloring::Flat;
    Image flat = render(s);
    RenderOptions one, three;
    one.threads = 1;
    three.threads = 3;
    for (auto c : {Coloring::Potential, Coloring::OrbitTrap, Coloring::W}) {
        INFO("colouring " << int(c));
        s.shading.coloring = c;
        if (c == Coloring::W) s.camera.target.w = 0.3;  // rays tilt into w
        Image a = render(s, one), b = render(s, three);
        CHECK(a.rgba == b.rgba);
        if (c != Coloring::W) CHECK(a.rgba != flat.rgba);
    }
}
