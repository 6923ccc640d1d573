#pragma once
// A rendered frame: linear RGBA plus the depth buffer, row-major with row 0 at the top.

#include <cstddef>
#include <cstdlib>
#include <limits>
#include <vector>

namespace j4d {

/// An allocator that asks the kernel for transparent huge pages on big blocks: first touching
/// a fresh 720p frame buffer costs tens of milliseconds in 4 KiB page faults otherwise.
template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}
    T* allocate(size_t n);
    void deallocate(T* p, size_t) { std::free(p); }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const {
        return true;
    }
};

void* allocateHuge(size_t bytes);

template <class T>
T* HugePageAllocator<T>::allocate(size_t n) {
    return static_cast<T*>(allocateHuge(n * sizeof(T)));
}

using FloatBuffer = std::vector<float, HugePageAllocator<float>>;

struct Image {
    int width = 0;
    int height = 0;
    FloatBuffer rgba;   // 4 floats per pixel, linear RGB, alpha 1 where the ray hit
    FloatBuffer depth;  // ray parameter t of the hit; +inf where the ray missed

    std::vector<unsigned char> cut;  // 1 where the near clip cuts the set (the hit is at t = near)

    Image() = default;
    Image(int w, int h) { reset(w, h); }

    /// Resizes and clears (black, no hits), reusing the memory it already has.
    void reset(int w, int h) {
        width = w;
        height = h;
        rgba.assign(size_t(w) * h * 4, 0.0f);
        depth.assign(size_t(w) * h, std::numeric_limits<float>::infinity());
        cut.assign(size_t(w) * h, 0);
    }
    /// Resizes without clearing, for a renderer that writes every pixel itself.
    void resize(int w, int h) {
        width = w;
        height = h;
        rgba.resize(size_t(w) * h * 4);
        depth.resize(size_t(w) * h);
        cut.resize(size_t(w) * h);
    }

    size_t index(int x, int y) const { return size_t(y) * width + x; }
    float* pixel(int x, int y) { return &rgba[index(x, y) * 4]; }
    const float* pixel(int x, int y) const { return &rgba[index(x, y) * 4]; }
};

/// 8-bit sRGB (RGB, 3 bytes a pixel) from the linear colour, as written to PNG and fed to video.
std::vector<unsigned char> toSrgb8(const Image& img);
/// The same into a buffer the caller keeps, so a frame loop does not fault in fresh pages.
void toSrgb8(const Image& img, std::vector<unsigned char>& out);

/// Self-check of the lookup table toSrgb8 uses against the exact curve (for the tests).
bool srgbTableMatchesCurve();

}  // namespace j4d
