#include "fractal/boundary_field.h"

#include <cmath>
#include <limits>

#include "fractal/queries.h"

namespace j4d {

namespace {
template <class A>
double boundaryDistanceIn(Q4<double> q, const JuliaConst<double>& c, bool& inside) {
    const double twoC = 2 * A::NORM_MUL_BOUND, logB = std::log(c.bailout);
    double dr = 1, r2 = norm2(q), best = -std::numeric_limits<double>::infinity();
    bool escaped = false;
    for (int k = 1; k <= c.maxIterations; ++k) {
        dr *= twoC * std::sqrt(r2);
        q = A::sqr(q) + c.mu;
        r2 = norm2(q);
        const double r = std::sqrt(r2);
        if (dr > 0 && r > 0) best = std::max(best, r * (std::log(r) - logB) / dr);
        escaped |= r2 > c.bailout2;
        if (escaped && r2 > DE_RADIUS2) break;
    }
    inside = !escaped;
    return escaped ? std::max(best, 0.0) : std::min(best, -0.0);
}
}  // namespace

double boundaryDistance(const FractalParams& f, const Vec4& p, bool& inside) {
    return withAlgebra(f.algebra,
                       [&](auto alg) { return boundaryDistanceIn<decltype(alg)>(toQ(p), juliaConst(f), inside); });
}

}  // namespace j4d
