#pragma once
// The surface colour's orbits (coloring potential and orbit_trap) in double SIMD packets.

#include <cstddef>
#include <cstdint>

#include "math/algebra.h"

namespace j4d {

/// What the surface colour of `coloring` potential or orbit_trap takes from each of `count`
/// points (structure of arrays), in double, with the scalar code's operations in its order, so
/// the same bits on every instruction set (surface_color.cpp: albedoAt is the reference):
/// - potential (trap null): the Newton distance |q_m| ln|q_m| / |q'_m| to J, the orbit followed
///   to |q|^2 = radius2 or n + 12 iterations; 0 where |q_m| <= 1;
/// - orbit trap: the orbit's closest approach to `trap` over q_0 .. q_n, until |q| > bailout.
/// Adds each lane's applications of f to iters[i].
struct ColorOrbit {
    Algebra algebra = Algebra::Quaternion;
    double mu[4] = {0, 0, 0, 0};
    int maxIterations = 8;
    double bailout = 4;
    double radius2 = 0;            // potential: where the orbit stops (fractal/julia.h DE_RADIUS2)
    const double* trap = nullptr;  // orbit trap: the trap point (4 values); null = potential
};
void colorOrbits(const ColorOrbit& f, size_t count, const double* px, const double* py, const double* pz,
                 const double* pw, double* value, uint32_t* iters);

}  // namespace j4d
