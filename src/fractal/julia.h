#pragma once
// The inner loops: iterating f(q) = q^2 + mu over one point. They are small pure functions
// templated on the algebra (see math/algebra.h) and the scalar, and the whole renderer's cost
// is spent in them.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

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

/// |q|^2 past which potential stops iterating.
constexpr double POTENTIAL_STOP_R2 = 1e100;

/// potential's value from the orbit's |q_k|^2 where it stopped at iteration k of n (k = n: not
/// stopped): 2^(n - k) ln|q_k| (ln|q| doubles per iteration out there). The double lanes
/// (fractal/fit_simd.h: potentialLanes) finish with it too.
template <class T>
inline T potentialAt(T r2, int k, int n) {
    T scale = T(1);
    for (int m = k; m < n; ++m) scale *= T(2);
    return T(0.5) * std::log(r2) * scale;
}

/// A smooth scalar field whose level set near the surface is the n-iteration set's boundary:
/// ln|q_n| (rescaled when the orbit is stopped early to stay finite). Used for gradient normals.
template <class A, class T>
inline T potential(Q4<T> q, const JuliaConst<T>& c, uint64_t& iterations) {
    for (int k = 1; k <= c.maxIterations; ++k) {
        q = A::sqr(q) + c.mu;
        T r2 = norm2(q);
        if (r2 > T(POTENTIAL_STOP_R2)) {
            iterations += uint64_t(k);
            return potentialAt(r2, k, c.maxIterations);
        }
    }
    iterations += uint64_t(c.maxIterations);
    return potentialAt(norm2(q), c.maxIterations, c.maxIterations);
}

/// |q|^2 past which smoothPotential stops iterating (|q| = 1e30).
constexpr double POTENTIAL_R2 = 1e60;

/// The smooth (Green's function) potential G = 2^-m ln|q_m| of a point that escapes within n
/// iterations, with the orbit followed past the bailout until |q_m| > 1e30 (at most 64 more
/// iterations), where G has converged to double precision for quaternions. 0 for a point
/// inside. For mu = 0 and quaternions G(p) = ln|p| exactly, and G / |grad G| estimates the
/// distance to the set.
template <class A, class T>
inline T smoothPotential(Q4<T> q, const JuliaConst<T>& c, uint64_t& iterations) {
    bool escaped = false;
    T scale = T(1);
    T r2 = norm2(q);
    const int limit = c.maxIterations + 64;
    int k = 1;
    for (; k <= limit; ++k) {
        if (!escaped && k > c.maxIterations) break;
        q = A::sqr(q) + c.mu;
        r2 = norm2(q);
        scale *= T(0.5);
        if (!escaped && r2 > c.bailout2) escaped = true;
        if (escaped && r2 > T(POTENTIAL_R2)) break;
    }
    iterations += uint64_t(std::min(k, limit));
    if (!escaped) return T(0);
    return T(0.5) * std::log(r2) * scale;
}

// ---------------------------------------------------------------------------------------------
// Ball certificates of empty space (hybrid's skipping). The orbit of a ball B(c_0, r_0) is
// enclosed by balls B(c_k, r_k): for x = c + e, |x^2 - c^2| = |c e + e c + e^2| <= C (2|c||e| +
// |e|^2), with C = A::NORM_MUL_BOUND (1 for quaternions), so
//     r_{k+1} = C (2 |c_k| r_k + r_k^2) + rounding.
// If |c_k| - r_k > bailout for some 1 <= k <= n, every point of B(c_0, r_0) escapes within n
// iterations: the ball holds no point the membership test calls inside. The largest such r_0
// comes from a backward pass over the centre's orbit: at an escape index k, r_k = |c_k| - bailout;
// the step is inverted (it is increasing in r) by r_j = s / (|c_j| + sqrt(|c_j|^2 + s)) with
// s = r_{j+1} / C, and the best k wins (R_j = max(direct_j, back(R_{j+1}))).
//
// Rounding. The certificate must hold for the membership test as it is computed, in T (float
// in the packet marcher), not only in exact arithmetic. With u the unit roundoff of T, one
// step fl(y^2 + mu) differs from y^2 + mu by at most gamma (|y|^2 + |mu|), gamma = 32 u (each
// of the algebras' components is at most five roundings of terms whose magnitudes sum to at
// most 4 |y|^2 + 2 |mu|). So the balls enclose the computed orbits of every point of B(c_0, r_0)
// around the computed centre orbit if
//     r_{k+1} = C (2 a r + r^2) + gamma ((a + r)^2 + a^2 + 2 |mu|),  a >= |c_k|,
// which inverts to s = (r_{k+1} - 2 gamma (a^2 + |mu|)) / (C + gamma). The computed escape test
// fl(|y|^2) > fl(bailout^2) surely fires once |y| > bEsc = sqrt(bail2) (1 + 8u). Norms are taken
// from fl(|c_k|^2) widened by 8u either way (a_hi for the backward steps, which shrink as a
// grows; a_lo for the escape margin), every quantity subtracted is rounded up, each step's
// result is shrunk by 32u and the cancellation in sqrt(a^2 + s) - a is paid for by
// 8u sqrt(a^2 + s), so the radius computed in T is never larger than the exact one of this
// recursion. The positional rounding of the samples themselves (fl(o + fl(t d))) is the
// caller's: see certSkipRadius.

