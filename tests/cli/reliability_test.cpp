// Issue 34 (reliability, round three), the inputs that broke a promise: labels on tiny
// thumbnails, blank flags, limits off by one, encode's exit status, FIFOs and devices in place of
// files, library noise, SIGXFSZ, outputs that collide with inputs, keys that do nothing.

#include <catch2/catch.hpp>
#include <filesystem>
#include <sys/stat.h>

#include "core/image.h"
#include "io/image_io.h"
#include "util.h"

using namespace j4d;
using test::runJulia;
using test::runShell;

namespace {

namespace fs = std::filesystem;

const char* TINY_TIMELINE =
    "fractal: {mu: [-0.2, 0.8, 0, 0], max_iterations: 6}\nmarch: {z_resolution: 64}\n"
    "image: {width: 32, height: 24}\nfps: 10\nframes: 3\n"
    "tracks:\n  camera.fov: {keys: [{time: 0, value: 40}, {time: 0.2, value: 44}]}\n";

/// Lines of `text` (a last line without '\n' counts).
int lineCount(const std::string& text) {
    int n = int(std::count(text.begin(), text.end(), '\n'));
    return n + (!text.empty() && text.back() != '\n');
}

/// Files whose name holds ".tmp-" under `dir`, at any depth.
int temporaries(const std::string& dir) {
    int n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
    return n;
}

}  // namespace

TEST_CASE("sheet: labels on thumbnails shorter than the label stay inside them", "[reliability][sheet]") {
    // Issue 34 item 1: --thumb-width 8-16 gave thumbnails under 10 px tall, and the label started
    // above the sheet's first row (heap corruption, exit 139).
    test::TempDir dir("sheet-tiny");
    std::string tl = dir / "t.yaml";
    test::writeText(tl, TINY_TIMELINE);
    for (int w : {8, 9, 12, 16}) {
        for (const char* ext : {".png", ".jpg", ".exr"}) {
            std::string out = dir / ("s" + std::to_string(w) + ext);
            auto r = runJulia("sheet " + tl + " -o " + out + " --count 2 --thumb-width " + std::to_string(w));
            INFO(w << ext << ": " << r.output);
            REQUIRE(r.status == 0);
            LoadedImage img = readImage(out);
            CHECK(img.width == 2 * w + 3 * 4);
            CHECK(img.height == std::max(8, int(std::lround(w * 24 / 32.0))) + 2 * 4);  // at least 8 pixels tall
        }
        auto r = runShell("{ " + std::string(J4D_BINARY) + " sheet " + tl + " -o - --count 2 --thumb-width " +
                          std::to_string(w) + " > " + (dir / "stdout.png") + "; }");
        INFO(r.output);
        CHECK(r.status == 0);
        CHECK(readImage(dir / "stdout.png").width == 2 * w + 3 * 4);
    }
    // The gap between thumbnails keeps the sheet's grey: no label reached over it.
    LoadedImage img = readImage(dir / "s8.exr");
    for (int y = 0; y < img.height; ++y)
        for (int x : {0, 1, 2, 3, 12, 13, 14, 15}) CHECK(img.pixels[size_t(y * img.width + x) * img.channels] == Approx(0.18f));
}

