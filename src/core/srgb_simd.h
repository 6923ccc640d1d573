#pragma once
// toSrgb8's dithered path and toSrgb16 in SIMD packets (Highway's runtime dispatch): the same operations as
// the scalar code in the same order (no fused multiply-adds), so the same bytes on every
// instruction set. core/image.cpp calls it; nothing else should.

#include <cstddef>
#include <cstdint>

namespace j4d::detail {

/// Row y of linear RGBA floats (rgba: 4 x width values) to dithered sRGB bytes (out: 3 x
/// width), for x in [0, done), where `done` (returned) is the largest multiple of the packet
/// width not above `width`; the caller encodes the rest one pixel at a time. `scaled` is the
/// curve table (SrgbTable::scaled: 255 x the exact curve at each of bins + 2 bin edges).
int ditherRow(const float* rgba, int width, int y, const float* scaled, int bins, unsigned char* out);

/// toSrgb16's row the same way: linear RGBA floats to undithered 16-bit sRGB (out: 3 x width
/// words) for x in [0, done), the same words as the scalar code. `pairs` holds each bin's two
/// edges side by side (SrgbTable::pairs: scaled[i], scaled[i + 1] for i in [0, bins]), 8-byte aligned.
int srgb16Row(const float* rgba, int width, const float* pairs, int bins, uint16_t* out);

}  // namespace j4d::detail
