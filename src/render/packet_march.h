#pragma once
// What every packet kernel of the march takes for a frame: the fractal, the eye and the march
// method (render/march_simd.h, cone_simd.h, cert_probe.h).

#include "math/algebra.h"

namespace j4d {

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

/// The largest bailout the float packets decide exactly: bailout^2 (and the certificate's
/// orbit) must stay finite in float. Larger bailouts go through the double reference.
constexpr double PACKET_MAX_BAILOUT = 1e18;

/// Marches `count` rays given as structure-of-arrays directions and [t0, t1] intervals.
/// tStart (may be null) is, per ray, a parameter before which the ray is known to be empty

}  // namespace j4d