TEST_CASE("every flag given an empty value is refused by name", "[reliability][cli]") {
    // Issue 34 item 8: --shard "", --pixel "" ... ran as if the flag were absent (exit 0).
    test::TempDir dir("empty-flags");
    std::string tl = dir / "t.yaml", scene = dir / "s.yaml";
    test::writeText(tl, TINY_TIMELINE);
    test::writeText(scene, "image: {width: 16, height: 12}\nmarch: {z_resolution: 32}\n");
    struct Case {
        std::string args, flag;
    };
    std::vector<Case> cases = {
        {"animate " + tl + " -q -o " + dir / "f_%03d.png" + " --shard ''", "--shard"},
        {"animate " + tl + " -q -o " + dir / "f_%03d.png" + " --frames ''", "--frames"},
        {"animate " + tl + " -q -o " + dir / "f_%03d.png" + " --stats ''", "--stats"},
        {"animate " + tl + " -q -o " + dir / "v.mp4" + " --keep-frames ''", "--keep-frames"},
        {"animate " + tl + " -q -o " + dir / "v.mp4" + " --audio-codec ''", "--audio-codec"},
        {"animate " + tl + " -q -o " + dir / "v.mp4" + " --codec ''", "--codec"},
        {"animate " + tl + " -q -o " + dir / "v.mp4" + " --pix-fmt ''", "--pix-fmt"},
        {"render " + scene + " -o " + dir / "a.png" + " --pixel ''", "--pixel"},
        {"render " + scene + " -o " + dir / "a.png" + " --stats ''", "--stats"},
        {"render " + scene + " -o " + dir / "a.png" + " --set ''", "--set"},
        {"render " + scene + " -o ''", "--output"},
        {"render '' -o " + dir / "a.png", "scene"},
        {"encode " + dir / "f_%03d.png" + " -o " + dir / "v.mp4" + " --timeline ''", "--timeline"},
        {"bench --rows '' --quick", "--rows"},
    };
    for (const auto& c : cases) {
        auto r = runJulia(c.args);
        INFO(c.args << "\n" << r.output);
        CHECK(r.status == 2);
        CHECK(r.output == "command line: error: " + c.flag + ": expected a value, got an empty one\n");
    }
    CHECK(fs::is_empty(dir.path / "") == false);
    CHECK_FALSE(fs::exists(dir / "a.png"));
    CHECK_FALSE(fs::exists(dir / "v.mp4"));
    CHECK_FALSE(fs::exists(dir / "f_000.png"));
}

TEST_CASE("a duration that rounds to one frame over the limit is refused", "[reliability][timeline]") {
    // Issue 34 item 8: fps 1000 and duration 1000.0005 gave 1,000,001 frames.
    test::TempDir dir("frame-cap");
    std::string tl = dir / "t.yaml";
    test::writeText(tl, "fps: 1000\nduration: 1000.0005\n");
    auto r = runJulia("validate " + tl);
    CHECK(r.status == 2);
    CHECK(r.output == tl + ":2:11: error: duration: 1000.0005 s at 1000 fps is 1000001 frames, more than the limit of "
                           "1000000\n");
    test::writeText(tl, "fps: 1000\nduration: 1000.0004\nimage: {width: 16, height: 12}\n");
    r = runJulia("validate " + tl);
    CHECK(r.status == 0);
    CHECK(r.output.find("1000000 frames") != std::string::npos);
}

TEST_CASE("an integer key driven far out of range by a formula is reported with its value", "[reliability][timeline]") {
    // Issue 34 item 8: 1e300 was reported as "-1 is out of range".
    test::TempDir dir("int-range");
    std::string tl = dir / "t.yaml";
    test::writeText(tl, "frames: 3\ntracks:\n  fractal.max_iterations: {expr: \"1e300\"}\n");
    auto r = runJulia("validate " + tl);
    CHECK(r.status == 2);
    CHECK(r.output == tl + ":3:3: error: fractal.max_iterations: 1e+300 is out of range at frame 0 (t = 0 s)\n");
}

