#pragma once
// Scene -> Image: rays through every pixel centre, marched by the chosen method (render/march.h),
// then normals from the depth buffer (or the field's gradient) and shading (render/shading.h);
// then, with image.samples > 1, more samples for the pixels that need them (render/sampling.h).
// Rendering is parallel over tiles; every pixel is computed independently of the thread that
// runs it, so the output is bit-identical for any thread count.
//
// A rendered pixel: RGB = the average of its samples' colours (misses give the background),
// A = coverage (the fraction of samples that hit), depth = the nearest sample's t (+inf when
// none hit). With RenderOptions::passes the image also carries, in Image::aux, the channels of
// passChannels(): N (unit 4D world normal) and P (4D world hit point) of the nearest sample
// (0 where every sample missed), then the shading passes averaged like the colour (misses
// contribute 0), so RGB = the sum of the passes + (1 - A) x background.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/image.h"
#include "scene/scene.h"

namespace j4d {

struct RenderStats {
    int width = 0;
    int height = 0;
    uint64_t rays = 0;        // pixel-centre rays (width x height)
    uint64_t samples = 0;     // every ray traced: the centres plus the refinement samples
    uint64_t refined = 0;     // pixels that got image.samples more samples
    uint64_t hits = 0;        // pixel-centre rays that hit
    uint64_t secondary = 0;   // shadow rays and occlusion taps (each a march or a distance query)
    uint64_t iterations = 0;  // applications of f, march and normals together (deterministic)
    uint64_t marchIterations = 0;
    double seconds = 0;       // wall time of render()
    double marchSeconds = 0;  // of which finding the surface
    int threads = 0;
};

struct RenderOptions {
    int threads = 0;                            // 0 = every core
    const std::atomic<bool>* cancel = nullptr;  // when set and true, render() throws Interrupted
    bool passes = false;                        // also fill Image::aux with passChannels()
    /// The scene at the frame's time plus an offset in frames (a timeline's frame; empty for a
    /// still). With it, camera.shutter blurs by the scene's motion (render/blur.h), and the
    /// passes also carry motionVectorChannels().
    std::function<Scene(double)> sceneAt = {};
    /// With image.samples > 1, called (on the calling thread) once the centre rays are shaded and
    /// before any pixel is refined: `centre` is then what render() gives at image.samples 1, so
    /// a caller can show it while the antialiased frame goes on (the studio's first step).
    std::function<void(const Image& centre)> onCentre = {};
    /// Every centre traces its own shadow rays, without the shadow lattice (render/shadow_lattice.h):
    /// the full-rate frame the lattice's tests compare against.
    bool fullRateShadows = false;
};

/// The compositing channels render() writes into Image::aux with RenderOptions::passes:
/// N.x N.y N.z N.w, P.x P.y P.z P.w, then shadePassChannels().
const std::vector<std::string>& passChannels();

/// Motion vectors, after passChannels() when RenderOptions::sceneAt is set: Blender's 4-channel
/// Vector pass, in pixels with +y up: (X, Y) = the nearest hit's screen position here minus in
/// the previous frame, (Z, W) = in the next frame minus here (the camera's motion; 0 on misses).
const std::vector<std::string>& motionVectorChannels();

Image render(const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr);

/// render() into an existing image, reusing its memory (animations recycle frame buffers).
void renderInto(Image& out, const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr);

/// Only the depth buffer (no shading); what the golden depth contract checks. With `cuts`, also
/// each pixel's cut code (render/cuts.h: 0 where the centre's hit is not a cut face).
Image renderDepth(const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr,
                  ByteBuffer* cuts = nullptr);

/// Writes stats as a JSON object.
std::string statsJson(const RenderStats& s, const Scene& scene);

}  // namespace j4d
