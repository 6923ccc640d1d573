// libjulia4d_av.so: the RGB to YUV conversion and dither of 8-bit video (io/av_dither.h).
#include "io/av_dither.h"

#include <algorithm>
#include <cmath>

namespace j4d::detail {

int32_t yuvDitherOffset(int x, int y, int plane) {
    // Two low-discrepancy patterns, so that neighbours differ more often than white noise lets
    // them (a flat row breaks into runs of 3 px, against 9 for white noise of the same spread):
    // Roberts' R2 sequence (golden ratios of the plane) and Jimenez's interleaved gradient noise,
    // each a fraction in 32-bit fixed point (overflow is the "mod 1"), shifted per plane.
    const uint32_t px = uint32_t(x), py = uint32_t(y), c = uint32_t(plane);
    const uint32_t r2 = (px + 17 * c) * 3242174889u + (py + 31 * c) * 2447445414u + 0x80000000u;
    const uint32_t inner = (px + 5 * c) * 288237660u + (py + 11 * c) * 25070368u;  // 0.06711056, 0.00583715
    const uint64_t ign = (uint64_t(inner) * 3472289u) & ((uint64_t(1) << 48) - 1);  // 52.9829189 x, mod 1
    return int32_t(r2 >> 16) + int32_t(ign >> 32) - 65536;
}

YuvDither::YuvDither(int width, int height, int log2W, int log2H, bool limited, double amplitudeLuma,
                     double amplitudeChroma)
    : m_width(width),
      m_height(height),
      m_log2W(log2W),
      m_log2H(log2H),
      m_chromaW((width + (1 << log2W) - 1) >> log2W),
      m_chromaH((height + (1 << log2H) - 1) >> log2H),
      m_limited(limited) {
    for (int p = 0; p < 3; ++p) {
        const int w = p ? m_chromaW : width, h = p ? m_chromaH : height;
        const double amp = (p ? amplitudeChroma : amplitudeLuma) / 65536.0;
        m_noise[p].resize(size_t(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) m_noise[p][size_t(y) * w + x] = float(0.5 + amp * yuvDitherOffset(x, y, p));
    }
}

namespace {

constexpr float KR = 0.2126f, KB = 0.0722f, KG = 1.0f - KR - KB;  // BT.709

/// The chroma planes for blocks of BW x BH pixels (the frame's size is a multiple of them:
/// the encoder pads 4:2:0 and 4:2:2 frames to even sizes).
template <int BW, int BH>
void chromaRows(const uint16_t* rgb, int width, int chromaW, int chromaH, float cs, float lo, float hi,
                const std::vector<float>& nb, const std::vector<float>& nr, uint8_t* ob, int sb, uint8_t* orr,
                int sr) {
    constexpr float inv = 1.0f / float(BW * BH);
    for (int cy = 0; cy < chromaH; ++cy) {
        const float* nbr = &nb[size_t(cy) * chromaW];
        const float* nrr = &nr[size_t(cy) * chromaW];
        uint8_t* b8 = ob + size_t(cy) * sb;
        uint8_t* r8 = orr + size_t(cy) * sr;
        for (int cx = 0; cx < chromaW; ++cx) {
            float r = 0, g = 0, b = 0;
            bool grey = true;
            for (int dy = 0; dy < BH; ++dy) {
                const uint16_t* p = rgb + (size_t(cy * BH + dy) * width + size_t(cx) * BW) * 3;
                for (int dx = 0; dx < BW; ++dx, p += 3) {
                    r += float(p[0]);
                    g += float(p[1]);
                    b += float(p[2]);
                    grey &= p[0] == p[1] && p[1] == p[2];
                }
            }
            const float luma = KR * r + KG * g + KB * b;
            // The noise includes the rounding half, and every value is positive: int() floors.
            const float vb = grey ? 128.5f : 128.0f + cs * inv * (b - luma) * (0.5f / (1.0f - KB)) + nbr[cx];
            const float vr = grey ? 128.5f : 128.0f + cs * inv * (r - luma) * (0.5f / (1.0f - KR)) + nrr[cx];
            b8[cx] = uint8_t(std::clamp(float(int(vb)), lo, hi));
            r8[cx] = uint8_t(std::clamp(float(int(vr)), lo, hi));
        }
    }
}

}  // namespace

void YuvDither::convert(const uint16_t* rgb, uint8_t* const planes[3], const int strides[3]) const {
    // BT.709 on the sRGB values (the matrix video applies to gamma-encoded RGB).
    const float ys = (m_limited ? 219.0f : 255.0f) / 65535.0f, cs = (m_limited ? 224.0f : 255.0f) / 65535.0f;
    const float lo = m_limited ? 16.0f : 0.0f, yMax = m_limited ? 235.0f : 255.0f, cMax = m_limited ? 240.0f : 255.0f;
    for (int y = 0; y < m_height; ++y) {
        const uint16_t* s = rgb + size_t(y) * m_width * 3;
        const float* n = &m_noise[0][size_t(y) * m_width];
        uint8_t* o = planes[0] + size_t(y) * strides[0];
        for (int x = 0; x < m_width; ++x) {
            const uint32_t r = s[3 * x], g = s[3 * x + 1], b = s[3 * x + 2];
            float v = lo + ys * (KR * float(r) + KG * float(g) + KB * float(b)) + n[x];
            v = (r | g | b) == 0 ? lo : (r & g & b) == 65535 ? yMax : v;  // black and white stay exact
            o[x] = uint8_t(std::clamp(float(int(v)), lo, yMax));
        }
    }
    const auto rows = m_log2W ? (m_log2H ? chromaRows<2, 2> : chromaRows<2, 1>) : (m_log2H ? chromaRows<1, 2> : chromaRows<1, 1>);
    rows(rgb, m_width, m_chromaW, m_chromaH, cs, lo, cMax, m_noise[1], m_noise[2], planes[1], strides[1], planes[2],
         strides[2]);
}

}  // namespace j4d::detail
