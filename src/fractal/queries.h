#pragma once
// Point queries on the n-iteration Julia set of a scene's fractal, in double precision: the
// runtime-dispatched forms of the kernels in fractal/julia.h, for the scalar reference marcher,
// shading, validation and the tests.

#include <cstdint>

#include "fractal/julia.h"
#include "math/vec4.h"
#include "scene/scene.h"

namespace j4d {

inline Q4<double> toQ(const Vec4& v) {
    return {v.x, v.y, v.z, v.w};
}
inline JuliaConst<double> juliaConst(const FractalParams& f) {
    return {toQ(f.mu), f.maxIterations, f.bailout, f.bailout * f.bailout};
}
inline CertConst<double> certConst(const FractalParams& f) {
    return certConst<double>(normMulBound(f.algebra), f.bailout * f.bailout, toQ(f.mu));
}

/// Membership (the depth contract): inside iff |q_k| <= bailout for every 1 <= k <= n.
/// `iterations` (if given) is incremented by the applications of f.
bool insideSet(const FractalParams& f, const Vec4& p, uint64_t* iterations = nullptr);

/// A distance estimate (see DEForm); 0 for a point inside.
double distanceEstimate(const FractalParams& f, const Vec4& p, DEForm form, uint64_t* iterations = nullptr);

/// ln|q_n|-based field for gradient normals (fractal/julia.h: potential).
double fieldPotential(const FractalParams& f, const Vec4& p, uint64_t* iterations = nullptr);

/// The smooth potential G = 2^-m ln|q_m|, iterated past the bailout (fractal/julia.h); 0 inside.
double smoothPotential(const FractalParams& f, const Vec4& p, uint64_t* iterations = nullptr);

/// The colourings' measures (shading.coloring), adding their applications of f to `iterations`:
/// the potential's Newton distance from p to the limit set J, G / |grad G| = |q_m| ln|q_m| /
/// |q'_m|, with the orbit followed past n to |q|^2 = DE_RADIUS2 (at most n + 12 steps; 0 where
/// |q_m| <= 1); and the orbit's closest approach to `trap` over q_0 .. q_n, until it escapes.
double potentialDistance(const FractalParams& f, const Vec4& p, uint64_t* iterations = nullptr);
double trapDistance(const FractalParams& f, const Vec4& trap, const Vec4& p, uint64_t* iterations = nullptr);

/// Radius of a sphere about the origin that contains the whole n-iteration set: every inside
/// point has |q_1| <= bailout, and |q^2| >= m |q|^2 (m = SQR_NORM_MIN), so
/// |q_0| <= sqrt((bailout + |mu|) / m).
double boundingRadius(const FractalParams& f);

/// The ball certificate (fractal/julia.h): a radius R such that no point within R of p is
/// inside; 0 where none is proven (always for p inside). `inside` (if given) receives p's
/// membership, which the same orbit decides.
double certifiedEmptyRadius(const FractalParams& f, const Vec4& p, bool* inside = nullptr,
                            uint64_t* iterations = nullptr);

/// True if the eye (camera.position after camera.rotate) lies inside the n-iteration set: the
/// near clip then cuts the set open (rays whose first sample is inside are hits at t = near,
/// flagged as cuts), which `validate` warns about. An eye on the removed side of a cut plane
/// (scene.cut) is not inside the rendered set.
bool eyeInsideSet(const Scene& scene);

}  // namespace j4d
