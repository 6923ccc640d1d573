// Surface colour (the albedo): flat, palettes over the position, the potential or an orbit trap
// (render/color_orbit_simd.h), the last two through the set's palette fit (fractal/palette_fit.h);
// a function of the point alone, and for a cut sample of the interior behind it along the ray.
#include "render/shading.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/check.h"
#include "fractal/detail.h"
#include "fractal/palette_fit.h"
#include "fractal/queries.h"
#include "render/color_orbit_simd.h"
#include "render/march.h"

namespace j4d {

namespace {

// Cut samples are coloured by the interior: INTERIOR_TAPS points along the ray behind the hit,
// the deepest INTERIOR_DEPTH of the set's bounding radius in, averaged with the hit's own colour.
constexpr int INTERIOR_TAPS = 6;
constexpr double INTERIOR_DEPTH = 0.2;

Vec3 paletteColor(const PaletteParams& p, double v) {
    double s = std::clamp(p.offset + p.scale * v, 0.0, 1.0);
    if (!std::isfinite(s)) s = 0;
    return s < 0.5 ? glm::mix(p.low, p.mid, 2 * s) : glm::mix(p.mid, p.high, 2 * s - 1);
}

/// The palette colour of what colorOrbits gives for potential (a distance, on a log scale) or
/// orbit_trap (a distance) colouring, through the set's fit where there is one.
Vec3 orbitColor(const ShadingParams& sh, double value, const QuantileMap* fit) {
    const double v = sh.coloring == Coloring::Potential ? std::log10(std::max(value, 1e-12)) : value;
    return paletteColor(sh.palette, fit ? (*fit)(v) : v);
}

/// The palette fit of the scene's set at m iterations (fractal.detail: pixel's levels).
/// Kept per thread, for the levels of the last frames (the fits themselves are computed once,
/// fractal/palette_fit.h).
std::shared_ptr<const PaletteFit> levelFit(const Scene& scene, int m) {
    struct Kept {
        FractalParams f;
        Coloring coloring;
        Vec4 trap;
        std::shared_ptr<const PaletteFit> fit;
    };
    thread_local std::vector<Kept> kept;
    const FractalParams& f = scene.fractal;
    const ShadingParams& sh = scene.shading;
    for (const Kept& k : kept)
        if (k.f.maxIterations == m && k.f.algebra == f.algebra && k.f.mu == f.mu && k.f.bailout == f.bailout &&
            k.coloring == sh.coloring && k.trap == sh.trap)
            return k.fit;
    Scene s = scene;
    s.fractal.maxIterations = m;
    s.fractal.detail = Detail::Fixed;
    if (kept.size() >= 40) kept.erase(kept.begin());
    kept.push_back({s.fractal, sh.coloring, sh.trap, scenePaletteFit(s)});
    return kept.back().fit;
}

}  // namespace

// A function of the point alone, so the colour cannot flicker under antialiasing or camera moves.
Vec3 albedoAt(const Scene& scene, const Vec4& p, uint64_t& iters) {
    const ShadingParams& sh = scene.shading;
    const FractalParams& f = scene.fractal;
    switch (sh.coloring) {
        case Coloring::Flat:
            return sh.color;
        case Coloring::W:
            return paletteColor(sh.palette, p.w);
        case Coloring::Potential: {
            // The potential's Newton distance from the hit to the limit set J, G / |grad G| =
            // |q_m| ln|q_m| / |q'_m|, with the orbit followed past n to |q| = 1e4 (log scale):
            // thin tips and creases lie close to J, round bulbs far from it.
            double d = withAlgebra(f.algebra, [&](auto alg) {
                using A = decltype(alg);
                Q4<double> q = toQ(p), mu = toQ(f.mu);
                double dr = 1, r2 = norm2(q);
                for (int k = 1; k <= f.maxIterations + 12 && r2 <= DE_RADIUS2; ++k) {
                    dr *= 2 * A::NORM_MUL_BOUND * std::sqrt(r2);
                    q = A::sqr(q) + mu;
                    r2 = norm2(q);
                    ++iters;
                }
                double r = std::sqrt(r2);
                return r > 1 ? r * std::log(r) / dr : 0.0;
            });
            const auto fit = scenePaletteFit(scene);
            return orbitColor(sh, d, fit ? &fit->surface : nullptr);
        }
        case Coloring::OrbitTrap: {
            // The orbit's closest approach to the trap point, over q_0 .. q_n (until it escapes).
            double m = withAlgebra(f.algebra, [&](auto alg) {
                using A = decltype(alg);
                Q4<double> q = toQ(p), mu = toQ(f.mu), trap = toQ(sh.trap);
                auto dist = [&](const Q4<double>& a) {
                    Q4<double> d{a.r - trap.r, a.i - trap.i, a.j - trap.j, a.k - trap.k};
                    return std::sqrt(norm2(d));
                };
                double best = dist(q), b2 = f.bailout * f.bailout;
                for (int k = 1; k <= f.maxIterations; ++k) {
                    q = A::sqr(q) + mu;
                    ++iters;
                    if (norm2(q) > b2) break;
                    best = std::min(best, dist(q));
                }
                return best;
            });
            const auto fit = scenePaletteFit(scene);
            return orbitColor(sh, m, fit ? &fit->surface : nullptr);
        }
    }
    return sh.color;
}

void surfaceColors(const Scene& scene, const ShadeInput* in, size_t n, Vec3* out, uint64_t* iters) {
    const ShadingParams& sh = scene.shading;
    if (sh.coloring != Coloring::Potential && sh.coloring != Coloring::OrbitTrap) {
        for (size_t i = 0; i < n; ++i) out[i] = albedoAt(scene, in[i].point, iters[i]);
        return;
    }
    const FractalParams& f = scene.fractal;
    ColorOrbit co;
    co.algebra = f.algebra;
    for (int c = 0; c < 4; ++c) co.mu[c] = f.mu[c];
    // fractal.detail: pixel: the orbit goes as deep as the levels do, and a hit at level nu takes
    // the fits of the sets at floor(nu) and floor(nu) + 1 iterations, blended by nu's fraction, so
    // that a close-up's surface spreads over the palette as the whole set's does at n.
    const bool pixel = f.detail == Detail::Pixel;
    co.maxIterations = pixel ? f.maxIterations + DETAIL_HEADROOM : f.maxIterations;
    co.bailout = f.bailout;
    const DetailLevel level =
        detailLevel(f, 2 * std::tan(scene.camera.fov * M_PI / 360) / scene.image.height, boundingRadius(f));
    co.radius2 = DE_RADIUS2;
    const double trap[4] = {sh.trap.x, sh.trap.y, sh.trap.z, sh.trap.w};
    if (sh.coloring == Coloring::OrbitTrap) co.trap = trap;
    // A cut sample (a cut plane's face, or the near clip with the eye inside) takes its colour
    // from the interior behind it: its own value and INTERIOR_TAPS points along the ray, all
    // through the fit's interior map, in the same packets as the surface samples.
    size_t cuts = 0;
    for (size_t i = 0; i < n; ++i) cuts += in[i].cut != CUT_NONE;
    const size_t total = n + cuts * INTERIOR_TAPS;
    thread_local std::vector<double> x, y, z, w, value;
    thread_local std::vector<uint32_t> counts;
    for (auto* v : {&x, &y, &z, &w, &value}) v->resize(total);
    counts.assign(total, 0);
    for (size_t i = 0; i < n; ++i) x[i] = in[i].point.x, y[i] = in[i].point.y, z[i] = in[i].point.z, w[i] = in[i].point.w;
    const double depth = cuts ? INTERIOR_DEPTH * boundingRadius(f) : 0.0;
    for (size_t i = 0, j = n; i < n; ++i) {
        if (in[i].cut == CUT_NONE) continue;
        for (int k = 1; k <= INTERIOR_TAPS; ++k, ++j) {
            const Vec4 p = in[i].point + (depth * k / INTERIOR_TAPS) * in[i].dir;
            x[j] = p.x, y[j] = p.y, z[j] = p.z, w[j] = p.w;
        }
    }
    colorOrbits(co, total, x.data(), y.data(), z.data(), w.data(), value.data(), counts.data());
    const auto fit = scenePaletteFit(scene);
    const QuantileMap* surface = fit ? &fit->surface : nullptr;
    const QuantileMap* interior = fit ? &fit->interior : nullptr;
    for (size_t i = 0, j = n; i < n; ++i) {
        iters[i] += counts[i];
        if (in[i].cut == CUT_NONE && pixel && fit) {
            const double nu = level.level(in[i].t), whole = std::floor(nu);
            const auto a = levelFit(scene, int(whole)), b = levelFit(scene, int(whole) + 1);
            out[i] = glm::mix(orbitColor(sh, value[i], &a->surface), orbitColor(sh, value[i], &b->surface), nu - whole);
            continue;
        }
        if (in[i].cut == CUT_NONE) {
            out[i] = orbitColor(sh, value[i], surface);
            continue;
        }
        Vec3 sum = orbitColor(sh, value[i], interior);
        for (int k = 0; k < INTERIOR_TAPS; ++k, ++j) {
            sum += orbitColor(sh, value[j], interior);
            iters[i] += counts[j];
        }
        out[i] = sum * (1.0 / (INTERIOR_TAPS + 1));
    }
}

}  // namespace j4d
