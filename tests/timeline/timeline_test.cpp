// Keyframe interpolation, timeline loading, its errors, and the shipped timelines.

#include <catch2/catch.hpp>
#include <cmath>

#include "io/audio_decode.h"
#include "math/interp.h"
#include "scene/camera_frame.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;

namespace {

std::vector<Keyframe> keys(Interp in, std::vector<std::pair<double, double>> tv) {
    std::vector<Keyframe> k;
    for (auto [t, v] : tv) k.push_back({t, {v}, in, {}, {}});
    return k;
}
double at(const std::vector<Keyframe>& k, double t) {
    return interpolate(k, t)[0];
}

Timeline timelineFrom(const std::string& yaml) {
    static test::TempDir dir("timeline");
    static int n = 0;
    std::string name = std::to_string(n++);
    name.insert(name.begin(), 't');  // not "t" + to_string(): GCC 12 warns falsely (-Wrestrict) on that
    std::string path = dir / (name + ".yaml");
    test::writeText(path, yaml);
    return loadTimeline(path);
}

/// The message of the InputError that loading `yaml` raises ("" if none).
std::string errorOf(const std::string& yaml) {
    try {
        timelineFrom(yaml).validateAllFrames();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("interpolation: linear, step, ease, smooth, bezier", "[timeline]") {
    auto lin = keys(Interp::Linear, {{0, 1}, {10, 3}});
    CHECK(at(lin, 5) == Approx(2));
    CHECK(at(lin, -4) == 1);  // holds before the first key
    CHECK(at(lin, 99) == 3);  // and after the last
    auto step = keys(Interp::Step, {{0, 1}, {10, 3}});
    CHECK(at(step, 9.99) == 1);
    CHECK(at(step, 10) == 3);
    auto ease = keys(Interp::Ease, {{0, 0}, {10, 1}});
    CHECK(at(ease, 5) == Approx(0.5));
    const double h = 1e-6;
    CHECK((at(ease, h) - at(ease, 0)) / h == Approx(0).margin(1e-4));
    CHECK((at(ease, 10) - at(ease, 10 - h)) / h == Approx(0).margin(1e-4));
    auto smooth = keys(Interp::Smooth, {{0, 0}, {7, 2}, {15, -1}, {30, 4}});
    for (const auto& k : smooth) CHECK(at(smooth, k.time) == k.value[0]);  // passes through every key
    // C1: the slope is continuous across an interior key.
    double left = (at(smooth, 7) - at(smooth, 7 - h)) / h, right = (at(smooth, 7 + h) - at(smooth, 7)) / h;
    CHECK(left == Approx(right).epsilon(1e-4));
    CHECK(left == Approx((-1.0 - 0.0) / 15).epsilon(1e-4));  // Catmull-Rom tangent
    auto bez = keys(Interp::Bezier, {{0, 0}, {10, 1}});
    CHECK(at(bez, 5) == Approx(0.5));  // default handles: a straight line
    bez[0].out = {1};
    bez[1].in = {1};
    CHECK(at(bez, 5) == Approx(0.875));  // 3/8 * 1 + 3/8 * 1 + 1/8 * 1 at u = 1/2
    CHECK(at(bez, 10) == 1);
}

TEST_CASE("timeline: frames, times and track overrides", "[timeline]") {
    Timeline tl = timelineFrom(R"(
fps: 24
duration: 2.5
march: {z_resolution: 100}
tracks:
  camera.position:
    - {frame: 0, value: [0, 0, 3, 0], interp: linear}
    - {frame: 60, value: [0, 0, 5, 0]}
  camera.position.w:
    - {time: 0, value: 0.5, interp: linear}
    - {time: 1, value: 1.5}
  march.z_resolution:
    - {frame: 0, value: 100, interp: linear}
    - {frame: 3, value: 101}
  march.method:
    - {frame: 0, value: poststep}
    - {frame: 10, value: fixed}
)");
    CHECK(tl.frameCount == 60);  // duration * fps, end exclusive
    Scene s = tl.evaluate(30);
    CHECK(s.camera.position.z == Approx(4));                  // the vector track
    CHECK(s.camera.position.w == Approx(1.5));                // overridden by the component track (t = 1.25 s holds)
    CHECK(tl.evaluate(12).camera.position.w == Approx(1.0));  // frame 12 = 0.5 s
    CHECK(tl.evaluate(1).march.zResolution == 100);           // 100.33 rounds down
    CHECK(tl.evaluate(2).march.zResolution == 101);           // 100.67 rounds up
    CHECK(tl.evaluate(9).march.method == Method::PostStep);
    CHECK(tl.evaluate(10).march.method == Method::Fixed);
    CHECK(timelineFrom("frames: 7\n").frameCount == 7);
}

TEST_CASE("timeline: rotation tracks keep the camera's distance to its target", "[timeline]") {
    for (const char* plane : {"xy", "xz", "xw", "yz", "yw", "zw"}) {
        Timeline tl = timelineFrom(std::string(R"(
frames: 40
camera: {position: [0.7, 0.4, 2.5, 0.3], target: [0.1, 0, 0.2, -0.1], up: [0, 1, 0, 0.1], limbo: [0.1, 0, 0, 1]}
tracks:
  camera.rotate.)") + plane + R"(:
    - {frame: 0, value: 0, interp: linear}
    - {frame: 40, value: 360}
)");
        Scene s0 = tl.evaluate(0);
        double d0 = glm::length(s0.camera.position - s0.camera.target);
        for (int f = 0; f < 40; f += 3) {
            CameraParams rotated = applyRotation(tl.frameScene(f).camera);
            INFO(plane << " frame " << f);
            CHECK(glm::length(rotated.position - rotated.target) == Approx(d0));
            if (f == 10) CHECK(glm::length(rotated.position - s0.camera.position) > 0.05);  // it does move
        }
    }
}

TEST_CASE("timeline: the studio look's keys are keyframeable", "[timeline][shading]") {
    Timeline tl = timelineFrom(R"(
frames: 10
shading: {preset: paper, fog: {density: 0.5}}
tracks:
  shading.ao:
    - {frame: 0, value: 0, interp: linear}
    - {frame: 10, value: 1}
  shading.fog.color.g:
    - {frame: 0, value: 0.2, interp: linear}
    - {frame: 10, value: 0.6}
  shading.shadows:
    - {frame: 0, value: none}
    - {frame: 5, value: soft}
)");
    Scene a = tl.frameScene(0), b = tl.frameScene(5), c = tl.frameScene(10);
    CHECK(a.shading.preset == Preset::Paper);
    CHECK(a.shading.fog.density == 0.5);
    CHECK(a.shading.ao == 0);
    CHECK(b.shading.ao == Approx(0.5));
    CHECK(c.shading.ao == 1);
    CHECK(b.shading.fog.color.g == Approx(0.4));
    CHECK(a.shading.shadows == Shadows::None);
    CHECK(b.shading.shadows == Shadows::Soft);
    CHECK(a.shading.tone == Tone::None);  // the rest stays paper
}

TEST_CASE("timeline errors name file:line:column and the key", "[timeline][errors]") {
    auto has = [](const std::string& msg, const std::string& part) {
        INFO(msg);
        CHECK(msg.find(part) != std::string::npos);
    };
    std::string e = errorOf("tracks:\n  camera.positon.w:\n    - {frame: 0, value: 1}\n");
    has(e, ":2:3: error: tracks.camera.positon.w: unknown track key (did you mean camera.position.w?)");
    e = errorOf("tracks:\n  shading.preset:\n    - {frame: 0, value: paper}\n");
    has(e, ":2:3: error: tracks.shading.preset: a preset is applied when the file is read and cannot be animated");
    e = errorOf("tracks:\n  mu.r:\n    - {frame: 5, value: 1}\n    - {frame: 2, value: 1}\n");
    has(e, ":4:7: error: tracks.mu.r: keys must be in increasing time order");
    e = errorOf("tracks:\n  mu.r:\n    - {frame: 5, value: 1}\n    - {time: 0.16666666666666666, value: 1}\n");
    has(e, "two keys at the same time");
    e = errorOf("tracks:\n  mu:\n    - {frame: 0, value: [1, 2, 3]}\n");
    has(e, ":3:25: error: tracks.mu.value: expected a list of 4 numbers, got a list of 3");
    e = errorOf("tracks:\n  camera.fov:\n    - {frame: 0, value: 30, interp: cubic}\n");
    has(e, "tracks.camera.fov.interp: unknown interp \"cubic\"");
    e = errorOf("tracks:\n  camera.fov:\n    - {frame: 0, valu: 30}\n");
    has(e, "tracks.camera.fov.valu: unknown key field (did you mean value?)");
    e = errorOf(
        "fps: 10\nframes: 30\ntracks:\n  camera.target.z:\n    - {frame: 0, value: 0, interp: linear}\n"
        "    - {frame: 20, value: 6}\n");
    has(e, ":4:3: error: camera.position: position and target are the same point");
    has(e, "at frame 10");
    e = errorOf("fps: 30\nframs: 3\n");
    has(e, ":2:1: error: frams: unknown key (did you mean frames?)");
    e = errorOf("duration: 2\nframes: 3\n");
    has(e, "give duration or frames, not both");
    // Magnitudes beyond what the render core computes exactly are refused, at the track.
    e = errorOf("fps: 10\nframes: 3\ntracks:\n  fractal.bailout:\n    - {frame: 0, value: 4}\n"
                "    - {frame: 2, value: 1e300}\n");
    has(e, ":4:3: error: fractal.bailout:");
    has(e, "out of range");
    e = errorOf("tracks:\n  fractal.mu.i:\n    - {frame: 0, value: 1e308}\n");
    has(e, "error: fractal.mu:");
    e = errorOf("tracks:\n  camera.position.w:\n    - {frame: 0, value: 1e9}\n");
    has(e, "error: camera.position:");
    e = errorOf("tracks:\n  fractal.algebra:\n    - {frame: 0, value: quaternoin}\n");
    has(e, "did you mean quaternion?");
}

TEST_CASE("timeline: a key after the end is a warning with its location", "[timeline]") {
    Timeline tl = timelineFrom(
        "fps: 10\nframes: 20\ntracks:\n  camera.fov:\n    - {frame: 0, value: 40}\n"
        "    - {frame: 20, value: 50}\n    - {time: 3, value: 60}\n");
    REQUIRE(tl.warnings.size() == 1);  // frame 20 is the end itself: fine; 3 s = frame 30 is not
    CHECK(tl.warnings[0].find(":7:7: warning: tracks.camera.fov: key at frame 30 is after the end") !=
          std::string::npos);
}

TEST_CASE("every shipped timeline loads and every frame validates", "[timeline]") {
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("timelines"))) {
        if (entry.path().extension() != ".yaml") continue;
        INFO(entry.path());
        Timeline tl = loadTimeline(entry.path().string(), decodeAudioMono);
        CHECK_NOTHROW(tl.validateAllFrames());
        CHECK(tl.frameCount > 1);
        CHECK(!tl.tracks.empty());
        CHECK(tl.warnings.empty());
        ++count;
    }
    CHECK(count >= 6);
}

TEST_CASE("every shipped example scene loads", "[scene]") {
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("examples"))) {
        if (entry.path().extension() != ".yaml") continue;
        INFO(entry.path());
        CHECK_NOTHROW(loadSceneFile(entry.path().string()));
        ++count;
    }
    CHECK(count >= 9);
}
