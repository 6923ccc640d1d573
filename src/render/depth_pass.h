#pragma once
// The depth pass: every pixel centre's ray marched to its first hit (the depth contract), through
// the packet marcher with cone starts or the double reference; and the parts of it the
// refinement pass shares. Internal to the renderer (render/renderer.cpp, render/refiner.cpp).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "render/camera.h"
#include "render/cuts.h"
#include "render/packet_march.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace j4d {

/// A frame's depth pass: the depths in img.depth and, per pixel, where the centre's hit is its
/// ray's first sample (the set cut open there) the cut's code in `cut` (render/cuts.h: 0 none,
/// CUT_NEAR, cutPlaneCode): render-private, so it stays out of core::Image and the sinks.
struct DepthPass {
    Image& img;
    ByteBuffer& cut;
    uint64_t iterations = 0;
    uint64_t hits = 0;
};

/// The packet marcher's parameters for a frame (the centres and the refinement samples share them).
PacketMarch makePacketMarch(const Scene& scene, const Camera& cam);

/// Whether a frame's rays go through the float packets: they decide escapes exactly up to
/// PACKET_MAX_BAILOUT; beyond, and for de, the double reference marches.
bool usePackets(const Scene& scene);

/// The second kept stretches of rays (cut.remove: overlap, past the removed region), for the rays
/// whose first stretch missed (tHit = +inf) and have one (has2[i]): marched through the packets
/// on their own grid, without a cone start. A hit replaces tHit[i], cut[i] and clipBy[i].
uint64_t marchSecondSpans(const PacketMarch& pm, size_t n, const float* dx, const float* dy, const float* dz,
                          const float* dw, const KeptSpan* second, const uint8_t* has2, float* tHit, uint8_t* cut,
                          uint8_t* clipBy);

/// |d - axis|^2 for unit d and axis: how far ray d leans out of a cone around axis.
/// Inline: the refinement asks it twice a sample.
inline double coneLean2(const Vec4& d, const Vec4& axis) {
    return 2.0 - 2.0 * glm::dot(d, axis);
}
/// The cone spread (march_simd.h: coneStart) that covers rays leaning out by at most sqrt(widest).
float coneSpread(double widest);

/// Depth of every pixel. fixed, poststep and hybrid go through the packet marcher (float,
/// SIMD); de through the scalar reference (double).
DepthPass traceDepth(Image& out, ByteBuffer& cut, const Scene& scene, const Camera& cam,
                     const RenderOptions& opt);

}  // namespace j4d
