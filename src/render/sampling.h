#pragma once
// How a pixel is sampled and reconstructed (antialiasing, image.samples / adaptive / filter).
//
// Every pixel first gets one ray through its centre (the depth contract's ray). With
// image.samples = S > 1 a pixel is then refined: it gets S new stratified samples and its value
// becomes their plain average (the centre sample is dropped). With image.adaptive only pixels
// whose 3x3 neighbourhood in the 1-sample pass differs in hit/miss, jumps in depth by more than
// a few pixel footprints, or differs strongly in colour are refined; the others keep the centre,
// unless a refined neighbour's samples found something its centre missed (render/cascade.h).
//
// Sample positions are Kensler's correlated multi-jittered pattern (stratified in 2D and in each
// axis for any S), seeded by a hash of the pixel's (x, y) alone: never of the frame, the tile or
// the thread, so frames are bit-identical across thread counts, shards and reruns, and a static
// camera gives a static image.
//
// Reconstruction never reaches into other pixels' samples: each pixel averages its own samples
// only, which keeps the "refine some pixels" bookkeeping exact. The filter shapes where those
// samples fall: `box` spreads them uniformly over the pixel's square; `gaussian` warps the
// stratified pattern through the inverse normal CDF (sigma GAUSSIAN_SIGMA pixels), so the plain
// average is a Gaussian-weighted estimate whose support reaches about a pixel into the
// neighbours' area (that is what suppresses flicker in motion more than a box).

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/image.h"
#include "render/camera.h"
#include "scene/scene.h"

namespace j4d {

constexpr double GAUSSIAN_SIGMA = 0.35;  // pixels

/// Offset of a sample from its pixel centre, in pixels (+x right, +y down the rows).
struct SampleOffset {
    double dx = 0, dy = 0;
};

/// The n samples of pixel (x, y) under the filter, into out[0 .. n), in stage order: when n is
/// the square of an even number (4, 16, 36, 64 ...) every run of four consecutive samples holds
/// one sample of each quadrant of the pattern, so the first stage (firstStage(n) samples) is
/// itself stratified 2x2. With count in [0, n), only out[0 .. count) (the same values: a
/// blurred pixel's first stage, most of which stop there). With from > 0, only out[from .. count)
/// (a blurred pixel's second stage, whose first stage's positions are already there).
void pixelSamples(int x, int y, int n, Filter filter, SampleOffset* out, int count = -1, int from = 0);

/// How many samples a refined pixel takes before deciding whether it needs all n: 4 when n
/// is the square of an even number above 4, else n (one stage).
int firstStage(int n);

/// A 32-bit integer hash finaliser (a bijection; good avalanche): the patterns' seeds. Inline:
/// blurSlot takes two a sample.
inline uint32_t hashMix(uint32_t h) {
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

/// A point of [0, 1)^2: sample s of n of Kensler's correlated multi-jittered pattern `pattern`.
void cmjSample(int s, int n, uint32_t pattern, double& u, double& v);

/// The standard normal quantile (inverse CDF) of p in (0, 1).
double normalQuantile(double p);

/// A display encoding close enough to sRGB for the contrast tests (gamma 2: sqrt is cheap); the
/// clamp written as min and max, without branches. The scale of every *_CONTRAST below.
inline float gamma2(float v) { return std::sqrt(std::min(std::max(v, 0.0f), 1.0f)); }

/// Thresholds of the adaptive refinement (see needsRefinement). A refined pixel stops after its
/// first stage when those samples and its centre agree in the same sense (all hit or all miss,
/// depths within REFINE_DEPTH_FOOTPRINTS footprints, colours within REFINE_CONTRAST). The values
/// come from a study against 64-sample frames (docs/performance.md: "The adaptive criterion").
constexpr double REFINE_DEPTH_FOOTPRINTS = 10.0;  // depth jump to a neighbour, in pixel footprints
constexpr double REFINE_CONTRAST = 0.13;          // colour difference to a neighbour, gamma-2 encoded 0..1
/// A neighbour this far off in a gamma-2 channel makes a pixel an Edge, which takes all its
/// samples: a sub-pixel lit sliver beside a dark step can escape all four first-stage samples,
/// which then agree with the centre and stop (a staircase along lit rims).
constexpr double REFINE_STRONG = 0.3;
/// A motion-blurred pixel takes the mean of the centre image along its screen path (the camera
/// alone moving, render/blur.cpp: evenPath) when that image there is within this of it in every
/// gamma-2 channel (0.03 kept the centre, 2-sample stops left grain).
constexpr double BLUR_PATH_CONTRAST = 0.1;
/// How far a blurred pixel's depth may move, in footprints, while it stays on its surface
/// (render/blur.cpp: surfaceJump).
constexpr double BLUR_DEPTH_FOOTPRINTS = 5.0;
/// A pixel blurred by the lens takes the mean of the centre image over its circle of confusion
/// when that image there is on its surface and within this of it in every gamma-2 channel
/// (render/blur.cpp: evenDisc). Studied against 64-sample frames (docs/performance.md: "The blur
/// paths' criterion"): 0.03, keeping the centre, left the 4-sample stops' grain; 0.3 took more error.
constexpr double BLUR_DISC_CONTRAST = 0.16;

/// Whether pixel (x, y) of the 1-sample pass (depth and colour in img) needs more samples:
/// some pixel of its 3x3 neighbourhood differs from it in hit/miss, in depth by more than
/// REFINE_DEPTH_FOOTPRINTS footprints, or in any display-encoded (gamma 2) colour channel by more than
/// REFINE_CONTRAST.
/// Edge pixels (hit/miss differs, or a channel by more than REFINE_STRONG) always take all their
/// samples; Detail pixels (depth or colour only) may stop after the first stage.
enum class Refine : uint8_t { None, Detail, Edge };
Refine needsRefinement(const Image& img, const Camera& cam, int x, int y);

/// needsRefinement for every pixel of the tile [x0, x1) x [y0, y1), written to marks[img.index(x, y)]
/// as uint8_t(Refine); encodes each colour once instead of once per neighbour.
void markRefinement(const Image& img, const Camera& cam, int x0, int y0, int x1, int y1, uint8_t* marks);

}  // namespace j4d
