// The input side under hostile or odd files: what is read, what is refused, what an error may
// quote, exact frame rates and the limits on a timeline.

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sys/stat.h>

#include "core/input_file.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;

namespace {

test::TempDir& dir() {
    static test::TempDir d("input");
    return d;
}

std::string fileWith(const std::string& name, const std::string& text) {
    std::string path = dir() / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

/// The message of the InputError that loading a timeline (or, with scene = true, a scene) raises.
std::string errorOf(const std::string& path, bool scene = false) {
    try {
        if (scene)
            loadSceneFile(path);
        else
            loadTimeline(path).validateAllFrames();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

bool printable(const std::string& s) {
    for (unsigned char c : s)
        if (c < 0x20 || c == 0x7f) return false;
    return true;
}

}  // namespace

TEST_CASE("errors never echo a file that is not a scene: shadow-like lines are not quoted", "[input][errors]") {
    std::string shadow = fileWith("shadow",
                                  "root:$y$j9T$SECRETHASHSECRETHASH:19700:0:99999:7:::\n"
                                  "daemon:*:19700:0:99999:7:::\n");
    std::string tl = fileWith("uses-shadow.yaml", "scene: shadow\n");
    for (const std::string& e : {errorOf(tl), errorOf(shadow, true)}) {
        INFO(e);
        CHECK(!e.empty());
        CHECK(e.find("SECRETHASH") == std::string::npos);
        CHECK(e.find("root") == std::string::npos);
        CHECK(e.find("is this a scene file?") != std::string::npos);
    }
    // A file that is plain text (a passwd or hosts file) is named as not a scene, unquoted.
    std::string passwd = fileWith("passwd", "root:x:0:0:root:/root:/bin/bash\nbin:x:2:2:bin:/bin:/usr/sbin/nologin\n");
    std::string e = errorOf(passwd, true);
    CHECK(e.find("not a scene file: expected a YAML map of keys") != std::string::npos);
    CHECK(e.find("/bin/bash") == std::string::npos);
    e = errorOf(fileWith("list.yaml", "- /root/.ssh/id_rsa\n"));
    CHECK(e.find("not a timeline") != std::string::npos);
    CHECK(e.find("id_rsa") == std::string::npos);
}

TEST_CASE("terminal escapes in a value are escaped, and quoted values are cut short", "[input][errors]") {
    std::string e = errorOf(fileWith("esc.yaml", "fractal:\n  algebra: \"\\e[2J\\e]0;owned\\a\\x9b31m\"\n"), true);
    INFO(e);
    CHECK(printable(e));
    CHECK(e.find("\\x1b[2J") != std::string::npos);
    CHECK(e.find("\\x07") != std::string::npos);
    CHECK(e.find("\\xc2\\x9b31m") != std::string::npos);  // U+009B (a C1 CSI) is escaped byte by byte...
    CHECK(e.find("\xc2\x9b") == std::string::npos);       // ...and never passes through raw
    std::string longValue(500, 'z');
    e = errorOf(fileWith("long.yaml", "camera:\n  fov: " + longValue + "\n"), true);
    CHECK(e.find("...") != std::string::npos);
    CHECK(e.size() < 200);
    // Keys that come from the file are escaped as well.
    e = errorOf(fileWith("esckey.yaml", "tracks:\n  \"camera.\\e[31m\":\n    - {frame: 0, value: 1}\n"));
    CHECK(printable(e));
    CHECK(e.find(":2:3: error: tracks: not a key name") != std::string::npos);
}

TEST_CASE("escapeText keeps UTF-8 and is idempotent", "[input]") {
    CHECK(escapeText("f\xc3\xbcr \xe2\x82\xac") == "f\xc3\xbcr \xe2\x82\xac");  // ü, €
    CHECK(escapeText("a\nb\tc\x1b") == "a\\nb\\tc\\x1b");
    CHECK(escapeText("\xff\xc0\xaf") == "\\xff\\xc0\\xaf");  // invalid and overlong
    CHECK(escapeText("\xc2\x85") == "\\xc2\\x85");           // C1 control NEL
    CHECK(escapeText("abcdef", 3) == "abc...");
    std::string once = escapeText("x\x1b\\y\xfe\n");
    CHECK(escapeText(once) == once);
}

TEST_CASE("a directory, a device or a huge file is refused, not read as an empty scene", "[input][errors]") {
    std::string sub = dir() / "adir";
    std::filesystem::create_directories(sub);
    std::string e = errorOf(sub, true);
    CHECK(e == sub + ": error: is a directory, not a scene or timeline file");
    e = errorOf(sub);
    CHECK(e == sub + ": error: is a directory, not a scene or timeline file");
    e = errorOf(fileWith("dot.yaml", "scene: .\n"));
    INFO(e);
    CHECK(e.find("dot.yaml:1:8: error: scene: \"" + dir() / "." + "\": is a directory") != std::string::npos);
    e = errorOf(fileWith("empty-scene.yaml", "scene: \"\"\n"));
    CHECK(e.find("dot.yaml") == std::string::npos);
    CHECK(e.find("error: scene:") != std::string::npos);
    for (const char* dev : {"/dev/null", "/dev/zero"}) {
        e = errorOf(dev, true);
        CHECK(e == std::string(dev) + ": error: is a character device, not a scene or timeline file");
    }
    CHECK_THROWS_AS(loadTimeline("/dev/zero"), InputError);
    CHECK_THROWS_AS(looksLikeTimeline("/dev/zero"), InputError);
    // Over the size limit: refused before parsing (a 5 MiB scalar would otherwise be parsed).
    std::string big = fileWith("big.yaml", std::string(5 << 20, 'a'));
    e = errorOf(big, true);
    CHECK(e == big + ": error: is larger than 4 MiB, the limit for a scene or timeline file");
    // FIFOs are refused too, never waited on: reliability_test runs those under a timeout.
    // A link to a device is what it points at.
    std::string link = dir() / "zero.yaml";
    REQUIRE(::symlink("/dev/zero", link.c_str()) == 0);
    e = errorOf(link, true);
    CHECK(e == link + ": error: is a character device, not a scene or timeline file");
}

TEST_CASE("binary content is not YAML and is not quoted", "[input][errors]") {
    std::string bin = fileWith("bin.yaml", std::string("camera:\n  fov: 3\x00\x01SECRET\n", 24));
    std::string e = errorOf(bin, true);
    CHECK(e == bin + ": error: is not a YAML text file (control byte 0x00 on line 2)");
    std::string tl = fileWith("uses-bin.yaml", "scene: bin.yaml\n");
    e = errorOf(tl);
    CHECK(e.find("uses-bin.yaml:1:8: error: scene: \"" + bin + "\": is not a YAML text file") != std::string::npos);
}

TEST_CASE("fps takes exact ratios and decimals and keeps the ratio", "[input][timeline]") {
    struct Case {
        std::string fps;
        int num, den;
        int frames;  // for duration: 10
    };
    for (const Case& c :
         {Case{"24000/1001", 24000, 1001, 240}, Case{"\"30000/1001\"", 30000, 1001, 300},
          Case{"60000 / 1001", 60000, 1001, 599}, Case{"29.97", 2997, 100, 300}, Case{"30", 30, 1, 300},
          Case{"25/1", 25, 1, 250}, Case{"48/2", 24, 1, 240}, Case{"2.5e1", 25, 1, 250}, Case{"0.5", 1, 2, 5}}) {
        INFO(c.fps);
        Timeline tl = loadTimeline(fileWith("fps.yaml", "fps: " + c.fps + "\nduration: 10\n"));
        CHECK(tl.fpsNum == c.num);
        CHECK(tl.fpsDen == c.den);
        CHECK(tl.fps == double(c.num) / double(c.den));
        CHECK(tl.frameCount == c.frames);
    }
    Timeline tl = loadTimeline(fileWith("fps-default.yaml", "frames: 3\n"));
    CHECK((tl.fpsNum == 30 && tl.fpsDen == 1 && tl.fps == 30));
    for (const char* bad : {"0/5", "5/0", "1/2/3", "-24000/1001", "2000000/1", "abc", "[30]", ".inf", "0"}) {
        INFO(bad);
        std::string e = errorOf(fileWith("badfps.yaml", std::string("fps: ") + bad + "\nframes: 2\n"));
        CHECK(e.find("badfps.yaml:1:6: error: fps: ") != std::string::npos);
    }
}

TEST_CASE("frame counts and key times are bounded", "[input][timeline][errors]") {
    std::string e = errorOf(fileWith("long.yaml", "fps: 30\nduration: 1e9\n"));
    CHECK(e.find("long.yaml:2:11: error: duration: 1000000000 s at 30 fps is 30000000000 frames, more than the "
                 "limit of 1000000") != std::string::npos);
    e = errorOf(fileWith("many.yaml", "frames: 2000000\n"));
    CHECK(e.find("many.yaml:1:9: error: frames: 2000000 frames is more than the limit of 1000000") !=
          std::string::npos);
    CHECK(loadTimeline(fileWith("max.yaml", "frames: 1000000\n")).frameCount == MAX_FRAMES);
    e = errorOf(fileWith("far.yaml", "tracks:\n  fov:\n    - {time: 1e308, value: 30}\n"));
    INFO(e);
    CHECK(e.find("far.yaml:3:14: error: tracks.fov.time: is more than 1000000000 frames away from frame 0") !=
          std::string::npos);
    e = errorOf(fileWith("far2.yaml", "tracks:\n  fov:\n    - {frame: -2e9, value: 30}\n"));
    CHECK(e.find("tracks.fov.frame: is more than") != std::string::npos);
}

TEST_CASE("other odd input gets the one-line error", "[input][errors]") {
    auto sceneError = [](const std::string& name, const std::string& yaml) {
        std::string e = errorOf(fileWith(name, yaml), true);
        INFO(e);
        CHECK(e.find('\n') == std::string::npos);
        return e;
    };
    auto has = [](const std::string& e, const std::string& part) {
        INFO(e);
        CHECK(e.find(part) != std::string::npos);
    };
    has(sceneError("big-int.yaml", "fractal: {max_iterations: 3e9}\n"),
        "big-int.yaml:1:27: error: fractal.max_iterations: is too large: \"3e9\" is beyond +-2000000000");
    has(sceneError("merge.yaml", "camera:\n  <<: {fov: 30}\n"),
        "merge.yaml:2:3: error: camera.<<: YAML merge keys are not supported");
    has(sceneError("dup.yaml", "camera: {fov: 30, fov: 40}\n"), "dup.yaml:1:19: error: camera.fov: duplicate key");
    has(sceneError("inf.yaml", "camera: {fov: .inf}\n"), "camera.fov: expected a finite number, got \".inf\"");
    has(sceneError("huge.yaml", "camera: {fov: 1e999}\n"), "camera.fov: expected a number, got \"1e999\"");
    has(sceneError("type.yaml", "fractal: {mu: {r: 1}}\n"), "fractal.mu: expected a list of 4 numbers, got a map");
    has(sceneError("alias.yaml", "camera: &c {fov: 30}\nshading: *c\n"), "shading.fov: unknown key");
    has(sceneError("utf8.yaml", "camera: {f\xc3\xb6v: 30}\n"), "camera.f\xc3\xb6v: unknown key (did you mean fov?)");
}

TEST_CASE("keys after the end give one warning per track", "[input][timeline]") {
    std::string yaml = "frames: 10\ntracks:\n  fov:\n    - {frame: 0, value: 30}\n";
    for (int f = 20; f <= 60; f += 10) yaml += "    - {frame: " + std::to_string(f) + ", value: 40}\n";
    Timeline tl = loadTimeline(fileWith("after-end.yaml", yaml));
    REQUIRE(tl.warnings.size() == 1);
    CHECK(tl.warnings[0].find(":5:7: warning: tracks.camera.fov: key at frame 20 is after the end") !=
          std::string::npos);
    CHECK(tl.warnings[0].find("(and 4 more keys after it)") != std::string::npos);
}
