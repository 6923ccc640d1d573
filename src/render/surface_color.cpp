// Surface colour (the albedo): flat, palettes over the position, the potential or an orbit trap
// (render/color_orbit_simd.h), the last two through the set's palette fit (fractal/palette_fit.h);
// a function of the point alone, and for a cut sample of the interior behind it along the ray.
#include "render/shading.h"

#include <algorithm>
#include <cmath>
#include <limits>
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
// evenly spaced INTERIOR_DEPTH of the set's bounding radius deep, composited front to back.
constexpr int INTERIOR_TAPS = 24;
constexpr int OPACITY_TAPS = 6;  // shading.interior.opacity: what a sixth of the depth covers
constexpr double INTERIOR_DEPTH = 0.2;
constexpr int CROSSING_STEPS = 5;  // bisections of a stretch's crossing of the boundary (1/32 of it)
constexpr size_t RELIEF_TAPS = 4;  // the relief's slope: two points along the image's right, two along its up

Vec3 paletteColor(const PaletteParams& p, double v) {
    double s = std::clamp(p.offset + p.scale * v, 0.0, 1.0);
    if (!std::isfinite(s)) s = 0;
    return s < 0.5 ? glm::mix(p.low, p.mid, 2 * s) : glm::mix(p.mid, p.high, 2 * s - 1);
}

/// The palette value of what colorOrbits gives for potential (a distance, on a log scale) or
/// orbit_trap (a distance) colouring.
double orbitValue(const ShadingParams& sh, double value) {
    return sh.coloring == Coloring::Potential ? std::log10(std::max(value, 1e-12)) : value;
}

/// Its palette colour, through the set's fit where there is one.
Vec3 orbitColor(const ShadingParams& sh, double value, const QuantileMap* fit) {
    const double v = orbitValue(sh, value);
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
            // The Newton distance to J (log scale): thin tips and creases lie close, round bulbs far.
            const double d = potentialDistance(f, p, &iters);
            const auto fit = scenePaletteFit(scene);
            return orbitColor(sh, d, fit ? &fit->surface : nullptr);
        }
        case Coloring::OrbitTrap: {
            const double m = trapDistance(f, sh.trap, p, &iters);
            const auto fit = scenePaletteFit(scene);
            return orbitColor(sh, m, fit ? &fit->surface : nullptr);
        }
    }
    return sh.color;
}

