// Validation in bounded time (issue 34): sample and animate --frames validate only the frames
// they render; validate checks every frame in parallel with the same result as in order, and
// reports progress on long timelines; the formulas' work per frame is capped.

#include <catch2/catch.hpp>
#include <oneapi/tbb/task_arena.h>

#include "core/error.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;
using test::runJulia;

namespace {

/// 1000 frames; camera.fov is 500 (out of range) at the frames in `bad`, 40 elsewhere.
std::string badFramesTimeline(const test::TempDir& dir, const std::string& bad) {
    std::string tl = dir / "bad.yaml";
    test::writeText(tl, "image: {width: 32, height: 24}\nfps: 10\nframes: 1000\ntracks:\n  camera.fov: {expr: \"" +
                            bad + " ? 500 : 40\"}\n");
    return tl;
}

std::string errorOf(const Timeline& tl) {
    try {
        tl.validateAllFrames();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("sample and animate --frames validate only the frames they render", "[validate][cli]") {
    test::TempDir dir("only");
    std::string tl = badFramesTimeline(dir, "f == 500");
    auto r = runJulia("sample " + tl + " --frame 0");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("fov: 40") != std::string::npos);
    r = runJulia("sample " + tl + " --frame 500");
    CHECK(r.status == 2);
    CHECK(r.output.find("bad.yaml:5:3: error: camera.fov:") != std::string::npos);
    CHECK(r.output.find("at frame 500") != std::string::npos);
    r = runJulia("animate " + tl + " -q --frames 0-1 -o " + (dir / "a/f_%03d.png"));
    CHECK(r.status == 0);
    CHECK(std::filesystem::exists(dir / "a/f_001.png"));
    // A range holding the bad frame is refused before anything is written.
    r = runJulia("animate " + tl + " -q --frames 498-502 -o " + (dir / "b/f_%03d.png"));
    CHECK(r.status == 2);
    CHECK(r.output.find("at frame 500") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "b"));
    r = runJulia("validate " + tl);
    CHECK(r.status == 2);
    CHECK(r.output.find("at frame 500") != std::string::npos);
}

TEST_CASE("validate in parallel reports the first bad frame, as in order, on any thread count", "[validate]") {
    test::TempDir dir("par");
    // Bad frames far apart: the one a parallel run meets first is rarely the first in order.
    Timeline tl = loadTimeline(badFramesTimeline(dir, "f == 977 || f == 613 || f == 71 || f == 999"));
    std::string many = errorOf(tl);
    INFO(many);
    CHECK(many.find("at frame 71 ") != std::string::npos);
    for (int threads : {1, 2, 3, 8}) {
        tbb::task_arena arena(threads);
        std::string got;
        arena.execute([&] { got = errorOf(tl); });
        CHECK(got == many);
    }
    // Each valid frame's scene reaches perFrame once, at its index.
    Timeline ok = loadTimeline(badFramesTimeline(dir, "f < 0"));
    std::vector<int> frames = {3, 5, 700, 999};
    std::vector<double> fov(frames.size(), 0);
    ok.validateFrames(frames, [&](size_t i, const Scene& s) { fov[i] = s.camera.fov + frames[i]; });
    CHECK(fov == std::vector<double>{43, 45, 740, 1039});
}

TEST_CASE("validate reports progress on a long timeline, in order, on stderr", "[validate][cli]") {
    test::TempDir dir("progress");
    test::writeText(dir / "long.yaml", "image: {width: 32, height: 24}\nfps: 1000\nframes: 100000\ntracks:\n"
                                       "  fractal.mu.j: {expr: \"0.1*sin(t)\"}\n");
    // (runShell adds 2>&1 after the group; the inner redirections decide.)
    auto r = test::runShell("(" + std::string(J4D_BINARY) + " validate " + (dir / "long.yaml") + " 2>" + (dir / "err") +
                            " >" + (dir / "out") + ")");
    REQUIRE(r.status == 0);
    std::string err = test::readText(dir / "err");
    INFO(err);
    std::string want;
    for (int i = 1; i <= 10; ++i) want += "validate: " + std::to_string(i * 10000) + " of 100000 frames checked\n";
    CHECK(err == want);
    CHECK(test::readText(dir / "out").find("ok: timeline, 100000 frames") != std::string::npos);
    // A short one says nothing but its result.
    test::writeText(dir / "short.yaml", "fps: 10\nframes: 50\n");
    r = test::runShell("(" + std::string(J4D_BINARY) + " validate " + (dir / "short.yaml") + " 2>" + (dir / "err") +
                       " >/dev/null)");
    CHECK(r.status == 0);
    CHECK(test::readText(dir / "err").empty());
}

TEST_CASE("a timeline's formulas are capped: one at 2000 characters, all at 16000", "[validate][cli]") {
    test::TempDir dir("caps");
    auto formula = [](size_t n) {
        std::string f = "t";
        while (f.size() + 2 <= n) f += "+t";
        while (f.size() < n) f += " ";
        return f;
    };
    // At the caps: accepted.
    std::string ok = "fps: 10\nframes: 5\ntracks:\n";
    const char* keys[] = {"fractal.mu.i", "fractal.mu.j", "fractal.mu.k", "camera.rotate.xw",
                          "camera.rotate.yw", "camera.rotate.zw", "camera.rotate.xy", "camera.rotate.xz"};
    for (const char* k : keys) ok += std::string("  ") + k + ": {expr: \"0.001*(" + formula(1990) + ")\"}\n";
    test::writeText(dir / "ok.yaml", ok);
    auto r = runJulia("validate " + (dir / "ok.yaml"));
    INFO(r.output);
    CHECK(r.status == 0);
    // One formula over its cap, reported at it.
    test::writeText(dir / "long.yaml", "fps: 10\nframes: 5\ntracks:\n  fractal.mu.j: {expr: \"" + formula(2001) + "\"}\n");
    r = runJulia("validate " + (dir / "long.yaml"));
    CHECK(r.status == 2);
    CHECK(r.output.find("long.yaml:4:24: error: tracks.fractal.mu.j.expr: a formula may hold at most 2000 characters, "
                        "this one has 2001") != std::string::npos);
    // Together over the cap: reported at the formula that goes over.
    test::writeText(dir / "many.yaml", ok + "  camera.fov: {keys: [{frame: 0, value: 40}], add: \"" + formula(200) + "\"}\n");
    r = runJulia("validate " + (dir / "many.yaml"));
    CHECK(r.status == 2);
    CHECK(r.output.find("many.yaml:12:") != std::string::npos);
    CHECK(r.output.find("the timeline's formulas hold more than 16000 characters together") != std::string::npos);
}
