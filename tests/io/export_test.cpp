// EXR for compositors: image.background: transparent gives premultiplied (associated) RGBA whose
// colour is the sum of its lighting passes; the file carries the pass names Blender and Nuke read.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "core/image.h"
#include "io/image_io.h"
#include "render/renderer.h"
#include "timeline/scene_doc.h"
#include "util.h"

using namespace j4d;

TEST_CASE("image.background: transparent leaves the background out and RGB is the sum of the passes",
          "[export][passes]") {
    Scene s = loadSceneText("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 96, height: 54}\n", "t.yaml").scene;
    s.shading.applyPreset(Preset::Paper);
    s.shading.background = {{0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}};
    RenderOptions opt;
    opt.passes = true;
    for (int samples : {1, 16}) {
        s.image.samples = samples;
        s.image.background = ImageBackground::Opaque;
        Image opaque = render(s, opt);
        s.image.background = ImageBackground::Transparent;
        Image clear = render(s, opt);
        REQUIRE(clear.auxNames == opaque.auxNames);
        const auto& names = clear.auxNames;
        double worstSum = 0, worstOver = 0;
        int empty = 0, partial = 0;
        for (int y = 0; y < clear.height; ++y)
            for (int x = 0; x < clear.width; ++x) {
                const float* px = clear.pixel(x, y);
                const float* op = opaque.pixel(x, y);
                const float* aux = clear.auxPixel(x, y);
                REQUIRE(px[3] == op[3]);  // the same coverage
                if (px[3] == 0) {
                    ++empty;
                    for (int c = 0; c < 3; ++c) REQUIRE(px[c] == 0.0f);  // nothing under A = 0
                }
                partial += px[3] > 0 && px[3] < 1;
                for (int c = 0; c < 3; ++c) {
                    double sum = 0;
                    for (size_t k = 8; k < names.size(); ++k)
                        if (names[k].back() == "RGB"[c]) sum += aux[k];
                    worstSum = std::max(worstSum, std::abs(sum - px[c]));
                    // The opaque beauty is the transparent one over the background.
                    const double over = px[c] + (1 - px[3]) * s.shading.background.top[c];
                    worstOver = std::max(worstOver, std::abs(over - op[c]));
                }
            }
        INFO(samples << " samples: worst |RGB - (diffuse + specular)| " << worstSum << ", worst over error "
                     << worstOver);
        CHECK(empty > 100);
        if (samples > 1) CHECK(partial > 20);  // silhouettes, where premultiplication shows
        CHECK(worstSum < 1e-5);
        CHECK(worstOver < 1e-5);
    }
}

TEST_CASE("EXR: transparent RGBA and the passes under the names compositors read", "[export][passes]") {
    test::TempDir dir("exr");
    Scene s = loadSceneText("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 40, height: 24, samples: 4, "
                            "background: transparent}\n",
                            "t.yaml")
                  .scene;
    RenderOptions opt;
    opt.passes = true;
    const Image img = render(s, opt);
    const std::string path = dir / "t.exr";
    writeImage(img, path);
    const LoadedImage back = readImage(path);
    const std::vector<std::string> want = {"R", "G", "B", "A", "Z", "N.x", "N.y", "N.z", "N.w", "P.x", "P.y", "P.z",
                                           "P.w"};
    REQUIRE(back.names.size() >= want.size());
    for (size_t i = 0; i < want.size(); ++i) CHECK(back.names[i] == want[i]);
    for (const char* n : {"diffuse.R", "specular.B", "shadow.Y", "ao.Y", "fog.Y"})
        CHECK(std::find(back.names.begin(), back.names.end(), n) != back.names.end());
    // The studio look's corner (a miss): its gradient background is not in the file.
    for (int c = 0; c < 4; ++c) CHECK(back.pixels[size_t(c)] == 0.0f);
}
