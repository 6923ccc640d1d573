#pragma once
// The lens's grain on detailed sets (docs/performance.md, "The lens's grain on detailed sets"):
// an out-of-focus pixel's samples estimate its circle of confusion's mean, and where the surface
// has detail finer than a pixel (a set of many iterations) its 16 samples disagree, so neighbours
// scatter about a smooth truth. A circle of a pixel or more is about as smooth over a pixel's step
// as over its own width, so a blurred pixel is pulled toward its neighbours' mean by the share of
// their difference its own samples' spread explains (a shrinkage estimator): noise goes, detail
// that its samples agree on stays.

#include <atomic>
#include <cstdint>
#include <vector>

#include "core/image.h"

namespace j4d {

/// Circles of confusion below this radius (pixels) keep their samples' mean.
constexpr double GRAIN_MIN_COC = 1.0;
/// The largest pull toward the neighbours' mean (where the spread explains all the difference).
constexpr double GRAIN_PULL = 0.5;

/// Pulls each pixel that took lens samples (refine[i] and blurMarks[i] not 0: the renderer's marks)
/// with a circle of GRAIN_MIN_COC or more (coc: markBlur's circles) toward the tent-weighted mean
/// of its 8 neighbours with such circles, by GRAIN_PULL times min(1, spread[i] / d^2): spread[i]
/// the variance of its samples' mean (linear RGB summed over the channels, refinePixels's), d^2
/// its squared distance (RGB) from that mean. RGBA alike, from the samples' means of all of them,
/// and the image's shading passes (Image::aux after N and P) by the same pull; on `threads`
/// (RenderOptions::threads), stopped by `cancel`.
void shrinkLensGrain(Image& img, const FloatBuffer& coc, const std::vector<float>& spread, const uint8_t* refine,
                     const uint8_t* blurMarks, int threads, const std::atomic<bool>* cancel);

}  // namespace j4d
