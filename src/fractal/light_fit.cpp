#include "fractal/light_fit.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/once_cache.h"
#include "core/parallel.h"
#include "fractal/fit_simd.h"
#include "fractal/palette_fit.h"
#include "fractal/queries.h"

namespace j4d {

#include "fractal/occlusion-inl.h"

namespace {

// In units of the set's bounding radius R: the normals' central-difference step, the shadow
// ray's start off the surface and its least step (about what the renderer uses for the default
// camera, 3 units away: shading's SHADOW_OFFSET and SHADOW_MIN_STEP of t).
constexpr double NORMAL_STEP = 1e-5;
constexpr double SHADOW_START = 3e-3;
constexpr double SHADOW_MIN_STEP = 7e-4;
constexpr int SHADOW_STEPS = 160;    // then it counts as lit, as the renderer's rays do
constexpr double SHADOW_SAFETY = 0.9;
constexpr int AO_TAPS = 4;           // as render/lighting.cpp's occlusion
constexpr int LINES = 2048;          // of the fit's lines, in the section w = 0
// The share of the light a set loses beyond the default set's that the fill gives back: what
// one bounce off the folds returns, about the palette's mean albedo (the whole of it flattened
// the deep sets' shading: mu = (-0.2, 0.8) at n = 20 came out 1.07x the default scene's luma).
constexpr double BOUNCE = 0.5;

/// The default scene's set, which every set's light is measured against.
FractalParams referenceSet() {
    FractalParams f;
    f.algebra = Algebra::Quaternion;
    f.mu = {-0.2, 0.8, 0, 0};
    f.maxIterations = 8;
    f.bailout = 4;
    return f;
}

bool keyCastsShadows(const ShadingParams& sh) {
    return sh.shadows != Shadows::None && sh.light.shadows == Toggle::On && sh.light.intensity > 0;
}

/// Parameter where the ray o + t d (|d| = 1) leaves the sphere of radius R about the origin.
double sphereExit(const Vec4& o, const Vec4& d, double R) {
    const double b = glm::dot(o, d), c = glm::dot(o, o) - R * R, disc = b * b - c;
    return disc > 0 ? std::max(0.0, -b + std::sqrt(disc)) : 0.0;
}

/// The key light's visibility from p along the unit L: 0 where a sample lands inside the set;
/// soft shadows take the penumbra estimate min d / (tan (t + start)) and smooth its edge as the
/// renderer does (render/lighting.cpp).
double keyVisibility(const FractalParams& f, const Vec4& p, const Vec4& L, double R, double tanSoft, double start) {
    const double end = sphereExit(p, L, R);
    double t = 0, v = 1;
    for (int s = 0; s < SHADOW_STEPS && t < end; ++s) {
        const double d = distanceEstimate(f, p + t * L, DEForm::Level);
        if (!(d > 0)) return 0;
        if (tanSoft > 0) v = std::min(v, d / (tanSoft * (t + start)));
        t += std::max(SHADOW_SAFETY * d, SHADOW_MIN_STEP * R);
    }
    v = std::clamp(v, 0.0, 1.0);
    return tanSoft > 0 ? v * v * (3 - 2 * v) : v;
}

struct ScalarOps {
    double set(double x) const { return x; }
    double min(double a, double b) const { return std::min(a, b); }
    double max(double a, double b) const { return std::max(a, b); }
};

/// The same points' terms as measureLight's scalar loop, for points [begin, end), with every
/// query in SIMD lanes (fractal/fit_simd.h): the normals' eight field samples of each point in
/// one batch, the shadow rays marched side by side (a step of every ray still going a batch),
/// the occlusion taps in one batch. The arithmetic around the queries is the scalar loop's.
void lightLanes(const FractalParams& f, const ShadingParams& sh, const std::vector<BoundarySample>& points,
                size_t begin, size_t end, double R, const Vec4& L, bool shadows, double tanSoft,
                std::vector<double>& weight, std::vector<double>& lit, std::vector<double>& occl) {
    const size_t count = end - begin;
    const double h = NORMAL_STEP * R, start = SHADOW_START * R;
    PointRows batch;
    for (size_t i = begin; i < end; ++i)
        for (int c = 0; c < 4; ++c) {
            Vec4 e(0);
            e[c] = h;
            batch.push(points[i].point + e);
            batch.push(points[i].point - e);
        }
    std::vector<double> field(batch.size());
    potentialLanes(f, batch, field.data());
    struct Ray {
        size_t i;
        Vec4 o;
        double end, t = 0, v = 1;
        int steps = 0;
        bool going = true, dark = false;
    };
    std::vector<Ray> rays;
    std::vector<Vec4> normal(count);
    std::vector<uint8_t> valid(count, 0);
    for (size_t i = begin; i < end; ++i) {
        const Vec4& p = points[i].point;
        const double mass = points[i].weight;
        Vec4 g(0);
        for (int c = 0; c < 4; ++c) g[c] = field[8 * (i - begin) + size_t(2 * c)] - field[8 * (i - begin) + size_t(2 * c + 1)];
        if (!(glm::length(g) > 0)) continue;
        const Vec4 n = glm::normalize(g);
        normal[i - begin] = n;
        valid[i - begin] = 1;
        const double facing = glm::dot(n, L);
        if (facing > 0) {
            weight[i] = mass * facing;
            if (shadows) {
                Ray r;
                r.i = i;
                r.o = p + start * n;
                r.end = sphereExit(r.o, L, R);
                rays.push_back(r);
            } else
                lit[i] = mass * facing * 1.0;  // the scalar loop's product, a visibility of 1
        }
    }
    // keyVisibility, every ray a step a batch.
    std::vector<double> dist;
    std::vector<size_t> live;
    for (;;) {
        batch.clear();
        live.clear();
        for (size_t k = 0; k < rays.size(); ++k) {
            Ray& r = rays[k];
            if (!r.going) continue;
            if (!(r.steps < SHADOW_STEPS && r.t < r.end)) {
                r.going = false;
                continue;
            }
            live.push_back(k);
            batch.push(r.o + r.t * L);
        }
        if (live.empty()) break;
        dist.resize(batch.size());
        distanceLanes(f, batch, dist.data());
        for (size_t b = 0; b < live.size(); ++b) {
            Ray& r = rays[live[b]];
            const double d = dist[b];
            if (!(d > 0)) {
                r.dark = true, r.going = false;
                continue;
            }
            if (tanSoft > 0) r.v = std::min(r.v, d / (tanSoft * (r.t + start)));
            r.t += std::max(SHADOW_SAFETY * d, SHADOW_MIN_STEP * R);
            ++r.steps;
        }
    }
    for (const Ray& r : rays) {
        double v = 0;
        if (!r.dark) {
            v = std::clamp(r.v, 0.0, 1.0);
            v = tanSoft > 0 ? v * v * (3 - 2 * v) : v;
        }
        const double facing = glm::dot(normal[r.i - begin], L);
        lit[r.i] = points[r.i].weight * facing * v;
    }
    if (!(sh.ao > 0)) return;
    batch.clear();
    for (size_t i = begin; i < end; ++i)
        if (valid[i - begin])
            for (int j = 1; j <= AO_TAPS; ++j) batch.push(points[i].point + aoTapHeight(sh.aoRadius, j, AO_TAPS) * normal[i - begin]);
    dist.resize(batch.size());
    distanceLanes(f, batch, dist.data());
    for (size_t i = begin, k = 0; i < end; ++i)
        if (valid[i - begin]) {
            occl[i] = aoFactor<double, double>(ScalarOps{}, AO_TAPS, sh.aoRadius, sh.ao, [&](int j) { return dist[k + size_t(j - 1)]; });
            k += AO_TAPS;
        }
}

}  // namespace

LightKept measureLight(const FractalParams& f, const ShadingParams& sh, FitPath path) {
    const std::vector<BoundarySample> points = boundaryPoints(f, true, LINES, path);
    const double R = boundingRadius(f);
    const Vec4 L = glm::normalize(sh.light.direction);
    const bool shadows = keyCastsShadows(sh);
    const double tanSoft = sh.shadows == Shadows::Soft ? std::tan(sh.shadowSoftness * M_PI / 180) : 0.0;
    // Per point: the Lambert weight, the weighted visibility and the occlusion factor, gathered
    // in the points' order so that the sums do not depend on the threads.
    std::vector<double> weight(points.size(), 0), lit(points.size(), 0), occl(points.size(), 1);
    parallelRanges(0, points.size(), 16, [&](size_t begin, size_t end) {
        if (path == FitPath::Lanes) {
            lightLanes(f, sh, points, begin, end, R, L, shadows, tanSoft, weight, lit, occl);
            return;
        }
        for (size_t i = begin; i < end; ++i) {
            const Vec4& p = points[i].point;
            const double mass = points[i].weight;
            Vec4 g(0);
            const double h = NORMAL_STEP * R;
            for (int c = 0; c < 4; ++c) {
                Vec4 e(0);
                e[c] = h;
                g[c] = fieldPotential(f, p + e) - fieldPotential(f, p - e);
            }
            if (!(glm::length(g) > 0)) continue;
            const Vec4 n = glm::normalize(g);
            const double facing = glm::dot(n, L);
            if (facing > 0) {
                weight[i] = mass * facing;
                const double start = SHADOW_START * R;
                lit[i] = mass * facing * (shadows ? keyVisibility(f, p + start * n, L, R, tanSoft, start) : 1.0);
            }
            if (sh.ao > 0)
                occl[i] = aoFactor<double, double>(ScalarOps{}, AO_TAPS, sh.aoRadius, sh.ao, [&](int j) {
                    return distanceEstimate(f, p + aoTapHeight(sh.aoRadius, j, AO_TAPS) * n, DEForm::Level);
                });
        }
    });
    double w = 0, l = 0, o = 0, m = 0;
    for (size_t i = 0; i < points.size(); ++i)
        w += weight[i], l += lit[i], o += points[i].weight * occl[i], m += points[i].weight;
    LightKept k;
    if (w > 0) k.key = l / w;
    if (m > 0) k.occlusion = o / m;
    return k;
}

LightFill lightFill(const LightKept& set, const LightKept& reference) {
    auto share = [](double s, double r) { return s < r && s < 1 ? BOUNCE * (r - s) / (1 - s) : 0.0; };
    return {share(set.key, reference.key), share(set.occlusion, reference.occlusion)};
}

LightFill sceneLightFill(const Scene& scene) {
    const ShadingParams& sh = scene.shading;
    if (sh.palette.fit != PaletteFitMode::Scene) return {};
    if (sh.coloring != Coloring::Potential && sh.coloring != Coloring::OrbitTrap) return {};  // as the palette fit
    if (!keyCastsShadows(sh) && !(sh.ao > 0)) return {};
    const FractalParams reference = referenceSet();
    if (sameSet(scene.fractal, reference)) return {};
    // Cached per set and lighting (the reference's too): the most recent last.
    struct Key {
        FractalParams f;
        Vec4 light;
        Shadows shadows;
        bool keyShadows;
        double softness, ao, aoRadius;
    };
    static OnceCache<Key, LightKept> cache(16);
    auto kept = [&](const FractalParams& f) {
        const Key key{f, sh.light.direction, sh.shadows, keyCastsShadows(sh), sh.shadowSoftness, sh.ao, sh.aoRadius};
        auto same = [](const Key& a, const Key& b) {
            return sameSet(a.f, b.f) && a.light == b.light && a.shadows == b.shadows && a.keyShadows == b.keyShadows &&
                   a.softness == b.softness && a.ao == b.ao && a.aoRadius == b.aoRadius;
        };
        return *cache.get(key, same, [&] { return measureLight(f, sh); });
    };
    return lightFill(kept(scene.fractal), kept(reference));
}

}  // namespace j4d
