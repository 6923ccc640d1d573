#pragma once
// A signed distance estimate to the boundary of the n-iteration set S_n, for meshing and
// volumes (julia4d mesh): negative inside, positive outside, its sign exactly the membership test
// (insideSet). S_n is the intersection of the level sets {|q_k| <= bailout}, k = 1 .. n, so the
// distance to its boundary is estimated, to first order, by the largest of
//     d_k = |q_k| ln(|q_k| / bailout) / |q_k'|      (k = 1 .. the escape iteration, or n)
// where |q_k'| bounds the gradient as in the distance estimate (fractal/julia.h). For mu = 0 and
// quaternions d_n = |p| (ln|p| - 2^-n ln bailout), whose zero is the ball's radius.

#include "math/vec4.h"
#include "scene/scene.h"

namespace j4d {

/// The estimate at p; `inside` receives p's membership (the sign).
double boundaryDistance(const FractalParams& f, const Vec4& p, bool& inside);

}  // namespace j4d
