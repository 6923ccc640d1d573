// The julia4d binary end to end: scene errors, outputs, stats, shards, resume, sample.

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <regex>
#include <thread>

#include "core/error.h"
#include "core/image.h"
#include "core/process.h"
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

TEST_CASE("scene errors: one line with file:line:column and the key - exit status 2", "[cli][errors]") {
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

TEST_CASE("render writes PNG and EXR with depth and stats", "[cli]") {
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
    // And the same bytes from run to run in the formats OpenImageIO writes, whose headers would
    // otherwise carry the time of writing (EXR's capDate, TIFF's DateTime: to the second).
    const char* stamped[] = {".exr", ".tif"};
    for (const char* ext : stamped)
        REQUIRE(runJulia("render " + scene + " -o " + (dir / (std::string("s1") + ext))).status == 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    for (const char* ext : stamped) {
        REQUIRE(runJulia("render " + scene + " -o " + (dir / (std::string("s2") + ext))).status == 0);
        CHECK(sameFiles(dir / (std::string("s1") + ext), dir / (std::string("s2") + ext)));
    }
}

TEST_CASE("shards end to end: an empty shard is a no-op and bad shards are refused", "[cli][animate]") {
    // Bit-identity of shards is checked in-process (pipeline_test.cpp); here the command itself.
    test::TempDir dir("shard");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl, std::string(SMALL_SCENE) +
                            "fps: 10\nframes: 3\ntracks:\n  mu.i:\n"
                            "    - {frame: 0, value: 0.6}\n    - {frame: 2, value: 0.9}\n");
    auto r = runJulia("animate " + tl + " -q --shard 5/8 -o " + (dir / "sh/f_%03d.png"));
    CHECK(r.status == 0);
    CHECK(r.output.find("note: shard 5/8 of this 3-frame timeline has no frames") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "sh"));
    REQUIRE(runJulia("animate " + tl + " -q --shard 1/8 -o " + (dir / "sh/f_%03d.png")).status == 0);
    CHECK(std::filesystem::exists(dir / "sh/f_001.png"));
    CHECK_FALSE(std::filesystem::exists(dir / "sh/f_000.png"));
    auto bad = runJulia("animate " + tl + " --shard 3/3 -o " + (dir / "x/f_%03d.png"));
    CHECK(bad.status == 2);
    CHECK(bad.output.find("command line: error: --shard") != std::string::npos);
}

TEST_CASE("command-line errors: one shape and exit 2 and nothing created", "[cli][errors]") {
    test::TempDir dir("flags");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl, std::string(SMALL_SCENE) + "fps: 10\nframes: 3\n");
    std::string scene = dir / "s.yaml";
    test::writeText(scene, SMALL_SCENE);
    std::string out = dir / "new";  // no command may create it
    struct Case {
        std::string args, expect;
    };
    std::vector<Case> cases = {
        {"animate " + tl + " --frames 99999999999 -o " + out + "/f_%d.png", "--frames: expected A-B"},
        {"animate " + tl + " --shard 1/99999999999 -o " + out + "/f_%d.png", "--shard: expected I/N"},
        {"animate " + tl + " --threads -3 -o " + out + "/f_%d.png", "--threads: "},
        {"animate " + tl + " --crf 1000 -o " + out + "/a.mp4", "--crf: "},
        {"animate " + tl + " --codec mpeg9 -o " + out + "/a.mp4", "--codec: unknown --codec \"mpeg9\""},
        {"animate " + tl + " -o " + out + "/f_%0999999999d.png",
         "--output: \"" + out + "/f_%0999999999d.png\": the frame number's padding is at most 9 digits"},
        {"animate " + tl + " -o -", "--output: an animation cannot go to stdout"},
        {"animate " + tl + " -o " + out + "/a.mp4 --shard 0/2", "--shard: shards write image sequences"},
        {"animate " + tl + " -o " + out + "/f_%d.png --stats " + dir.path.string(),
         "--stats: " + dir.path.string() + ": is a folder"},
        {"sheet " + tl + " -o " + out + "/s.png --thumb-width 2147483647", "--thumb-width: "},
        {"sample " + tl + " --frame 99999999999", "--frame: "},
        {"encode '" + out + "/f_%05d.png' -o " + out + "/a.mp4 --fps 0", "--fps: expected a rate above 0"},
        {"render " + scene + " --width 99999999999 -o " + out + "/a.png", "--width: "},
        {"render " + scene + " --pixel 1,1, -o " + out + "/a.png", "--pixel: expected x,y"},
        {"render " + scene, "--output: is required"},
        {"render " + scene + " -o " + out + "/a.png --bogus", "--bogus: not expected"},
        // the first extra named, as it was given, not CLI11's list of them last first
        {"animate " + tl + " -o " + out + "/a.mp4 --width 640 --height 360", "--width: not expected here (see --help)\n"},
    };
    for (const auto& c : cases) {
        INFO(c.args);
        auto r = runJulia(c.args);
        INFO(r.output);
        CHECK(r.status == 2);
        CHECK(r.output.rfind("command line: error: " + c.expect, 0) == 0);
        CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}

