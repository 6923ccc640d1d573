// An EXR whose header claims more than its file holds is refused before OpenEXR reads it.

#include <catch2/catch.hpp>
#include <fstream>
#include <iterator>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "io/image_io.h"
#include "util.h"

using namespace j4d;

TEST_CASE("an EXR attribute that claims more bytes than its file holds is refused, not allocated", "[io][exr]") {
    test::TempDir dir("exr-header");
    const std::string good = (dir.path / "good.exr").string(), bad = (dir.path / "bad.exr").string();
    Image img(4, 3);
    writeImage(img, good);
    REQUIRE(checkImage(good, 4, 3).empty());

    // The first attribute's size field follows its name and type; claim 2 GB for it (the shape
    // fuzz_image found: OpenEXR allocated it before reading, and the fuzzer ran out of memory).
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t at = 8;
    at = bytes.find('\0', at) + 1;  // name
    at = bytes.find('\0', at) + 1;  // type
    REQUIRE(at + 4 < bytes.size());
    bytes[at] = '\0', bytes[at + 1] = '\0', bytes[at + 2] = '\0', bytes[at + 3] = '\x7f';
    std::ofstream(bad, std::ios::binary) << bytes;

    const std::string problem = checkImage(bad, 4, 3);
    INFO(problem);
    CHECK(problem.find("bad.exr: the OpenEXR attribute") != std::string::npos);
    CHECK(problem.find("claims 2130706432 bytes") != std::string::npos);
    int w = 0, h = 0;
    CHECK_THROWS_AS(loadRgb8(bad, w, h, 4, 3), RuntimeError);
    CHECK_THROWS_AS(readImage(bad), RuntimeError);
    // A cut file too: its last attribute ends early.
    std::ofstream(bad, std::ios::binary) << bytes.substr(0, 40);
    CHECK_FALSE(checkImage(bad, 4, 3).empty());
}

TEST_CASE("an EXR whose data window is over the pixel cap is refused before OpenEXR sizes its buffers", "[io][exr]") {
    test::TempDir dir("exr-window");
    const std::string good = (dir.path / "good.exr").string(), bad = (dir.path / "bad.exr").string();
    writeImage(Image(4, 3), good);
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The window fuzz_image found: 3866628x769 (xMax and yMax after xMin = yMin = 0).
    const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
    const size_t at = bytes.find(key);
    REQUIRE(at != std::string::npos);
    auto put = [&](size_t i, uint32_t v) {
        for (int k = 0; k < 4; ++k) bytes[i + k] = char((v >> (8 * k)) & 0xff);
    };
    const size_t box = at + key.size() + 4;
    put(box + 8, 3866627);
    put(box + 12, 768);
    std::ofstream(bad, std::ios::binary) << bytes;
    const std::string problem = checkImage(bad, 4, 3);
    INFO(problem);
    CHECK(problem.find("bad.exr: the OpenEXR dataWindow is 3866628x769, not an image julia4d reads") !=
          std::string::npos);
    int w = 0, h = 0;
    CHECK_THROWS_AS(loadRgb8(bad, w, h, 4, 3), RuntimeError);
    CHECK_THROWS_AS(readImage(bad), RuntimeError);
    // An empty window (xMax before xMin) is refused too; the file's own window is read.
    put(box + 8, uint32_t(-5));
    std::ofstream(bad, std::ios::binary) << bytes;
    CHECK(checkImage(bad, 4, 3).find("dataWindow is -4x769") != std::string::npos);
    CHECK(checkImage(good, 4, 3).empty());
}
