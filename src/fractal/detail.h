#pragma once
// fractal.detail: pixel (docs/detail.md, "Detail that follows the pixel"): membership at a real
// iteration level nu that falls with the distance t along the ray, so the set shows structure
// down to about a pixel's footprint at every depth and nothing finer.
//
//   L(x)    = e + (m - 1) for x = m 2^e, 1 <= m < 2: log2 made piecewise linear between powers
//             of two (continuous, increasing, exact in +, - and bit operations);
//   nu(t)   = clamp(n + s (D + DETAIL_NEAR max(D, 0)), 1, n + DETAIL_HEADROOM), D = L(t_n) -
//             L(t), s the strength, t_n = DETAIL_FOOTPRINT / pixelAngle (the distance at which a
//             pixel spans DETAIL_FOOTPRINT units: nu = n there): 2.4 levels for each halving of
//             the footprint nearer than t_n, one less for each doubling beyond;
//   inside at nu, N = floor(nu), f = nu - N: |q_k|^2 <= bailout^2 for k = 1 .. N and
//             L(|q_{N+1}|^2) <= lambda(f) = Lmax + (Lb - Lmax) f, Lb = L(bailout^2),
//             Lmax = L(BMAX) with BMAX above every |q_{N+1}|^2 an orbit with |q_N| <= bailout
//             reaches.
// At f = 0 the last test never fires: the set is the N-iteration set S_N; as f -> 1 it shrinks
// continuously to S_{N+1}. So S(nu) is continuous and decreasing in nu, and equals `fixed`'s
// S_n wherever nu = n.

#include <cmath>
#include <cstdint>
#include <cstring>

#include "fractal/julia.h"
#include "math/algebra.h"
#include "scene/scene.h"

namespace j4d {

/// The footprint (scene units) at which a pixel sees level n: a 720-row frame at 40 degrees,
/// 3 units from what it looks at (the default view at 720p).
constexpr double DETAIL_FOOTPRINT = 3 * 2 * 0.36397023426620234 / 720;
/// Levels added for each halving of the footprint nearer than t_n, beyond the one level a
/// halving takes farther out: the flight's structure showed at 2.4 (3 flickered on 1.7% of the
/// pixels, 1 stayed one flat field; docs/detail.md).
constexpr double DETAIL_NEAR = 1.4;
/// Hybrid's certificates on the pixel grid prove escapes within floor(nu(DETAIL_CERT_REACH t))
/// iterations and are used out to t / 4 (the margin covers float's rounding of the positions):
/// at 2 (out to t) the shell between that level and the sample's took 15 times fixed's march.
constexpr double DETAIL_CERT_REACH = 1.3;
/// The most levels above n a close-up takes (the cost of one sample grows with its level).
constexpr int DETAIL_HEADROOM = 20;

/// Arguments below this count as it (the first sample of a ray from inside the set's sphere is
/// at t = 0; it also keeps float's subnormals out).
constexpr double DETAIL_LOG2_FLOOR = 0x1p-100;

/// log2 made piecewise linear between powers of two (x below DETAIL_LOG2_FLOOR counts as it;
/// inf gives 1024).
inline double detailLog2(double x) {
    int e = 0;
    const double m = std::frexp(x > DETAIL_LOG2_FLOOR ? x : DETAIL_LOG2_FLOOR, &e);  // 0.5 <= m < 1
    return double(e - 1) + (2 * m - 1);
}

/// The inverse of detailLog2: 2^floor(u) (1 + (u - floor(u))), for -126 <= u < 128.
inline double detailExp2(double u) {
    const double e = std::floor(u);
    return std::ldexp(1.0 + (u - e), int(e));
}

/// The pixel grid's spacing: at most this many footprints between samples at z_resolution 1000
/// (at 2, sheets of the set thinner than the spacing were skipped and hit by turns: rings).
constexpr double DETAIL_GRID = 0.5;

/// What one frame's rays need for membership at their level.
struct DetailLevel {
    bool on = false;
    double n = 0, ln = 0, s = 0;  // nu(t) = clamp(n + s (D + DETAIL_NEAR max(D, 0)), lo, hi), D = ln - L(t)
    double lo = 1, hi = 1;
    double lb = 0, lmax = 0;  // L(bailout^2), L(BMAX)
    int certIterations = 0;   // a certificate of escape within this many iterations holds at every t of the frame
    int levelIterations = 0;  // the most a membership test iterates: floor(hi) + 1
    // The grid: a stretch [t0, t1] is sampled at t_k = E(u0 + k du), k = 0 .. samples, with
    // u0 = L(max(t0, tMin)), du = (L(t1) - u0) / samples (E = detailExp2, L = detailLog2): uniform
    // in L, so the spacing is at most du t, a fixed share of the footprint.
    double tMin = 0;
    int samples = 0;
    double step = 0;  // du at most: (L(tFar) - L(tMin)) / samples

