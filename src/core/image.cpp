#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <sys/mman.h>

namespace j4d {

void* allocateHuge(size_t bytes) {
    constexpr size_t HUGE_PAGE = size_t(1) << 21;
    void* p = nullptr;
    if (bytes >= HUGE_PAGE) {
        size_t rounded = (bytes + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
        p = std::aligned_alloc(HUGE_PAGE, rounded);
        if (p) ::madvise(p, rounded, MADV_HUGEPAGE);
    } else {
        p = std::malloc(bytes ? bytes : 1);
    }
    if (!p) throw std::bad_alloc();
    return p;
}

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
