// The modules (io/modules.h): OpenImageIO, FFmpeg and the studio's HTTP server are loaded only by
// the commands that read images, write images other than PNG (libpng, in the executable) or
// video, or serve the studio, from beside the executable or $JULIA4D_MODULE_DIR; a missing
// module is one line and exit status 2, before anything is rendered or written.

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "util.h"

using namespace j4d;
namespace fs = std::filesystem;

namespace {

/// `julia4d ARGS` with an environment assignment in front ("" for none).
test::RunResult runWithEnv(const std::string& env, const std::string& args) {
    return test::runShell(env + " " + std::string(J4D_BINARY) + " " + args);
}

/// Lines of `text` that contain `needle`.
std::vector<std::string> linesWith(const std::string& text, const std::string& needle) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(start, end - start);
        if (line.find(needle) != std::string::npos) out.push_back(line);
        start = end + 1;
    }
    return out;
}

size_t lineCount(const std::string& text) {
    size_t n = 0;
    for (char c : text) n += c == '\n';
    return n + (!text.empty() && text.back() != '\n');
}

}  // namespace

TEST_CASE("commands that touch no images load neither OpenImageIO nor FFmpeg", "[modules][cli]") {
    test::TempDir dir("nomod");
    const std::string scene = test::sourcePath("examples/default.yaml");
    const std::string timeline = test::sourcePath("timelines/flyby.yaml");
    const std::vector<std::string> commands = {
        "--version",
        "keys",
        "validate " + scene,
        "validate " + timeline,
        "sample " + timeline + " --frame 3",
        "render " + scene + " --pixel 10,10",
    };
    for (const auto& cmd : commands) {
        INFO(cmd);
        // The dynamic loader names every object it maps, at start-up and through dlopen.
        auto r = runWithEnv("LD_DEBUG=files", cmd);
        REQUIRE(r.status == 0);
        CHECK(linesWith(r.output, "file=").size() > 3);  // the trace is there
        CHECK(linesWith(r.output, "libOpenImageIO").empty());
        CHECK(linesWith(r.output, "libavcodec").empty());
        CHECK(linesWith(r.output, "libavformat").empty());
        CHECK(linesWith(r.output, "libcpp-httplib").empty());
        CHECK(linesWith(r.output, "libssl").empty());
        CHECK(linesWith(r.output, "libjulia4d_").empty());
        // And they need no module at all.
        CHECK(runWithEnv("JULIA4D_MODULE_DIR=" + dir / "none", cmd).status == 0);
    }
    CHECK_FALSE(fs::exists(dir / "unused.png"));
}

TEST_CASE("libhwy's load-time timer calibration is the executable's own and measures nothing", "[modules][cli]") {
    // cli/hwy_calibration.cpp: the dynamic loader reports each symbol it binds, and whose it is.
    auto r = runWithEnv("LD_DEBUG=bindings", "--version");
    REQUIRE(r.status == 0);
    const auto bound = linesWith(r.output, "_ZN3hwy8platform15TimerResolutionEv");
    REQUIRE(bound.size() == 1);
    CHECK(bound[0].find("libhwy") != std::string::npos);
    CHECK(bound[0].find("to " + std::string(J4D_BINARY)) != std::string::npos);
}

