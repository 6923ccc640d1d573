#include "render/sampling.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace j4d {

namespace {

// Kensler, "Correlated Multi-Jittered Sampling" (Pixar tech memo 13-01, 2013): a permutation of
// [0, l) chosen by p, and a hashed float in [0, 1).
uint32_t permute(uint32_t i, uint32_t l, uint32_t p) {
    uint32_t w = l - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    do {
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
    uint32_t h = uint32_t(x) * 0x8da6b343u ^ uint32_t(y) * 0xd8163841u;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

// A display encoding close enough to sRGB for a contrast test (gamma 2; sqrt is cheap).
float encoded(float v) {
    return std::sqrt(std::clamp(v, 0.0f, 1.0f));
}

}  // namespace

void cmjSample(int s, int n, uint32_t p, double& u, double& v) {
    int m = std::max(1, int(std::sqrt(double(n))));
    int rows = (n + m - 1) / m;
    uint32_t k = permute(uint32_t(s), uint32_t(n), p * 0x51633e2du);
    uint32_t sx = permute(k % uint32_t(m), uint32_t(m), p * 0x68bc21ebu);
    uint32_t sy = permute(k / uint32_t(m), uint32_t(rows), p * 0x02e5be93u);
    double jx = randUnit(k, p * 0x967a889bu), jy = randUnit(k, p * 0x368cc8b7u);
    u = (sx + (sy + jx) / rows) / m;
    v = (k + jy) / n;
}

double normalQuantile(double p) {
    // Acklam's rational approximation: relative error below 1.2e-9, some 1e-10 pixels here (a
    // Halley step to full precision cost 4% of a default frame, in erfc and exp).
    static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                               1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                               6.680131188771972e+01, -1.328068155288572e+01};
    static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                               -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
    static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                               3.754408661907416e+00};
    const double lo = 0.02425;
    double x;
    if (p < lo) {
        double q = std::sqrt(-2 * std::log(p));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    } else if (p <= 1 - lo) {
        double q = p - 0.5, r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
    } else {
        double q = std::sqrt(-2 * std::log(1 - p));
        x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    }
    return x;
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

void pixelSamples(int x, int y, int n, Filter filter, SampleOffset* out) {
    const uint32_t pattern = pixelHash(x, y);
    int side;
    const bool quadrants = evenSquare(n, side);
    int filled[4] = {0, 0, 0, 0};
    for (int s = 0; s < n; ++s) {
        double u, v;
        cmjSample(s, n, pattern, u, v);
        int slot = s;
        if (quadrants) {
            // The pattern has one sample in each of its side x side cells, so each quadrant holds
            // n / 4: the j-th sample of quadrant q goes to 4j + q.
            int q = (u >= 0.5) + 2 * (v >= 0.5);
            slot = 4 * filled[q]++ + q;
        }
        if (filter == Filter::Box) {
            out[slot] = {u - 0.5, v - 0.5};
            continue;
        }
        // Keep the tails finite: at most 3.7 sigma from the centre.
        constexpr double EDGE = 1e-4;
        u = std::clamp(u, EDGE, 1 - EDGE);
        v = std::clamp(v, EDGE, 1 - EDGE);
        out[slot] = {GAUSSIAN_SIGMA * normalQuantile(u), GAUSSIAN_SIGMA * normalQuantile(v)};
    }
}

namespace {

/// needsRefinement with the display-encoded colour of pixel (x, y) given by enc(x, y, channel).
template <class Enc>
Refine refinement(const Image& img, const Camera& cam, int x, int y, const Enc& enc) {
    size_t i = img.index(x, y);
    float t = img.depth[i];
    bool hit = std::isfinite(t);
    double jump = REFINE_DEPTH_FOOTPRINTS * (hit ? t : 0) * 2.0 * cam.tanHalfFov / cam.height;
    const float mine[3] = {enc(x, y, 0), enc(x, y, 1), enc(x, y, 2)};
    bool detail = false;
    for (int ny = std::max(0, y - 1); ny <= std::min(img.height - 1, y + 1); ++ny)
        for (int nx = std::max(0, x - 1); nx <= std::min(img.width - 1, x + 1); ++nx) {
            size_t j = img.index(nx, ny);
            float tn = img.depth[j];
            if (std::isfinite(tn) != hit) return Refine::Edge;
            if (detail) continue;
            if (hit && std::abs(double(tn) - double(t)) > jump) detail = true;
            for (int k = 0; k < 3; ++k)
                if (std::abs(enc(nx, ny, k) - mine[k]) > float(REFINE_CONTRAST)) detail = true;
        }
    return detail ? Refine::Detail : Refine::None;
}

}  // namespace

Refine needsRefinement(const Image& img, const Camera& cam, int x, int y) {
    return refinement(img, cam, x, y, [&](int px, int py, int k) { return encoded(img.pixel(px, py)[k]); });
}

void markRefinement(const Image& img, const Camera& cam, int x0, int y0, int x1, int y1, uint8_t* marks) {
    // needsRefinement asks whether any pixel of the 3x3 neighbourhood differs from the centre by
    // more than a threshold. Subtraction and abs are monotone, so that is the same question asked
    // of the neighbourhood's minimum and maximum: these are found separably (three across, then
    // three down), over the tile and its one-pixel border, in flat arrays the compiler vectorises.
    // The answers are exactly needsRefinement's (tests compare them pixel by pixel).
    const int bx0 = std::max(0, x0 - 1), by0 = std::max(0, y0 - 1);
    const int bx1 = std::min(img.width, x1 + 1), by1 = std::min(img.height, y1 + 1);
    const int side = bx1 - bx0, rows = by1 - by0, w = x1 - x0;
    // Per quantity: encoded R, G, B and depth (maxima, then minima), and hits (a count).
    constexpr int Q = 4;
    thread_local std::vector<float> cell, rowMax, rowMin;
    thread_local std::vector<uint8_t> cellHit, rowHits, rowCount;
    cell.resize(size_t(side) * rows * Q);
    cellHit.resize(size_t(side) * rows);
    rowMax.resize(size_t(w) * rows * Q);
    rowMin.resize(size_t(w) * rows * Q);
    rowHits.resize(size_t(w) * rows);
    rowCount.resize(size_t(w));
    for (int y = by0; y < by1; ++y) {
        float* c = &cell[size_t(y - by0) * side * Q];
        uint8_t* h = &cellHit[size_t(y - by0) * side];
        for (int x = bx0; x < bx1; ++x) {
            const size_t i = img.index(x, y), j = size_t(x - bx0);
            for (int k = 0; k < 3; ++k) c[size_t(k) * side + j] = encoded(img.rgba[i * 4 + k]);
            c[3 * size_t(side) + j] = img.depth[i];
            h[j] = std::isfinite(img.depth[i]);
        }
    }
    // Across: the window of output column x is [max(bx0, x-1), min(bx1-1, x+1)].
    for (int x = x0; x < x1; ++x)
        rowCount[size_t(x - x0)] = uint8_t(std::min(bx1 - 1, x + 1) - std::max(bx0, x - 1) + 1);
    for (int r = 0; r < rows; ++r) {
        const uint8_t* h = &cellHit[size_t(r) * side];
        uint8_t* hs = &rowHits[size_t(r) * w];
        for (int x = x0; x < x1; ++x) {
            const int a = std::max(bx0, x - 1) - bx0, b = std::min(bx1 - 1, x + 1) - bx0;
            int n = 0;
            for (int j = a; j <= b; ++j) n += h[j];
            hs[x - x0] = uint8_t(n);
        }
        for (int q = 0; q < Q; ++q) {
            const float* c = &cell[(size_t(r) * Q + size_t(q)) * side];
            float* mx = &rowMax[(size_t(r) * Q + size_t(q)) * w];
            float* mn = &rowMin[(size_t(r) * Q + size_t(q)) * w];
            for (int x = x0; x < x1; ++x) {
                const int a = std::max(bx0, x - 1) - bx0, b = std::min(bx1 - 1, x + 1) - bx0;
                float hi = c[a], lo = c[a];
                for (int j = a + 1; j <= b; ++j) hi = std::max(hi, c[j]), lo = std::min(lo, c[j]);
                mx[x - x0] = hi;
                mn[x - x0] = lo;
            }
        }
    }
    for (int y = y0; y < y1; ++y) {
        const int ra = std::max(by0, y - 1) - by0, rb = std::min(by1 - 1, y + 1) - by0;
        const float* self = &cell[size_t(y - by0) * side * Q];
        for (int x = x0; x < x1; ++x) {
            const size_t o = size_t(x - x0), j = size_t(x - bx0);
            int hits = 0;
            for (int r = ra; r <= rb; ++r) hits += rowHits[size_t(r) * w + o];
            const int count = rowCount[o] * (rb - ra + 1);
            Refine mark = Refine::None;
            if (hits != 0 && hits != count) {
                mark = Refine::Edge;
            } else {
                bool detail = false;
                for (int q = 0; q < Q; ++q) {
                    if (q == 3 && hits == 0) break;  // misses have no depth to compare
                    float hi = rowMax[(size_t(ra) * Q + size_t(q)) * w + o];
                    float lo = rowMin[(size_t(ra) * Q + size_t(q)) * w + o];
                    for (int r = ra + 1; r <= rb; ++r) {
                        hi = std::max(hi, rowMax[(size_t(r) * Q + size_t(q)) * w + o]);
                        lo = std::min(lo, rowMin[(size_t(r) * Q + size_t(q)) * w + o]);
                    }
                    const float mine = self[size_t(q) * side + j];
                    if (q < 3) {
                        detail |= hi - mine > float(REFINE_CONTRAST) || mine - lo > float(REFINE_CONTRAST);
                    } else {
                        const double jump = REFINE_DEPTH_FOOTPRINTS * mine * 2.0 * cam.tanHalfFov / cam.height;
                        detail |= double(hi) - double(mine) > jump || double(mine) - double(lo) > jump;
                    }
                }
                if (detail) mark = Refine::Detail;
            }
            marks[img.index(x, y)] = uint8_t(mark);
        }
    }
}

}  // namespace j4d
