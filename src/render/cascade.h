#pragma once
// The refinement's cascade: the adaptive antialiasing's blind spot for a lit ridge thinner than a
// pixel that runs between the centres of a whole 3x3 neighbourhood (docs/performance.md, "The
// antialiasing's blind spot: a cascade"). Where the ridge's line is broken, the pixels at its
// ends were refined and their samples found it: their means ended far from their centres. Each
// such pixel marks its unsampled neighbours (on the side of its samples that moved, or along
// them), which are refined in turn, for a few rounds: the refinement walks along the line.
// Internal to the renderer.

#include <cstdint>
#include <vector>

#include "core/image.h"
#include "render/camera.h"
#include "render/refiner.h"
#include "render/renderer.h"
#include "render/shading.h"
#include "scene/scene.h"

namespace j4d {

/// A refined pixel whose mean ends more than this (gamma-2, in a channel) from its centre sample
/// marks its neighbours.
constexpr double CASCADE_CONTRAST = 0.13;
/// Rounds of the cascade after the refinement (more gave the same frames in the study scenes).
constexpr int CASCADE_ROUNDS = 4;
/// A moved pixel whose samples' weighted mean offset (MovedPixel) is longer than this, in pixels,
/// saw a step to one side: it marks none of its neighbours behind that side (most of the cost
/// at the antialiased edges of the defaults, which found nothing there).
constexpr double CASCADE_ONE_SIDED = 0.3;
/// A round of at most this many pixels runs on the calling thread (refineFew), a larger one on
/// the render's threads: the same frame either way.
constexpr size_t CASCADE_FEW = 2048;

/// The cascade after the refinement pass: `moved` are the refined pixels whose means ended far
/// from their centres (refinePixels's); `refine` the frame's marks, `skip` per pixel not 0 where
/// no cascade may go (a blurred pixel's gathered mean). Every neighbour of a moved pixel that
/// took no samples, is a hit and lies on the moved samples' side (or along them) is refined with
/// image.samples samples, and the same test runs from it. Each round's marks are decided from
/// the previous round's results alone, after all its tiles are through, so frames are the same
/// whatever the thread count or the order tiles finish in. `cascaded` gets the pixels it refined.
RefineCounts refineCascade(const Scene& scene, const Camera& cam, const ShadingContext& ctx, Image& img,
                           const ByteBuffer& refine, const uint8_t* skip, std::vector<MovedPixel> moved, bool passes,
                           const RenderOptions& opt, uint64_t& cascaded);

}  // namespace j4d
