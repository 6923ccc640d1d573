#include "math/vec4.h"

#include <cmath>
#include <numbers>

#include "math/algebra.h"

namespace j4d {

Vec4 cross4(const Vec4& a, const Vec4& b, const Vec4& c) {
    // Components as printed in the paper, with its 1-based indices shifted to 0-based.
    return {
        a[1] * (b[3] * c[2] - b[2] * c[3]) + b[1] * (a[2] * c[3] - a[3] * c[2]) + c[1] * (a[3] * b[2] - a[2] * b[3]),
        a[0] * (b[2] * c[3] - b[3] * c[2]) + b[0] * (a[3] * c[2] - a[2] * c[3]) + c[0] * (a[2] * b[3] - a[3] * b[2]),
        a[0] * (b[3] * c[1] - b[1] * c[3]) + b[0] * (a[1] * c[3] - a[3] * c[1]) + c[0] * (a[3] * b[1] - a[1] * b[3]),
        a[0] * (b[1] * c[2] - b[2] * c[1]) + b[0] * (a[2] * c[1] - a[1] * c[2]) + c[0] * (a[1] * b[2] - a[2] * b[1])};
}

Vec4 rotatePlane(const Vec4& v, int a, int b, double degrees) {
    double rad = degrees * std::numbers::pi / 180.0;
    double c = std::cos(rad), s = std::sin(rad);
    Vec4 r = v;
    r[a] = c * v[a] - s * v[b];
    r[b] = s * v[a] + c * v[b];
    return r;
}

double normMulBound(Algebra a) {
    return withAlgebra(a, [](auto alg) { return decltype(alg)::NORM_MUL_BOUND; });
}
double sqrNormMin(Algebra a) {
    return withAlgebra(a, [](auto alg) { return decltype(alg)::SQR_NORM_MIN; });
}

}  // namespace j4d