    double level(double t) const {
        const double D = ln - detailLog2(t);
        const double nu = n + s * (D + DETAIL_NEAR * (D > 0 ? D : 0.0));
        return nu < lo ? lo : (nu > hi ? hi : nu);
    }
};

/// The level of a frame seen with `pixelAngle` (a pixel's footprint per unit distance) whose rays
/// end at most tFar from the eye. Off (on = false) under fixed.
inline DetailLevel detailLevel(const FractalParams& f, double pixelAngle, double tFar, int zResolution = 1000) {
    DetailLevel d;
    if (f.detail != Detail::Pixel) return d;
    d.on = true;
    d.n = f.maxIterations;
    d.s = f.detailStrength;
    d.ln = detailLog2(DETAIL_FOOTPRINT / pixelAngle);
    d.lo = 1;
    d.hi = f.maxIterations + DETAIL_HEADROOM;
    const double b2 = f.bailout * f.bailout;
    // |q_N| <= bailout gives |q_{N+1}| <= C bailout^2 + |mu|; BMAX is above its square with room
    // for rounding.
    const double top = normMulBound(f.algebra) * b2 + std::sqrt(double(glm::dot(f.mu, f.mu)));
    d.lb = detailLog2(b2);
    d.lmax = detailLog2(top * top * 1.01);
    d.levelIterations = int(std::floor(d.hi)) + 1;
    // The level falls with t: the farthest t has the least. The margin covers float's level
    // (the packets compute nu in float, a few 1e-7 off).
    d.certIterations = std::max(1, int(std::floor(d.level(tFar * 1.001) - 1e-3)));
    // Samples start 2^-20 tFar out (float's resolution of a ray from an eye inside the set's
    // sphere) and are DETAIL_GRID footprints apart at z_resolution 1000.
    d.tMin = std::ldexp(tFar, -20);
    const double du = DETAIL_GRID * pixelAngle * 1000.0 / zResolution;
    const double range = detailLog2(tFar * 1.001) - detailLog2(d.tMin);
    d.samples = int(std::min(std::ceil(range / du), double(1 << 22)));
    d.step = range / d.samples;
    return d;
}

/// Membership at level nu (>= 1) in T: inside iff no |q_k|^2 > bailout^2 for k <= floor(nu) and
/// L(|q_{N+1}|^2) <= lambda. Adds the applications of f.
template <class A, class T>
inline bool insideAtLevel(Q4<T> q, const JuliaConst<T>& c, const DetailLevel& d, T nu, uint64_t& iterations) {
    const int n = int(std::floor(nu));
    const T f = nu - T(n);
    const T lambda = T(d.lmax) + (T(d.lb) - T(d.lmax)) * f;
    for (int k = 1; k <= n; ++k) {
        q = A::sqr(q) + c.mu;
        if (norm2(q) > c.bailout2) {
            iterations += uint64_t(k);
            return false;
        }
    }
    q = A::sqr(q) + c.mu;
    iterations += uint64_t(n) + 1;
    return !(T(detailLog2(double(norm2(q)))) > lambda);
}

}  // namespace j4d
