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

}  // namespace j4d
