// The studio's full frame in steps from one render (Session::renderView with a first-step
// callback, what /api/render?quality=steps streams): the first step is the one-ray-a-pixel
// view, the second the antialiased one, and the centre pass is traced once, not twice.

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "core/error.h"
#include "io/image_memory.h"
#include "render/renderer.h"
#include "studio/session.h"
#include "util.h"

using namespace j4d;
using namespace j4d::studio;

TEST_CASE("a full view in steps hands over the one-sample view and renders its centre pass once", "[studio]") {
    test::TempDir dir("studio-steps");
    test::writeText(dir / "t.yaml",
                    "fps: 10\nframes: 10\nfractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 64, height: 36, samples: 4}\n"
                    "tracks:\n  camera.rotate.xw:\n    - {frame: 0, value: 0}\n    - {frame: 9, value: 90}\n");
    Session session(dir.path, dir / "t.yaml", J4D_BINARY, 2);
    const Scene scene = session.frameScene(4);
    const ViewImage first = session.renderView("page", 1, scene, Session::Quality::First);
    const ViewImage full = session.renderView("page", 2, scene, Session::Quality::Full);

    std::vector<ViewImage> steps;
    const ViewImage last = session.renderView("page", 3, scene, Session::Quality::Full,
                                              [&](const ViewImage& step) { steps.push_back(step); });
    REQUIRE_FALSE(last.stale);
    REQUIRE(steps.size() == 1);
    CHECK(steps[0].png == first.png);
    CHECK(steps[0].width == 64);
    CHECK(steps[0].height == 36);
    CHECK(last.png == full.png);
    CHECK(first.png != full.png);
    // One render: what a full view alone costs, against both views one after the other before.
    CHECK(last.iterations == full.iterations);
    CHECK(last.iterations < first.iterations + full.iterations);

    // The raw pixels (what the page puts on its canvas) are the PNG's bytes with alpha 255.
    std::vector<ViewImage> raw;
    const ViewImage rawLast = session.renderView(
        "page", 3, scene, Session::Quality::Full, [&](const ViewImage& step) { raw.push_back(step); },
        Session::Encoding::Rgba);
    REQUIRE(raw.size() == 1);
    Scene one = scene;
    one.image.samples = 1;
    for (const auto& [view, image] : {std::pair{raw[0], render(one)}, std::pair{rawLast, render(scene)}}) {
        REQUIRE(view.png.empty());
        const std::vector<unsigned char> rgb = toSrgb8(image);
        REQUIRE(view.rgba.size() == rgb.size() / 3 * 4);
        bool same = true;
        for (size_t i = 0; i < rgb.size() / 3; ++i)
            same = same && std::equal(&rgb[i * 3], &rgb[i * 3 + 3], &view.rgba[i * 4]) && view.rgba[i * 4 + 3] == 255;
        CHECK(same);
    }
    CHECK(encodePng(render(one), PngCompression::zlib(0)) == first.png);

    // A step handed to a page that went away stops the render there; the view is stale.
    const ViewImage gone = session.renderView("page", 4, scene, Session::Quality::Full,
                                              [](const ViewImage&) { throw Interrupted(); });
    CHECK(gone.stale);
    // The counter is claimed before the answer starts: an older one is refused then, and a
    // claimed one may render afterwards (a stream's render starts after its headers went out).
    CHECK_THROWS_AS(session.claimView("page", 3), InputError);
    session.claimView("page", 5);
    CHECK_FALSE(session.renderView("page", 5, scene, Session::Quality::Draft).stale);
    // Another page's counter is its own.
    session.claimView("other", 1);
    CHECK_THROWS_AS(session.renderView("page", 4, scene, Session::Quality::Full), InputError);
}

TEST_CASE("the refinement waits for the page's go after the first step, and a newer request ends the wait", "[studio]") {
    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    test::TempDir dir("studio-steps-wait");
    test::writeText(dir / "t.yaml", "fps: 10\nframes: 4\nfractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 32, height: 18, samples: 4}\n");
    Session session(dir.path, dir / "t.yaml", J4D_BINARY, 2);
    const Scene scene = session.frameScene(1);
    // The go given as the step is handed over (before the wait): the render goes straight on.
    auto t = Clock::now();
    ViewImage v = session.renderView("page", 1, scene, Session::Quality::Full,
                                     [&](const ViewImage&) { CHECK(session.continueView("page", 1)); },
                                     Session::Encoding::Png, 20000);
    CHECK_FALSE(v.stale);
    CHECK(seconds(t) < 10);
    // No go: it waits its bound, then finishes the frame.
    t = Clock::now();
    v = session.renderView("page", 2, scene, Session::Quality::Full, [](const ViewImage&) {}, Session::Encoding::Png, 300);
    CHECK_FALSE(v.stale);
    CHECK(seconds(t) >= 0.3);
    CHECK_FALSE(session.continueView("page", 1));  // an older counter's go is refused
    // A newer request of the page ends the wait and cancels the render.
    std::atomic<bool> handed{false};
    std::thread newer([&] {
        while (!handed) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        session.claimView("page", 4);
    });
    t = Clock::now();
    v = session.renderView("page", 3, scene, Session::Quality::Full, [&](const ViewImage&) { handed = true; },
                           Session::Encoding::Png, 20000);
    newer.join();
    CHECK(v.stale);
    CHECK(seconds(t) < 10);
}