TEST_CASE("FIFOs and devices and links to them are refused as inputs and never waited on", "[reliability][input]") {
    // Issue 34 item 4: validate FIFO, probe FIFO, a timeline whose scene: or audio: is a FIFO,
    // animate --resume and encode over a FIFO or a /dev/zero link in place of a frame all hung
    // (blocked in open, or reading /dev/zero without end). Every run is under `timeout`, so a
    // hang fails the test instead of blocking it.
    test::TempDir dir("fifo-inputs");
    const std::string run = "timeout 20 " + std::string(J4D_BINARY) + " ";
    std::string fifo = dir / "pipe.yaml", zero = dir / "zero.png";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    REQUIRE(::symlink("/dev/zero", zero.c_str()) == 0);
    auto refused = [&](const std::string& args, const std::string& expect) {
        auto r = runShell(run + args);
        INFO(args << "\n" << r.output);
        CHECK(r.status == 2);
        CHECK(lineCount(r.output) == 1);
        CHECK(r.output.find(expect) != std::string::npos);
    };
    refused("validate " + fifo, fifo + ": error: is a named pipe (FIFO), not a scene or timeline file");
    refused("validate " + zero, zero + ": error: is a character device, not a scene or timeline file");
    refused("render " + fifo + " -o " + dir / "a.png", "is a named pipe (FIFO)");
    refused("probe " + fifo, fifo + ": error: is a named pipe (FIFO), not a video file");
    refused("probe " + zero, zero + ": error: is a character device, not a video file");
    test::writeText(dir / "scene-fifo.yaml", "scene: pipe.yaml\nframes: 2\n");
    refused("validate " + dir / "scene-fifo.yaml", "scene-fifo.yaml:1:8: error: scene: \"" + fifo + "\": is a named pipe");
    test::writeText(dir / "audio-fifo.yaml", "audio: pipe.yaml\nframes: 2\n");
    refused("validate " + dir / "audio-fifo.yaml",
            "audio-fifo.yaml:1:8: error: audio: \"" + fifo + "\": is a named pipe (FIFO), not a sound file");
    test::writeText(dir / "audio-zero.yaml", "audio: zero.png\nframes: 2\n");
    refused("validate " + dir / "audio-zero.yaml", "audio: \"" + zero + "\": is a character device, not a sound file");
    CHECK(test::readText(dir / "scene-fifo.yaml").size() > 0);  // the inputs are untouched

    // Frames: --resume over a FIFO and a /dev/zero link in place of frames.
    std::string tl = dir / "t.yaml";
    test::writeText(tl, TINY_TIMELINE);
    fs::create_directories(dir / "seq");
    REQUIRE(::mkfifo((dir / "seq/f_001.png").c_str(), 0600) == 0);
    refused("animate " + tl + " -q --resume -o " + dir / "seq/f_%03d.png", "seq/f_001.png: error: is a named pipe");
    fs::remove(dir / "seq/f_001.png");
    REQUIRE(::symlink("/dev/zero", (dir / "seq/f_001.png").c_str()) == 0);
    refused("animate " + tl + " -q --resume -o " + dir / "seq/f_%03d.png", "seq/f_001.png: error: is a character device");
    fs::create_directories(dir / "kept");
    REQUIRE(::mkfifo((dir / "kept/frame_00001.png").c_str(), 0600) == 0);
    refused("animate " + tl + " -q --resume -o " + dir / "v.mkv" + " --codec ffv1 --keep-frames " + dir / "kept",
            "kept/frame_00001.png: error: is a named pipe");
    CHECK_FALSE(fs::exists(dir / "v.mkv"));
    CHECK(temporaries(dir.path.string()) == 0);

    // encode: the FIFO is the third frame, so the video was begun: its temporary goes too.
    fs::create_directories(dir / "enc");
    Image img(16, 16);
    for (int f = 0; f < 2; ++f) writeImage(img, dir / ("enc/f_" + std::to_string(f) + ".png"));
    REQUIRE(::mkfifo((dir / "enc/f_2.png").c_str(), 0600) == 0);
    refused("encode " + dir / "enc/f_%d.png" + " -q -o " + dir / "e.mp4", "enc/f_2.png: error: is a named pipe (FIFO), not an image file");
    fs::remove(dir / "enc/f_2.png");
    REQUIRE(::symlink("/dev/zero", (dir / "enc/f_2.png").c_str()) == 0);
    refused("encode " + dir / "enc/f_%d.png" + " -q -o " + dir / "e.mp4", "enc/f_2.png: error: is a character device");
    CHECK_FALSE(fs::exists(dir / "e.mp4"));
    CHECK(temporaries(dir.path.string()) == 0);
}

