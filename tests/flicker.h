// The issue-31 flicker measure for flights (tests/render/closeup_test.cpp, detail_test.cpp).
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

namespace j4d::test {

/// 8-bit sRGB luma of pixel i of packed RGB bytes (dithered as the PNG writer does: the dither is
/// a function of the pixel, the same in every frame).
inline double luma(const std::vector<unsigned char>& px, size_t i) {
    return 0.2126 * px[i * 3] + 0.7152 * px[i * 3 + 1] + 0.0722 * px[i * 3 + 2];
}

/// The share of pixels that flicker over frames[first .. first + 5): their frame-to-frame luma
/// change flips its sign three or more times among the changes larger than 6/255.
inline double flickerShare(const std::vector<std::vector<unsigned char>>& frames, size_t first) {
    const size_t pixels = frames[first].size() / 3;
    size_t flicker = 0;
    for (size_t i = 0; i < pixels; ++i) {
        int flips = 0, lastSign = 0;
        for (size_t f = first; f + 1 < first + 5; ++f) {
            const double change = luma(frames[f + 1], i) - luma(frames[f], i);
            if (std::abs(change) <= 6) continue;
            const int sign = change > 0 ? 1 : -1;
            if (lastSign && sign != lastSign) ++flips;
            lastSign = sign;
        }
        flicker += flips >= 3;
    }
    return double(flicker) / double(pixels);
}

}  // namespace j4d::test
