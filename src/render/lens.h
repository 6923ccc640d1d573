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

#include <cmath>
#include <cstdint>
#include <vector>

#include "math/vec4.h"
#include "render/sampling.h"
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

/// The slots of pixel (x, y)'s samples: its two hashes once, then slot(s, S) for each sample
/// (the refiner asks for a pixel's samples one after another).
struct PixelBlurSlots {
    uint32_t h = 0, off = 0;
    PixelBlurSlots() = default;
    PixelBlurSlots(int x, int y)
        : h(hashMix(uint32_t(x) * 0x2c1b3c6du ^ uint32_t(y) * 0x297a2d39u ^ 0x9e3779b9u)),
          // The offset into the strata is the 64x64 block's (slot() below).
          off(hashMix(uint32_t(x / 64) * 0x9e3779b1u ^ uint32_t(y / 64) * 0x85ebca77u ^ 0x27d4eb2fu) %
              uint32_t(BLUR_SLOTS)) {}

    /// The slot of sample s (0 .. S).
    int slot(int s, int S) const {
        // S a power of two (the usual 4, 16, 64): the same quotients and remainders by shifts
        // and masks, where the divisions by S were most of a sample's bookkeeping.
        const bool pow2 = (S & (S - 1)) == 0;
        // The stratum j of [0, S): with S a multiple of 4, sample s's quarter is (s + h) mod 4 (the
        // first stage's four samples cover the four quarters) and its place in it rotates by h too.
        int j;
        if (S % 4 == 0) {
            const uint32_t q = uint32_t(S / 4);
            // Quarters in the order 0 2 1 3: the first two samples lie in opposite halves.
            constexpr uint32_t ORDER[4] = {0, 2, 1, 3};
            const uint32_t r = uint32_t(s / 4) + (h >> 8);
            j = int((ORDER[s % 4] + h) % 4u) * int(q) + int(pow2 ? r & (q - 1) : r % q);
        } else {
            j = int((uint32_t(s) + h) % uint32_t(S));
        }
        // Stratum j holds slots [j K / S, (j + 1) K / S); the offset in it is the 64x64 block's, so
        // that a block's pixels share S slots (the renderer's packets of one slot fill up: a
        // different offset per 8x8 square left them 8 rays at 720p) while other blocks take the others.
        const uint64_t a = uint64_t(j) * BLUR_SLOTS + off;
        return int(pow2 ? a >> __builtin_ctz(unsigned(S)) : a / uint64_t(S)) % BLUR_SLOTS;
    }
};

/// The slot of sample s (0 .. S) of pixel (x, y).
inline int blurSlot(int x, int y, int s, int S) {
    return PixelBlurSlots(x, y).slot(s, S);
}

/// A point of the unit square onto the unit disc (Shirley's concentric map) or, with blades >= 3,
/// uniformly onto the regular polygon inscribed in it, turned by rotation degrees.
Vec2 lensPoint(double u, double v, int blades, double rotation);

/// The circle of confusion's radius in pixels of a point at depth z along forward (z > 0), for
/// a lens of radius aperture focused at f, in an image of `height` rows and tan(fov/2).
/// Inline: markBlur takes one a pixel.
inline double cocPixels(double aperture, double focus, double z, double tanHalfFov, int height) {
    return aperture * std::abs(1 / z - 1 / focus) * height / (2 * tanHalfFov);
}

}  // namespace j4d
