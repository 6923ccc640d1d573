// The float lighting kernels (render/light_simd.h): their formula lane by lane on every SIMD
// target, and whole frames through them the same on every target and thread count.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "render/light_simd.h"
#include "render/renderer.h"
#include "render/simd_target.h"
#include "timeline/scene_doc.h"
#include "util.h"

using namespace j4d;

namespace {

/// The lighting of one sample in scalar float, operation for operation as light_simd.h states it
/// (a multiply and an add always apart).
struct Lit {
    float color[3], diffuse[3], specular[3], shadow;
};

Lit lightOne(const LightLook& p, const float n[4], const float dir[4], const float al[3], const float vis[2],
             float occ, float fog) {
    Lit r{};
    float lit[3] = {0, 0, 0}, shine[3] = {0, 0, 0};
    r.shadow = 1;
    const float b[4] = {-dir[0], -dir[1], -dir[2], -dir[3]};
    for (int l = 0; l < 2; ++l) {
        const LightLook::Light& L = p.light[l];
        if (!L.on) continue;
        const float* ld = L.dir;
        const float d = (n[0] * ld[0] + n[1] * ld[1]) + (n[2] * ld[2] + n[3] * ld[3]);
        const float diffuse = std::max(0.0f, d), k = d + d;
        float rf[4];
        for (int c = 0; c < 4; ++c) rf[c] = k * n[c] - ld[c];
        float x = std::max(0.0f, (rf[0] * b[0] + rf[1] * b[1]) + (rf[2] * b[2] + rf[3] * b[3]));
        float power = 1;
        if (p.wholeExponent)
            for (unsigned e = p.wholeExponent; e; e >>= 1, x = x * x) {
                if (e & 1) power = power * x;
            }
        else
            power = std::pow(x, p.shininess);
        const float v = L.shadowed ? vis[l] : occ;
        const float spec = diffuse > 0 ? power : 0.0f;
        const float kd = (L.intensity * diffuse) * v, ks = (L.intensity * spec) * v;
        for (int c = 0; c < 3; ++c) lit[c] = lit[c] + L.color[c] * kd, shine[c] = shine[c] + L.color[c] * ks;
        if (l == 0) r.shadow = diffuse > 0 ? vis[0] : 0.0f;
    }
    const float up = 0.5f + 0.5f * n[1];
    for (int c = 0; c < 3; ++c) {
        float amb = p.hemisphere ? p.ambient * (p.ground[c] * (1 - up) + p.sky[c] * up) : p.ambient * p.sky[c];
        if (p.ao) amb = amb * occ;
        r.diffuse[c] = al[c] * (amb + p.oneMinusAmbient * lit[c]);
        r.specular[c] = p.metallic ? (p.specularColor[c] * p.keep + al[c] * p.metal) * (p.specular * shine[c])
                                   : p.specularColor[c] * (p.specular * shine[c]);
        float col = r.diffuse[c] + r.specular[c];
        if (p.exposure) col = col * p.exposureScale;
        if (p.filmic) {
            const float x = std::max(0.0f, col);
            col = std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
        }
        if (p.fog) col = col * (1 - fog) + p.fogColor[c] * fog;
        r.color[c] = col;
    }
    return r;
}

float unit(std::mt19937& rng) {
    return std::uniform_real_distribution<float>(0, 1)(rng);
}

/// A random unit 4-vector.
void unitVector(std::mt19937& rng, float* v) {
    std::normal_distribution<float> g;
    float s = 0;
    for (int c = 0; c < 4; ++c) v[c] = g(rng), s += v[c] * v[c];
    for (int c = 0; c < 4; ++c) v[c] /= std::sqrt(s);
}

/// Lights with both lights on, one shadowed, and every option of the look either way.
LightLook someLook(int variant) {
    LightLook p;
    const float key[4] = {-0.57f, 0.57f, 0.57f, 0.1f}, fill[4] = {0.6f, -0.2f, 0.7f, -0.3f};
    for (int c = 0; c < 4; ++c) p.light[0].dir[c] = key[c], p.light[1].dir[c] = fill[c];
    p.light[0] = {true, true, {key[0], key[1], key[2], key[3]}, {1.0f, 0.95f, 0.9f}, 1.1f};
    p.light[1] = {variant != 2, variant == 1, {fill[0], fill[1], fill[2], fill[3]}, {0.4f, 0.5f, 0.7f}, 0.35f};
    p.ambient = 0.2f, p.oneMinusAmbient = 0.8f;
    p.hemisphere = variant != 1;
    const float sky[3] = {0.5f, 0.6f, 0.9f}, ground[3] = {0.3f, 0.25f, 0.2f};
    for (int c = 0; c < 3; ++c) p.sky[c] = sky[c], p.ground[c] = ground[c], p.fogColor[c] = 0.1f * float(c + 1);
    p.ao = variant != 2;
    p.specular = 0.6f;
    p.metallic = variant != 1, p.metal = 0.7f, p.keep = 0.3f;
    p.exposure = variant == 0, p.exposureScale = 1.4142135f;
    p.filmic = variant != 2;
    p.wholeExponent = variant == 1 ? 0 : 40, p.shininess = variant == 1 ? 31.7f : 40.0f;
    p.fog = variant == 0;
    return p;
}

}  // namespace