void surfaceColors(const Scene& scene, const ShadeInput* in, size_t n, Vec3* out, uint64_t* iters, const ReliefAxes& axes,
                   CutLook* look) {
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
    // from the interior behind it: INTERIOR_TAPS points along the ray, then four about the first
    // (the relief's slope), in the same packets as the surface samples.
    size_t cuts = 0;
    for (size_t i = 0; i < n; ++i) cuts += in[i].cut != CUT_NONE;
    const size_t taps = n, slopes = n + cuts * INTERIOR_TAPS, total = slopes + cuts * RELIEF_TAPS;
    thread_local std::vector<double> x, y, z, w, value;
    thread_local std::vector<uint32_t> counts;
    for (auto* v : {&x, &y, &z, &w, &value}) v->resize(total);
    counts.assign(total, 0);
    for (size_t i = 0; i < n; ++i) x[i] = in[i].point.x, y[i] = in[i].point.y, z[i] = in[i].point.z, w[i] = in[i].point.w;
    const double spacing = cuts ? INTERIOR_DEPTH * boundingRadius(f) / INTERIOR_TAPS : 0.0, h = 0.5 * spacing;
    auto put = [&](size_t j, const Vec4& p) { x[j] = p.x, y[j] = p.y, z[j] = p.z, w[j] = p.w; };
    thread_local std::vector<size_t> cutSample;  // the sample of each cut, in order
    cutSample.clear();
    for (size_t i = 0, c = 0; i < n; ++i) {
        if (in[i].cut == CUT_NONE) continue;
        cutSample.push_back(i);
        for (int k = 1; k <= INTERIOR_TAPS; ++k) put(taps + c * INTERIOR_TAPS + size_t(k - 1), in[i].point + (spacing * k) * in[i].dir);
        // Half a tap's spacing along the image's right and up about the face (about the first
        // tap for the near clip, whose face is the eye point).
        const Vec4 centre = in[i].cut == CUT_NEAR ? in[i].point + spacing * in[i].dir : in[i].point;
        for (int a = 0; a < 2; ++a)
            for (int sgn : {0, 1}) put(slopes + c * RELIEF_TAPS + size_t(2 * a + sgn), centre + ((sgn ? -h : h)) * axes.axis[a]);
        ++c;
    }
    colorOrbits(co, total, x.data(), y.data(), z.data(), w.data(), value.data(), counts.data());
    // Which taps lie in the set (the membership test: |q_k| <= bailout for k = 1 .. n, so an
    // orbit cut off at n + 1 reaches it), and where the ray crosses the set's boundary between
    // an inside and an outside end of a stretch (bisected CROSSING_STEPS times, all crossings of
    // the batch a packet a step): how much of each stretch lies inside, continuous in the view.
    const size_t tapCount = cuts * INTERIOR_TAPS;
    ColorOrbit member = co;
    static constexpr double ORIGIN[4] = {0, 0, 0, 0};
    member.trap = ORIGIN;
    member.maxIterations = f.maxIterations + 1;
    const uint32_t stays = uint32_t(f.maxIterations + 1);
    thread_local std::vector<double> dummy, lo, hi, bx, by, bz, bw;
    thread_local std::vector<uint32_t> memberCounts, extra;
    thread_local std::vector<size_t> crossing;  // the stretch (c INTERIOR_TAPS + k) of each crossing
    thread_local std::vector<double> inside;    // each stretch's share inside, 0..1
    dummy.resize(std::max(tapCount, size_t(1)));
    memberCounts.assign(tapCount, 0);
    extra.assign(cuts, 0);
    if (tapCount)
        colorOrbits(member, tapCount, x.data() + n, y.data() + n, z.data() + n, w.data() + n, dummy.data(), memberCounts.data());
    auto tapInside = [&](size_t c, int k) { return k < 0 || memberCounts[c * INTERIOR_TAPS + size_t(k)] >= stays; };
    inside.assign(tapCount, 0.0);
    crossing.clear(), lo.clear(), hi.clear();
    for (size_t c = 0; c < cuts; ++c)
        for (int k = 0; k < INTERIOR_TAPS; ++k) {
            const bool a = tapInside(c, k - 1), b = tapInside(c, k);  // tap -1: the face, inside
            if (a && b) inside[c * INTERIOR_TAPS + size_t(k)] = 1;
            if (a == b) continue;
            crossing.push_back(c * INTERIOR_TAPS + size_t(k));
            lo.push_back(a ? 0.0 : 1.0), hi.push_back(a ? 1.0 : 0.0);  // inside end, outside end
        }
    if (!crossing.empty()) {
        thread_local std::vector<Vec4> from, along;  // each crossing's stretch: start, direction
        from.resize(crossing.size()), along.resize(crossing.size());
        for (size_t m = 0; m < crossing.size(); ++m) {
            const ShadeInput& s = in[cutSample[crossing[m] / INTERIOR_TAPS]];
            from[m] = s.point + (spacing * double(crossing[m] % INTERIOR_TAPS)) * s.dir;
            along[m] = spacing * s.dir;
        }
        for (auto* v : {&bx, &by, &bz, &bw}) v->resize(crossing.size());
        dummy.resize(std::max(dummy.size(), crossing.size()));
        thread_local std::vector<uint32_t> stepCounts;
        for (int step = 0; step < CROSSING_STEPS; ++step) {
            for (size_t m = 0; m < crossing.size(); ++m) {
                const Vec4 p = from[m] + (0.5 * (lo[m] + hi[m])) * along[m];
                bx[m] = p.x, by[m] = p.y, bz[m] = p.z, bw[m] = p.w;
            }
            stepCounts.assign(crossing.size(), 0);
            colorOrbits(member, crossing.size(), bx.data(), by.data(), bz.data(), bw.data(), dummy.data(), stepCounts.data());
            for (size_t m = 0; m < crossing.size(); ++m) {
                (stepCounts[m] >= stays ? lo[m] : hi[m]) = 0.5 * (lo[m] + hi[m]);
                extra[crossing[m] / INTERIOR_TAPS] += stepCounts[m];
            }
        }
        for (size_t m = 0; m < crossing.size(); ++m) inside[crossing[m]] = std::abs(0.5 * (lo[m] + hi[m]) - (lo[m] < hi[m] ? 0.0 : 1.0));
    }
    const auto fit = scenePaletteFit(scene);
    const QuantileMap* surface = fit ? &fit->surface : nullptr;
    const QuantileMap* interior = fit ? &fit->interior : nullptr;
    // A whole stretch inside covers `opacity` of what lies behind it (Beer-Lambert: a part of it
    // covers in proportion to the log).
    const double opacity = std::clamp(sh.interior.opacity, 0.0, 1.0);
    const double density = opacity < 1 ? -std::log1p(-opacity) * OPACITY_TAPS / INTERIOR_TAPS
                                       : std::numeric_limits<double>::infinity();
    for (size_t i = 0, c = 0; i < n; ++i) {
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
        const size_t t0 = taps + c * INTERIOR_TAPS, s0 = slopes + c * RELIEF_TAPS;
        for (size_t k = 0; k < INTERIOR_TAPS; ++k) iters[i] += counts[t0 + k] + memberCounts[c * INTERIOR_TAPS + k];
        iters[i] += extra[c];
        for (size_t k = 0; k < RELIEF_TAPS; ++k) iters[i] += counts[s0 + k];
        // Front to back through the stretches between the face (inside) and the taps: each
        // covers by its share inside, coloured by its inside end (both ends' mean where both are
        // inside; the near clip's face is the eye point, the same for every ray, and is left out).
        Vec3 sum(0);
        double open = 1;
        for (int k = 0; k < INTERIOR_TAPS; ++k) {
            const size_t q = c * INTERIOR_TAPS + size_t(k);
            if (!(inside[q] > 0)) continue;
            const bool a = tapInside(c, k - 1) && !(k == 0 && in[i].cut == CUT_NEAR), b = tapInside(c, k);
            const Vec3 ca = orbitColor(sh, k == 0 ? value[i] : value[t0 + size_t(k - 1)], interior);
            const Vec3 cb = orbitColor(sh, value[t0 + size_t(k)], interior);
            const Vec3 colour = a && b ? 0.5 * (ca + cb) : b ? cb : ca;
            const double cover = std::isinf(density) ? 1.0 : -std::expm1(-density * inside[q]);
            sum += (cover * open) * colour;
            open *= 1 - cover;
        }
        const double weight = 1 - open;
        out[i] = weight > 0 ? sum / weight : orbitColor(sh, value[i], interior);
        if (look) {
            look[i].cover = in[i].cut == CUT_NEAR ? weight : 1.0;
            // The relief: the interior's palette position as a height toward the eye, its slope
            // across the image tilting the face's normal (-dir for the near clip) as a height
            // field's: the shape of the interior's field, seen from the eye.
            const double* r = &value[s0];
            auto pos = [&](double v) { return sh.palette.scale * (interior ? (*interior)(orbitValue(sh, v)) : orbitValue(sh, v)); };
            const Vec4 slope = ((pos(r[0]) - pos(r[1])) / (2 * h)) * axes.axis[0] + ((pos(r[2]) - pos(r[3])) / (2 * h)) * axes.axis[1];
            const Vec4 base = in[i].cut == CUT_NEAR ? -in[i].dir : in[i].normal;  // a plane's face: its normal
            const Vec4 nrm = base - (sh.interior.relief * spacing) * slope;
            const double len = glm::length(nrm);
            look[i].normal = std::isfinite(len) && len > 0 ? nrm / len : base;
        }
        ++c;
    }
}

}  // namespace j4d
