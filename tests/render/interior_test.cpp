// The interior (issue 31): where the eye is inside the set (timelines/flythrough.yaml's frames
// 93-104) and on cut faces, the colour and light come from the interior's orbit statistics
// (render/shading.h: surfaceColors, docs/flythrough.md), measured against the flight's own
// surface frames.

#include <catch2/catch.hpp>
#include <algorithm>
#include <vector>

#include "core/image.h"
#include "render/renderer.h"
#include "render/simd_target.h"
#include "timeline/scene_doc.h"
#include "timeline/timeline.h"
#include "flicker.h"
#include "util.h"

using namespace j4d;
using j4d::test::flickerShare;
using j4d::test::luma;

namespace {

/// A frame of the flight at 160x90 as 8-bit sRGB (the PNG writer's bytes).
std::vector<unsigned char> flightFrame(const Timeline& tl, int frame) {
    Scene s = tl.frameScene(frame);
    s.image.width = 160, s.image.height = 90;
    return toSrgb8(render(s));
}

/// The tonal spread (luma p95 - p5, 0..255) and the share of saturated pixels (HSV saturation
/// at least 0.25, value at least 20/255: the 9-case table's measure) of a frame.
struct FrameTone {
    double spread = 0, saturated = 0;
};
FrameTone toneOf(const std::vector<unsigned char>& px) {
    const size_t n = px.size() / 3;
    std::vector<double> l(n);
    size_t sat = 0;
    for (size_t i = 0; i < n; ++i) {
        l[i] = luma(px, i);
        const int mx = std::max({px[i * 3], px[i * 3 + 1], px[i * 3 + 2]});
        const int mn = std::min({px[i * 3], px[i * 3 + 1], px[i * 3 + 2]});
        sat += mx >= 20 && mx - mn >= 0.25 * mx;
    }
    std::sort(l.begin(), l.end());
    return {l[n * 19 / 20] - l[n / 20], double(sat) / double(n)};
}

}  // namespace

TEST_CASE("interior: the flight's eye-inside frames have the tonal range and colour of its surface frames",
          "[interior][cut]") {
    const Timeline tl = loadTimeline(test::sourcePath("timelines/flythrough.yaml"));
    // The surface frames either side of the stretch with the eye inside (93-104).
    FrameTone surface{1e9, 1e9};
    for (int f : {90, 106}) {
        const FrameTone t = toneOf(flightFrame(tl, f));
        surface.spread = std::min(surface.spread, t.spread), surface.saturated = std::min(surface.saturated, t.saturated);
    }
    INFO("surface frames: spread " << surface.spread << ", saturated share " << surface.saturated);
    // Nine consecutive frames with the eye inside: each readable (at 4992b5b: spreads of 64-66
    // against the surface frames' 141, saturated shares 0.61-0.69 against 0.99: grey-brown and
    // flat), and together smooth in time (the flight's flicker measure over every five: six
    // taps along the ray instead of 24 let thin sheets between them pop, 0.9-2.4% at 320x180).
    std::vector<std::vector<unsigned char>> frames;
    for (int f = 95; f < 104; ++f) {
        frames.push_back(flightFrame(tl, f));
        const FrameTone t = toneOf(frames.back());
        INFO("frame " << f << ": spread " << t.spread << ", saturated share " << t.saturated);
        CHECK(t.spread >= 0.55 * surface.spread);
        CHECK(t.saturated >= 0.8 * surface.saturated);
    }
    for (size_t first = 0; first + 5 <= frames.size(); ++first) {
        const double flicker = flickerShare(frames, first);
        INFO("flicker over frames " << 95 + first << "-" << 99 + first << ": " << 100 * flicker << "% of pixels");
        CHECK(flicker <= 0.001);
    }
}

TEST_CASE("interior: an eye-inside frame and a cut face are the same on every thread count and SIMD target",
          "[interior][cut][simd]") {
    // The interior's taps, crossings and relief go through the colour orbits' packets: a frame
    // must not depend on how its samples are batched or on the instruction set.
    const Timeline tl = loadTimeline(test::sourcePath("timelines/flythrough.yaml"));
    Scene inside = tl.frameScene(97);
    inside.image.width = 96, inside.image.height = 54;
    Scene cut = loadSceneFile(test::sourcePath("examples/cut-open.yaml")).scene;
    cut.image.width = 96, cut.image.height = 54;
    for (const Scene* s : {&inside, &cut}) {
        const Image best = render(*s);
        RenderOptions one;
        one.threads = 1;
        CHECK(render(*s, one).rgba == best.rgba);
        for (int64_t t : simdTargets()) {
            forceSimdTarget(t);
            INFO(simdTargetName(t));
            CHECK(render(*s).rgba == best.rgba);
        }
        forceSimdTarget(0);
    }
}