TEST_CASE("float lighting: lightSamples, occlusionLanes and backgroundLanes are their formula, lane by lane",
          "[shading][simd]") {
    // Batch sizes that leave partial vectors on every target; random samples, normals facing
    // every way (some away from the lights, some past the highlight).
    std::mt19937 rng(36);
    const size_t n = 77;
    std::vector<float> nrm[4], dir[4], al[3], vis[2], occ(n), fog(n);
    for (auto* v : {&nrm[0], &nrm[1], &nrm[2], &nrm[3], &dir[0], &dir[1], &dir[2], &dir[3], &al[0], &al[1], &al[2],
                    &vis[0], &vis[1]})
        v->resize(n);
    for (size_t i = 0; i < n; ++i) {
        float a[4], d[4];
        unitVector(rng, a), unitVector(rng, d);
        for (int c = 0; c < 4; ++c) nrm[c][i] = a[c], dir[c][i] = d[c];
        for (int c = 0; c < 3; ++c) al[c][i] = unit(rng);
        vis[0][i] = unit(rng), vis[1][i] = unit(rng), occ[i] = unit(rng), fog[i] = unit(rng);
    }
    std::vector<int64_t> targets = simdTargets();
    REQUIRE(!targets.empty());
    int checked = 0, lit = 0;
    for (int64_t t : targets) {
        forceSimdTarget(t);
        INFO("on " << simdTargetName(t));
        for (int variant = 0; variant < 3; ++variant) {
            const LightLook p = someLook(variant);
            std::vector<float> out[10];
            for (auto& o : out) o.assign(n, -1.0f);
            LightBatch b;
            b.count = n;
            b.nx = nrm[0].data(), b.ny = nrm[1].data(), b.nz = nrm[2].data(), b.nw = nrm[3].data();
            b.dx = dir[0].data(), b.dy = dir[1].data(), b.dz = dir[2].data(), b.dw = dir[3].data();
            for (int c = 0; c < 3; ++c)
                b.albedo[c] = al[c].data(), b.color[c] = out[c].data(), b.diffuse[c] = out[3 + c].data(),
                b.specular[c] = out[6 + c].data();
            b.vis[0] = vis[0].data(), b.vis[1] = vis[1].data(), b.occlusion = occ.data(), b.fog = fog.data();
            b.shadow = out[9].data();
            lightSamples(p, b);
            for (size_t i = 0; i < n; ++i) {
                const float nv[4] = {nrm[0][i], nrm[1][i], nrm[2][i], nrm[3][i]};
                const float dv[4] = {dir[0][i], dir[1][i], dir[2][i], dir[3][i]};
                const float av[3] = {al[0][i], al[1][i], al[2][i]}, vv[2] = {vis[0][i], vis[1][i]};
                const Lit want = lightOne(p, nv, dv, av, vv, occ[i], fog[i]);
                INFO("variant " << variant << ", sample " << i);
                for (int c = 0; c < 3; ++c) {
                    REQUIRE(out[c][i] == want.color[c]);
                    REQUIRE(out[3 + c][i] == want.diffuse[c]);
                    REQUIRE(out[6 + c][i] == want.specular[c]);
                }
                REQUIRE(out[9][i] == want.shadow);
                lit += want.specular[0] > 0;
                ++checked;
            }
        }

        // The occlusion of four taps (tap-major rows), and the background of misses.
        std::vector<float> dist(4 * n), got(n, -1.0f);
        for (auto& d : dist) d = 0.12f * unit(rng) - 0.01f;
        occlusionLanes(n, 4, dist.data(), 0.1f, 0.8f, got.data());
        const float most = ((1.0f + 1.0f / 2) + 1.0f / 3) + 1.0f / 4;
        for (size_t i = 0; i < n; ++i) {
            float s = 0;
            for (int j = 1; j <= 4; ++j) {
                const float h = 0.1f * float(j) / 4.0f;
                s = s + std::clamp((h - dist[size_t(j - 1) * n + i]) / h, 0.0f, 1.0f) / float(j);
            }
            REQUIRE(got[i] == 1.0f - 0.8f * std::min(1.0f, s / most));
        }
        BackgroundLook bg{{0.2f, 0.3f, 0.4f}, {0.0f, 0.05f, 0.1f}, 0.36f};
        std::vector<float> up(n), fw(n), rgb[3];
        for (auto& c : rgb) c.assign(n, -1.0f);
        for (size_t i = 0; i < n; ++i) up[i] = 0.8f * unit(rng) - 0.4f, fw[i] = 1.2f * unit(rng) - 0.2f;
        backgroundLanes(bg, n, up.data(), fw.data(), rgb[0].data(), rgb[1].data(), rgb[2].data());
        for (size_t i = 0; i < n; ++i) {
            const float y = fw[i] > 0 ? up[i] / (fw[i] * bg.tanHalfFov) : up[i];
            const float s = std::clamp(0.5f + 0.5f * y, 0.0f, 1.0f);
            for (int c = 0; c < 3; ++c) REQUIRE(rgb[c][i] == bg.bottom[c] * (1 - s) + bg.top[c] * s);
        }
    }
    forceSimdTarget(0);
    CHECK(checked == int(targets.size() * 3 * n));
    CHECK(lit > int(targets.size()) * 20);  // highlights seen, not only dark samples
}