TEST_CASE("encode is bounded: a stray frame number far away is refused at once", "[cli][errors]") {
    test::TempDir dir("stray");
    Image img(16, 16);
    writeImage(img, dir / "f_0.png");
    writeImage(img, dir / "f_1.png");
    test::writeText(dir / "f_2000000000.png", "x");
    auto r = runJulia("encode '" + (dir / "f_%d.png") + "' -q -o " + (dir / "a.mp4"));
    CHECK(r.status == 2);  // bad input (issue 34: was 1)
    CHECK(r.output.find("f_2000000000.png: error: frame numbers above 99999999 are not read") != std::string::npos);
    std::filesystem::remove(dir / "f_2000000000.png");
    writeImage(img, dir / "f_9000000.png");
    r = runJulia("encode '" + (dir / "f_%d.png") + "' -q -o " + (dir / "a.mp4"));
    CHECK(r.status == 2);
    CHECK(r.output.find("frames 0 to 9000000 are more than 1000000 frames") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "a.mp4"));
}

TEST_CASE("stdout and devices: - and /dev/stdout and /dev/full are written in place", "[cli]") {
    test::TempDir dir("special");
    std::string scene = dir / "s.yaml";
    test::writeText(scene, SMALL_SCENE);
    auto r = runJulia("render " + scene + " -o " + (dir / "a.png") + " --stats -");
    REQUIRE(r.status == 0);
    CHECK(r.output.find("\"rays\": 1728") != std::string::npos);
    r = runJulia("render " + scene + " -o " + (dir / "b.png") + " --stats /dev/stdout");
    REQUIRE(r.status == 0);
    CHECK(r.output.find("\"rays\": 1728") != std::string::npos);
    CHECK(std::filesystem::is_symlink("/dev/stdout"));
    r = runJulia("render " + scene + " -o " + (dir / "c.png") + " --stats /dev/full");
    CHECK(r.status == 1);
    CHECK(r.output.find("cannot write /dev/full: No space left on device") != std::string::npos);
    CHECK(std::filesystem::is_character_file("/dev/full"));
    // A PNG on stdout, byte for byte the file.
    r = runJulia("render " + scene + " -o - 2>/dev/null");
    REQUIRE(r.status == 0);
    CHECK(r.output == test::readText(dir / "a.png"));
    CHECK(tempFiles(dir.path.string()) == 0);
}

TEST_CASE("a full disk makes animate fail and leaves no frame under its final name", "[cli][animate]") {
    test::TempDir dir("fulldisk");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl, std::string(SMALL_SCENE) + "fps: 10\nframes: 3\n");
    for (const char* ext : {"png", "jpg"}) {
        INFO(ext);
        // Files are limited to 1 KiB (ulimit -f counts 512-byte blocks in sh) and SIGXFSZ is
        // ignored, so writes fail with EFBIG as on a full disk.
        auto r =
            runJulia("animate " + tl + " -q -o " + (dir / "out/f_%d.") + ext + " 2>&1 --stats " + (dir / "st.json"));
        REQUIRE(r.status == 0);  // without the limit it works
        std::filesystem::remove_all(dir / "out");
        std::string cmd = "trap '' XFSZ; ulimit -f 2; exec " + std::string(J4D_BINARY) + " animate " + tl + " -q -o " +
                          (dir / "out/f_%d.") + ext;
        r = test::runShell(cmd);
        INFO(r.output);
        CHECK(r.status == 1);
        CHECK(r.output.find("File too large") != std::string::npos);
        if (std::filesystem::exists(dir / "out")) CHECK(std::filesystem::is_empty(dir / "out"));
    }
}

