#include "render/sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/check.h"
#include "core/clones.h"

namespace j4d {

namespace {

// Kensler, "Correlated Multi-Jittered Sampling" (Pixar tech memo 13-01, 2013): a permutation of
// [0, l) chosen by p, and a hashed float in [0, 1).
/// One round of Kensler's hash over the bits under w (w + 1 a power of two at least l): a
/// permutation of [0, w], which permute repeats until the value falls below l.
inline uint32_t permuteRound(uint32_t i, uint32_t w, uint32_t p) {
    i ^= p;
    i *= 0xe170893d;
    i ^= p >> 16;
    i ^= (i & w) >> 4;
    i ^= p >> 8;
    i *= 0x0929eb3f;
    i ^= p >> 23;
    i ^= (i & w) >> 1;
    i *= 1 | p >> 27;
    i *= 0x6935fa69;
    i ^= (i & w) >> 11;
    i *= 0x74dcb303;
    i ^= (i & w) >> 2;
    i *= 0x9e501cc3;
    i ^= (i & w) >> 2;
    i *= 0xc860a3df;
    i &= w;
    i ^= i >> 5;
    return i;
}

uint32_t permute(uint32_t i, uint32_t l, uint32_t p) {
    uint32_t w = l - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    do {
        i = permuteRound(i, w, p);
    } while (i >= l);
    return (i + p) % l;
}

double randUnit(uint32_t i, uint32_t p) {
    i ^= p;
    i ^= i >> 17;
    i ^= i >> 10;
    i *= 0xb36534e5;
    i ^= i >> 12;
    i ^= i >> 21;
    i *= 0x93fc4795;
    i ^= 0xdf6e307f;
    i ^= i >> 17;
    i *= 1 | p >> 18;
    return double(i) * (1.0 / 4294967296.0);
}

uint32_t pixelHash(int x, int y) {
    return hashMix(uint32_t(x) * 0x8da6b343u ^ uint32_t(y) * 0xd8163841u);
}

/// permute(s, l, p) for s = 0 .. count-1 where l is a power of two, in one loop the compiler
/// vectorises: the masked value is then always below l, so permute's loop runs once, and its
/// (i + p) % l is (i + p) & (l - 1). The same integer operations, so the same cells.
J4D_VECTOR_CLONES
void permutePow2(uint32_t l, uint32_t p, uint32_t* __restrict out, int count) {
    const uint32_t w = l - 1;
    for (int s = 0; s < count; ++s) {
        uint32_t i = uint32_t(s);
        i = permuteRound(i, w, p);
        out[s] = (i + p) & w;
    }
}

/// permute(j, l, p) for j = 0 .. l-1.
inline void permutations(uint32_t l, uint32_t p, uint32_t* out) {
    if ((l & (l - 1)) == 0)
        permutePow2(l, p, out, int(l));
    else
        for (uint32_t j = 0; j < l; ++j) out[j] = permute(j, l, p);
}

/// One pixel's n-sample pattern: the column and row permutations, which only depend on k mod m
/// and k / m, are tabulated once instead of once per sample.
struct CmjPattern {
    static constexpr int MAX_SIDE = 32;  // image.samples <= 256: m <= 16, rows <= 18
    int n, m, rows;
    uint32_t p;
    uint32_t column[MAX_SIDE], row[MAX_SIDE];

