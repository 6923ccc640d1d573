#pragma once
// The dither of 8-bit YUV video (io/video.h). Frames reach the encoder as 16-bit sRGB; libswscale
// converts them to 16-bit YUV, and each plane is rounded to 8 bits here with triangular noise
// added in the YUV code values themselves. Dithering the RGB bytes instead (as stills are) leaves
// the luma only a quarter of an LSB of noise after the matrix, and the chroma half of that after
// 4:2:0 averaging: x264 quantises it away and the dark background bands. The pattern is a
// function of (x, y, plane) only, the same in every frame: a still background stays still,
// P-frames skip it, and an I-frame codes the same pixels again instead of a new pattern.
// Private to the module.

#include <cstdint>
#include <vector>

namespace j4d::detail {

/// Triangular noise on (-1, 1) code values for pixel (x, y) of plane p (0 Y, 1 Cb, 2 Cr), in
/// 1/65536 of a code value: the sum of two low-discrepancy 16-bit fractions, less one.
int32_t yuvDitherOffset(int x, int y, int plane);

/// One plane's dither, made once for the frame size: 16-bit samples (256 x the 8-bit code value,
/// as libswscale's 16-bit YUV holds them) to 8-bit ones, with `amplitude` code values of noise
/// (the triangle's half width). Results stay within [lo, hi], the legal range of limited-range
/// video (16-235 luma, 16-240 chroma), and a sample exactly at lo or hi (black, white) stays exact.
class PlaneDither {
  public:
    PlaneDither(int width, int height, int plane, double amplitude, int lo, int hi);
    /// Strides in samples (in) and bytes (out).
    void apply(const uint16_t* in, int inStride, uint8_t* out, int outStride) const;
    int width() const { return m_width; }
    int height() const { return m_height; }

  private:
    int m_width = 0, m_height = 0, m_lo = 0, m_hi = 255;
    std::vector<int16_t> m_offset;  // the noise plus the rounding half, in 1/256 code value
};

}  // namespace j4d::detail
