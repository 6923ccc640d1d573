#pragma once
// The N and P channels ahead of the shading passes in Image::aux (render/renderer.h:
// passChannels), and a cut face's normal: what the centre samples and the refinement write alike.
// Internal to the renderer.

#include <cstddef>
#include <cstdint>

#include "core/image.h"
#include "render/camera.h"
#include "render/cuts.h"

namespace j4d {

/// The normal of a cut face: -forward for the near clip, the plane's unit normal (which faces
/// the eye, since the plane raised the ray's near end) for a cut plane.
inline Vec4 cutNormal(const CutSet& cuts, const Camera& cam, uint8_t code) {
    return code == CUT_NEAR ? -cam.forward : cuts.capNormal(code);
}

constexpr int NP_CHANNELS = 8;  // N.x .. N.w, P.x .. P.w ahead of the shading passes in Image::aux

/// Pixel i's shading passes (shadePassChannels(), after N and P in Image::aux).
inline const float* shadePassesOf(const Image& img, size_t i) {
    return img.aux.data() + i * img.auxChannels() + NP_CHANNELS;
}
inline float* shadePassesOf(Image& img, size_t i) {
    return img.aux.data() + i * img.auxChannels() + NP_CHANNELS;
}

/// How many shading passes `img` holds: all of shadePassChannels() when its aux channels have
/// them (render with RenderOptions::passes), else 0.
int shadePassCount(const Image& img);

inline void writeNP(float* aux, const Vec4& n, const Vec4& p) {
    for (int c = 0; c < 4; ++c) aux[c] = float(n[c]), aux[4 + c] = float(p[c]);
}

}  // namespace j4d