TEST_CASE("a scene or timeline comes from stdin only when given as -", "[reliability][input]") {
    test::TempDir dir("stdin");
    test::writeText(dir / "s.yaml", "image: {width: 16, height: 12}\nmarch: {z_resolution: 32}\n");
    auto r = runShell("timeout 20 " + std::string(J4D_BINARY) + " validate - < " + dir / "s.yaml");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output == "-: ok: scene, 16x12\n");
    r = runShell("timeout 20 " + std::string(J4D_BINARY) + " render - -o " + dir / "a.png" + " < " + dir / "s.yaml");
    CHECK(r.status == 0);
    CHECK(readImage(dir / "a.png").width == 16);
}

namespace {

/// A 16-bit mono WAV of `n` samples at 8 kHz whose header says it holds `claimedBytes` of data
/// (by default what it holds).
void writeWavClaiming(const std::string& path, int n, uint32_t claimedBytes = 0xffffffffu) {
    std::vector<double> mono(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) mono[size_t(i)] = 8000.0 / 32767 * std::sin(i * 0.05);
    test::writeWav(path, mono, 1, 8000, claimedBytes);
}

}  // namespace

TEST_CASE("libav's messages are hidden unless --verbose: the located error is the only line", "[reliability][audio]") {
    // Issue 34 item 5: a header-only WAV printed "[wav @ 0x...] Cannot check for SPDIF" before the
    // located error; a damaged FLAC printed [flac @ ...] lines; a WAV whose header claims 4 GB
    // passed with "[wav] Packet corrupt" on stderr.
    test::TempDir dir("libav-noise");
    writeWavClaiming(dir / "header-only.wav", 0);
    writeWavClaiming(dir / "claims-4gb.wav", 8000, 0xffffff00u);
    std::string flac = test::readText(test::sourcePath("timelines/music.flac"));
    REQUIRE(flac.size() > 60000);
    for (size_t i = 9000; i < 60000; i += 7) flac[i] = char(flac[i] ^ 0x5a);  // damaged frames, intact header
    test::writeText(dir / "damaged.flac", flac);
    auto validate = [&](const std::string& audio, const std::string& flags = "") {
        std::string tl = dir / ("t-" + audio + ".yaml");
        test::writeText(tl, "audio: " + audio + "\nduration: audio\nimage: {width: 16, height: 12}\n");
        return runJulia("validate " + flags + tl);
    };
    auto r = validate("header-only.wav");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(lineCount(r.output) == 1);
    CHECK(r.output.rfind(dir / "t-header-only.wav.yaml:1:8: error: audio: ", 0) == 0);
    for (const char* ok : {"claims-4gb.wav", "damaged.flac"}) {
        r = validate(ok);
        INFO(ok << ": " << r.output);
        CHECK(r.status == 0);
        CHECK(lineCount(r.output) == 1);  // the ok line alone
        CHECK(r.output.find(" ok: timeline") != std::string::npos);
        CHECK(r.output.find("[wav") == std::string::npos);
        CHECK(r.output.find("[flac") == std::string::npos);
    }
    // --verbose shows them, through julia4d's logger.
    r = validate("header-only.wav", "--verbose ");
    CHECK(r.status == 2);
    CHECK(r.output.find("julia4d: libav: [wav @ ") != std::string::npos);
    r = validate("claims-4gb.wav", "--verbose ");
    CHECK(r.status == 0);
    CHECK(r.output.find("julia4d: libav: [wav @ ") != std::string::npos);
}

