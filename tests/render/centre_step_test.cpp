// RenderOptions::onCentre: the centre pass handed over before the refinement (the studio's
// first step) is the one-sample render, and handing it over changes nothing in the final image.

#include <catch2/catch.hpp>

#include "core/error.h"
#include "render/renderer.h"

using namespace j4d;

namespace {

Scene smallSet() {
    Scene s;
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    s.fractal.maxIterations = 8;
    s.camera.position = {0, 0, 3, 0};
    s.image.width = 64;
    s.image.height = 36;
    return s;
}

}  // namespace

TEST_CASE("onCentre hands over the one-sample image, and the antialiased frame stays bit-identical", "[render]") {
    struct Case {
        const char* name;
        void (*apply)(Scene&);
    };
    const Case cases[] = {
        {"adaptive", [](Scene&) {}},
        {"every pixel refined", [](Scene& s) { s.image.adaptive = Toggle::Off; }},
        {"transparent background", [](Scene& s) { s.image.background = ImageBackground::Transparent; }},
        {"depth of field", [](Scene& s) { s.camera.aperture = 0.05; }},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        Scene s = smallSet();
        s.image.samples = 4;
        c.apply(s);
        Scene one = s;
        one.image.samples = 1;
        const Image reference = render(s, {2});
        const Image single = render(one, {2});
        REQUIRE(reference.rgba != single.rgba);  // antialiasing changed something

        int calls = 0;
        Image centre;
        RenderOptions opt;
        opt.threads = 2;
        opt.onCentre = [&](const Image& img) {
            ++calls;
            centre = img;
        };
        RenderStats stepped, alone;
        const Image final = render(s, opt, &stepped);
        render(s, {2}, &alone);
        CHECK(calls == 1);
        CHECK(centre.rgba == single.rgba);
        CHECK(centre.depth == single.depth);
        CHECK(final.rgba == reference.rgba);
        CHECK(final.depth == reference.depth);
        CHECK(stepped.iterations == alone.iterations);
    }
    // One sample a pixel: the render is its centre pass, and there is nothing to hand over early.
    Scene one = smallSet();
    one.image.samples = 1;
    int calls = 0;
    RenderOptions opt;
    opt.onCentre = [&](const Image&) { ++calls; };
    render(one, opt);
    CHECK(calls == 0);
}

TEST_CASE("an Interrupted thrown by onCentre stops the render", "[render]") {
    Scene s = smallSet();
    s.image.samples = 4;
    RenderOptions opt;
    opt.onCentre = [](const Image&) { throw Interrupted(); };
    CHECK_THROWS_AS(render(s, opt), Interrupted);
}
