#pragma once
// The packet marcher: fixed, poststep and hybrid over many rays at once, in float, on the
// widest SIMD instruction set the processor has (Highway's runtime dispatch: SSE4, AVX2,
// AVX-512 ...). Lanes run the same state machine as the scalar reference in march.cpp:
// grid samples, certified skips (hybrid) and post-steps, masked per lane.
//
// Results are the same on every instruction set: membership uses only +, - and *, and the
// empty-space certificate (fractal/julia.h, computed here in float with its rounding
// allowances) only decides which grid samples are skipped, never where the hit is.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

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
};

/// The largest bailout the float packets decide exactly: bailout^2 (and the certificate's
/// orbit) must stay finite in float. Larger bailouts go through the double reference.
constexpr double PACKET_MAX_BAILOUT = 1e18;

/// Marches `count` rays given as structure-of-arrays directions and [t0, t1] intervals.
/// tStart (may be null) is, per ray, a parameter before which the ray is known to be empty
/// (from coneStart); the scan then begins at the first grid sample at or after it.
/// Writes the hit parameter (or +inf) to tHit and returns the number of applications of f.
/// cut (may be null) receives 1 where the hit is the first sample, at t0 (a cut by the near clip).
uint64_t marchPacket(const PacketMarch& p, size_t count, const float* dx, const float* dy, const float* dz,
                     const float* dw, const float* t0, const float* t1, const float* tStart, float* tHit,
                     uint8_t* cut = nullptr);

/// Cone marching for blocks of neighbouring rays. Each cone has a unit axis and a spread
/// (2 sin of its half-angle: every ray of the block is within spread * t of the axis point at t).
/// Balls that the certificate proves empty are chained along the axis, each shrunk by the
/// cone's width, from t0 until they become too small; tOut is where the chain ends. Every ray of
/// the block is empty before tOut, so its own march can start there. Returns f's applications.
uint64_t coneStart(const PacketMarch& p, size_t count, const float* ax, const float* ay, const float* az,
                   const float* aw, const float* spread, const float* t0, const float* t1, float* tOut);

/// The packet marcher's empty-space certificate at `count` points (p.origin is ignored), as
/// hybrid uses it: every point within radius[i] of point i escapes within n iterations, in
/// float as computed here and in exact arithmetic (<= 0: nothing certified). For the tests.
void certifyPoints(const PacketMarch& p, size_t count, const float* x, const float* y, const float* z, const float* w,
                   float* radius);

/// The certificate's reciprocal-root estimate on the instruction set marchPacket runs on here:
/// the relative error the certificate allows for (0: it takes exact roots instead), and the
/// largest this machine's instruction gives over every normal input. For the tests: the
/// certificate is sound only where measured <= assumed.
struct RootEstimate {
    double assumed, measured;
};
RootEstimate rootEstimate();

/// The machine's own rate for the bare kernel on one thread: q = q^2 + mu (quaternions, float,
/// no bailout test, no masks) over independent SIMD packets, in applications of f per second.
/// The benchmark compares the renderer's rate against it.
double kernelRate(double seconds);

/// Name of the instruction set marchPacket runs on here (e.g. "AVX3").
const char* simdTarget();

/// The instruction sets (Highway target bits) this machine can run, best first.
std::vector<int64_t> simdTargets();
/// Makes marchPacket use only the given target (for tests and benchmarks); 0 restores the best.
void forceSimdTarget(int64_t target);
/// Highway's name of a target bit.
std::string simdTargetName(int64_t target);

}  // namespace j4d
