#pragma once
// Packet kernels of the field for the lighting: the potential (gradient normals) and distance taps
// (ambient occlusion), in float on the widest SIMD instruction set (Highway's runtime dispatch, as
// in march_simd); the shadow rays (render/shadow_simd.h) march the same distance.
//
// The distance is the Newton estimate of the smooth potential G = 2^-m ln|q_m| (the orbit is
// followed past the bailout, up to |q| = 1e4): d = (G - G_s) / |grad G|, where G_s = 2^-n ln(bailout)
// is G's value on the n-iteration set's surface. Membership (the depth contract's test) decides
// what is inside. Each lane depends on its own inputs only, and only +, -, *, /, sqrt and bit
// operations are used (the logarithm is a polynomial of our own), so results are bit-identical
// on every instruction set and whatever other samples share a packet.

#include <cstddef>
#include <cstdint>

#include "math/algebra.h"

namespace j4d {

struct FieldPacket {
    Algebra algebra = Algebra::Quaternion;
    float mu[4] = {0, 0, 0, 0};
    int maxIterations = 8;
    float bailout = 4;
    // Cut planes (render/cuts.h): distances are at least the distance into the removed region,
    // s_k = dot(normal_k, p) - offset_k: max_k s_k for cut.remove each, min_k s_k (where all are
    // positive) for overlap, so the removed part neither occludes nor darkens a penumbra. Shadow
    // rays are clipped to the kept side by the caller.
    int cutCount = 0;
    bool cutOverlap = false;
    float cutNormal[3][4] = {};  // unit normals, toward the removed side
    float cutOffset[3] = {};
};

/// Newton distance estimate to the n-iteration set at `count` points (structure of arrays), as
/// AO takes it (field-inl.h: shadeGrowth); 0 where a point is inside. Adds each lane's
/// applications of f to iters[i].
void fieldDistance(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                   const float* pw, float* d, uint32_t* iters);

/// The potential ln|q_n| at `count` points (fractal/julia.h: potential, in float; orbits that
/// pass |q| = 1e9 stop early and are rescaled), whose gradient gives the surface normal. Adds
/// each lane's applications of f to iters[i].
void fieldPotential(const FieldPacket& f, size_t count, const float* px, const float* py, const float* pz,
                    const float* pw, float* g, uint32_t* iters);

}  // namespace j4d
