#pragma once
// Four-component hypercomplex algebras (paper section 8) as small value types, templated on the
// scalar so the same code runs on double, float and SIMD lanes. Components are (r, i, j, k),
// which the renderer maps to world (x, y, z, w).
//
// Only +, - and * are used, so the same code serves Highway's SIMD vectors, and the results
// are bit-identical on every instruction set (no fused multiply-add).
//
// Each algebra gives sqr(q) (what the Julia iteration needs) and mul(a, b) (the multiplication
// table, used by the tests and the derivative). NORM_MUL_BOUND is sup |ab| / (|a||b|) and
// SQR_NORM_MIN is inf |q^2| / |q|^2 over nonzero arguments; both are used to keep the distance
// estimate and the automatic near/far planes conservative for algebras whose norm is not
// multiplicative (tests/algebra_test.cpp checks both bounds by sampling).

#include <cmath>

namespace j4d {

enum class Algebra { Quaternion, Hypercomplex, CQuat, Commutative };

#include "math/algebra-inl.h"  // Q4, norm2, Quaternion, Hypercomplex, CQuat, Commutative

double normMulBound(Algebra a);
double sqrNormMin(Algebra a);

}  // namespace j4d
