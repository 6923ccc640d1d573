// Flight paths (camera.path, timeline/camera_path.h): the view looks ahead along the
// camera.position track and banks into its turns.

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "core/error.h"
#include "scene/camera_frame.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;

namespace {

Timeline flight(const std::string& path) {
    return loadTimelineText("fps: 10\nduration: 4\ncamera: {fov: 50, path: " + path +
                                "}\n"
                                "tracks:\n"
                                "  camera.position:\n"
                                "    - {time: 0, value: [0, 0, 3, 0], interp: linear}\n"
                                "    - {time: 2, value: [0, 0, 1, 0]}\n"
                                "    - {time: 4, value: [1, 0, 0, 0]}\n",
                            "flight.yaml");
}

}  // namespace

TEST_CASE("camera.path: the view looks ahead along the position track", "[timeline][path]") {
    const Timeline tl = flight("{look_ahead: 0.5}");
    // Frame 5 (t = 0.5 s) on the straight first segment: the target is the position at t = 1 s.
    Scene s = tl.frameScene(5);
    CHECK(s.camera.position.z == Approx(2.5));
    CHECK(s.camera.target.z == Approx(2.0));
    CHECK(s.camera.target.x == Approx(0).margin(1e-12));
    // On the second segment the target leads the camera round the corner, toward +x.
    s = tl.frameScene(25);
    const Scene later = tl.evaluate(30);
    CHECK(s.camera.target.x == Approx(later.camera.position.x));
    CHECK(s.camera.target.z == Approx(later.camera.position.z));
    // Past the track's end the position holds: the view keeps the last direction of motion.
    s = tl.frameScene(39);
    CHECK(glm::length(s.camera.target - s.camera.position) > 0.01);
    // Off (the default): camera.target as written.
    const Timeline off = flight("{look_ahead: 0}");
    CHECK(off.frameScene(25).camera.target == Vec4(0));
}

TEST_CASE("camera.path: bank rolls the view into turns, not on straight stretches", "[timeline][path]") {
    const Timeline tl = flight("{look_ahead: 0.5, bank: 0.2}");
    const Timeline flat = flight("{look_ahead: 0.5}");
    // On the straight first segment (a linear key) the up vector stays camera.up's.
    const Scene a = tl.frameScene(5), b = flat.frameScene(5);
    CHECK(glm::length(cameraFrame(a.camera).up - cameraFrame(b.camera).up) < 1e-9);
    // In the turn toward +x the up vector leans toward the image's right (the turn's centre).
    const Scene c = tl.frameScene(28), d = flat.frameScene(28);
    const CameraFrame banked = cameraFrame(c.camera), level = cameraFrame(d.camera);
    CHECK(glm::dot(banked.up, level.right) > 0.01);
    CHECK(glm::length(banked.up) == Approx(1));
}

TEST_CASE("camera.path: bad values are located errors", "[timeline][path]") {
    try {
        flight("{look_ahead: -1}");
        FAIL("a negative look-ahead loaded");
    } catch (const InputError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("flight.yaml:3:") != std::string::npos);
        CHECK(what.find("camera.path.look_ahead") != std::string::npos);
    }
}

TEST_CASE("camera.path: validate warns where the path keys are set without a camera.position track",
          "[timeline][path][cli]") {
    // The path is the camera.position track; without one look_ahead and bank do nothing, which
    // validate (and every load) says at the key: file:line:column.
    test::TempDir dir("path-warn");
    const std::string tl = dir / "t.yaml";
    test::writeText(tl, "frames: 2\nimage: {width: 16, height: 12}\ncamera:\n  path: {look_ahead: 0.5, bank: 0.1}\n"
                        "tracks:\n  camera.target.x: {expr: \"0.1*t\"}\n");
    auto r = test::runJulia("validate " + tl);
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find(tl + ":4:22: warning: camera.path.look_ahead: has no effect: there is no camera.position track") !=
          std::string::npos);
    CHECK(r.output.find(tl + ":4:33: warning: camera.path.bank: has no effect: there is no camera.position track") !=
          std::string::npos);
    // A track on a path key counts as setting it; a key left at its default (0, off) says nothing.
    test::writeText(tl, "frames: 2\nimage: {width: 16, height: 12}\ncamera: {path: {bank: 0}}\n"
                        "tracks:\n  camera.path.look_ahead: {expr: \"0.2 + 0.1*t\"}\n");
    r = test::runJulia("validate " + tl);
    CHECK(r.status == 0);
    CHECK(r.output.find(tl + ":5:3: warning: camera.path.look_ahead: has no effect") != std::string::npos);
    CHECK(r.output.find("camera.path.bank") == std::string::npos);
    // With a camera.position track (even of one component) the keys act: no warning.
    test::writeText(tl, "frames: 2\nimage: {width: 16, height: 12}\ncamera: {path: {look_ahead: 0.5, bank: 0.1}}\n"
                        "tracks:\n  camera.position.x: {expr: \"0.1*t\"}\n");
    r = test::runJulia("validate " + tl);
    CHECK(r.status == 0);
    CHECK(r.output.find("warning") == std::string::npos);
    // A scene has no tracks: the keys never act there.
    const std::string scene = dir / "s.yaml";
    test::writeText(scene, "image: {width: 16, height: 12}\ncamera: {path: {bank: 0.1}}\n");
    r = test::runJulia("validate " + scene);
    CHECK(r.output.find(scene + ":2:23: warning: camera.path.bank: has no effect") != std::string::npos);
}