TEST_CASE("a second Ctrl-C aborts at once and leaves nothing half-written", "[cli][animate]") {
    test::TempDir dir("twice");
    std::string tl = dir / "tl.yaml";
    // A quick first frame (1 sample a pixel: fractions of a second, seconds under the sanitizers),
    // then slow ones (every pixel at 64 samples: ten seconds each on one thread), so the first
    // Ctrl-C alone would wait for the frame in hand and the second one finds the run still going.
    test::writeText(tl,
                    "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 1280, height: 960, adaptive: false}\n"
                    "march: {z_resolution: 4000}\nfps: 10\nframes: 50\ntracks:\n  image.samples:\n"
                    "    - {frame: 0, value: 1, interp: step}\n    - {frame: 1, value: 64}\n");
    pid_t pid = test::spawnJulia({"animate", tl, "--threads", "1", "-o", dir / "out/f_%03d.png"}, dir / "log");
    REQUIRE(
        test::waitUntil([&] { return test::readText(dir / "log").find("frame 0 done") != std::string::npos; }, 60000));
    ::kill(pid, SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ::kill(pid, SIGINT);
    int status = test::waitChild(pid);
    std::string log = test::readText(dir / "log");
    INFO(log);
    CHECK(status == 130);
    CHECK(log.find("julia4d: aborted") != std::string::npos);
    CHECK(tempFiles(dir / "out") == 0);
    for (const auto& e : std::filesystem::directory_iterator(dir / "out"))
        CHECK(readImage(e.path().string()).width == 1280);
}

TEST_CASE("a video refuses a timeline that changes the image size", "[cli][animate]") {
    test::TempDir dir("vsize");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl, std::string(SMALL_SCENE) +
                            "fps: 10\nframes: 4\ntracks:\n  image.height:\n"
                            "    - {frame: 0, value: 36}\n    - {frame: 3, value: 60}\n");
    auto r = runJulia("animate " + tl + " -q -o " + (dir / "x.mp4"));
    CHECK(r.status == 2);
    CHECK(r.output.find("tl.yaml:7:3: error: image.height: a video has one frame size") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "x.mp4"));
    CHECK(tempFiles(dir.path.string()) == 0);
    // An image sequence may change size.
    CHECK(runJulia("animate " + tl + " -q -o " + (dir / "f_%d.png")).status == 0);
}

