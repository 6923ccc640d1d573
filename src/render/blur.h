#pragma once
// A blurred frame's setup (render/lens.h has the pattern): the scenes and cameras of its sample
// slots, and which pixels need their samples spread over the shutter and the lens.
//
// The centre samples stay the depth contract's pinhole rays at the frame's time (the fast depth
// pass); what the shutter and the lens change is decided from them and from two more depth
// passes, at the first and the last slot time:
//  - motion: a pixel whose 3x3 neighbourhood changes between hit and miss over those three
//    passes is an edge (all its samples), and so is one whose own depth jumps (another surface
//    slides over it, as at a fold's rim); one whose own depths differ otherwise is detail (it may
//    stop after its first stage, when those samples agree with its centre, and takes half its
//    samples otherwise), unless the camera alone moves and the centre image along its screen
//    path is even (evenPath in blur.cpp): then it takes that image's mean along the path (where
//    the path is uneven or its depth steps: BLUR_UNEVEN, BLUR_STEPPED). Around the edges, every
//    pixel within half the block's largest screen motion over half the shutter of an edge pixel
//    is a guard-band edge (where a thin part seen at both ends of that half passed in between:
//    its first stage, and all its samples where they disagree with its centre). A pixel whose
//    three depths are the same bits keeps the closed shutter's samples, so what does not move
//    renders as with the shutter closed.
//  - lens: a hit whose circle of confusion is half a pixel or more is detail, unless the centre
//    image over that circle is on its surface and even (evenDisc in blur.cpp): then, with the
//    shutter closed, it takes that image's mean over the circle (BLUR_GATHERED); around the
//    silhouette pixels (the spatial refinement's edge marks), every pixel within the largest
//    circle of the hits of their 8x8 block is an edge (an out-of-focus silhouette spreads that
//    far). Edges inside the set (depth jumps) are left to the detail pixels' first stage.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/image.h"
#include "render/camera.h"
#include "render/lens.h"
#include "render/march.h"
#include "render/shading.h"
#include "scene/scene.h"