TEST_CASE("past the file size limit a write fails as an I/O error and not by SIGXFSZ", "[reliability][video]") {
    // Issue 34 item 6: under `ulimit -f`, animate to PNG, MP4, FFV1 MKV or with --keep-frames died
    // of SIGXFSZ (exit 153) without a word.
    test::TempDir dir("sigxfsz");
    std::string tl = dir / "t.yaml";
    test::writeText(tl,
                    "fractal: {mu: [-0.2, 0.8, 0, 0], max_iterations: 6}\nmarch: {z_resolution: 64}\n"
                    "image: {width: 64, height: 48}\nfps: 10\nframes: 3\n");
    struct Case {
        std::string flags, output;
    };
    std::vector<Case> cases = {
        {"-o " + dir / "f_%03d.png", dir / "f_000.png"},
        {"-o " + dir / "v.mp4", dir / "v.mp4"},
        {"-o " + dir / "v.mkv --codec ffv1", dir / "v.mkv"},
        {"-o " + dir / "w.mp4 --keep-frames " + dir / "kept", dir / "w.mp4"},
        {"-o " + dir / "g_%03d.exr", dir / "g_000.exr"},
    };
    for (const auto& c : cases) {
        // A 1 KiB limit: every output here is larger.
        auto r = runShell("bash -c 'ulimit -f 1; exec timeout 60 " + std::string(J4D_BINARY) + " animate " + tl +
                          " -q " + c.flags + "'");
        INFO(c.flags << "\n" << r.output);
        CHECK(r.status == 1);
        CHECK(lineCount(r.output) == 1);
        CHECK(r.output.rfind("julia4d: error: ", 0) == 0);
        CHECK(r.output.find("File too large") != std::string::npos);
        CHECK_FALSE(fs::exists(c.output));
        CHECK(temporaries(dir.path.string()) == 0);
    }
}

TEST_CASE("no output is written over an input or over another output", "[reliability][cli]") {
    // Issue 34 item 7: these replaced the image, the video, a frame or the input timeline with
    // the stats JSON (exit 0), and -o v.mp4 --keep-frames v.mp4 made a folder v.mp4/.
    test::TempDir dir("collide");
    std::string scene = dir / "x.yaml", tl = dir / "victim.yaml";
    const std::string sceneText = "image: {width: 16, height: 12}\nmarch: {z_resolution: 32}\n";
    const std::string tlText = sceneText + "frames: 2\n";
    test::writeText(scene, sceneText);
    test::writeText(tl, tlText);
    REQUIRE(::link(scene.c_str(), (dir / "hard.png").c_str()) == 0);  // the scene under another name
    REQUIRE(::link(tl.c_str(), (dir / "tl.png").c_str()) == 0);
    Image img(16, 12);
    fs::create_directories(dir / "frames");
    for (int f = 0; f < 2; ++f) writeImage(img, dir / ("frames/f_" + std::to_string(f) + ".png"));
    struct Case {
        std::string args, expect;
    };
    std::vector<Case> cases = {
        {"render " + scene + " -o " + dir / "x.png" + " --stats " + dir / "x.png",
         "--stats: \"" + dir / "x.png" + "\" is --output " + dir / "x.png"},
        {"render " + scene + " -o " + dir / "hard.png", "--output: \"" + dir / "hard.png" + "\" is the input scene"},
        {"render " + scene + " -o " + dir / "y.png" + " --stats " + scene, "--stats: \"" + scene + "\" is the input scene"},
        {"animate " + tl + " -q -o " + dir / "w.mp4" + " --stats " + dir / "w.mp4", "--stats: \"" + dir / "w.mp4" + "\" is --output"},
        {"animate " + tl + " -q -o " + dir / "g_%03d.png" + " --stats " + dir / "g_001.png",
         "--stats: \"" + dir / "g_001.png" + "\" is frame 1 of --output " + dir / "g_%03d.png"},
        {"animate " + tl + " -q -o " + dir / "h_%03d.png" + " --stats " + tl, "--stats: \"" + tl + "\" is the input timeline"},
        {"animate " + tl + " -q -o " + dir / "v.mp4" + " --keep-frames " + dir / "v.mp4",
         "--keep-frames: \"" + dir / "v.mp4" + "\" is --output " + dir / "v.mp4"},
        {"animate " + tl + " -q -o " + dir / "v.mp4" + " --keep-frames " + dir / "k" + " --stats " + dir / "k/frame_00000.png",
         "--stats: \"" + dir / "k/frame_00000.png" + "\" is frame 0 of --keep-frames " + dir / "k"},
        {"animate " + tl + " -q -o " + dir / "victim%d.png", ""},  // victim.yaml is no frame name: fine
        {"sheet " + tl + " -o " + dir / "tl.png", "--output: \"" + dir / "tl.png" + "\" is the input timeline"},
        {"encode " + dir / "frames/f_%d.png" + " -q -o " + dir / "e.mp4" + " --timeline " + dir / "e.mp4", ""},
        {"bench --quick --rows nothing --compare " + scene + " --json " + scene, "--json: \"" + scene + "\" is the input --compare"},
    };
    for (const auto& c : cases) {
        auto r = runJulia(c.args);
        INFO(c.args << "\n" << r.output);
        if (c.expect.empty()) {
            CHECK(r.output.find("different files") == std::string::npos);
            continue;
        }
        CHECK(r.status == 2);
        CHECK(lineCount(r.output) == 1);
        CHECK(r.output.rfind("command line: error: " + c.expect, 0) == 0);
        CHECK(r.output.find("(outputs and inputs must all be different files)") != std::string::npos);
    }
    // Nothing was made or replaced.
    CHECK(test::readText(scene) == sceneText);
    CHECK(test::readText(tl) == tlText);
    for (const char* made : {"x.png", "y.png", "w.mp4", "g_000.png", "h_000.png", "v.mp4", "k"})
        CHECK_FALSE(fs::exists(dir / made));
    // An encode's output that is one of its input frames' names.
    fs::remove(dir / "frames/f_1.png");
    auto r = runJulia("encode " + dir / "frames/f_%d.mkv" + " -q -o " + dir / "frames/f_1.mkv");
    CHECK(r.status == 2);
    CHECK(r.output.find("--output: \"" + dir / "frames/f_1.mkv" + "\" is frame 1 of the input frames") != std::string::npos);
}

