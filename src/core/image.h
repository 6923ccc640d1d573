#pragma once
// A rendered frame: linear RGBA plus the depth buffer, row-major with row 0 at the top.

#include <cstddef>
#include <limits>
#include <vector>

namespace j4d {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;   // 4 floats per pixel, linear RGB, alpha 1 where the ray hit
    std::vector<float> depth;  // ray parameter t of the hit; +inf where the ray missed

    Image() = default;
    Image(int w, int h)
        : width(w), height(h), rgba(size_t(w) * h * 4, 0.0f),
          depth(size_t(w) * h, std::numeric_limits<float>::infinity()) {}

    size_t index(int x, int y) const { return size_t(y) * width + x; }
    float* pixel(int x, int y) { return &rgba[index(x, y) * 4]; }
    const float* pixel(int x, int y) const { return &rgba[index(x, y) * 4]; }
};

/// 8-bit sRGB (RGB, 3 bytes a pixel) from the linear colour, as written to PNG and fed to video.
std::vector<unsigned char> toSrgb8(const Image& img);

}  // namespace j4d