namespace j4d {

/// One sample slot: the scene at its time, its camera (the eye moved to its lens point) and what
/// marching and shading it need.
struct BlurView {
    Scene scene;
    Camera cam;        // eye on the lens; the other axes as at the slot's time
    Vec2 shift{0, 0};  // camera-space screen offset of its rays: lens point / focus distance
    MarchSetup setup;
    std::unique_ptr<ShadingContext> ctx;
};

struct BlurFrame {
    bool motion = false, lens = false;  // what blurs this frame
    bool cameraOnly = false;  // motion: only camera.* keys change, and the camera's 3-space stays (no turn through w)
    std::vector<BlurSlot> slots;        // BLUR_SLOTS of them when either
    std::vector<std::unique_ptr<BlurView>> views;
    double focus = 0;  // the frame's focus distance (lens)
    bool active() const { return motion || lens; }
};

/// The scene at the frame's time plus an offset in frames (RenderOptions::sceneAt).
using SceneAt = std::function<Scene(double)>;

/// Whether two scenes have the same value for every key (bit for bit); with `butCamera`, for
/// every key outside camera.*.
bool sameScene(const Scene& a, const Scene& b, bool butCamera = false);

/// A flag of markBlur's marks beside their uint8_t(Refine): an edge only by the growth around the
/// motion's edges (the guard band, where a thin part may pass between the depth passes). It takes
/// its first stage and goes on to all its samples only where those disagree with its centre.
constexpr uint8_t BLUR_GUARD = 0x80;

/// A flag of markBlur's marks on a pixel that moves over an even stretch of the centre image, or
/// whose circle of confusion covers one (level None): its colour is the mean of the centre image
/// along its path or over its circle (markBlur's `gathered`).
constexpr uint8_t BLUR_GATHERED = 0x40;

/// A flag of markBlur's marks on a detail pixel whose depths at both ends of the shutter are on
/// its surface while the centre image along its path is not even (evenPath): it takes half its
/// samples at once (a first stage of two agreeing with its centre left shading edges and fold
/// rims as jagged as the centre image: the orbit's frame 44.7 against 48.5 dB).
constexpr uint8_t BLUR_UNEVEN = 0x20;

/// A flag of markBlur's marks on a detail pixel whose own depth at an end of the shutter steps
/// off its surface, by less than a slide (an edge): its first stage is one sample in each quarter
/// of the shutter, and where they disagree with its centre it takes half its samples (its first
/// stage of two left fold rims jagged: the orbit's frame 48.5 against 50.3 dB).
constexpr uint8_t BLUR_STEPPED = 0x10;

/// The uint8_t(Refine) of a mark of markBlur's.
inline uint8_t blurLevel(uint8_t mark) {
    return uint8_t(mark & ~(BLUR_GUARD | BLUR_GATHERED | BLUR_UNEVEN | BLUR_STEPPED));
}

/// The frame's focus distance along forward: the pixel camera.focus_pixel names (its centre hit
/// in `centre`, the frame's depth pass) when on and hit, else camera.focus_distance, else
/// |target - position|.
double focusDistance(const Scene& scene, const Camera& cam, const Image& centre);

/// The slots of a frame (nothing active with shutter 0 or no sceneAt and aperture 0, or where
/// the scene does not change over the shutter and the aperture is 0).
BlurFrame makeBlurFrame(const Scene& scene, const Camera& cam, const SceneAt& sceneAt, const Image& centre);

/// The camera-space direction of slot view v's ray through image point (px, py) (pixel units,
/// 0.5 = the first pixel's centre... as Camera::screen takes them), in world space, not yet of
/// unit length: the refiner normalises a batch's at once (normalizeRows).
inline Vec4 blurRayToWorld(const BlurView& v, double px, double py) {
    const Vec3 s = v.cam.screen(px, py);
    return v.cam.toWorld(Vec3(s.x - v.shift.x, s.y - v.shift.y, s.z));
}

/// Pixel coordinates (as Camera::screen's px, py) where camera c sees world point p; false
/// behind the eye.
/// Inline: markBlur takes two a hit pixel.
inline bool projectPoint(const Camera& c, const Vec4& p, double& px, double& py) {
    const Vec4 d = p - c.eye;
    const double z = glm::dot(d, c.forward);
    if (!(z > 0)) return false;
    const double sx = glm::dot(d, c.right) / z, sy = glm::dot(d, c.up) / z;
    px = (sx / c.aspectTan + 1.0) / c.xScale - 0.5;
    py = (1.0 - sy / c.tanHalfFov) / c.yScale - 0.5;
    return true;
}

/// The shading passes a gathered pixel's mean carries after its linear RGB (markBlur's `gathered`:
/// 3 + this many floats a pixel): all of shadePassChannels() when `centre` has them in its aux
/// channels (after N and P), else none.
int gatheredPasses(const Image& centre);
/// The most shading passes a gathered mean carries.
constexpr int MAX_GATHERED_PASSES = 16;

/// Marks the pixels whose samples spread over the shutter and the lens, as uint8_t(Refine) (with
/// BLUR_GUARD on the guard band's edges) into marks (every pixel written): `centre` is the
/// frame's depth pass, `spatial` the antialiasing marks; d0, d1 the depth passes at the first and the last slot (motion), seen
/// through pinhole cameras c0, c1. On `threads` (RenderOptions::threads), stopped by `cancel`. With
/// `circles` and a lens, every pixel's circle of confusion in pixels (a miss's at infinite depth).
/// A BLUR_GATHERED pixel's mean goes to gathered[i * (3 + gatheredPasses(centre)) ..): its linear
/// RGB, then its shading passes (the other pixels' entries are left unwritten, and unread).
void markBlur(const BlurFrame& blur, const Camera& cam, const Image& centre, const Image* d0, const Camera& c0,
              const Image* d1, const Camera& c1, const ByteBuffer& spatial, std::vector<uint8_t>& marks,
              FloatBuffer& gathered, int threads, const std::atomic<bool>* cancel,
              FloatBuffer* circles = nullptr);

}  // namespace j4d
