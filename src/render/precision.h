#pragma once
// Close-up precision: how far a hit may lie from the crossing it stands for, where the float
// packets stop resolving a pixel, and the double-precision work that takes over there
// (docs/detail.md, "Precision"). Far from the surface nothing here changes a frame: the rules
// only act where a pixel's footprint falls below the march's depth bracket or below what float
// coordinates resolve.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/camera.h"
#include "render/march.h"
#include "scene/scene.h"

namespace j4d {

struct ShadeInput;  // render/shading.h

/// What a frame's hits are known to within.
struct HitPrecision {
    double pixelAngle = 0;  // a pixel's footprint per unit distance, 2 tan(fov/2) / height
    double eyeNorm = 0;     // |eye|: float coordinates along a ray are spaced about u (|eye| + t)
    double bracket = 0;     // the most a grid hit lies from its crossing along the ray: L / z / 2^P (de: 0)
    bool bisects = false;   // poststep or hybrid: the bracket halves with every post step
    int postSteps = 0;
    bool packets = false;   // the frame marches in float packets (else in double already)
    double relBracket = 0;  // fractal.detail: pixel: the bracket is relBracket t (the grid's spacing / 2^P)

    double footprint(double t) const { return pixelAngle * t; }
    /// The most a hit at t (after closeUpHit) lies from its crossing, along the ray.
    double hitBracket(double t) const;
    /// Whether the hit at t, marched in float packets, is marched again in double (closeUpHit):
    /// its footprint is below float's resolution there, or (poststep, hybrid) below four times
    /// the depth bracket.
    bool remarch(double t) const;  // inline below: every traced sample asks it
    /// The post steps that bring a bracket of `bracket0` (one z-step) below a quarter of the
    /// footprint at t: at least postSteps, at most MAX_POST_STEPS.
    int postStepsAt(double t, double bracket0) const;
};

/// The footprint, relative to |eye| + t, below which float coordinates (spaced 2^-24 to 2^-23
/// of that) put fewer than 16 spacings into a pixel.
constexpr double FLOAT_FOOTPRINT = 0x1p-20;

/// Post steps a close-up hit takes at most (double resolves 2^-52 of t).
constexpr int MAX_POST_STEPS = 44;

inline bool HitPrecision::remarch(double t) const {
    if (!std::isfinite(t)) return false;
    const double w = footprint(t);
    return (packets && w < FLOAT_FOOTPRINT * (eyeNorm + t)) || (bisects && relBracket == 0 && w < 4 * bracket);
}

// Inline: every shadow ray's start asks it (lighting.cpp: shadowOffset).
inline double HitPrecision::hitBracket(double t) const {
    if (relBracket > 0) return relBracket * t;  // far below a quarter footprint (docs/detail.md)
    if (!bisects) return bracket;
    // A hit marched again has post steps down to a quarter of its footprint, as far as
    // MAX_POST_STEPS reaches.
    const double finest = std::ldexp(bracket, -(MAX_POST_STEPS - postSteps));
    return std::min(bracket, std::max(0.25 * footprint(t), finest));
}

HitPrecision hitPrecision(const Scene& scene, const Camera& cam, const MarchSetup& setup);

/// The hit of ray eye + t dir as the frame reports it: `packetHit` (t = +inf for a miss) where it
/// resolves the pixel, else the ray marched again in double (render/march.h: marchRay) with the
/// post steps extended to a quarter of the footprint (postStepsAt). Adds the applications of f.
RayHit closeUpHit(const HitPrecision& hp, const MarchSetup& setup, const Vec4& eye, const Vec4& dir, double packetHit,
                  uint8_t packetCut, uint64_t& iterations);

/// The gradient normals' tap distance for a hit at t along its ray: half a pixel footprint there
/// (render/normals.cpp's float taps and the double ones below alike).
inline double gradientTapDistance(double t, const Camera& cam) {
    return 0.5 * t * 2.0 * cam.tanHalfFov / cam.height;
}

/// Gradient normals need double where their taps, half a footprint apart, are fewer than 2^8
/// float spacings of the point's coordinates (a direction error above 2^-8 rad).
/// For a hit at t along its ray, at `point`; inline: gradientNormals asks it of every sample.
inline bool doubleGradient(double t, const Vec4& point, const Camera& cam) {
    return gradientTapDistance(t, cam) < 0x1p-16 * glm::length(point);
}

/// gradientNormals' normal for one sample (render/shading.h), with the potential in double: the
/// scalar form, which gradientNormalsDouble's lanes give bit for bit.
void gradientNormalDouble(const FractalParams& f, const Camera& cam, ShadeInput& in, uint64_t& iterations);

/// gradientNormalDouble for the samples in[which[0]], ..., in[which[count - 1]]: their six taps
/// each go through double SIMD lanes (fractal/fit_simd.h: potentialLanes) together.
void gradientNormalsDouble(const FractalParams& f, const Camera& cam, ShadeInput* in, const size_t* which, size_t count,
                           uint64_t& iterations);

}  // namespace j4d