TEST_CASE("PNG is written without the image module, other formats load it and only it", "[modules][cli]") {
    test::TempDir dir("withmod");
    const std::string scene = test::sourcePath("examples/default.yaml");
    // PNG (a still, a frame sequence, the contact sheet) is libpng in the executable.
    for (const std::string& cmd : {"render " + scene + " -o " + dir / "a.png" + " --width 32 --height 18",
                                   "animate " + test::sourcePath("timelines/flyby.yaml") + " -o " + dir / "f_%03d.png" +
                                       " --preview --frames 0-1",
                                   "sheet " + test::sourcePath("timelines/flyby.yaml") + " -o " + dir / "s.png" +
                                       " --count 2 --thumb-width 32"}) {
        INFO(cmd);
        auto r = runWithEnv("LD_DEBUG=files", cmd);
        REQUIRE(r.status == 0);
        CHECK_FALSE(linesWith(r.output, "libpng16").empty());
        CHECK(linesWith(r.output, "libjulia4d_").empty());
        CHECK(linesWith(r.output, "libOpenImageIO").empty());
        // And needs no module at all.
        CHECK(runWithEnv("JULIA4D_MODULE_DIR=" + dir / "none", cmd).status == 0);
    }
    CHECK(fs::file_size(dir / "a.png") > 0);
    CHECK(fs::file_size(dir / "f_001.png") > 0);
    auto r = runWithEnv("LD_DEBUG=files", "render " + scene + " -o " + dir / "a.exr" + " --width 32 --height 18");
    REQUIRE(r.status == 0);
    CHECK_FALSE(linesWith(r.output, "libjulia4d_oiio.so").empty());
    CHECK_FALSE(linesWith(r.output, "libOpenImageIO").empty());
    CHECK(linesWith(r.output, "libjulia4d_av.so").empty());  // (Debian's OpenImageIO itself links libav*)
    CHECK(fs::file_size(dir / "a.exr") > 0);
}

TEST_CASE("a missing module is one line and exit 2 before anything is rendered or written", "[modules][cli][errors]") {
    test::TempDir dir("missing");
    fs::create_directories(dir / "empty");
    const std::string env = "JULIA4D_MODULE_DIR=" + dir / "empty";
    const std::string scene = test::sourcePath("examples/default.yaml");
    const std::string timeline = test::sourcePath("timelines/flyby.yaml");

    auto r = runWithEnv(env, "render " + scene + " -o " + dir / "a.exr" + " --width 32 --height 18");
    CHECK(r.status == 2);
    CHECK(lineCount(r.output) == 1);
    CHECK(r.output.rfind("julia4d: error: ", 0) == 0);
    CHECK(r.output.find(dir / "empty/libjulia4d_oiio.so") != std::string::npos);
    CHECK(r.output.find("JULIA4D_MODULE_DIR") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "a.exr"));

    r = runWithEnv(env, "animate " + timeline + " -o " + dir / "v.mp4" + " --preview --frames 0-1");
    CHECK(r.status == 2);
    CHECK(lineCount(r.output) == 1);
    CHECK(r.output.find("libjulia4d_av.so") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "v.mp4"));

    r = runWithEnv(env, "animate " + timeline + " -o " + dir / "f_%03d.tif" + " --preview --frames 0-1");
    CHECK(r.status == 2);
    CHECK(r.output.find("libjulia4d_oiio.so") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "f_000.tif"));
    // --resume reads frames back, PNG ones too, through the module.
    r = runWithEnv(env, "animate " + timeline + " -o " + dir / "f_%03d.png" + " --preview --frames 0-1 --resume");
    CHECK(r.status == 2);
    CHECK(r.output.find("libjulia4d_oiio.so") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "f_000.png"));

    // A file under the module's name that is not a julia4d module (here the other module).
    fs::create_symlink(fs::path(J4D_BINARY).parent_path() / "libjulia4d_av.so", dir / "empty/libjulia4d_oiio.so");
    r = runWithEnv(env, "render " + scene + " -o " + dir / "a.exr" + " --width 32 --height 18");
    CHECK(r.status == 2);
    CHECK(lineCount(r.output) == 1);
    CHECK(r.output.find("julia4d_image_module") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "a.exr"));
}

TEST_CASE("JULIA4D_MODULE_DIR points julia4d at modules in another folder", "[modules][cli]") {
    test::TempDir dir("moddir");
    fs::create_directories(dir / "mods");
    const fs::path built = fs::path(J4D_BINARY).parent_path();
    for (const char* m : {"libjulia4d_oiio.so", "libjulia4d_av.so"}) fs::copy_file(built / m, dir.path / "mods" / m);
    auto r = runWithEnv("JULIA4D_MODULE_DIR=" + dir / "mods" + " LD_DEBUG=files",
                        "render " + test::sourcePath("examples/default.yaml") + " -o " + dir / "a.exr" +
                            " --width 32 --height 18");
    REQUIRE(r.status == 0);
    CHECK_FALSE(linesWith(r.output, dir / "mods" + "/libjulia4d_oiio.so").empty());
    CHECK(fs::file_size(dir / "a.exr") > 0);
}
