#pragma once
// Scene -> Image: rays through every pixel, marched by the chosen method (render/march.h),
// then normals from the depth buffer (or the field's gradient) and Phong shading in 4D.
// Rendering is parallel over tiles; every pixel is computed independently of the thread that
// runs it, so the output is bit-identical for any thread count.

#include <atomic>
#include <cstdint>
#include <string>

#include "core/image.h"
#include "scene/scene.h"

namespace j4d {

struct RenderStats {
    int width = 0;
    int height = 0;
    uint64_t rays = 0;
    uint64_t hits = 0;
    uint64_t iterations = 0;  // applications of f, march and normals together (deterministic)
    uint64_t marchIterations = 0;
    double seconds = 0;       // wall time of render()
    double marchSeconds = 0;  // of which finding the surface
    int threads = 0;
};

struct RenderOptions {
    int threads = 0;                            // 0 = every core
    const std::atomic<bool>* cancel = nullptr;  // when set and true, render() throws Interrupted
};

Image render(const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr);

/// render() into an existing image, reusing its memory (animations recycle frame buffers).
void renderInto(Image& out, const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr);

/// Only the depth buffer (no shading); what the golden depth contract checks.
Image renderDepth(const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr);

/// Writes stats as a JSON object.
std::string statsJson(const RenderStats& s, const Scene& scene);

}  // namespace j4d
