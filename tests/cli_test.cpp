// The julia4d binary end to end: scene errors, outputs, stats, shards, resume, sample.

#include <catch2/catch.hpp>
#include <csignal>
#include <regex>
#include <thread>

#include "io/image_io.h"
#include "util.h"

using namespace j4d;
using test::runJulia;

namespace {

const char* SMALL_SCENE =
    "fractal: {mu: [-0.2, 0.8, 0, 0]}\nmarch: {z_resolution: 300}\nimage: {width: 48, height: 36}\n";

/// Renders a scene file with the given YAML, expecting failure; returns the output.
test::RunResult renderBad(const test::TempDir& dir, const std::string& yaml, const std::string& extra = "") {
    std::string scene = dir / "bad.yaml";
    test::writeText(scene, yaml);
    std::string out = dir / "bad.png";
    auto r = runJulia("render " + scene + " -o " + out + " " + extra);
    CHECK(r.status == 2);
    CHECK_FALSE(std::filesystem::exists(out));  // nothing half-written
    // One line.
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    return r;
}

bool sameFiles(const std::string& a, const std::string& b) {
    return test::readText(a) == test::readText(b);
}

/// Leftover temporary files ("dir/.name.tmp-PID.ext") in a folder.
int tempFiles(const std::string& dir) {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
    return n;
}

}  // namespace

TEST_CASE("scene errors: one line, file:line:column, the key, exit status 2", "[cli][errors]") {
    test::TempDir dir("errors");
    struct Case {
        std::string yaml, extra, expect;
    };
    std::vector<Case> cases = {
        {"fractal:\n  mu: [0, 0, 0, 0]\n  max_iteration: 8\n", "",
         ":3:3: error: fractal.max_iteration: unknown key (did you mean max_iterations?)"},
        {"camera:\n  fov: wide\n", "", ":2:8: error: camera.fov: expected a number, got \"wide\""},
        {"camera:\n  position: [0, 0, 3]\n", "",
         ":2:13: error: camera.position: expected a list of 4 numbers, got a list of 3"},
        {"fractal: {bailout: .nan}\n", "", "fractal.bailout: expected a finite number"},
        {"image: {width: 0, height: 10}\n", "", ":1:16: error: image.width: 0 is out of range"},
        {"image: {width: -5, height: 10}\n", "", "image.width: -5 is out of range"},
        {"image: {width: 100000, height: 100000}\n", "", "image.width: 100000 is out of range"},
        {"image: {width: 12000, height: 12000}\n", "", "more than 100 megapixels"},
        {"camera: {position: [1, 2, 3, 4], target: [1, 2, 3, 4]}\n", "",
         ":1:20: error: camera.position: position and target are the same point"},
        {"camera: {up: [0, 0, 1, 0]}\n", "", ":1:14: error: camera.up: is parallel to the viewing direction"},
        {"camera: {limbo: [0, 0, 2, 0]}\n", "", ":1:17: error: camera.limbo: is parallel to the viewing direction"},
        {"march: {method: bisect}\n", "", "march.method: expected one of fixed poststep de hybrid, got \"bisect\""},
        {"march: {z_resolution: 2.5}\n", "", "march.z_resolution: expected a whole number"},
        {"march: {near: 3, far: 2}\n", "", "march.far: must be greater than march.near"},
        {"camera: [1, 2]\n", "", ":1:9: error: camera: expected a map of keys, got a list of 2"},
        {"fractal: {mu: [0, 0, 0, 0]\n", "", "error: YAML syntax"},
        {"fractal: {mu: [0, 0, 0, 0]}\nfractal: {max_iterations: 3}\n", "", ":2:1: error: fractal: duplicate key"},
        {SMALL_SCENE, "--set camera.fov=abc", "--set 1:1:12: error: camera.fov: expected a number, got \"abc\""},
        {SMALL_SCENE, "--set camera.positon.w=1",
         "--set 1:1:1: error: camera.positon.w: unknown key (did you mean camera.position.w?)"},
        {SMALL_SCENE, "--set fractal.mu=[1,2]",
         "--set 1:1:12: error: fractal.mu: expected a list of 4 numbers, got a list of 2"},
        {SMALL_SCENE, "--set camera.target=[0,0,3,0]", "camera.position: position and target are the same point"},
    };
    for (const auto& c : cases) {
        INFO(c.yaml << " " << c.extra);
        auto r = renderBad(dir, c.yaml, c.extra);
        INFO(r.output);
        CHECK(r.output.find(c.expect) != std::string::npos);
    }
    auto r = runJulia("render " + (dir / "missing.yaml") + " -o " + (dir / "x.png"));
    CHECK(r.status == 2);
    CHECK(r.output.find("missing.yaml: error: cannot open the file") != std::string::npos);
}

