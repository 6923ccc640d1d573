#pragma once
// What every packet kernel of the march takes for a frame: the fractal, the eye and the march
// method (render/march_simd.h, cone_simd.h, cert_probe.h).

#include <cstring>

#include "math/algebra.h"

namespace j4d {

/// (A field added here goes into sameButEye too.)
struct PacketMarch {
    Algebra algebra = Algebra::Quaternion;
    float mu[4] = {0, 0, 0, 0};
    float origin[4] = {0, 0, 0, 0};
    int maxIterations = 8;
    float bailout2 = 16;
    int zResolution = 250;
    int postSteps = 10;
    bool skipEmpty = false;  // hybrid: skip samples in certified empty balls
    // fractal.detail: pixel (fractal/detail.h): membership at the level nu(t) of each sample;
    // maxIterations is then the certificates' depth (DetailLevel::certIterations).
    bool detail = false;
    float detailN = 0, detailLn = 0, detailS = 0, detailLo = 1, detailHi = 1, detailLb = 0, detailLmax = 0;
    int levelIterations = 0;
    float detailTMin = 0;  // the pixel grid (fractal/detail.h); zResolution is its samples
};

/// Whether two frames' packet marches are the same but for their eyes (PacketMarch::origin):
/// their rays can go through one packet run with per-ray eyes (RayBatch::ox).
inline bool sameButEye(const PacketMarch& a, const PacketMarch& b) {
    auto same = [](float x, float y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    bool eq = a.algebra == b.algebra && a.maxIterations == b.maxIterations && a.zResolution == b.zResolution &&
              a.postSteps == b.postSteps && a.skipEmpty == b.skipEmpty && a.detail == b.detail &&
              a.levelIterations == b.levelIterations;
    for (int c = 0; c < 4; ++c) eq &= same(a.mu[c], b.mu[c]);
    eq &= same(a.bailout2, b.bailout2) && same(a.detailN, b.detailN) && same(a.detailLn, b.detailLn) &&
          same(a.detailS, b.detailS) && same(a.detailLo, b.detailLo) && same(a.detailHi, b.detailHi) &&
          same(a.detailLb, b.detailLb) && same(a.detailLmax, b.detailLmax) && same(a.detailTMin, b.detailTMin);
    return eq;
}

/// The largest bailout the float packets decide exactly: bailout^2 (and the certificate's
/// orbit) must stay finite in float. Larger bailouts go through the double reference.
constexpr double PACKET_MAX_BAILOUT = 1e18;

/// Marches `count` rays given as structure-of-arrays directions and [t0, t1] intervals.
/// tStart (may be null) is, per ray, a parameter before which the ray is known to be empty

}  // namespace j4d
