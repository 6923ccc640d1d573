#pragma once
// The palette fitted to the set (shading.palette.fit: scene): potential and orbit-trap values
// are mapped through the set's own distribution onto the default scene's, so the studio look
// keeps its tonal range and palette for every constant and iteration count (issue 31).
//
// The distribution is the set's, not the frame's: the values where a fixed pattern of lines in
// 4D (isotropic uniform lines through the bounding sphere) enters the set, each weighted by how
// much of it a view along the line sees (and, for cut faces and views from inside, the inside
// points along the same lines), a function of the fractal, the colouring and the trap only. So a still, every frame of a flythrough and every shard compute the same
// map, and the camera never moves the colours; it is computed once per set (cached).

#include <array>
#include <memory>
#include <vector>

#include "scene/scene.h"

namespace j4d {

/// A monotone piecewise-linear map of palette values (the value that palette.offset and
/// palette.scale turn into a position: the orbit trap's distance, or log10 of the potential's
/// distance) from one distribution's quantiles onto another's.
struct QuantileMap {
    static constexpr int POINTS = 17;  // the 0, 1/16, ..., 1 quantiles of the trimmed values
    std::array<double, POINTS> from{}, to{};
    bool identity = false;  // from == to: v itself (not v to rounding)
    /// to[k] at from[k], linear between, slope 1 beyond the ends.
    double operator()(double v) const;
};

struct PaletteFit {
    QuantileMap surface;   // boundary values onto the default scene's boundary values
    QuantileMap interior;  // inside values (cut faces, the eye inside) onto the same
};

/// How the fits query the set: in double SIMD lanes, batches of their lines' samples and their
/// entries' bisections side by side (fractal/fit_simd.h), or one point at a time (the reference
/// the tests hold the lanes to: the same values bit for bit).
enum class FitPath { Lanes, Scalar };

/// The fit for a set, coloured by `coloring` (potential or orbit_trap) with the orbit trap at
/// `trap`; deterministic (double arithmetic in a fixed order; `path` gives the same bits either
/// way). Costs about 1e6 applications of f at n = 8.
PaletteFit fitPalette(const FractalParams& f, Coloring coloring, const Vec4& trap, FitPath path = FitPath::Lanes);

/// A point where one of the fit's lines enters the set, with its weight: the chord the line then
/// runs inside as a share of 0.2 of the bounding radius, at most 1 (thin pieces weigh little, so
/// the fit changes continuously as they thin away), times what the pieces in front leave open.
struct BoundarySample {
    Vec4 point;
    double weight;
};

/// Every point where the first `lines` of the fit's fixed lines (16384; each through the bounding
/// sphere) enter the set, in the lines' order, each bisected onto the boundary, weighted by how
/// much of it a view along the line sees (a piece in front hides it by its own weight). With
/// `section`, the lines lie in the 3D section w = 0 (directions a Fibonacci lattice on its
/// 2-sphere) instead of 4D: fractal/light_fit.h measures the light there.
std::vector<BoundarySample> boundaryPoints(const FractalParams& f, bool section = false, int lines = 16384,
                                           FitPath path = FitPath::Lanes);

/// fitPalette through a process-wide cache of the last few sets (thread-safe), so a timeline
/// with a constant set computes it once. Null where the scene does not fit its palette
/// (shading.palette.fit: none, or a colouring other than potential and orbit_trap).
std::shared_ptr<const PaletteFit> scenePaletteFit(const Scene& scene);

/// Whether a and b are the same set for the set's fits (palette and light): the same algebra,
/// mu, iteration count and bailout.
bool sameSet(const FractalParams& a, const FractalParams& b);

/// The palette value of point p under the scene's colouring (orbit_trap: the closest approach
/// of the orbit to the trap; potential: log10 of the Newton distance to J), in double, one
/// point at a time: what render/shading.cpp's albedoAt passes to the palette.
double paletteValue(const FractalParams& f, Coloring coloring, const Vec4& trap, const Vec4& p);

}  // namespace j4d