TEST_CASE("float lighting: the same frames on every SIMD target and thread count, studio and paper",
          "[shading][simd]") {
    // The studio look with fog, a metallic highlight of a shininess that is no whole number and
    // the gradient background; the paper look. Four adaptive samples a pixel: the refinement's
    // hits and misses go through the kernels too. The passes as well as the colours.
    Scene studio;
    studio.fractal.mu = {-0.2, 0.8, 0, 0};
    studio.image = {64, 48};
    studio.image.samples = 4;
    studio.shading.fog = {0.5, 2.2, {0.1, 0.12, 0.2}};
    studio.shading.shininess = 37.5;
    studio.shading.metallic = 0.5;
    REQUIRE(studio.shading.background.top != studio.shading.background.bottom);
    SceneDoc doc = loadSceneFile(test::sourcePath("examples/fig5.yaml"));
    Scene paper = doc.scene;
    paper.image = {64, 48};
    paper.image.samples = 4;
    REQUIRE(paper.shading.preset == Preset::Paper);
    for (const Scene* s : {&studio, &paper}) {
        RenderOptions opt;
        opt.passes = true;
        opt.threads = 1;
        const Image ref = render(*s, opt);
        for (int64_t t : simdTargets()) {
            forceSimdTarget(t);
            for (int threads : {1, 2}) {
                INFO((s == &studio ? "studio" : "paper") << " on " << simdTargetName(t) << ", " << threads
                                                          << " thread(s)");
                opt.threads = threads;
                const Image img = render(*s, opt);
                CHECK(img.rgba == ref.rgba);
                CHECK(img.aux == ref.aux);
            }
        }
        forceSimdTarget(0);
    }
}