TEST_CASE("render writes PNG, EXR with depth, and stats", "[cli]") {
    test::TempDir dir("render");
    std::string scene = dir / "s.yaml";
    test::writeText(scene, SMALL_SCENE);
    auto r = runJulia("render " + scene + " -o " + (dir / "a.png") + " --stats " + (dir / "a.json") +
                      " --set camera.position.w=0.25 --width 40 --height 30");
    REQUIRE(r.status == 0);
    LoadedImage png = readImage(dir / "a.png");
    CHECK(png.width == 40);
    CHECK(png.height == 30);
    CHECK(png.channels == 3);
    std::string json = test::readText(dir / "a.json");
    for (const char* key : {"\"width\": 40", "\"height\": 30", "\"rays\": 1200", "\"hits\"", "\"iterations\"",
                            "\"seconds\"", "\"samples\"", "\"refined_fraction\""})
        CHECK(json.find(key) != std::string::npos);
    REQUIRE(runJulia("render " + scene + " -o " + (dir / "a.exr") + " --passes none").status == 0);
    LoadedImage exr = readImage(dir / "a.exr");
    REQUIRE(exr.channels == 5);
    CHECK(exr.names == std::vector<std::string>{"R", "G", "B", "A", "Z"});
    int hits = 0, misses = 0;
    for (int i = 0; i < exr.width * exr.height; ++i) {
        float a = exr.pixels[i * 5 + 3], z = exr.pixels[i * 5 + 4];
        if (a == 0) {
            CHECK(std::isinf(z));
            ++misses;
        } else {
            CHECK(z > 1.0f);
            CHECK(z < 4.0f);
            ++hits;
        }
    }
    CHECK(hits > 100);
    CHECK(misses > 100);
    CHECK(tempFiles(dir.path.string()) == 0);
    // By default an EXR also carries the compositing passes, named as Nuke and Blender read layers.
    REQUIRE(runJulia("render " + scene + " -o " + (dir / "p.exr")).status == 0);
    LoadedImage full = readImage(dir / "p.exr");
    REQUIRE(full.channels > 13);
    std::vector<std::string> head(full.names.begin(), full.names.begin() + 13);
    CHECK(head == std::vector<std::string>{"R", "G", "B", "A", "Z", "N.x", "N.y", "N.z", "N.w", "P.x", "P.y", "P.z",
                                           "P.w"});
    CHECK(std::find(full.names.begin(), full.names.end(), "diffuse.R") != full.names.end());
    CHECK(std::find(full.names.begin(), full.names.end(), "specular.B") != full.names.end());
    for (int i = 0; i < full.width * full.height; ++i) {
        const float* px = &full.pixels[size_t(i) * full.channels];
        double n = std::sqrt(px[5] * px[5] + px[6] * px[6] + px[7] * px[7] + px[8] * px[8]);
        if (px[3] == 0)
            CHECK(n == 0);
        else
            CHECK(n == Approx(1).margin(1e-5));
    }
    // A bad --passes is a one-line input error.
    auto bad = runJulia("render " + scene + " -o " + (dir / "b.exr") + " --passes some");
    CHECK(bad.status == 2);
    CHECK(bad.output.find("command line: error: --passes:") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "b.exr"));
    // The same scene and the same output, whatever the thread count.
    REQUIRE(runJulia("render " + scene + " -o " + (dir / "t1.png") + " --threads 1").status == 0);
    REQUIRE(runJulia("render " + scene + " -o " + (dir / "t2.png") + " --threads 2").status == 0);
    CHECK(sameFiles(dir / "t1.png", dir / "t2.png"));
}

