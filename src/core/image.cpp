#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/srgb_simd.h"

namespace j4d {

static unsigned char encodeSrgb(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return static_cast<unsigned char>(std::lround(s * 255.0f));
}

namespace {

/// encodeSrgb() without a pow per channel: the curve's steepest slope (12.92) moves the 8-bit
/// result by less than one step within 1/4096 of linear range, so a 4096-entry table gives the
/// value at the start of each bin and one comparison with the next threshold (the smallest
/// float that encodes to the next value, found by bisection on encodeSrgb itself) finishes it.
/// The result is exactly encodeSrgb's.
struct SrgbTable {
    static constexpr int BINS = 4096;
    unsigned char start[BINS + 1];
    float next[256];         // next[k]: smallest v with encodeSrgb(v) > k (inf for 255)
    float scaled[BINS + 2];  // 255 x the exact curve at each bin edge, for the dithered path
    alignas(8) float pairs[2 * (BINS + 1)];  // scaled[i], scaled[i + 1]: a bin's edges side by side

    SrgbTable() {
        for (int k = 0; k < 256; ++k) {
            if (k == 255) {
                next[k] = INFINITY;
                break;
            }
            float lo = 0.0f, hi = 1.0f;  // encodeSrgb(lo) <= k < encodeSrgb(hi)
            while (std::nextafter(lo, 2.0f) < hi) {
                float mid = lo + (hi - lo) * 0.5f;
                if (mid <= lo || mid >= hi) mid = std::nextafter(lo, 2.0f);
                (encodeSrgb(mid) > k ? hi : lo) = mid;
            }
            next[k] = hi;
        }
        for (int i = 0; i <= BINS; ++i) start[i] = encodeSrgb(float(i) / BINS);
        for (int i = 0; i <= BINS + 1; ++i) {
            double v = std::min(1.0, double(i) / BINS);
            scaled[i] = float(255.0 * (v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055));
        }
        for (int i = 0; i <= BINS; ++i) pairs[2 * i] = scaled[i], pairs[2 * i + 1] = scaled[i + 1];
    }

    /// The encoded value in LSB (0..255) by linear interpolation between bin edges: within
    /// 0.005 LSB of the curve, far below the dither's spread.
    float encoded(float v) const {
        float f = v * BINS;
        int bin = int(f);
        return scaled[bin] + (f - float(bin)) * (scaled[bin + 1] - scaled[bin]);
    }

    unsigned char dithered(float v, float noise) const {
        if (!(v > 0.0f)) return 0;  // also NaN
        if (v >= 1.0f) return 255;
        float e = std::floor(encoded(v) + noise + 0.5f);
        return static_cast<unsigned char>(std::clamp(e, 0.0f, 255.0f));
    }

    unsigned char operator()(float v) const {
        if (!(v > 0.0f)) return 0;  // also NaN
        if (v >= 1.0f) return 255;
        int bin = int(v * BINS);
        unsigned char c = start[bin];
        return v >= next[c] ? c + 1 : c;
    }
};

const SrgbTable& srgbTable() {
    static const SrgbTable table;
    return table;
}

}  // namespace

float ditherOffset(int x, int y, int c) {
    uint32_t h = uint32_t(x) * 0x8da6b343u ^ uint32_t(y) * 0xd8163841u ^ uint32_t(c) * 0xcb1ab31fu;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    // Two 16-bit uniforms; their difference is triangular on (-1, 1).
    return float(int(h & 0xffffu) - int(h >> 16)) * (1.0f / 65536.0f);
}

void toSrgb8Row(const Image& img, int y, unsigned char* out, bool dither) {
    const SrgbTable& table = srgbTable();
    const float* rgba = img.rgba.data() + img.index(0, y) * 4;
    if (!dither) {
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c) out[x * 3 + c] = table(rgba[x * 4 + c]);
        return;
    }
    // Whole packets in SIMD (the same bytes), the rest of the row one pixel at a time.
    const int done = detail::ditherRow(rgba, img.width, y, table.scaled, SrgbTable::BINS, out);
    for (int x = done; x < img.width; ++x)
        for (int c = 0; c < 3; ++c) out[x * 3 + c] = table.dithered(rgba[x * 4 + c], ditherOffset(x, y, c));
}

void toSrgb8(const Image& img, std::vector<unsigned char>& out, bool dither) {
    out.resize(size_t(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y) toSrgb8Row(img, y, out.data() + img.index(0, y) * 3, dither);
}

void toSrgb16(const Image& img, std::vector<uint16_t>& out) {
    const SrgbTable& table = srgbTable();
    out.resize(size_t(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y) {
        // Whole packets in SIMD (the same words), the rest of the row one pixel at a time.
        const size_t row = img.index(0, y);
        const int done = detail::srgb16Row(&img.rgba[row * 4], img.width, table.pairs, SrgbTable::BINS, &out[row * 3]);
        for (size_t i = row + size_t(done); i < row + size_t(img.width); ++i)
            for (int c = 0; c < 3; ++c) out[i * 3 + c] = srgb16(img.rgba[i * 4 + c]);
    }
}

uint16_t srgb16(float v) {
    // 257 x the 8-bit value is the 16-bit one (255 -> 65535).
    return !(v > 0.0f) ? 0 : v >= 1.0f ? 65535 : uint16_t(srgbTable().encoded(v) * 257.0f + 0.5f);
}

std::vector<unsigned char> toSrgb8(const Image& img, bool dither) {
    std::vector<unsigned char> out;
    toSrgb8(img, out, dither);
    return out;
}

unsigned char ditheredSrgb8(float v, int x, int y, int c) {
    return srgbTable().dithered(v, ditherOffset(x, y, c));
}

bool srgbTableMatchesCurve() {
    const SrgbTable& table = srgbTable();
    // Every float in [0, 1] near a threshold or bin edge, plus a dense sweep.
    for (int k = 0; k < 255; ++k)
        for (float v : {std::nextafter(table.next[k], 0.0f), table.next[k], std::nextafter(table.next[k], 2.0f)})
            if (table(v) != encodeSrgb(v)) return false;
    for (int i = 0; i <= 1 << 22; ++i) {
        float v = float(i) / float(1 << 22);
        if (table(v) != encodeSrgb(v)) return false;
    }
    return table(-1.0f) == 0 && table(2.0f) == 255 && table(NAN) == 0;
}

}  // namespace j4d