TEST_CASE("keys that have no effect in the scene's configuration are warned about at the key", "[reliability][timeline]") {
    // Issue 34 item 11: timelines/music.yaml animated shading.color.r under the default
    // orbit_trap colouring (renders at 0.6 and 0.95 byte-identical) and validate said nothing.
    test::TempDir dir("inert-keys");
    std::string tl = dir / "t.yaml";
    test::writeText(tl, "frames: 2\nimage: {width: 16, height: 12}\ntracks:\n  shading.color.r: {expr: \"0.5 + 0.1*t\"}\n");
    auto r = runJulia("validate " + tl);
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find(tl + ":4:3: warning: shading.color: has no effect: shading.coloring is orbit_trap") !=
          std::string::npos);
    // Under flat colouring the same track counts, and is not warned about.
    test::writeText(tl, "frames: 2\nimage: {width: 16, height: 12}\nshading: {coloring: flat}\ntracks:\n"
                        "  shading.color.r: {expr: \"0.5 + 0.1*t\"}\n");
    r = runJulia("validate " + tl);
    CHECK(r.status == 0);
    CHECK(r.output.find("warning") == std::string::npos);
    // A scene: fog keys with no fog, a softness with hard shadows, a palette under flat colour, a
    // filter with one sample; at load (render) as at validate, in the file's order.
    std::string scene = dir / "s.yaml";
    test::writeText(scene,
                    "shading: {fog: {start: 2}, shadows: hard, shadow_softness: 3, coloring: flat, palette: {mid: [1, 0, 0]}}\n"
                    "image: {width: 16, height: 12, samples: 1, filter: box}\nmarch: {z_resolution: 32}\n");
    const std::string expect = scene + ":1:24: warning: shading.fog.start: has no effect: shading.fog.density is 0 (no fog)\n" +
                               scene + ":1:60: warning: shading.shadow_softness: has no effect: shading.shadows is hard, not soft\n" +
                               scene + ":1:94: warning: shading.palette.mid: has no effect: shading.coloring is flat, which uses shading.color\n" +
                               scene + ":2:52: warning: image.filter: has no effect: image.samples is 1 (one ray per pixel)\n";
    r = runJulia("validate " + scene);
    CHECK(r.status == 0);
    CHECK(r.output == expect + scene + ": ok: scene, 16x12\n");
    r = runJulia("render " + scene + " -o " + dir / "s.png");
    CHECK(r.status == 0);
    CHECK(r.output == expect);
    // The march: distance-estimate keys outside de, bisection steps under fixed.
    test::writeText(scene, "march: {method: fixed, post_steps: 4, de_safety: 0.5}\n");
    r = runJulia("validate " + scene);
    CHECK(r.output.find(scene + ":1:36: warning: march.post_steps: has no effect: march.method is fixed") != std::string::npos);
    CHECK(r.output.find(scene + ":1:50: warning: march.de_safety: has no effect: march.method is fixed; only de") !=
          std::string::npos);
    test::writeText(scene, "march: {method: de, de_safety: 0.5}\n");
    r = runJulia("validate " + scene);
    CHECK(r.output.find("warning") == std::string::npos);
    test::writeText(scene,
                    "shading: {fog: {start: 2}, shadows: hard, shadow_softness: 3, coloring: flat, palette: {mid: [1, 0, 0]}}\n"
                    "image: {width: 16, height: 12, samples: 1, filter: box}\nmarch: {z_resolution: 32}\n");
    // The condition set on the command line counts: with fog, fog.start is no longer inert.
    r = runJulia("render " + scene + " -o " + dir / "s.png --set shading.fog.density=0.1");
    CHECK(r.output.find("fog.start") == std::string::npos);
}