TEST_CASE("shards together are the whole animation, bit for bit", "[cli][animate]") {
    test::TempDir dir("shard");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl, std::string(SMALL_SCENE) +
                            "fps: 10\nframes: 9\ntracks:\n  mu.i:\n"
                            "    - {frame: 0, value: 0.6}\n    - {frame: 8, value: 0.9}\n");
    REQUIRE(runJulia("animate " + tl + " -q -o " + (dir / "full/f_%03d.png")).status == 0);
    for (int i = 0; i < 3; ++i)
        REQUIRE(runJulia("animate " + tl + " -q --threads 1 --shard " + std::to_string(i) + "/3 -o " +
                         (dir / "sh/f_%03d.png"))
                    .status == 0);
    for (int f = 0; f < 9; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "f_%03d.png", f);
        INFO(name);
        CHECK(sameFiles(dir / ("full/" + std::string(name)), dir / ("sh/" + std::string(name))));
    }
    // --frames selects an inclusive range.
    REQUIRE(runJulia("animate " + tl + " -q --frames 2-4 -o " + (dir / "part/f_%03d.png")).status == 0);
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "part")) n += e.path().extension() == ".png";
    CHECK(n == 3);
    CHECK(std::filesystem::exists(dir / "part/f_002.png"));
    CHECK(std::filesystem::exists(dir / "part/f_004.png"));
    auto bad = runJulia("animate " + tl + " --shard 3/3 -o " + (dir / "x/f_%03d.png"));
    CHECK(bad.status == 2);
    CHECK(bad.output.find("--shard") != std::string::npos);
}

TEST_CASE("resume after a kill completes the animation with nothing lost", "[cli][animate]") {
    test::TempDir dir("resume");
    std::string tl = dir / "tl.yaml";
    test::writeText(
        tl,
        "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 160, height: 120}\nfps: 10\nframes: 120\n"
        "tracks:\n  camera.rotate.xz:\n    - {frame: 0, value: 0, interp: linear}\n    - {frame: 120, value: 90}\n");
    REQUIRE(runJulia("animate " + tl + " -q -o " + (dir / "ref/f_%03d.png")).status == 0);
    // Start a run, kill it hard once some frames are there.
    pid_t pid = test::spawnJulia({"animate", tl, "-q", "--threads", "1", "-o", dir / "out/f_%03d.png"}, dir / "log");
    auto countFrames = [&] {
        int n = 0;
        if (std::filesystem::exists(dir / "out"))
            for (const auto& e : std::filesystem::directory_iterator(dir / "out"))
                n += e.path().extension() == ".png" && e.path().filename().string()[0] != '.';
        return n;
    };
    test::waitUntil([&] { return countFrames() >= 5; });
    ::kill(pid, SIGKILL);
    CHECK(test::waitChild(pid) == 128 + SIGKILL);
    int before = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "out"))
        if (e.path().filename().string()[0] != '.') {
            ++before;
            // Every frame under its final name is complete: it reads back whole.
            CHECK(readImage(e.path().string()).width == 160);
        }
    CHECK(before >= 5);
    CHECK(before < 120);
    auto r = runJulia("animate " + tl + " --resume -o " + (dir / "out/f_%03d.png") + " --stats " + (dir / "st.json"));
    REQUIRE(r.status == 0);
    std::string st = test::readText(dir / "st.json");
    CHECK(st.find("\"rendered\": " + std::to_string(120 - before)) != std::string::npos);
    CHECK(tempFiles(dir / "out") == 0);  // what the killed run had half-written is gone
    for (int f = 0; f < 120; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "f_%03d.png", f);
        CHECK(sameFiles(dir / ("ref/" + std::string(name)), dir / ("out/" + std::string(name))));
    }
}