/// Constants of the certificate's recursion for one algebra, mu and bailout, in T.
template <class T>
struct CertConst {
    T bEsc;      // |y| above which the escape test surely fires
    T twoGamma;  // 2 gamma, rounded up
    T invCG;     // 1 / (C + gamma), rounded down
    T muNorm;    // |mu|, rounded up
    T lo, hi;    // 1 -+ 8u: bounds on |c| from sqrt(fl(|c|^2))
    T shrink;    // 1 - 32u: absorbs each step's own rounding
    T slack;     // 8u: the cancellation in sqrt(a^2 + s) - a, relative to sqrt(a^2 + s)
};

template <class T>
inline T unitRoundoff() {
    return std::numeric_limits<T>::epsilon() / 2;
}

template <class T>
CertConst<T> certConst(double normMulBound, T bail2, const Q4<T>& mu) {
    const double u = double(unitRoundoff<T>());
    const double gamma = 32 * u;
    CertConst<T> k;
    k.bEsc = T(std::sqrt(double(bail2)) * (1 + 8 * u) * (1 + 4 * u));
    k.twoGamma = T(2 * gamma * (1 + 64 * u));
    k.invCG = T(1.0 / (normMulBound + gamma) * (1 - 8 * u));
    k.muNorm = T(std::sqrt(double(norm2(mu))) * (1 + 8 * u));
    k.lo = T(1 - 8 * u);
    k.hi = T(1 + 8 * u);
    k.shrink = T(1 - 32 * u);
    k.slack = T(8 * u);
    return k;
}

/// The certificate at step j from the squared norm r2 of c_j alone: |c_j| - bEsc (or <= 0).
template <class T>
inline T certDirect(const CertConst<T>& k, T r2) {
    return (std::sqrt(r2) * k.lo - k.bEsc) * k.shrink;
}

/// The radius at step j whose ball maps into B(c_{j+1}, rNext), given r2 = fl(|c_j|^2); <= 0 if
/// none. r = sqrt(a^2 + s) - a is taken without the division of the cancellation-free form:
/// its rounding is at most a few u sqrt(a^2 + s), which `slack` takes off.
template <class T>
inline T certBack(const CertConst<T>& k, T rNext, T r2) {
    const T a = std::sqrt(r2) * k.hi;
    const T num = rNext - k.twoGamma * (a * a + k.muNorm);
    if (!(num > T(0))) return T(0);
    const T root = std::sqrt(a * a + num * k.invCG);
    return (root - a) * k.shrink - k.slack * root;
}

/// The backward pass: given orbitR2[j] = fl(|c_j|^2) of the centre for j = 0..last (last <= n),
/// the largest radius about c_0 the recursion certifies (0: none).
template <class T>
inline T certifiedRadius(const CertConst<T>& k, const T* orbitR2, int last) {
    T r = T(0);
    for (int j = last; j >= 1; --j) {
        T back = j < last ? certBack(k, r, orbitR2[j]) : T(0);
        r = std::max(certDirect(k, orbitR2[j]), back);
    }
    return last >= 1 ? std::max(T(0), certBack(k, r, orbitR2[0])) : T(0);
}

/// After the first escape the centre's orbit goes on (up to n) while |c|^2 <= CERT_GO_ON *
/// bailout^2: a later escape index gives a larger ball where the first escape was narrow.
/// Measured on examples/default.yaml (iterations, hits equal): stopping at the first escape
/// 189M, 2: 89.0M, 4: 89.5M, 16: 93.1M, 1e4: 101M, 1e16: 108M.
constexpr double CERT_GO_ON = 2;

/// Membership and the certificate in one pass over the orbit of p. Returns 0 for a point inside
/// (no empty ball) and otherwise the certified radius (which may be 0 as well).
/// `orbitR2` must hold n + 1 values.
template <class A, class T>
inline T ballCertificate(Q4<T> q, const JuliaConst<T>& c, const CertConst<T>& k, T* orbitR2, bool& inside,
                         uint64_t& iterations) {
    T stop2 = std::min(c.bailout2 * T(CERT_GO_ON), std::numeric_limits<T>::max());
    orbitR2[0] = norm2(q);
    bool escaped = false;
    int j = 1;
    for (; j <= c.maxIterations; ++j) {
        q = A::sqr(q) + c.mu;
        T r2 = norm2(q);
        orbitR2[j] = std::min(r2, std::numeric_limits<T>::max());
        if (r2 > c.bailout2) escaped = true;
        if (escaped && !(r2 <= stop2)) break;
    }
    int last = std::min(j, c.maxIterations);
    iterations += uint64_t(last);
    inside = !escaped;
    if (!escaped) return T(0);
    return certifiedRadius(k, orbitR2, last);
}

/// Of a certified radius R about a sample computed as fl(o + fl(t d)), the part that other
/// samples along the same ray (or a neighbouring one) may use: the samples' own positions are
/// rounded by a few u (|o| + t) and unit directions are unit only to a few u, so R shrinks by
/// 2^-16 relatively and by 64 u (|o| + tFar) absolutely.
template <class T>
inline T certSkipRadius(T r, T originNorm, T tFar) {
    return r * T(1 - 1.0 / 65536) - T(64) * unitRoundoff<T>() * (originNorm + tFar);
}

}  // namespace j4d
