#include "fractal/palette_fit.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <vector>

#include "core/huge_pages.h"
#include "core/once_cache.h"
#include "core/parallel.h"
#include "fractal/fit_simd.h"
#include "fractal/queries.h"
#include "math/algebra-inl.h"

namespace j4d {

namespace {

constexpr int RAYS = 16384;      // lines (fitLine): a fixed pattern of directions and offsets
constexpr int STEPS = 160;       // samples across the bounding sphere's diameter (a line's step)
constexpr int BISECTIONS = 24;   // refine each entry into the set (and exit) onto the boundary
constexpr int INTERIOR_TAPS = 4; // inside samples per line past its first entry, for the interior map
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
    if (coloring == Coloring::Potential) return std::log10(std::max(potentialDistance(f, p), 1e-12));
    return trapDistance(f, trapPoint, p);
}

namespace {

/// The radical inverse of j in base b (Halton's sequence), in [0, 1).
double radicalInverse(int j, int b) {
    double x = 0, scale = 1.0 / b;
    for (; j > 0; j /= b, scale /= b) x += (j % b) * scale;
    return x;
}

/// One of the fit's lines: o + a d for a from h down to -h, the chord of the bounding sphere.
/// Line j has direction j of the pattern and an offset from the origin uniform over the ball
/// of radius R orthogonal to it (Halton bases 2, 3, 5): isotropic uniform lines, whose entries
/// into the set sample its boundary uniformly by area (Crofton). Lines all through the origin
/// sampled the set's centre on every line: where the centre pinches off (a morph of mu, when the
/// orbit of 0 escapes within n) every line lost a hit at once and the fit stepped.
struct Line {
    Vec4 o, d;
    double h;
};

/// The j-th of `count` directions in the section w = 0: a Fibonacci lattice on the 2-sphere.
Vec4 sectionDirection(int j, int count) {
    const double z = 1 - (2 * j + 1) / double(count), r = std::sqrt(1 - z * z);
    const double phi = M_PI * (3 - std::sqrt(5.0)) * j;  // the golden angle
    return {r * std::cos(phi), r * std::sin(phi), z, 0};
}

/// What of a line does not depend on the bounding radius R: its direction d and its offset
/// o = (R c) u (c the radius' share, cbrt or sqrt of a Halton value, u a unit vector), so the
/// line is the same double arithmetic whether the shape is computed afresh or kept.
struct LineShape {
    Vec4 d, u;
    double c;
};

LineShape lineShape(int j, bool section, int count) {
    LineShape l;
    const double u1 = radicalInverse(j + 1, 2), u2 = radicalInverse(j + 1, 3), u3 = radicalInverse(j + 1, 5);
    if (!section) {
        const Vec4 d = direction(j);
        // d i, d j, d k (quaternion products): an orthonormal basis of the space orthogonal to d.
        const Vec4 e1{-d.y, d.x, d.w, -d.z}, e2{-d.z, -d.w, d.x, d.y}, e3{-d.w, d.z, -d.y, d.x};
        const double z = 1 - 2 * u2, s = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * M_PI * u3;
        l.d = d;
        l.c = std::cbrt(u1);
        l.u = s * std::cos(phi) * e1 + s * std::sin(phi) * e2 + z * e3;
    } else {
        const Vec4 d = sectionDirection(j, count);
        const Vec3 d3{d.x, d.y, d.z};
        const Vec3 a = glm::normalize(glm::cross(d3, std::abs(d.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0}));
        const Vec3 b = glm::cross(d3, a);
        const double phi = 2 * M_PI * u2;
        const Vec3 u = std::cos(phi) * a + std::sin(phi) * b;
        l.d = d;
        l.c = std::sqrt(u1);
        l.u = {u.x, u.y, u.z, 0};
    }
    return l;
}

using LineShapes = std::vector<LineShape, HugePageAllocator<LineShape>>;  // 1.2 MB in 4D

/// The shapes of the `count` lines (16384 in 4D, or in the section w = 0), computed once a
/// process: a mu morph fits a new set every frame, over the same lines. They are computed in
/// parallel (each line's shape is its own arithmetic) and outside the lock, so no thread holds it
/// while it waits for its loop; two threads that miss at once both compute the same shapes.
const LineShapes& lineShapes(bool section, int count) {
    static std::mutex mutex;
    static std::map<std::pair<bool, int>, LineShapes> kept;
    {
        std::lock_guard lock(mutex);
        const auto it = kept.find({section, count});
        if (it != kept.end()) return it->second;
    }
    LineShapes v(static_cast<size_t>(count));
    parallelRanges(0, size_t(count), 512, [&](size_t begin, size_t end) {
        for (size_t j = begin; j < end; ++j) v[j] = lineShape(int(j), section, count);
    });
    std::lock_guard lock(mutex);
    return kept.try_emplace({section, count}, std::move(v)).first->second;
}

Line fitLine(const LineShape& shape, double R) {
    Line l;
    const double r = R * shape.c;
    l.d = shape.d;
    l.o = r * shape.u;
    l.h = std::sqrt(std::max(0.0, R * R - glm::dot(l.o, l.o)));
    return l;
}

/// Where a line enters the set: each entry's parameter a (an outside sample followed by an
/// inside one, bisected onto the boundary: its inside end) and the chord the line then runs
/// inside (to the next exit, bisected too) as a share of FULL_CHORD of the bounding radius, at
/// most 1: a piece of the set that thins away gives samples whose weight goes to 0 with its
/// thickness, so the fit does not step as it vanishes.
struct Entry {
    double at, weight;
    int sample;  // the index of its first inside sample
};
constexpr double FULL_CHORD = 0.2;

/// What the pieces in front leave open of each entry: each piece hides what lies behind it by
/// its weight, so a thick piece in front hides the rest and a thin one lets the next show
/// through in part.
void occludeEntries(std::vector<Entry>& entries) {
    double open = 1;
    for (Entry& e : entries) {
        const double w = e.weight;
        e.weight *= open;
        open *= 1 - w;
    }
}

std::vector<Entry> lineEntries(const FractalParams& f, double R, const Line& l) {
    const double step = 2 * R / STEPS;
    const int samples = int(std::ceil(2 * l.h / step));
    auto at = [&](double a) { return l.o + a * l.d; };
    auto bisect = [&](double out, double in) {  // returns the inside end
        for (int b = 0; b < BISECTIONS; ++b) {
            const double mid = 0.5 * (out + in);
            (insideSet(f, at(mid)) ? in : out) = mid;
        }
        return in;
    };
    std::vector<Entry> entries;
    bool was = false;  // the line starts on the bounding sphere, outside the set
    for (int s = 1, start = -1; s <= samples + 1; ++s) {
        const bool is = s <= samples && insideSet(f, at(l.h - s * step));
        if (is && !was) {
            entries.push_back({bisect(l.h - (s - 1) * step, l.h - s * step), 0, s});
            start = s;
        } else if (!is && was && start > 0) {
            const double exit = s <= samples ? bisect(l.h - s * step, l.h - (s - 1) * step) : -l.h;
            entries.back().weight = std::min(1.0, (entries.back().at - exit) / (FULL_CHORD * R));
        }
        was = is;
    }
    occludeEntries(entries);  // what a view along the line sees
    return entries;
}

/// lineEntries of a run of lines at once, their queries in SIMD lanes (fractal/fit_simd.h):
/// every line's scan samples in one batch, then the entries' and exits' bisections side by
/// side, a bisection a lane. The points and the arithmetic on them are lineEntries', so are the
/// entries.
/// `inside` receives each line's scan memberships (sample s at inside[l].first[s - 1], of
/// inside[l].second samples), valid until this thread's next call: its rows are kept per thread
/// (a fit makes hundreds of runs; growing them afresh each time was a tenth of its time).
void runEntries(const FractalParams& f, double R, const std::vector<Line>& lines, std::vector<std::vector<Entry>>& out,
                std::vector<std::pair<const uint8_t*, int>>* inside = nullptr) {
    struct Piece {
        int entry, exit;  // job indices; exit -1: the line leaves at -h
    };
    struct Rows {
        std::vector<LineScan> scans;
        std::vector<uint8_t> is;
        Bisections jobs;
        std::vector<Piece> pieces;
    };
    thread_local Rows rows;
    const double step = 2 * R / STEPS;
    const size_t count = lines.size();
    std::vector<LineScan>& scans = rows.scans;
    scans.resize(count);
    size_t total = 0;
    for (size_t j = 0; j < count; ++j) {
        const Line& l = lines[j];
        scans[j] = {l.o, l.d, l.h, total, int(std::ceil(2 * l.h / step))};
        total += size_t(scans[j].samples);
    }
    std::vector<uint8_t>& is = rows.is;
    is.resize(total);
    scanLanes(f, scans, step, is.data());
    // The bisections, side by side; the inside end is the result.
    Bisections& jobs = rows.jobs;
    std::vector<Piece>& pieces = rows.pieces;
    jobs.clear();
    pieces.clear();
    if (inside) inside->resize(count);
    out.assign(count, {});
    for (size_t j = 0; j < count; ++j) {
        const Line& l = lines[j];
        const int samples = scans[j].samples;
        const uint8_t* in = is.data() + scans[j].first;
        // lineEntries' walk over the samples, from one change of membership to the next (the
        // flags are 0 or 1, so memchr finds the next sample of the other kind).
        for (int s = 1; s <= samples;) {
            const void* enter = std::memchr(in + (s - 1), 1, size_t(samples - s + 1));
            if (!enter) break;
            s = int(static_cast<const uint8_t*>(enter) - in) + 1;  // the first inside sample
            pieces.push_back({int(jobs.size()), -1});
            jobs.push(l.o, l.d, l.h - (s - 1) * step, l.h - s * step);
            out[j].push_back({0, 0, s});
            const void* leave = std::memchr(in + s, 0, size_t(samples - s));
            if (!leave) break;  // inside to the end: the exit is -h
            s = int(static_cast<const uint8_t*>(leave) - in) + 1;  // the first outside sample again
            pieces.back().exit = int(jobs.size());
            jobs.push(l.o, l.d, l.h - s * step, l.h - (s - 1) * step);
        }
        if (inside) (*inside)[j] = {in, samples};
    }
    bisectLanes(f, jobs, BISECTIONS);
    for (size_t j = 0, p = 0; j < count; ++j) {
        for (Entry& e : out[j]) {
            const Piece& pc = pieces[p++];
            e.at = jobs.in[size_t(pc.entry)];
            const double exit = pc.exit >= 0 ? jobs.in[size_t(pc.exit)] : -lines[j].h;
            e.weight = std::min(1.0, (e.at - exit) / (FULL_CHORD * R));
        }
        occludeEntries(out[j]);
    }
}

/// The sorted values' quantiles 0, 1/16, ..., 1 by weight after trimming TRIM of the whole
/// weight at either end (each value holds its weight over an interval of the cumulative weight,
/// centred on it).
std::array<double, QuantileMap::POINTS> weightedQuantiles(std::vector<std::pair<double, double>> v) {
    std::array<double, QuantileMap::POINTS> q{};
    double total = 0;
    for (const auto& e : v) total += e.second;
    if (v.empty() || !(total > 0)) return q;
    std::sort(v.begin(), v.end());
    // The value at cumulative weight c: linear between the centres of neighbouring values.
    std::vector<double> centre(v.size());
    double sum = 0;
    for (size_t i = 0; i < v.size(); ++i) centre[i] = sum + 0.5 * v[i].second, sum += v[i].second;
    for (int k = 0; k < QuantileMap::POINTS; ++k) {
        const double c = total * (TRIM + (1 - 2 * TRIM) * k / (QuantileMap::POINTS - 1));
        const size_t i = size_t(std::upper_bound(centre.begin(), centre.end(), c) - centre.begin());
        if (i == 0) q[size_t(k)] = v.front().first;
        else if (i == v.size()) q[size_t(k)] = v.back().first;
        else {
            const double u = (c - centre[i - 1]) / (centre[i] - centre[i - 1]);
            q[size_t(k)] = v[i - 1].first + u * (v[i].first - v[i - 1].first);
        }
    }
    return q;
}

}  // namespace

std::vector<BoundarySample> boundaryPoints(const FractalParams& f, bool section, int lines, FitPath path) {
    const double R = boundingRadius(f);
    lines = std::clamp(lines, 1, RAYS);
    std::vector<std::vector<Entry>> found(size_t(lines), std::vector<Entry>{});
    const LineShapes& shapes = lineShapes(section, section ? lines : RAYS);  // 4D: the first `lines`
    parallelRanges(0, size_t(lines), 32, [&](size_t begin, size_t end) {
        if (path == FitPath::Scalar) {
            for (size_t j = begin; j < end; ++j) found[j] = lineEntries(f, R, fitLine(shapes[j], R));
            return;
        }
        std::vector<Line> run;
        for (size_t j = begin; j < end; ++j) run.push_back(fitLine(shapes[j], R));
        std::vector<std::vector<Entry>> entries;
        runEntries(f, R, run, entries);
        for (size_t j = begin; j < end; ++j) found[j] = std::move(entries[j - begin]);
    });
    std::vector<BoundarySample> samples;
    for (int j = 0; j < lines; ++j) {
        const Line l = fitLine(shapes[size_t(j)], R);
        for (const Entry& e : found[size_t(j)])
            if (e.weight > 0) samples.push_back({l.o + e.at * l.d, e.weight});
    }
    return samples;
}

PaletteFit fitPalette(const FractalParams& f, Coloring coloring, const Vec4& trap, FitPath path) {
    const double R = boundingRadius(f);
    // Each line's entries (value and weight) and inside values (NaN: none), found in parallel and
    // gathered in the lines' order, so the quantiles do not depend on the threads.
    std::vector<std::vector<std::pair<double, double>>> rays(RAYS);  // (value, weight) of each entry
    std::vector<double, HugePageAllocator<double>> inside(size_t(RAYS) * INTERIOR_TAPS, NAN);  // 512 KB
    const LineShapes& shapes = lineShapes(false, RAYS);
    parallelRanges(0, RAYS, 32, [&](size_t begin, size_t end) {
        std::vector<Line> run;
        std::vector<std::vector<Entry>> found;
        std::vector<std::pair<const uint8_t*, int>> scan(end - begin);  // the lanes' scan memberships
        if (path == FitPath::Lanes) {
            for (size_t j = begin; j < end; ++j) run.push_back(fitLine(shapes[j], R));
            runEntries(f, R, run, found, &scan);
        }
        for (size_t j = begin; j < end; ++j) {
            const Line l = path == FitPath::Lanes ? run[j - begin] : fitLine(shapes[j], R);
            const double step = 2 * R / STEPS;
            const std::vector<Entry> entries = path == FitPath::Lanes ? std::move(found[j - begin]) : lineEntries(f, R, l);
            for (const Entry& e : entries)
                if (e.weight > 0) rays[j].push_back({paletteValue(f, coloring, trap, l.o + e.at * l.d), e.weight});
            if (entries.empty()) continue;
            // Inside samples past the first entry, up to the line's next exit, for the interior map
            // (the scan's own samples: the lanes have their membership).
            const auto [known, scanned] = scan[j - begin];
            const int first = entries.front().sample;
            for (int s = first, taps = 0; l.h - s * step > -l.h && taps < INTERIOR_TAPS; ++s) {
                const Vec4 p = l.o + (l.h - s * step) * l.d;
                if (!(s <= scanned ? known[s - 1] != 0 : insideSet(f, p))) break;
                if ((s - first) % 2 == 0) inside[j * INTERIOR_TAPS + size_t(taps++)] = paletteValue(f, coloring, trap, p);
            }
        }
    });
    std::vector<std::pair<double, double>> surface;
    std::vector<double> interior;
    for (const auto& r : rays) surface.insert(surface.end(), r.begin(), r.end());
    for (double v : inside)
        if (!std::isnan(v)) interior.push_back(v);
    const auto& reference = coloring == Coloring::Potential ? REFERENCE_POTENTIAL : REFERENCE_TRAP;
    PaletteFit fit;
    fit.surface = mapOnto(weightedQuantiles(surface), reference);
    fit.interior = mapOnto(interior.empty() ? weightedQuantiles(surface) : quantiles(interior), reference);
    return fit;
}

bool sameSet(const FractalParams& a, const FractalParams& b) {
    return a.algebra == b.algebra && a.mu == b.mu && a.maxIterations == b.maxIterations && a.bailout == b.bailout;
}

std::shared_ptr<const PaletteFit> scenePaletteFit(const Scene& scene) {
    const ShadingParams& sh = scene.shading;
    if (sh.palette.fit != PaletteFitMode::Scene) return nullptr;
    if (sh.coloring != Coloring::Potential && sh.coloring != Coloring::OrbitTrap) return nullptr;
    struct Key {
        FractalParams f;
        Coloring coloring;
        Vec4 trap;
    };
    static OnceCache<Key, PaletteFit> cache(40);  // fractal.detail: pixel takes a fit a level
    const Key key{scene.fractal, sh.coloring, sh.coloring == Coloring::OrbitTrap ? sh.trap : Vec4(0)};
    return cache.get(
        key, [](const Key& a, const Key& b) { return sameSet(a.f, b.f) && a.coloring == b.coloring && a.trap == b.trap; },
        [&] { return fitPalette(key.f, key.coloring, key.trap); });
}

}  // namespace j4d
