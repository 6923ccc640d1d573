// libjulia4d_av.so: the YUV dither of 8-bit video (io/av_dither.h).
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

PlaneDither::PlaneDither(int width, int height, int plane, double amplitude, int lo, int hi)
    : m_width(width), m_height(height), m_lo(lo), m_hi(hi), m_offset(size_t(width) * height) {
    // In 1/256 code value; integer arithmetic, so every machine makes the same table.
    const int64_t amp = std::lround(amplitude * 256);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            m_offset[size_t(y) * width + x] = int16_t(128 + (int64_t(yuvDitherOffset(x, y, plane)) * amp >> 16));
}

void PlaneDither::apply(const uint16_t* in, int inStride, uint8_t* out, int outStride) const {
    const int32_t lo16 = m_lo << 8, hi16 = m_hi << 8;
    for (int y = 0; y < m_height; ++y) {
        const uint16_t* s = in + size_t(y) * inStride;
        const int16_t* d = &m_offset[size_t(y) * m_width];
        uint8_t* o = out + size_t(y) * outStride;
        for (int x = 0; x < m_width; ++x) {
            const int32_t v = s[x];
            const int32_t e = v == lo16 ? m_lo : v == hi16 ? m_hi : (v + d[x]) >> 8;
            o[x] = uint8_t(std::clamp(e, m_lo, m_hi));
        }
    }
}

}  // namespace j4d::detail
