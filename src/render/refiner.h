#pragma once
// The refinement pass of the renderer: more samples for the pixels marked in `refine`.
// Internal to the renderer.

#include <cstdint>
#include <vector>

#include "core/image.h"
#include "render/blur.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/shading.h"
#include "scene/scene.h"

namespace j4d {

/// What the refinement spent: applications of f, samples traced, and shadow rays and occlusion
/// taps.
struct RefineCounts {
    uint64_t iterations = 0, traced = 0, secondary = 0;
};

/// The refinement pass: every pixel marked in `refine` gets image.samples new samples (see
/// render/sampling.h), traced through the same packet marcher as the centres (a pixel's samples
/// form one cone block) and shaded with gradient normals (depth-buffer normals do not exist
/// between pixel centres). Only marked pixels are written, so tiles never race.
/// With blurMarks (per pixel, 1 = its samples take the blur slots) and an active blur frame, the
/// marked pixels' samples spread over the shutter and the lens (render/blur.h); with `spread`, a
/// blurred pixel's variance of its samples' mean (linear RGB, summed) goes to spread[pixel].
RefineCounts refinePixels(const Scene& scene, const Camera& cam, const ShadingContext& ctx, Image& img,
                          const ByteBuffer& refine, bool passes, const BlurFrame* blur,
                          const uint8_t* blurMarks, const RenderOptions& opt, float* spread = nullptr);

}  // namespace j4d
