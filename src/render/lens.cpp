#include "render/lens.h"

#include <algorithm>
#include <cmath>

#include "render/sampling.h"

namespace j4d {

namespace {

constexpr double PI = 3.14159265358979323846;

}  // namespace

double shutterOpen(const CameraParams& c) {
    switch (c.shutterPosition) {
        case ShutterPosition::Opening:
            return 0;
        case ShutterPosition::Closing:
            return -c.shutter;
        case ShutterPosition::Centred:
            break;
    }
    return -0.5 * c.shutter;
}

std::vector<BlurSlot> blurSlots(const CameraParams& c, bool motion, bool lens) {
    std::vector<BlurSlot> slots(BLUR_SLOTS);
    const double open = shutterOpen(c);
    for (int k = 0; k < BLUR_SLOTS; ++k) {
        BlurSlot& s = slots[size_t(k)];
        if (motion) s.time = open + c.shutter * (k + 0.5) / BLUR_SLOTS;
        if (lens) {
            // The pattern's own permutation pairs the time strata with lens strata at random.
            double u, v;
            cmjSample(k, BLUR_SLOTS, 0x5eed1e75u, u, v);
            s.lens = lensPoint(u, v, c.bokehBlades, c.bokehRotation);
        }
    }
    return slots;
}

int blurSlot(int x, int y, int s, int S) {
    const uint32_t h = hashMix(uint32_t(x) * 0x2c1b3c6du ^ uint32_t(y) * 0x297a2d39u ^ 0x9e3779b9u);
    // The stratum j of [0, S): with S a multiple of 4, sample s's quarter is (s + h) mod 4 (the
    // first stage's four samples cover the four quarters) and its place in it rotates by h too.
    int j;
    if (S % 4 == 0) {
        const int q = S / 4;
        // Quarters in the order 0 2 1 3: the first two samples lie in opposite halves.
        constexpr uint32_t ORDER[4] = {0, 2, 1, 3};
        j = int((ORDER[s % 4] + h) % 4u) * q + int((uint32_t(s / 4) + (h >> 8)) % uint32_t(q));
    } else {
        j = int((uint32_t(s) + h) % uint32_t(S));
    }
    // Stratum j holds slots [j K / S, (j + 1) K / S); the offset in it is the 64x64 block's, so
    // that a block's pixels share S slots (the renderer's packets of one slot fill up: a
    // different offset per 8x8 square left them 8 rays at 720p) while other blocks take the others.
    const uint32_t sq = hashMix(uint32_t(x / 64) * 0x9e3779b1u ^ uint32_t(y / 64) * 0x85ebca77u ^ 0x27d4eb2fu);
    const uint32_t off = sq % uint32_t(BLUR_SLOTS);
    return int((uint64_t(j) * BLUR_SLOTS + off) / uint64_t(S)) % BLUR_SLOTS;
}

Vec2 lensPoint(double u, double v, int blades, double rotation) {
    const double rot = rotation * PI / 180;
    if (blades >= 3) {
        // A triangle of the polygon (u picks it, stretched back to [0, 1)), then a uniform
        // point in the triangle between the centre and two neighbouring corners.
        const double w = u * blades;
        const int tri = std::min(blades - 1, int(w));
        const double a = w - tri;
        double r1 = std::sqrt(v), r2 = a;  // uniform in the triangle: sqrt for the radial part
        const double t0 = rot + 2 * PI * tri / blades, t1 = rot + 2 * PI * (tri + 1) / blades;
        const Vec2 c0(std::cos(t0), std::sin(t0)), c1(std::cos(t1), std::sin(t1));
        return r1 * ((1 - r2) * c0 + r2 * c1);
    }
    const double a = 2 * u - 1, b = 2 * v - 1;
    if (a == 0 && b == 0) return {0, 0};
    double r, phi;
    if (std::abs(a) > std::abs(b))
        r = a, phi = (PI / 4) * (b / a);
    else
        r = b, phi = PI / 2 - (PI / 4) * (a / b);
    return {r * std::cos(phi + rot), r * std::sin(phi + rot)};
}

double cocPixels(double aperture, double focus, double z, double tanHalfFov, int height) {
    return aperture * std::abs(1 / z - 1 / focus) * height / (2 * tanHalfFov);
}

}  // namespace j4d
