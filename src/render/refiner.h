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
    RefineCounts& operator+=(const RefineCounts& o) {
        iterations += o.iterations, traced += o.traced, secondary += o.secondary;
        return *this;
    }
};

/// A refined pixel whose samples' mean ended far from its centre sample (the cascade's source,
/// render/cascade.h): its index and the mean offset of its samples weighted by how far each is
/// from the centre (where in the pixel the unseen feature lies).
struct MovedPixel {
    uint32_t index;
    float dx, dy;
};

/// The refinement pass: every pixel marked in `refine` gets image.samples new samples (see
/// render/sampling.h), traced through the same packet marcher as the centres (a pixel's samples
/// form one cone block) and shaded with gradient normals (depth-buffer normals do not exist
/// between pixel centres). Only marked pixels are written, so tiles never race.
/// With blurMarks (per pixel, 1 = its samples take the blur slots) and an active blur frame, the
/// marked pixels' samples spread over the shutter and the lens (render/blur.h); with `spread`, a
/// blurred pixel's variance of its samples' mean (linear RGB, summed) goes to spread[pixel].
/// With `moved`, every refined pixel not through the blur slots whose centre is a hit and whose
/// hit samples' mean ends more than `movedContrast` (gamma-2) from its centre sample in a channel
/// is appended to it, in no fixed order (the background's colour decides nothing).
RefineCounts refinePixels(const Scene& scene, const Camera& cam, const ShadingContext& ctx, Image& img,
                          const ByteBuffer& refine, bool passes, const BlurFrame* blur,
                          const uint8_t* blurMarks, const RenderOptions& opt, float* spread = nullptr,
                          std::vector<MovedPixel>* moved = nullptr, double movedContrast = 0);

/// refinePixels (no blur, no spread) for few marked pixels, `pixels` their indices: only the
/// refinement tiles that hold them, one after another on the calling thread (a pass over the
/// frame's tiles on the threads costs more than a handful of pixels' samples). The same frame.
/// Throws Interrupted between tiles once `cancel` is set, as forTiles does.
RefineCounts refineFew(const Scene& scene, const Camera& cam, const ShadingContext& ctx, Image& img,
                       const ByteBuffer& refine, const std::vector<uint32_t>& pixels, bool passes,
                       std::vector<MovedPixel>* moved, double movedContrast, const std::atomic<bool>* cancel);

}  // namespace j4d
