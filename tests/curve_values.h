// Test input for the sRGB conversions' SIMD rows (tests/io/video_test.cpp, render/look_test.cpp).
#pragma once
#include <cmath>
#include <iterator>
#include <random>

#include "core/image.h"

namespace j4d::test {

/// A w x h image whose channels lie across the sRGB curve and past both ends, one in seven one of
/// the odd values (the table's bin edges, the linear toe's end, -0, NaN, the infinities).
inline Image curveValuesImage(int w, int h, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-0.1f, 1.1f);
    const float odd[] = {0.0f, -0.0f, 1.0f, std::nextafter(1.0f, 0.0f), std::nextafter(0.0f, 1.0f), 1.0f / 4096,
                         4095.0f / 4096, 0.0031308f, NAN, INFINITY, -INFINITY, 2.0f, -1.0f};
    Image img(w, h);
    for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = rng() % 7 == 0 ? odd[rng() % std::size(odd)] : u(rng);
    return img;
}

}  // namespace j4d::test
