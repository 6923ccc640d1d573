#include "core/image.h"

#include <algorithm>
#include <cmath>

namespace j4d {

static unsigned char encodeSrgb(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return static_cast<unsigned char>(std::lround(s * 255.0f));
}

std::vector<unsigned char> toSrgb8(const Image& img) {
    std::vector<unsigned char> out(size_t(img.width) * img.height * 3);
    for (size_t i = 0, n = size_t(img.width) * img.height; i < n; ++i)
        for (int c = 0; c < 3; ++c) out[i * 3 + c] = encodeSrgb(img.rgba[i * 4 + c]);
    return out;
}

}  // namespace j4d