TEST_CASE("resume after a kill completes the animation with nothing lost", "[cli][animate]") {
    test::TempDir dir("resume");
    std::string tl = dir / "tl.yaml";
    test::writeText(
        tl,
        "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 160, height: 120, samples: 4}\nfps: 10\nframes: 60\n"
        "tracks:\n  camera.rotate.xz:\n    - {frame: 0, value: 0, interp: linear}\n    - {frame: 60, value: 90}\n");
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
    CHECK(before < 60);
    auto r = runJulia("animate " + tl + " --resume -o " + (dir / "out/f_%03d.png") + " --stats " + (dir / "st.json"));
    REQUIRE(r.status == 0);
    std::string st = test::readText(dir / "st.json");
    CHECK(st.find("\"rendered\": " + std::to_string(60 - before)) != std::string::npos);
    CHECK(tempFiles(dir / "out") == 0);  // what the killed run had half-written is gone
    for (int f = 0; f < 60; ++f) {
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

TEST_CASE("docs/scene-keys.md's key table is what julia4d keys prints", "[cli][docs]") {
    // The table between the page's markers is scripts/update-scene-keys.sh's copy of the
    // registry: a key added, removed or changed since makes it stale.
    auto r = runJulia("keys");
    REQUIRE(r.status == 0);
    const std::string page = test::readText(test::sourcePath("docs/scene-keys.md"));
    const std::string begin = "<!-- generated by scripts/update-scene-keys.sh", end = "<!-- end of generated table -->";
    const size_t b = page.find(begin), e = page.find("\n" + end);
    REQUIRE(b != std::string::npos);
    REQUIRE(e != std::string::npos);
    const size_t first = page.find('\n', b) + 1;
    std::string table = page.substr(first, e + 1 - first), keys = r.output;
    if (!keys.empty() && keys.back() != '\n') keys += '\n';
    INFO("run scripts/update-scene-keys.sh build/julia4d");
    CHECK(table == keys);
    CHECK(std::count(keys.begin(), keys.end(), '\n') > 30);
}

TEST_CASE("the README's ten-line timeline is valid, and its still and timeline commands run", "[cli][docs]") {
    // The README's first examples: what a newcomer types must work as the page says.
    const std::string readme = test::readText(test::sourcePath("README.md"));
    std::smatch m;
    REQUIRE(std::regex_search(readme, m, std::regex("## A timeline in ten lines[\\s\\S]*?```yaml\n([\\s\\S]*?)```")));
    const std::string yaml = m[1];
    CHECK(std::count(yaml.begin(), yaml.end(), '\n') == 10);
    test::TempDir dir("readme");
    test::writeText(dir / "orbit.yaml", yaml);
    auto r = runJulia("validate " + (dir / "orbit.yaml"));
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("ok: timeline, 120 frames at 30 fps, 2 tracks, 640x360") != std::string::npos);
    CHECK(r.output.find("warning") == std::string::npos);
    REQUIRE(readme.find("./build/julia4d render examples/default.yaml -o default.png --width 640 --height 360") !=
            std::string::npos);
    r = runJulia("render " + test::sourcePath("examples/default.yaml") + " -o " + (dir / "default.png") +
                 " --width 64 --height 36");
    CHECK(r.status == 0);
    CHECK(readImage(dir / "default.png").width == 64);
}

TEST_CASE("render --pixel prints one ray's march with no -o, and with -o writes the image too", "[cli]") {
    test::TempDir dir("pixel");
    const std::string fig5 = test::sourcePath("examples/fig5.yaml");
    auto r = runJulia("render " + fig5 + " --pixel 320,240");
    REQUIRE(r.status == 0);
    CHECK(r.output.find("pixel: [320, 240]") != std::string::npos);
    CHECK(r.output.find("hit: true") != std::string::npos);
    CHECK(r.output.find("iterations: ") != std::string::npos);
    CHECK(runJulia("render " + fig5 + " --pixel 999,1").status == 2);
    // -o as well: the trace, and the image it names (it used to be demanded and then not written).
    r = runJulia("render " + fig5 + " --width 64 --height 48 --pixel 32,24 -o " + (dir / "a.png"));
    REQUIRE(r.status == 0);
    CHECK(r.output.find("pixel: [32, 24]") != std::string::npos);
    CHECK(std::filesystem::file_size(dir / "a.png") > 100);
    r = runJulia("render " + fig5 + " --pixel 32,24 -o -");
    CHECK(r.status == 2);
    CHECK(r.output.find("command line: error: --pixel: ") != std::string::npos);
    // Neither: -o is required, as before.
    r = runJulia("render " + fig5);
    CHECK(r.status == 2);
    CHECK(r.output.find("command line: error: --output: is required") != std::string::npos);
}

TEST_CASE("studio's --threads is checked like every command's", "[cli]") {
    auto r = runJulia("studio --threads 5000");
    CHECK(r.status == 2);
    CHECK(r.output.find("command line: error: --threads: ") != std::string::npos);
}

TEST_CASE("validate warns, at the key that moves the eye, about frames with the eye inside the set", "[cli]") {
    test::TempDir dir("eye");
    // mu = 0: the set is the unit ball, so z = 0.5 is inside and z = 3 is not.
    test::writeText(dir / "in.yaml", "fractal: {mu: [0, 0, 0, 0]}\ncamera: {position: [0, 0, 0.5, 0]}\n");
    auto r = runJulia("validate " + (dir / "in.yaml"));
    CHECK(r.status == 0);
    CHECK(r.output.find("in.yaml:2:20: warning: camera.position: the eye is inside the set;") != std::string::npos);
    test::writeText(dir / "out.yaml", "fractal: {mu: [0, 0, 0, 0]}\ncamera: {position: [0, 0, 3, 0]}\n");
    r = runJulia("validate " + (dir / "out.yaml"));
    CHECK(r.status == 0);
    CHECK(r.output.find("warning") == std::string::npos);
    // The eye flies from z = 3 to z = 0.2 over frames 0-19: inside (|z| <= 1) from frame 13 on.
    test::writeText(dir / "tl.yaml",
                    "scene: out.yaml\nfps: 10\nframes: 20\ntracks:\n  camera.position.z:\n"
                    "    - {frame: 0, value: 3}\n    - {frame: 19, value: 0.2}\n");
    r = runJulia("validate " + (dir / "tl.yaml"));
    CHECK(r.status == 0);
    CHECK(r.output.find("tl.yaml:5:3: warning: camera.position: the eye is inside the set in frames 13-19;") !=
          std::string::npos);
}

TEST_CASE("bench --ab times two builds in turn, row by row", "[cli][bench]") {
    // The build against itself: the same rows on both sides, the same work (iterations).
    test::TempDir dir("bench-ab");
    const std::string json = dir / "ab.json", rows = " --quick --threads 1 --rows 'fig. 5, hybrid'";
    auto r = runJulia("bench" + rows + " --ab " + J4D_BINARY + " --rounds 2 --json " + json);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("2 rounds, 1 thread(s)") != std::string::npos);
    CHECK(std::regex_search(r.output, std::regex("paper fig\\. 5, hybrid z2000 +[0-9.]+ +[0-9.]+ +[0-9.]+x +[0-9.]+-[0-9.]+x "
                                                 "+[0-9.]+x +same\\n")));
    CHECK(r.output.find("poststep") == std::string::npos);
    const std::string text = test::readText(json);
    CHECK(text.find("\"rounds\": 2") != std::string::npos);
    CHECK(text.find("\"same_work\": true") != std::string::npos);
    std::smatch m;
    REQUIRE(std::regex_search(text, m, std::regex("\"other_seconds\": ([0-9.e+-]+)")));
    CHECK(std::stod(m[1]) > 0);
    // No such program: exit 2, naming the flag. A program that writes no report: a failure, not 0.
    auto missing = runJulia("bench" + rows + " --ab " + (dir / "nothing"));
    CHECK(missing.status == 2);
    CHECK(missing.output.find("--ab") != std::string::npos);
    auto other = runJulia("bench" + rows + " --ab /bin/true --rounds 1");
    CHECK(other.status == 1);
    CHECK(other.output.find("wrote no report") != std::string::npos);
    // --rounds means nothing without --ab.
    CHECK(runJulia("bench" + rows + " --rounds 2").status == 2);
}