TEST_CASE("timelines/music.yaml's colour track has an effect", "[reliability][timeline]") {
    auto r = runJulia("validate " + test::sourcePath("timelines/music.yaml"));
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("warning") == std::string::npos);
    // Its bass track's two ends give different pictures.
    test::TempDir dir("music-colour");
    auto r1 = runJulia("sample " + test::sourcePath("timelines/music.yaml") + " --frame 0");
    REQUIRE(r1.status == 0);
    CHECK(r1.output.find("# tracks.shading.palette.mid.b: ") != std::string::npos);
    for (const char* v : {"0.1", "0.45"}) {
        auto s = runJulia("render " + test::sourcePath("examples/default.yaml") + " --width 48 --height 27 -o " +
                          dir / (std::string(v) + ".png") + " --set shading.palette.mid.b=" + v);
        REQUIRE(s.status == 0);
    }
    CHECK(test::readText(dir / "0.1.png") != test::readText(dir / "0.45.png"));
}

TEST_CASE("shading.background takes one colour on the command line as in a scene", "[reliability][cli]") {
    // Issue 34 item 11: --set 'shading.background=[0,1,0]' was refused though the README lists a
    // single colour as a form of that key.
    test::TempDir dir("background");
    std::string scene = dir / "s.yaml";
    test::writeText(scene, "image: {width: 16, height: 12, samples: 1}\nmarch: {z_resolution: 32}\n"
                           "camera: {position: [0, 0, 30, 0]}\nshading: {tone: none}\n");
    auto r = runJulia("render " + scene + " -o " + dir / "a.exr --set 'shading.background=[0,1,0]'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    LoadedImage img = readImage(dir / "a.exr");
    CHECK(img.pixels[0] == 0.0f);  // the top-left corner misses the set: the background
    CHECK(img.pixels[1] == 1.0f);
    CHECK(img.pixels[2] == 0.0f);
    r = runJulia("render " + scene + " -o " + dir / "b.exr --set 'shading.background={top: [0,1,0], bottom: [0,1,0]}'");
    REQUIRE(r.status == 0);
    CHECK(readImage(dir / "b.exr").pixels == img.pixels);
    r = runJulia("render " + scene + " -o " + dir / "c.exr --set 'shading.background=[0,1]'");
    CHECK(r.status == 2);
    CHECK(r.output.find("shading.background.top: expected a list of 3 numbers") != std::string::npos);
}

TEST_CASE("render of a timeline says it is one and what to do instead", "[reliability][cli]") {
    // Issue 34 item 11: it said only "scene: unknown key".
    test::TempDir dir("render-timeline");
    auto r = runJulia("render " + test::sourcePath("timelines/flyby.yaml") + " -o " + dir / "a.png");
    CHECK(r.status == 2);
    CHECK(lineCount(r.output) == 1);
    CHECK(r.output.find("flyby.yaml: error: is a timeline") != std::string::npos);
    CHECK(r.output.find("julia4d sample FILE --frame N") != std::string::npos);
    CHECK(r.output.find("julia4d animate FILE --frames N") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "a.png"));
}

