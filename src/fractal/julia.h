#pragma once
// The inner loops: iterating f(q) = q^2 + mu over one point. They are small pure functions
// templated on the algebra (see math/algebra.h) and the scalar, and the whole renderer's cost
// is spent in them.

#include <cmath>
#include <cstdint>

#include "math/algebra.h"

namespace j4d {

/// The constant part of an iteration: mu, the iteration depth and the squared bailout.
template <class T>
struct JuliaConst {
    Q4<T> mu;
    int maxIterations;
    T bailout;
    T bailout2;
};

/// Membership (the depth contract): q_0 = p, q_k = f(q_{k-1}); p is outside as soon as
/// |q_k| > bailout for some 1 <= k <= n. Returns the escape iteration k, or 0 if p is inside.
/// `iterations` is incremented by the number of applications of f.
template <class A, class T>
inline int escapeIteration(Q4<T> q, const JuliaConst<T>& c, uint64_t& iterations) {
    for (int k = 1; k <= c.maxIterations; ++k) {
        q = A::sqr(q) + c.mu;
        if (norm2(q) > c.bailout2) {
            iterations += uint64_t(k);
            return k;
        }
    }
    iterations += uint64_t(c.maxIterations);
    return 0;
}

/// Radius past which continued iteration stops for the distance estimate (|q| = 1e4).
constexpr double DE_RADIUS2 = 1e8;

/// Which set the distance estimate measures the distance to.
enum class DEForm {
    /// Hart, Sandin & Kauffman: d = |q| ln|q| / (2 |q'|), the distance to the limit set J.
    Hart,
    /// The distance to the level set |q_m| = bailout, i.e. to the rendered n-iteration set
    /// S_n (S_n contains J, so this never overshoots the surface the fixed scan finds):
    /// d = |q_m| ln(|q_m| / bailout) / (2 |q'_m|).
    Level,
};

/// Membership plus a distance estimate in one pass. Returns 0 for a point inside (where the
/// membership test says so) and a positive lower-bound estimate otherwise. After the first
/// escape the orbit is followed further (up to n iterations or |q| = 1e4) so the estimate is
/// that of the deepest level set reached, which is the tightest bound available.
/// The derivative is carried as the scalar bound |q'_k| <= 2 C |q_{k-1}| |q'_{k-1}|, where
/// C = A::NORM_MUL_BOUND (1 for quaternions, for which it is exact).
template <class A, DEForm FORM, class T>
inline T distanceEstimate(Q4<T> q, const JuliaConst<T>& c, uint64_t& iterations) {
    const T twoC = T(2 * A::NORM_MUL_BOUND);
    T dr = T(1);
    T r2 = norm2(q);
    bool escaped = false;
    int k = 1;
    for (; k <= c.maxIterations; ++k) {
        dr *= twoC * std::sqrt(r2);
        q = A::sqr(q) + c.mu;
        r2 = norm2(q);
        if (!escaped && r2 > c.bailout2) escaped = true;
        if (escaped && r2 > T(DE_RADIUS2)) break;
    }
    iterations += uint64_t(k > c.maxIterations ? c.maxIterations : k);
    if (!escaped) return T(0);
    T r = std::sqrt(r2);
    if constexpr (FORM == DEForm::Hart) return r * std::log(r) / (T(2) * dr);
    return r * std::log(r / c.bailout) / (T(2) * dr);
}

/// A smooth scalar field whose level set near the surface is the n-iteration set's boundary:
/// ln|q_n| (rescaled when the orbit is stopped early to stay finite). Used for gradient normals.
template <class A, class T>
inline T potential(Q4<T> q, const JuliaConst<T>& c, uint64_t& iterations) {
    T scale = T(1);
    for (int k = 1; k <= c.maxIterations; ++k) {
        q = A::sqr(q) + c.mu;
        T r2 = norm2(q);
        if (r2 > T(1e100)) {
            iterations += uint64_t(k);
            for (int m = k; m < c.maxIterations; ++m) scale *= T(2);
            return T(0.5) * std::log(r2) * scale;
        }
    }
    iterations += uint64_t(c.maxIterations);
    return T(0.5) * std::log(norm2(q));
}

}  // namespace j4d
