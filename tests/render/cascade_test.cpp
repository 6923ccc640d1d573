// The refinement's cascade (render/cascade.h): a lit ridge thinner than a pixel between the
// centres of whole 3x3 neighbourhoods, which the adaptive antialiasing alone leaves unsampled.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "render/renderer.h"
#include "util.h"

using namespace j4d;
using test::sceneFrom;
using test::srgb;

namespace {

/// The largest sRGB channel difference of a and b over columns [x0, x1) and rows [y0, y1).
double largestError(const Image& a, const Image& b, int x0, int x1, int y0, int y1) {
    double worst = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(srgb(a.pixel(x, y)[c]) - srgb(b.pixel(x, y)[c])));
    return worst;
}

}  // namespace

TEST_CASE("antialiasing: the cascade finds a sub-pixel lit ridge between the centres", "[look][aa][refine]") {
    // The blur study's lens20 scene without the lens (docs/performance.md, round nine): a window
    // of its 640x360 frame (x 288..351, y 130..229) with the same pixel grid, through a narrower
    // field of view. Two ridges about 0.4 px wide run between pixel centres, down columns 32
    // (rows 0..10) and 31 (rows 89..99); without the cascade they are 51-66/255 off there.
    const double fov = 2 * std::atan(std::tan(20.0 * M_PI / 180) * 100 / 360) * 180 / M_PI;
    Scene s =
        sceneFrom(fmt::format("fractal: {{mu: [-1, 0.2, 0, 0], max_iterations: 20}}\n"
                              "camera: {{fov: {:.17g}}}\nimage: {{width: 64, height: 100}}\n",
                              fov));
    Scene ref = s;
    ref.image.samples = 64;
    ref.image.adaptive = Toggle::Off;
    const Image want = render(ref);
    RenderOptions one, three;
    one.threads = 1, three.threads = 3;
    RenderStats stats;
    const Image got = render(s, one, &stats);
    const double top = largestError(got, want, 32, 33, 0, 11), bottom = largestError(got, want, 31, 32, 89, 100);
    INFO("ridge errors " << 255 * top << " and " << 255 * bottom << " /255, " << stats.refined << " pixels refined");
    CHECK(top < 32 / 255.0);
    CHECK(bottom < 32 / 255.0);
    CHECK(stats.refined < uint64_t(64 * 100 * 9 / 10));  // still adaptive (a detailed window: 81% before)
    // The cascade's rounds depend on whole rounds only: the same bits on any thread count.
    const Image again = render(s, three);
    CHECK(got.rgba == again.rgba);
    CHECK(got.depth == again.depth);
}
