#include "fractal/palette_fit.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "core/parallel.h"
#include "fractal/queries.h"
#include "math/algebra-inl.h"

namespace j4d {

namespace {

constexpr int RAYS = 1024;       // directions through the origin, a fixed pattern on the 3-sphere
constexpr int STEPS = 160;       // samples along each ray across the bounding sphere
constexpr int BISECTIONS = 24;   // refine each ray's first inside sample onto the boundary
constexpr int INTERIOR_TAPS = 4; // inside samples per ray past the boundary, for the interior map
constexpr double TRIM = 0.02;    // share of the values cut off at either end before the quantiles
constexpr double MAX_SLOPE = 24;    // the map stretches no stretch of values more than this
constexpr double MIN_SPREAD = 0.25; // below this share of the reference's spread, toward the identity

/// The default scene's (mu = -0.2 + 0.8i, n = 8, quaternions, the origin as trap) boundary and
/// interior quantiles, which every fitted set is mapped onto: what fitPalette measures for it
/// (tests/palette_test.cpp checks the table), so the default scene keeps its look.
constexpr std::array<double, QuantileMap::POINTS> REFERENCE_TRAP = {
#include "fractal/palette_reference_trap.inc"
};
constexpr std::array<double, QuantileMap::POINTS> REFERENCE_POTENTIAL = {
#include "fractal/palette_reference_potential.inc"
};

/// The j-th of RAYS directions on the 3-sphere: an R3 low-discrepancy point (Roberts' sequence)
/// through Shoemake's uniform map of the unit cube onto unit quaternions.
Vec4 direction(int j) {
    constexpr double g = 1.2207440846057596;  // the plastic-like root of x^4 = x + 1
    const double a1 = 1 / g, a2 = 1 / (g * g), a3 = 1 / (g * g * g);
    const double u1 = std::fmod(0.5 + a1 * (j + 1), 1.0), u2 = std::fmod(0.5 + a2 * (j + 1), 1.0),
                 u3 = std::fmod(0.5 + a3 * (j + 1), 1.0);
    const double r1 = std::sqrt(1 - u1), r2 = std::sqrt(u1), t1 = 2 * M_PI * u2, t2 = 2 * M_PI * u3;
    return {r1 * std::sin(t1), r1 * std::cos(t1), r2 * std::sin(t2), r2 * std::cos(t2)};
}

/// The sorted values' quantiles 0, 1/16, ..., 1 after trimming TRIM at either end.
std::array<double, QuantileMap::POINTS> quantiles(std::vector<double> v) {
    std::array<double, QuantileMap::POINTS> q{};
    if (v.empty()) return q;
    std::sort(v.begin(), v.end());
    const double lo = TRIM * double(v.size() - 1), hi = (1 - TRIM) * double(v.size() - 1);
    for (int k = 0; k < QuantileMap::POINTS; ++k) {
        const double x = lo + (hi - lo) * k / (QuantileMap::POINTS - 1);
        const size_t i = size_t(x);
        const double f = x - double(i);
        q[size_t(k)] = i + 1 < v.size() ? v[i] + f * (v[i + 1] - v[i]) : v[i];
    }
    return q;
}

/// A map whose source quantiles are `from`, onto `to`, that never stretches a stretch of values
/// by more than MAX_SLOPE (the targets are rebuilt outward from the median with the stretch
/// capped), and that turns into the identity as the source's spread falls below MIN_SPREAD of the
/// target's: a set whose values barely vary (the mu = 0 ball: all 1 up to rounding) keeps them
/// as they are instead of spreading its rounding noise over the whole palette.
QuantileMap mapOnto(const std::array<double, QuantileMap::POINTS>& from,
                    const std::array<double, QuantileMap::POINTS>& to) {
    constexpr int N = QuantileMap::POINTS, M = N / 2;
    QuantileMap m;
    m.from = from;
    m.to = to;
    if (from == to) {  // the default scene: its values as they are, bit for bit
        m.identity = true;
        return m;
    }
    for (int k = 1; k < N; ++k)  // strictly increasing, so the map is a function
        m.from[size_t(k)] = std::max(m.from[size_t(k)], m.from[size_t(k - 1)] + 1e-9);
    auto step = [&](int k) {  // target step from quantile k to k + 1, capped
        return std::min(to[size_t(k + 1)] - to[size_t(k)], MAX_SLOPE * (m.from[size_t(k + 1)] - m.from[size_t(k)]));
    };
    for (int k = M + 1; k < N; ++k) m.to[size_t(k)] = m.to[size_t(k - 1)] + step(k - 1);
    for (int k = M - 1; k >= 0; --k) m.to[size_t(k)] = m.to[size_t(k + 1)] - step(k);
    const double w = std::clamp((m.from[N - 1] - m.from[0]) / (MIN_SPREAD * (to[N - 1] - to[0])), 0.0, 1.0);
    for (int k = 0; k < N; ++k) m.to[size_t(k)] = w * m.to[size_t(k)] + (1 - w) * m.from[size_t(k)];
    return m;
}

}  // namespace

double QuantileMap::operator()(double v) const {
    if (identity) return v;
    if (!(v >= from[0])) return std::isfinite(v) ? to[0] + (v - from[0]) : v;
    if (v >= from[POINTS - 1]) return to[POINTS - 1] + (v - from[POINTS - 1]);
    const auto it = std::upper_bound(from.begin(), from.end(), v);
    const size_t k = size_t(it - from.begin()) - 1;
    const double u = (v - from[k]) / (from[k + 1] - from[k]);
    return to[k] + u * (to[k + 1] - to[k]);
}

double paletteValue(const FractalParams& f, Coloring coloring, const Vec4& trapPoint, const Vec4& p) {
    return withAlgebra(f.algebra, [&](auto alg) {
        using A = decltype(alg);
        Q4<double> q = toQ(p), mu = toQ(f.mu);
        if (coloring == Coloring::Potential) {
            double dr = 1, r2 = norm2(q);
            for (int k = 1; k <= f.maxIterations + 12 && r2 <= DE_RADIUS2; ++k) {
                dr *= 2 * A::NORM_MUL_BOUND * std::sqrt(r2);
                q = A::sqr(q) + mu;
                r2 = norm2(q);
            }
            const double r = std::sqrt(r2);
            return std::log10(std::max(r > 1 ? r * std::log(r) / dr : 0.0, 1e-12));
        }
        const Q4<double> trap = toQ(trapPoint);
        auto dist = [&](const Q4<double>& a) {
            Q4<double> d{a.r - trap.r, a.i - trap.i, a.j - trap.j, a.k - trap.k};
            return std::sqrt(norm2(d));
        };
        double best = dist(q), b2 = f.bailout * f.bailout;
        for (int k = 1; k <= f.maxIterations; ++k) {
            q = A::sqr(q) + mu;
            if (norm2(q) > b2) break;
            best = std::min(best, dist(q));
        }
        return best;
    });
}

PaletteFit fitPalette(const FractalParams& f, Coloring coloring, const Vec4& trap) {
    const double R = boundingRadius(f);
    // Each ray's boundary value (NaN: a miss) and inside values (NaN: none), found in parallel
    // and gathered in the rays' order, so the quantiles do not depend on the threads.
    std::vector<double> rays(RAYS, NAN), inside(size_t(RAYS) * INTERIOR_TAPS, NAN);
    parallelRanges(0, RAYS, 32, [&](size_t begin, size_t end) {
        for (size_t j = begin; j < end; ++j) {
            // The ray from R d to -R d: its first inside sample, bisected onto the boundary.
            const Vec4 d = direction(int(j));
            const double step = 2 * R / STEPS;
            int first = -1;
            for (int s = 0; s <= STEPS && first < 0; ++s)
                if (insideSet(f, (R - s * step) * d)) first = s;
            if (first <= 0) continue;  // a miss (or a bounding sphere inside the set: not for a set)
            double out = R - (first - 1) * step, in = R - first * step;
            for (int b = 0; b < BISECTIONS; ++b) {
                const double mid = 0.5 * (out + in);
                (insideSet(f, mid * d) ? in : out) = mid;
            }
            rays[j] = paletteValue(f, coloring, trap, in * d);
            // Inside samples past the boundary, up to the ray's next exit, for the interior map.
            for (int s = first, taps = 0; s <= STEPS && taps < INTERIOR_TAPS; ++s) {
                const Vec4 p = (R - s * step) * d;
                if (!insideSet(f, p)) break;
                if ((s - first) % 2 == 0) inside[j * INTERIOR_TAPS + size_t(taps++)] = paletteValue(f, coloring, trap, p);
            }
        }
    });
    std::vector<double> surface, interior;
    for (double v : rays)
        if (!std::isnan(v)) surface.push_back(v);
    for (double v : inside)
        if (!std::isnan(v)) interior.push_back(v);
    const auto& reference = coloring == Coloring::Potential ? REFERENCE_POTENTIAL : REFERENCE_TRAP;
    PaletteFit fit;
    fit.surface = mapOnto(quantiles(surface), reference);
    fit.interior = mapOnto(quantiles(interior.empty() ? surface : interior), reference);
    return fit;
}

std::shared_ptr<const PaletteFit> scenePaletteFit(const Scene& scene) {
    const ShadingParams& sh = scene.shading;
    if (sh.palette.fit != PaletteFitMode::Scene) return nullptr;
    if (sh.coloring != Coloring::Potential && sh.coloring != Coloring::OrbitTrap) return nullptr;
    struct Entry {
        FractalParams f;
        Coloring coloring;
        Vec4 trap;
        std::shared_ptr<const PaletteFit> fit;
    };
    static std::mutex mutex;
    static std::vector<Entry> cache;  // the most recent last
    const FractalParams& f = scene.fractal;
    const Vec4 trap = sh.coloring == Coloring::OrbitTrap ? sh.trap : Vec4(0);
    auto same = [&](const Entry& e) {
        return e.f.algebra == f.algebra && e.f.mu == f.mu && e.f.maxIterations == f.maxIterations &&
               e.f.bailout == f.bailout && e.coloring == sh.coloring && e.trap == trap;
    };
    {
        std::lock_guard lock(mutex);
        for (const Entry& e : cache)
            if (same(e)) return e.fit;
    }
    auto fit = std::make_shared<const PaletteFit>(fitPalette(f, sh.coloring, trap));
    std::lock_guard lock(mutex);
    cache.push_back({f, sh.coloring, trap, fit});
    if (cache.size() > 40) cache.erase(cache.begin());  // fractal.detail: pixel takes a fit a level
    return fit;
}

}  // namespace j4d
