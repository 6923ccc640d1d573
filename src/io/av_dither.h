#pragma once
// The RGB to YUV conversion and dither of 8-bit YUV video (io/video.h). Frames reach the
// encoder as 16-bit sRGB; each is converted here with the BT.709 matrix in float, and every
// plane is rounded to 8 bits with triangular noise added in the YUV code values themselves.
// Dithering the RGB bytes instead (as stills are) leaves the luma only a quarter of an LSB of
// noise after the matrix, and the chroma half of that after 4:2:0 averaging: x264 quantises it
// away and the dark background bands. The pattern is a function of (x, y, plane) only, the same
// in every frame: a still background stays still, P-frames skip it, and an I-frame codes the
// same pixels again instead of a new pattern. (libswscale's 16-bit RGB to YUV takes 20-28 ms a
// 720p frame on this machine, this 6 ms as scalar code and 0.9 ms in its SIMD rows, libswscale's
// 8-bit path 3-4 ms.) Private to the module.

#include <cstdint>
#include <vector>

namespace j4d::detail {

/// Triangular noise on (-1, 1) code values for pixel (x, y) of plane p (0 Y, 1 Cb, 2 Cr), in
/// 1/65536 of a code value: the sum of two low-discrepancy 16-bit fractions, less one.
int32_t yuvDitherOffset(int x, int y, int plane);

/// Converts frames of one size to planar 8-bit Y, Cb, Cr with chroma subsampled by 2^log2W
/// across and 2^log2H down (0 or 1; the size a multiple of the block), as the box average of
/// the sRGB values (so chroma is sited at the block's centre), limited range (16-235, 16-240) or full, with `amplitude` code values of noise (the
/// triangle's half width) in every plane. Black and white stay exact, as does the chroma of a
/// grey block.
class YuvDither {
  public:
    YuvDither(int width, int height, int log2W, int log2H, bool limited, double amplitudeLuma,
              double amplitudeChroma);
    /// rgb: width x height pixels of 3 16-bit sRGB samples; planes and strides (bytes) as in an AVFrame.
    void convert(const uint16_t* rgb, uint8_t* const planes[3], const int strides[3]) const;

  private:
    int m_width, m_height, m_log2W, m_log2H, m_chromaW, m_chromaH;
    bool m_limited;
    std::vector<float> m_noise[3];  // per plane, in code values, plus the rounding half
};

}  // namespace j4d::detail