TEST_CASE("a frame read back whose EXR header is damaged is named once, in resume's note and encode's error", "[reliability][exr]") {
    // The header check's reason used to carry the path, and resume put the path before it again.
    test::TempDir dir("exr-named-once");
    std::string tl = dir / "t.yaml";
    test::writeText(tl, TINY_TIMELINE);
    auto r = runJulia("animate " + tl + " -q -o " + dir / "f_%03d.exr");
    REQUIRE(r.status == 0);
    const std::string path = dir / "f_001.exr", whole = test::readText(path);
    test::writeText(path, whole.substr(0, 40));  // the magic, then a header cut short
    auto count = [](const std::string& text, const std::string& what) {
        size_t n = 0;
        for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
        return n;
    };
    r = runJulia("animate " + tl + " -q --resume -o " + dir / "f_%03d.exr");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.rfind("julia4d: note: rendering frame 1 again: " + path + ": ", 0) == 0);
    CHECK(count(r.output, path) == 1);
    CHECK(lineCount(r.output) == 1);
    CHECK(test::readText(path).size() == whole.size());  // rendered again, whole
    test::writeText(path, whole.substr(0, 40));
    r = runJulia("encode " + dir / "f_%03d.exr" + " -q -o " + dir / "e.mp4");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.rfind(path + ": error: pattern: ", 0) == 0);
    CHECK(count(r.output, path) == 1);
    CHECK(lineCount(r.output) == 1);
    CHECK_FALSE(fs::exists(dir / "e.mp4"));
}

TEST_CASE("a damaged frame read back gives one line of julia4d's and no libpng message before it", "[reliability][video]") {
    // Issue 34 item 5, the image side: OpenImageIO let libpng print "libpng error: IDAT: Read
    // error: hit end of file" on stderr before julia4d's note (resume) or error (encode).
    test::TempDir dir("png-noise");
    std::string tl = dir / "t.yaml";
    test::writeText(tl, TINY_TIMELINE);
    auto r = runJulia("animate " + tl + " -q -o " + dir / "f_%03d.png");
    REQUIRE(r.status == 0);
    const std::string whole = test::readText(dir / "f_001.png");
    test::writeText(dir / "f_001.png", whole.substr(0, 300));  // cut inside its pixels
    r = runJulia("animate " + tl + " -q --resume -o " + dir / "f_%03d.png");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.rfind("julia4d: note: rendering frame 1 again: " + dir / "f_001.png: ", 0) == 0);
    CHECK(lineCount(r.output) == 1);
    CHECK(test::readText(dir / "f_001.png") == whole);  // rendered again, the same bytes
    test::writeText(dir / "f_001.png", whole.substr(0, 300));
    // To encode, the frames are the user's input: a damaged one is bad input, exit 2 at its path.
    r = runJulia("encode " + dir / "f_%03d.png" + " -q -o " + dir / "e.mp4");
    CHECK(r.status == 2);
    CHECK(lineCount(r.output) == 1);
    CHECK(r.output.rfind(dir / "f_001.png: error: pattern: cannot read the image: ", 0) == 0);
    CHECK_FALSE(fs::exists(dir / "e.mp4"));
    // So is a frame of another size, found from its header.
    test::writeText(dir / "f_001.png", whole);
    test::writeText(dir / "s.yaml", "fractal: {max_iterations: 6}\nmarch: {z_resolution: 64}\nimage: {width: 32, height: 18}\n");
    REQUIRE(runJulia("render " + dir / "s.yaml" + " -o " + dir / "f_002.png").status == 0);
    r = runJulia("encode " + dir / "f_%03d.png" + " -q -o " + dir / "e.mp4");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(lineCount(r.output) == 1);
    CHECK(r.output.find(dir / "f_002.png: error: pattern: it is 32x18, the frames are ") == 0);
    CHECK_FALSE(fs::exists(dir / "e.mp4"));
}
