// An EXR or PNG whose header claims more than its file holds, or more pixels than julia4d reads,
// is refused before OpenEXR or libpng reads it, whatever the file's name.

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
    CHECK(problem.rfind("the OpenEXR attribute", 0) == 0);  // why, without the path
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
    CHECK(problem.rfind("the OpenEXR dataWindow is 3866628x769, not an image julia4d reads", 0) == 0);
    int w = 0, h = 0;
    CHECK_THROWS_AS(loadRgb8(bad, w, h, 4, 3), RuntimeError);
    CHECK_THROWS_AS(readImage(bad), RuntimeError);
    // An empty window (xMax before xMin) is refused too; the file's own window is read.
    put(box + 8, uint32_t(-5));
    std::ofstream(bad, std::ios::binary) << bytes;
    CHECK(checkImage(bad, 4, 3).find("dataWindow is -4x769") != std::string::npos);
    CHECK(checkImage(good, 4, 3).empty());
}

TEST_CASE("an EXR attribute whose size is not what OpenEXR reads for its type is refused", "[io][exr]") {
    // OpenEXR reads a channel list up to its empty name and a fixed-size value by its type, not
    // by the declared size, and goes on from there: a size that disagrees puts its next
    // attribute somewhere else than the check saw (fuzz_image: a 757-byte file led it to a 242 MB
    // attribute).
    test::TempDir dir("exr-sizes");
    const std::string good = (dir.path / "good.exr").string(), bad = (dir.path / "bad.exr").string();
    writeImage(Image(4, 3), good);
    REQUIRE(checkImage(good, 4, 3).empty());
    std::ifstream in(good, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto withSize = [&](const std::string& nameAndType, int delta) {
        std::string b = bytes;
        const size_t at = b.find(nameAndType);
        REQUIRE(at != std::string::npos);
        const size_t field = at + nameAndType.size();
        uint32_t v = 0;
        for (int k = 0; k < 4; ++k) v |= uint32_t(uint8_t(b[field + k])) << (8 * k);
        v = uint32_t(int64_t(v) + delta);
        for (int k = 0; k < 4; ++k) b[field + k] = char((v >> (8 * k)) & 0xff);
        std::ofstream(bad, std::ios::binary) << b;
    };
    withSize(std::string("channels") + '\0' + "chlist" + '\0', -8);
    std::string problem = checkImage(bad, 4, 3);
    INFO(problem);
    CHECK(problem.rfind("the OpenEXR channel list channels is ", 0) == 0);  // why, without the path
    int w = 0, h = 0;
    CHECK_THROWS_AS(loadRgb8(bad, w, h, 4, 3), RuntimeError);
    withSize(std::string("dataWindow") + '\0' + "box2i" + '\0', 4);
    problem = checkImage(bad, 4, 3);
    CHECK(problem.rfind("the OpenEXR attribute dataWindow is 20 bytes, its type box2i is 16", 0) == 0);
    CHECK(checkImage(good, 4, 3).empty());
}

TEST_CASE("a PNG or an EXR under another name is checked as what its bytes say it is", "[io][exr][png]") {
    // OpenImageIO reads a file by its content when the name's reader refuses it: fuzz_image found
    // a PNG named .jpg whose tEXt chunk claims 1.9 GB, which libpng allocated.
    test::TempDir dir("image-content");
    const std::string png = (dir.path / "f.png").string(), exr = (dir.path / "f.exr").string();
    writeImage(Image(4, 4), png);
    writeImage(Image(4, 4), exr);
    auto bytesOf = [](const std::string& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    };
    std::string p = bytesOf(png);
    const size_t text = p.find("tEXt");
    REQUIRE(text != std::string::npos);
    p[text - 4] = '\x7f', p[text - 3] = '\0', p[text - 2] = '\0', p[text - 1] = '\0';  // its length: 2 GB
    const std::string asJpg = (dir.path / "png.jpg").string();
    std::ofstream(asJpg, std::ios::binary) << p;
    CHECK(checkImage(asJpg, 4, 4).find("a chunk runs past the end of the file") != std::string::npos);
    CHECK_THROWS_WITH(readImage(asJpg), Catch::Contains("a chunk runs past the end of the file"));
    int w = 0, h = 0;
    CHECK_THROWS_WITH(loadRgb8(asJpg, w, h, 4, 4), Catch::Contains("a chunk runs past the end of the file"));

    std::string e = bytesOf(exr);
    const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
    const size_t at = e.find(key);
    REQUIRE(at != std::string::npos);
    const size_t box = at + key.size() + 4;
    e[box + 11] = '\x3b';  // xMax 3 -> 989855747: over the pixel cap
    const std::string asTif = (dir.path / "exr.tif").string();
    std::ofstream(asTif, std::ios::binary) << e;
    CHECK(checkImage(asTif, 4, 4).find("the OpenEXR dataWindow is 989855748x4") != std::string::npos);
    CHECK_THROWS_WITH(readImage(asTif), Catch::Contains("the OpenEXR dataWindow"));
    // Named right, the same files read whole.
    CHECK(checkImage(png, 4, 4).empty());
    CHECK(readImage(exr).width == 4);
}