TEST_CASE("bench measures the rows asked for and --compare reads its own JSON back", "[cli][bench]") {
    test::TempDir dir("bench");
    const std::string json = dir / "run.json", rows = " --quick --threads 1 --rows 'fig. 5, hybrid'";
    auto r = runJulia("bench" + rows + " --json " + json);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("paper fig. 5, hybrid z2000") != std::string::npos);
    CHECK(r.output.find("poststep") == std::string::npos);  // only the rows that match
    const std::string text = test::readText(json);
    std::smatch m;
    REQUIRE(std::regex_search(text, m, std::regex("\"kernel_iterations_per_second\": ([0-9.e+]+)")));
    CHECK(std::stod(m[1]) > 1e8);
    // The row's share of the kernel rate: its iterations per second over the machine's.
    REQUIRE(std::regex_search(text, m, std::regex("\"kernel_fraction\": ([0-9.e+-]+)")));
    CHECK(std::stod(m[1]) > 0);
    CHECK(std::stod(m[1]) < 1);
    // The depth pass's share of the frame: a part of it, not all (the shading pass follows).
    REQUIRE(std::regex_search(text, m, std::regex("\"depth_pass_fraction\": ([0-9.e+-]+)")));
    CHECK(std::stod(m[1]) > 0);
    CHECK(std::stod(m[1]) < 1);
    REQUIRE(std::regex_search(text, m, std::regex("\"iterations\": ([0-9]+)")));
    CHECK(std::stoull(m[1]) > 0);
    // Against the kept run: the row's speed-up (old seconds / new seconds) at the end of its line.
    auto again = runJulia("bench" + rows + " --compare " + json);
    REQUIRE(again.status == 0);
    CHECK(std::regex_search(again.output, std::regex("paper fig\\. 5, hybrid z2000 [^\\n]* [0-9]+\\.[0-9]{2}x\\n")));
    // A file that is no bench report: exit 2, naming the flag.
    test::writeText(dir / "other.json", "{\"rows\": 3}\n");
    auto bad = runJulia("bench" + rows + " --compare " + (dir / "other.json"));
    CHECK(bad.status == 2);
    CHECK(bad.output.find("--compare") != std::string::npos);
}

TEST_CASE("the spawn helper passes each argument as it is, and reports status, signals and failures", "[cli][process]") {
    // A word with a space and both quotes reaches the child as one argument: no shell between.
    const std::string odd = "a b'c\"d $HOME";
    CHECK(runProcess({"/bin/sh", "-c", "test \"$1\" = 'a b'\"'\"'c\"d $HOME' && test $# = 1", "sh", odd}) == 0);
    CHECK(runProcess({"/bin/sh", "-c", "exit 3"}) == 3);
    CHECK(runProcess({"/bin/sh", "-c", "kill -9 $$"}) == 128 + 9);
    CHECK(runProcess({"sh", "-c", "exit 0"}) == 0);  // found in PATH
    CHECK(runProcess({"/bin/sh", "-c", "echo out; echo err >&2"}, {.nullOutput = true, .nullErrors = true}) == 0);
    CHECK_THROWS_WITH(runProcess({"/no/such/program", "x"}),
                      Catch::Contains("cannot start /no/such/program x: No such file or directory"));
    CHECK(commandLine({"a", "b c"}) == "a b c");
}
