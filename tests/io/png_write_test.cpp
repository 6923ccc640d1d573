// PNG files as writeImage() compresses them (io/image_memory.h: PNG_FILE_COMPRESSION): the same
// pixels through an independent decoder, and the cheap compression no larger than zlib level 3's.

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <string>

#include "io/image_io.h"
#include "io/image_memory.h"
#include "render/renderer.h"
#include "util.h"

using namespace j4d;

namespace {

/// The two bytes of the zlib header that opens the first IDAT chunk (RFC 1950: CMF, FLG).
std::pair<int, int> zlibHeader(const std::string& png) {
    size_t at = png.find("IDAT");
    REQUIRE(at != std::string::npos);
    return {uint8_t(png[at + 4]), uint8_t(png[at + 5])};
}

}  // namespace

TEST_CASE("PNG files decode through OpenImageIO to toSrgb8's bytes of rendered frames", "[io][png]") {
    test::TempDir dir("png-write");
    // The defaults, the paper's look, and a transparent background (runs of zeros).
    for (const char* look :
         {"image: {width: 160, height: 90}\n",
          "image: {width: 160, height: 90, samples: 1}\nshading: {preset: paper, normals: zbuffer4}\n",
          "image: {width: 160, height: 90, background: transparent}\n"}) {
        Scene s = test::sceneFrom(std::string("fractal: {mu: [-0.2, 0.8, 0, 0]}\n") + look);
        const Image img = render(s);
        const std::vector<unsigned char> want = toSrgb8(img);
        const std::string file = dir / "frame.png";
        writeImage(img, file);
        const LoadedImage got = readImage(file);  // OpenImageIO's PNG reader, in the image module
        INFO(look);
        REQUIRE(got.width == 160);
        REQUIRE(got.height == 90);
        REQUIRE(got.channels == 3);
        size_t differ = 0;
        for (size_t i = 0; i < want.size(); ++i) differ += std::lround(got.pixels[i] * 255.0f) != want[i];
        CHECK(differ == 0);
    }
}

TEST_CASE("PNG files are run-length deflated, no larger than zlib level 3 with adaptive filters", "[io][png]") {
    test::TempDir dir("png-size");
    Scene s = test::sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 320, height: 180}\n");
    const Image img = render(s);
    const std::string file = dir / "frame.png";
    writeImage(img, file);
    const std::string bytes = test::readText(file);
    const std::vector<unsigned char> level3 = encodePng(img, PngCompression::zlib(3));
    // zlib writes FLEVEL 0 ("fastest") for its run-length strategy, 1 for levels 2-5.
    const auto [cmf, flg] = zlibHeader(bytes);
    CHECK(cmf % 16 == 8);  // deflate
    CHECK(flg >> 6 == 0);
    CHECK(zlibHeader(std::string(level3.begin(), level3.end())).second >> 6 == 1);
    CHECK(bytes.size() <= level3.size());
}