    CmjPattern(int samples, uint32_t pattern)
        : n(samples), m(std::max(1, int(std::sqrt(double(samples))))), rows((n + m - 1) / m), p(pattern) {
        J4D_CHECK(m <= MAX_SIDE && rows <= MAX_SIDE);
        permutations(uint32_t(m), p * 0x68bc21ebu, column);
        permutations(uint32_t(rows), p * 0x02e5be93u, row);
    }
    void sample(int s, double& u, double& v) const { at(cell(s), u, v); }
    /// The cell sample s falls in (row-major over the m columns).
    uint32_t cell(int s) const { return permute(uint32_t(s), uint32_t(n), p * 0x51633e2du); }
    void at(uint32_t k, double& u, double& v) const {
        uint32_t sx = column[k % uint32_t(m)];
        uint32_t sy = row[k / uint32_t(m)];
        double jx = randUnit(k, p * 0x967a889bu), jy = randUnit(k, p * 0x368cc8b7u);
        u = (sx + (sy + jx) / rows) / m;
        v = (k + jy) / n;
    }
};

}  // namespace

void cmjSample(int s, int n, uint32_t p, double& u, double& v) {
    CmjPattern(n, p).sample(s, u, v);
}

namespace {

/// CmjPattern::at for `count` cells k[i] whose column and row permutations are sx[i] and sy[i],
/// in one loop the compiler vectorises: randUnit's integer steps and at's double operations
/// (+ and / round alike at every width, and the conversions are exact), so at's bits.
J4D_VECTOR_CLONES
void cmjPositions(const uint32_t* __restrict k, const uint32_t* __restrict sx, const uint32_t* __restrict sy, int count,
                  uint32_t px, uint32_t py, double m, double rows, double n, double* __restrict u,
                  double* __restrict v) {
    for (int c = 0; c < count; ++c) {
        const double jx = randUnit(k[c], px), jy = randUnit(k[c], py);
        u[c] = (double(sx[c]) + (double(sy[c]) + jx) / rows) / m;
        v[c] = (double(k[c]) + jy) / n;
    }
}

}  // namespace

namespace {

// Acklam's rational approximation: relative error below 1.2e-9, some 1e-10 pixels here (a Halley
// step to full precision cost 4% of a default frame, in erfc and exp). The central region's
// coefficients, and the tails' (p < QUANTILE_TAIL or p > 1 - QUANTILE_TAIL).
constexpr double QA[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                         1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
constexpr double QB[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                         6.680131188771972e+01, -1.328068155288572e+01};
constexpr double QC[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                         -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
constexpr double QD[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                         3.754408661907416e+00};
constexpr double QUANTILE_TAIL = 0.02425;

inline double centralQuantile(double p) {
    const double q = p - 0.5, r = q * q;
    return (((((QA[0] * r + QA[1]) * r + QA[2]) * r + QA[3]) * r + QA[4]) * r + QA[5]) * q /
           (((((QB[0] * r + QB[1]) * r + QB[2]) * r + QB[3]) * r + QB[4]) * r + 1);
}

inline double tailQuantile(double p) {
    const bool low = p < QUANTILE_TAIL;
    const double q = std::sqrt(-2 * std::log(low ? p : 1 - p));
    const double x = (((((QC[0] * q + QC[1]) * q + QC[2]) * q + QC[3]) * q + QC[4]) * q + QC[5]) /
                     ((((QD[0] * q + QD[1]) * q + QD[2]) * q + QD[3]) * q + 1);
    return low ? x : -x;
}

/// GAUSSIAN_SIGMA * centralQuantile for n values, in a loop the compiler vectorises (the same
/// operations per value, so normalQuantile's bits); the tails are fixed up by the caller.
J4D_VECTOR_CLONES
void centralQuantiles(const double* __restrict p, double* __restrict out, int n) {
    for (int i = 0; i < n; ++i) out[i] = GAUSSIAN_SIGMA * centralQuantile(p[i]);
}

}  // namespace

double normalQuantile(double p) {
    return p < QUANTILE_TAIL || p > 1 - QUANTILE_TAIL ? tailQuantile(p) : centralQuantile(p);
}

namespace {

bool evenSquare(int n, int& side) {
    side = int(std::lround(std::sqrt(double(n))));
    return side * side == n && side % 2 == 0;
}

}  // namespace

int firstStage(int n) {
    int side;
    return n > 4 && evenSquare(n, side) ? 4 : n;
}

void pixelSamples(int x, int y, int n, Filter filter, SampleOffset* out, int count, int from) {
    if (count < 0 || count > n) count = n;
    from = std::clamp(from, 0, count);
    const uint32_t pattern = pixelHash(x, y);
    int side;
    const bool quadrants = evenSquare(n, side);
    const CmjPattern cmj(n, pattern);
    constexpr int MAX = 256;  // image.samples <= 256
    J4D_CHECK(n <= MAX);
    const int last = quadrants ? n : count;  // without quadrants sample s is slot s
    // The cells of samples 0 .. last-1 (CmjPattern::cell), in one vectorised loop where n is a
    // power of two (4, 16, 64, 256).
    uint32_t cells[MAX];
    const uint32_t cellPattern = cmj.p * 0x51633e2du;
    if ((n & (n - 1)) == 0)
        permutePow2(uint32_t(n), cellPattern, cells, last);
    else
        for (int s = 0; s < last; ++s) cells[s] = permute(uint32_t(s), uint32_t(n), cellPattern);
    // Each cell's column and row permutations (CmjPattern::at's column[k % m] and row[k / m]).
    const int m = cmj.m;
    uint32_t colOf[MAX], rowOf[MAX];
    for (int r = 0, k = 0; r < cmj.rows; ++r)
        for (int c = 0; c < m && k < n; ++c, ++k) colOf[k] = cmj.column[c], rowOf[k] = cmj.row[r];
    // The slot of sample s (in cell k): the pattern has one sample in each of its side x side
    // cells, so each quadrant holds n / 4: the j-th sample of quadrant q goes to 4j + q. Only
    // the slots in [from, count) get their jittered position, found in sample order until all are.
    int filled[4] = {0, 0, 0, 0};
    int keptSlot[MAX], kept = 0;
    uint32_t keptCell[MAX], keptCol[MAX], keptRow[MAX];
    for (int s = 0; s < last && kept < count - from; ++s) {
        const uint32_t k = cells[s];
        int slot = s;
        if (quadrants) {
            // The quadrant of cell k's sample, (u >= 0.5) + 2 (v >= 0.5), from the integers
            // alone: with n = m * m and m even, u's half is its column's and v's its row's (the
            // jitter stays inside).
            const int q = (colOf[k] >= uint32_t(m / 2)) + 2 * (k >= uint32_t(n / 2));
            slot = 4 * filled[q]++ + q;
        }
        if (slot >= count || slot < from) continue;
        keptSlot[kept] = slot, keptCell[kept] = k, keptCol[kept] = colOf[k], keptRow[kept] = rowOf[k];
        ++kept;
    }
    double u[MAX], v[MAX];
    cmjPositions(keptCell, keptCol, keptRow, kept, cmj.p * 0x967a889bu, cmj.p * 0x368cc8b7u, double(m),
                 double(cmj.rows), double(n), u, v);
    if (filter == Filter::Box) {
        for (int i = 0; i < kept; ++i) out[keptSlot[i]] = {u[i] - 0.5, v[i] - 0.5};
        return;
    }
    // The Gaussian's quantiles of the coordinates, u's then v's, in one vectorised loop.
    // Per thread: zeroing a stack copy on each call (for GCC's -Wmaybe-uninitialized) was 8% of
    // this function.
    thread_local double uv[2 * MAX], at[2 * MAX];
    for (int i = 0; i < kept; ++i) {
        // Keep the tails finite: at most 3.7 sigma from the centre.
        constexpr double EDGE = 1e-4;
        uv[i] = std::clamp(u[i], EDGE, 1 - EDGE);
        uv[kept + i] = std::clamp(v[i], EDGE, 1 - EDGE);
    }
    centralQuantiles(uv, at, 2 * kept);
    for (int i = 0; i < 2 * kept; ++i)
        if (uv[i] < QUANTILE_TAIL || uv[i] > 1 - QUANTILE_TAIL) at[i] = GAUSSIAN_SIGMA * tailQuantile(uv[i]);
    for (int s = 0; s < kept; ++s) out[keptSlot[s]] = {at[s], at[kept + s]};
}

Refine needsRefinement(const Image& img, const Camera& cam, int x, int y) {
    auto enc = [&](int px, int py, int k) { return gamma2(img.pixel(px, py)[k]); };
    size_t i = img.index(x, y);
    float t = img.depth[i];
    bool hit = std::isfinite(t);
    double jump = REFINE_DEPTH_FOOTPRINTS * (hit ? t : 0) * 2.0 * cam.tanHalfFov / cam.height;
    const float mine[3] = {enc(x, y, 0), enc(x, y, 1), enc(x, y, 2)};
    bool detail = false, edge = false;
    for (int ny = std::max(0, y - 1); ny <= std::min(img.height - 1, y + 1); ++ny)
        for (int nx = std::max(0, x - 1); nx <= std::min(img.width - 1, x + 1); ++nx) {
            size_t j = img.index(nx, ny);
            float tn = img.depth[j];
            if (std::isfinite(tn) != hit) return Refine::Edge;
            for (int k = 0; k < 3; ++k) {
                const float step = std::abs(enc(nx, ny, k) - mine[k]);
                edge |= step > float(REFINE_STRONG);
                detail |= step > float(REFINE_CONTRAST);
            }
            if (hit && std::abs(double(tn) - double(t)) > jump) detail = true;
        }
    return edge ? Refine::Edge : detail ? Refine::Detail : Refine::None;
}

namespace {

// markRefinement's loops, each over restrict-qualified rows so that they vectorise, and built
// for each instruction set (J4D_VECTOR_CLONES: the same bits at every width).
J4D_VECTOR_CLONES
void max3(const float* __restrict a, const float* __restrict b, const float* __restrict c, float* __restrict out,
          int n) {
    for (int x = 0; x < n; ++x) out[x] = std::max(std::max(a[x], b[x]), c[x]);
}
J4D_VECTOR_CLONES
void min3(const float* __restrict a, const float* __restrict b, const float* __restrict c, float* __restrict out,
          int n) {
    for (int x = 0; x < n; ++x) out[x] = std::min(std::min(a[x], b[x]), c[x]);
}
J4D_VECTOR_CLONES
void encodeRow(const float* __restrict rgba, const float* __restrict depth, int n, float* __restrict r,
               float* __restrict g, float* __restrict b, float* __restrict d, float* __restrict hit) {
    for (int j = 0; j < n; ++j) {
        r[j] = gamma2(rgba[4 * j]);
        g[j] = gamma2(rgba[4 * j + 1]);
        b[j] = gamma2(rgba[4 * j + 2]);
    }
    for (int j = 0; j < n; ++j) {
        d[j] = depth[j];
        hit[j] = std::abs(depth[j]) < std::numeric_limits<float>::infinity() ? 1.0f : 0.0f;  // isfinite
    }
}
void extremes3(const float* a, const float* b, const float* c, float* hi, float* lo, int n) {
    max3(a, b, c, hi, n);
    min3(a, b, c, lo, n);
}

/// One row of marks from the neighbourhoods' extremes (hi, lo: planes R G B depth hit, ps apart)
/// and the pixels' own encoded colours and depths; branch-free. Where a pixel's neighbourhood is
/// all misses its depth is +inf and every depth comparison is false; where it is mixed the pixel
/// is an edge whatever the rest says.
J4D_VECTOR_CLONES
void markRow(const float* __restrict hi, const float* __restrict lo, size_t ps, const float* __restrict r,
             const float* __restrict g, const float* __restrict b, const float* __restrict depth, int n,
             double footprints, double twoTan, int height, uint8_t* __restrict out) {
    const float contrast = float(REFINE_CONTRAST), strong = float(REFINE_STRONG);
    for (int x = 0; x < n; ++x) {
        // Whether some neighbour is more than `by` off the pixel in a colour channel.
        auto steps = [&](float by) {
            return (hi[x] - r[x] > by) | (r[x] - lo[x] > by) | (hi[ps + x] - g[x] > by) | (g[x] - lo[ps + x] > by) |
                   (hi[2 * ps + x] - b[x] > by) | (b[x] - lo[2 * ps + x] > by);
        };
        const bool edge = hi[4 * ps + x] != lo[4 * ps + x];
        bool detail = steps(contrast);
        const float t = depth[x];
        const double jump = footprints * t * twoTan / height;  // needsRefinement's order: (5 t) 2 tan / H
        detail |= (double(hi[3 * ps + x]) - double(t) > jump) | (double(t) - double(lo[3 * ps + x]) > jump);
        const bool all = edge | steps(strong);
        static_assert(int(Refine::None) == 0 && int(Refine::Detail) == 1 && int(Refine::Edge) == 2);
        out[x] = uint8_t(2 * int(all) + (int(detail) & int(!all)));
    }
}

}  // namespace

void markRefinement(const Image& img, const Camera& cam, int x0, int y0, int x1, int y1, uint8_t* marks) {
    // needsRefinement asks whether any pixel of the 3x3 neighbourhood differs from the centre by
    // more than a threshold. Subtraction and abs are monotone, so that is the same question asked
    // of the neighbourhood's minimum and maximum, and "some neighbour's hit differs from mine" is
    // "the hits' minimum and maximum differ". Minima and maxima do not change when a pixel is
    // counted twice, so the window is the tile and a one-pixel border, with the image's edge
    // pixels repeated past the edge: then every pixel's neighbourhood is the same 3x3 shape, and
    // the extremes are found separably (three across, then three down) in flat loops the compiler
    // vectorises. The marks are exactly needsRefinement's (tests compare them pixel by pixel).
    constexpr int Q = 5;  // the planes: encoded R, G, B, depth, hit (1 or 0)
    const int w = x1 - x0, h = y1 - y0, W = w + 2, H = h + 2;
    // Each plane's passes run over the whole window at once, its rows W apart (a row's threes
    // across at r W + x, x < w; the columns past w mix two rows and are never read): ten calls
    // a tile, not ten a row, which for a shading tile's 30-pixel rows and its ring's sides of
    // one pixel cost more than the loops.
    thread_local std::vector<float> cell, across, hi, lo;
    const size_t planeSize = size_t(W) * H, outSize = size_t(W) * h;
    cell.resize(Q * planeSize);
    across.resize(2 * Q * planeSize);  // planes 0..Q-1: maxima of each row's threes, Q..2Q-1: minima
    hi.resize(Q * outSize);
    lo.resize(Q * outSize);
    // The columns inside the image, c0 .. c1 of the window, are one contiguous run of each row.
    const int c0 = x0 > 0 ? 0 : 1, c1 = x1 < img.width ? W : W - 1;
    for (int r = 0; r < H; ++r) {
        const int y = std::clamp(y0 - 1 + r, 0, img.height - 1);
        const float* rgba = &img.rgba[img.index(x0 - 1 + c0, y) * 4];
        const float* depth = &img.depth[img.index(x0 - 1 + c0, y)];
        float* row = &cell[size_t(r) * W + c0];
        encodeRow(rgba, depth, c1 - c0, row, row + planeSize, row + 2 * planeSize, row + 3 * planeSize,
                  row + 4 * planeSize);
        for (int q = 0; q < Q; ++q) {  // past the image's left and right edges: the edge pixel again
            float* p = &cell[q * planeSize + size_t(r) * W];
            if (c0) p[0] = p[1];
            if (c1 < W) p[W - 1] = p[W - 2];
        }
    }
    const int acrossN = int(planeSize) - 2, downN = (h - 1) * W + w;  // through the last used entry
    for (int q = 0; q < Q; ++q) {
        const float* c = &cell[q * planeSize];
        float *aHi = &across[q * planeSize], *aLo = &across[(Q + q) * planeSize];
        extremes3(c, c + 1, c + 2, aHi, aLo, acrossN);
        max3(aHi, aHi + W, aHi + 2 * W, &hi[q * outSize], downN);
        min3(aLo, aLo + W, aLo + 2 * W, &lo[q * outSize], downN);
    }
    for (int r = 0; r < h; ++r) {
        const float* self = &cell[size_t(r + 1) * W + 1];  // the row's own pixels, plane by plane
        markRow(&hi[size_t(r) * W], &lo[size_t(r) * W], outSize, self, self + planeSize, self + 2 * planeSize,
                self + 3 * planeSize, w, REFINE_DEPTH_FOOTPRINTS, 2.0 * cam.tanHalfFov, cam.height,
                marks + img.index(x0, y0 + r));
    }
}

}  // namespace j4d
