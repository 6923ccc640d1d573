#pragma once
// The packet marcher's certificate, exposed for the tests: its radii at given points and its
// reciprocal-root estimate's error on this machine.

#include <cstddef>

#include "render/packet_march.h"

namespace j4d {

/// The packet marcher's empty-space certificate at `count` points (p.origin is ignored), as
/// hybrid uses it: every point within radius[i] of point i escapes within n iterations, in
/// float as computed here and in exact arithmetic (<= 0: nothing certified). For the tests.
void certifyPoints(const PacketMarch& p, size_t count, const float* x, const float* y, const float* z, const float* w,
                   float* radius);

/// The certificate's reciprocal-root estimate on the instruction set marchPacket runs on here:
/// the relative error the certificate allows for (0: it takes exact roots instead), and the
/// largest this machine's instruction gives over every normal input. For the tests: the
/// certificate is sound only where measured <= assumed.
struct RootEstimate {
    double assumed, measured;
};
RootEstimate rootEstimate();

}  // namespace j4d
