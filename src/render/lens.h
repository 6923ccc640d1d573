#pragma once
// Motion blur and depth of field: where a blurred pixel's samples sit in time (camera.shutter)
// and on the lens (camera.aperture), and the thin lens's geometry.
//
// A blurred frame has BLUR_SLOTS fixed sample slots. Slot k has a time in the open shutter,
// stratified (the k-th of BLUR_SLOTS equal parts, at its middle), and a point on the lens (slot
// k of a correlated multi-jittered pattern over the unit square, mapped onto the disc or the
// bokeh polygon). The renderer evaluates the scene once per slot time and builds one camera per
// slot, so every sample of a slot shares its scene, its ray origin and its packets. Sample s of
// pixel (x, y) takes the slot blurSlot(x, y, s, S): the pixel's S samples fall in S different
// strata of the slots (the first two in opposite halves of the shutter, the first four in its
// four quarters), chosen
// by a hash of (x, y) alone, so frames are bit-identical across threads, shards and reruns. The
// pixels of a 64x64 block share one offset into the strata, so they use S of the slots between
// them (the renderer traces a batch's samples of one slot as one packet).
//
// The thin lens (pbrt's, in the camera's right/up plane of its 4D frame): a ray through screen
// point s = (sx, sy, 1) from lens point L = aperture (lx, ly) meets the plane at focus distance
// f along forward where the pinhole ray does, so its camera-space direction is
// s - (L / f, 0). A point at depth z along forward then lands aperture |1/z - 1/f| |l| away
// (in screen units) from the pinhole's image: the circle of confusion (cocPixels).

#include <cstdint>
#include <vector>

#include "math/vec4.h"
#include "scene/scene.h"

namespace j4d {

/// Sample slots of a blurred frame (scene evaluations and cameras per frame).
constexpr int BLUR_SLOTS = 64;

struct BlurSlot {
    double time = 0;  // frames after the frame's time (negative: before)
    Vec2 lens{0, 0};  // on the unit disc or the bokeh polygon inscribed in it
};

/// The shutter's open interval in frames relative to the frame time, [open, open + shutter].
double shutterOpen(const CameraParams& c);

/// The frame's BLUR_SLOTS slots: times spread over the open shutter when `motion`, else 0;
/// lens points when `lens`, else the centre.
std::vector<BlurSlot> blurSlots(const CameraParams& c, bool motion, bool lens);

/// The slot of sample s (0 .. S) of pixel (x, y).
int blurSlot(int x, int y, int s, int S);

/// A point of the unit square onto the unit disc (Shirley's concentric map) or, with blades >= 3,
/// uniformly onto the regular polygon inscribed in it, turned by rotation degrees.
Vec2 lensPoint(double u, double v, int blades, double rotation);

/// The circle of confusion's radius in pixels of a point at depth z along forward (z > 0), for
/// a lens of radius aperture focused at f, in an image of `height` rows and tan(fov/2).
double cocPixels(double aperture, double focus, double z, double tanHalfFov, int height);

}  // namespace j4d