TEST_CASE("sample prints a scene that renders exactly like the frame", "[cli][animate]") {
    test::TempDir dir("sample");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl, std::string(SMALL_SCENE) +
                            "fps: 7\nframes: 12\ntracks:\n  mu:\n"
                            "    - {frame: 0, value: [-0.2, 0.8, 0, 0]}\n    - {frame: 5, value: [-0.3, 0.7, 0.1, 0]}\n"
                            "    - {frame: 11, value: [-0.1, 0.75, 0, 0.1]}\n  camera.rotate.yw:\n"
                            "    - {time: 0, value: 0, interp: ease}\n    - {time: 1.5, value: 33.3}\n");
    auto s = runJulia("sample " + tl + " --frame 7");
    REQUIRE(s.status == 0);
    test::writeText(dir / "f7.yaml", s.output);
    REQUIRE(runJulia("render " + (dir / "f7.yaml") + " -o " + (dir / "sampled.png")).status == 0);
    REQUIRE(runJulia("animate " + tl + " -q --frames 7 -o " + (dir / "anim_%d.png")).status == 0);
    CHECK(sameFiles(dir / "sampled.png", dir / "anim_7.png"));
    CHECK(runJulia("validate " + tl).status == 0);
    CHECK(runJulia("validate " + (dir / "f7.yaml")).status == 0);
}

TEST_CASE("the shipped timelines render at --preview", "[cli][animate]") {
    test::TempDir dir("preview");
    for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("timelines"))) {
        if (entry.path().extension() != ".yaml") continue;
        std::string name = entry.path().stem().string();
        INFO(name);
        // Every tenth frame keeps the suite fast; the test above shows shards equal a full run.
        auto r = runJulia("animate " + entry.path().string() + " --preview -q --shard 0/10 -o " +
                          (dir / (name + "/f_%04d.png")));
        INFO(r.output);
        REQUIRE(r.status == 0);
        LoadedImage img = readImage(dir / (name + "/f_0000.png"));
        CHECK(img.width == 320);
        CHECK(img.height == 180);
    }
    auto r = runJulia("sheet " + test::sourcePath("timelines/w-sweep.yaml") + " -o " + (dir / "sheet.png") +
                      " --count 6 --thumb-width 96");
    REQUIRE(r.status == 0);
    LoadedImage sheet = readImage(dir / "sheet.png");
    CHECK(sheet.width == 5 * 4 + 4 * 96);  // 4 columns between and beside 4-pixel gaps
}

TEST_CASE("the README's key table is what julia4d keys prints", "[cli][docs]") {
    auto r = runJulia("keys");
    REQUIRE(r.status == 0);
    std::string readme = test::readText(test::sourcePath("README.md"));
    std::istringstream lines(r.output);
    int n = 0;
    for (std::string line; std::getline(lines, line); ++n) {
        INFO(line);
        CHECK(readme.find(line) != std::string::npos);
    }
    CHECK(n > 30);
}

TEST_CASE("render --pixel prints one ray's march", "[cli]") {
    auto r = runJulia("render " + test::sourcePath("examples/fig5.yaml") + " -o /tmp/unused.png --pixel 320,240");
    REQUIRE(r.status == 0);
    CHECK(r.output.find("pixel: [320, 240]") != std::string::npos);
    CHECK(r.output.find("hit: true") != std::string::npos);
    CHECK(r.output.find("iterations: ") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists("/tmp/unused.png"));
    CHECK(runJulia("render " + test::sourcePath("examples/fig5.yaml") + " -o x.png --pixel 999,1").status == 2);
}
