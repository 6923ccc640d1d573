#include "math/interp.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace j4d {

int segmentAt(const std::vector<Keyframe>& keys, double t) {
    if (std::isnan(t)) return -1;
    // The last key at or before t (keys are sorted), in log time: a long track costs little per frame.
    auto it = std::upper_bound(keys.begin(), keys.end(), t, [](double x, const Keyframe& k) { return x < k.time; });
    return int(it - keys.begin()) - 1;
}

// Catmull-Rom tangent at key i, in value per frame.
static double tangent(const std::vector<Keyframe>& k, size_t i, size_t c) {
    size_t n = k.size();
    if (n < 2) return 0;
    if (i == 0) return 0.5 * (k[1].value[c] - k[0].value[c]) / (k[1].time - k[0].time);
    if (i == n - 1) return 0.5 * (k[n - 1].value[c] - k[n - 2].value[c]) / (k[n - 1].time - k[n - 2].time);
    return (k[i + 1].value[c] - k[i - 1].value[c]) / (k[i + 1].time - k[i - 1].time);
}

std::vector<double> interpolate(const std::vector<Keyframe>& keys, double t) {
    if (keys.empty()) return {};
    int i = segmentAt(keys, t);
    if (i < 0) return keys.front().value;
    if (size_t(i) + 1 >= keys.size()) return keys.back().value;
    const Keyframe& a = keys[size_t(i)];
    const Keyframe& b = keys[size_t(i) + 1];
    // The segment and the neighbours its tangents read must all have the same width.
    J4D_CHECK_EQ(b.value.size(), a.value.size());
    J4D_CHECK(b.time > a.time);
    if (i > 0) J4D_CHECK_EQ(keys[size_t(i) - 1].value.size(), a.value.size());
    if (size_t(i) + 2 < keys.size()) J4D_CHECK_EQ(keys[size_t(i) + 2].value.size(), a.value.size());
    if (a.interp == Interp::Bezier) {
        if (!a.out.empty()) J4D_CHECK_EQ(a.out.size(), a.value.size());
        if (!b.in.empty()) J4D_CHECK_EQ(b.in.size(), a.value.size());
    }
    double span = b.time - a.time;
    double u = (t - a.time) / span;
    if (u == 0) return a.value;  // exactly the key, whatever the interpolation
    std::vector<double> v(a.value.size());
    for (size_t c = 0; c < v.size(); ++c) {
        double p0 = a.value[c], p1 = b.value[c];
        switch (a.interp) {
            case Interp::Step:
                v[c] = p0;
                break;
            case Interp::Linear:
                v[c] = p0 + (p1 - p0) * u;
                break;
            case Interp::Ease:
                v[c] = p0 + (p1 - p0) * u * u * (3 - 2 * u);
                break;
            case Interp::Smooth: {
                double m0 = tangent(keys, size_t(i), c) * span, m1 = tangent(keys, size_t(i) + 1, c) * span;
                double u2 = u * u, u3 = u2 * u;
                v[c] = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
                break;
            }
            case Interp::Bezier: {
                double c1 = a.out.empty() ? p0 + (p1 - p0) / 3 : a.out[c];
                double c2 = b.in.empty() ? p1 - (p1 - p0) / 3 : b.in[c];
                double w = 1 - u;
                v[c] = w * w * w * p0 + 3 * w * w * u * c1 + 3 * w * u * u * c2 + u * u * u * p1;
                break;
            }
        }
    }
    return v;
}

const char* toString(Interp i) {
    switch (i) {
        case Interp::Step:
            return "step";
        case Interp::Linear:
            return "linear";
        case Interp::Smooth:
            return "smooth";
        case Interp::Ease:
            return "ease";
        case Interp::Bezier:
            return "bezier";
    }
    return "?";
}

}  // namespace j4d
