// The key registry (typed field references), J4D_CHECK, and the module walls around scene/.

#include <catch2/catch.hpp>
#include <fstream>
#include <regex>

#include "core/check.h"
#include "core/error.h"
#include "scene/camera_frame.h"
#include "scene/params.h"
#include "scene/validate.h"
#include "timeline/scene_doc.h"
#include "timeline/yaml_writer.h"
#include <cmath>
#include <cstdlib>
#include <sstream>
#include "util.h"

using namespace j4d;

TEST_CASE("J4D_CHECK throws InvariantError with the place and, for _EQ, both values", "[check]") {
    int three = 3, four = 4;
    try {
        J4D_CHECK_EQ(three, four);
        FAIL("no throw");
    } catch (const InvariantError& e) {
        std::string w = e.what();
        INFO(w);
        CHECK(w.rfind("internal error: check failed: three == four (3 vs 4) at ", 0) == 0);
        CHECK(w.find("registry_test.cpp:") != std::string::npos);
        CHECK(std::string(e.file()).find("registry_test.cpp") != std::string::npos);
        CHECK(e.line() > 0);
        CHECK(e.values() == "3 vs 4");
    }
    CHECK_THROWS_AS([] { J4D_CHECK(1 + 1 == 3); }(), InvariantError);
    CHECK_NOTHROW([] { J4D_CHECK(1 + 1 == 2); }());
    // An invariant is not the user's fault: it is neither an InputError nor a RuntimeError.
    bool asInput = false;
    try {
        J4D_CHECK(false);
    } catch (const InputError&) {
        asInput = true;
    } catch (const InvariantError&) {
    }
    CHECK_FALSE(asInput);
    // Operands are evaluated once.
    int calls = 0;
    auto next = [&] { return ++calls; };
    J4D_CHECK_EQ(next(), 1);
    CHECK(calls == 1);
}

TEST_CASE("registry: every key reads and writes its own field, typed", "[scene][registry]") {
    for (const auto& p : sceneParams()) {
        INFO(p.path);
        Scene s;
        const std::string before = sceneToYaml(s);
        if (p.kind == ParamKind::Enum) {
            REQUIRE(p.choices.size() >= 2);
            for (const auto& c : p.choices) {
                REQUIRE(setEnum(s, p, c));
                CHECK(getEnum(s, p) == c);
            }
            CHECK_FALSE(setEnum(s, p, "no-such-choice"));
        } else {
            ParamTarget whole{&p, -1, p.path};
            std::vector<double> v(size_t(numericWidth(p.kind)));
            for (size_t i = 0; i < v.size(); ++i) v[i] = 7 + double(i);
            setNumeric(s, whole, v);
            CHECK(getNumeric(s, whole) == v);
            for (int c = 0; c < numericWidth(p.kind) && numericWidth(p.kind) > 1; ++c) {
                ParamTarget part{&p, c, p.path};
                setNumeric(s, part, {42});
                CHECK(getNumeric(s, part) == std::vector<double>{42});
            }
            if (p.kind == ParamKind::NumberOrAuto) {
                setAuto(s, p);
                CHECK(isAuto(s, p));
            }
        }
        // Only this key's line of the scene changed (no key writes another's field).
        std::string after = sceneToYaml(s);
        std::string leaf = p.path.substr(p.path.rfind('.') + 1) + ":";
        std::istringstream a(before), b(after);
        std::string la, lb;
        int changed = 0;
        while (std::getline(a, la) && std::getline(b, lb))
            if (la != lb) {
                ++changed;
                CHECK(lb.find(leaf) != std::string::npos);
            }
        CHECK(changed <= 1);
    }
}

TEST_CASE("registry: each row's range is what validation checks, with its message", "[scene][registry]") {
    // The messages of validateScene() from before the ranges moved into the rows (924286a).
    auto message = [](const std::string& yaml) {
        try {
            loadSceneText(yaml, "s.yaml");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("ok");
    };
    const std::pair<const char*, const char*> cases[] = {
        {"fractal: {max_iterations: 0}\n", "s.yaml:1:27: error: fractal.max_iterations: 0 is out of range [1, 100000]"},
        {"fractal: {bailout: 0}\n", "s.yaml:1:20: error: fractal.bailout: must be positive"},
        {"fractal: {bailout: 1e200}\n", "s.yaml:1:20: error: fractal.bailout: 1e+200 is out of range [0, 1e+100]"},
        {"camera: {fov: 180}\n", "s.yaml:1:15: error: camera.fov: must be between 0 and 180 degrees (exclusive)"},
        {"camera: {shutter: 2.5}\n", "s.yaml:1:19: error: camera.shutter: 2.5 is out of range [0, 2]"},
        {"camera: {focus_distance: 0}\n", "s.yaml:1:26: error: camera.focus_distance: must be positive"},
        {"camera: {bokeh_blades: 2}\n", "s.yaml:1:24: error: camera.bokeh_blades: 2 is out of range [3, 16]"},
        {"march: {near: -1}\n", "s.yaml:1:15: error: march.near: must not be negative"},
        {"march: {far: 0}\n", "s.yaml:1:14: error: march.far: must be positive"},
        {"march: {near: 3, far: -2}\n", "s.yaml:1:23: error: march.far: must be greater than march.near"},
        {"march: {de_safety: 1.5}\n", "s.yaml:1:20: error: march.de_safety: must be in (0, 1]"},
        {"cut: {plane3: {normal: [0, 0, 3e6, 0]}}\n",
         "s.yaml:1:24: error: cut.plane3.normal: 3000000 is out of range [-1000000, 1000000]"},
        {"shading: {fog: {start: -1}}\n", "s.yaml:1:24: error: shading.fog.start: must not be negative"},
        {"shading: {palette: {mid: [-1, 0, 0]}}\n",
         "s.yaml:1:26: error: shading.palette.mid: -1 is negative; colours are linear RGB, 0 or more"},
        {"image: {width: 12000, height: 12000}\n", "s.yaml:1:16: error: image.width: the image has more than 100 megapixels"},
    };
    for (const auto& [yaml, expected] : cases) CHECK(message(yaml) == expected);
    // Every colour key carries the colour range, and the ends of every range are accepted.
    for (const auto& p : sceneParams()) {
        INFO(p.path);
        if (p.kind == ParamKind::Vector3) CHECK((p.range && p.range->lo == 0 && std::isinf(p.range->hi)));
        if (!p.range || p.kind == ParamKind::Enum) continue;
        for (double end : {p.range->lo, p.range->hi}) {
            const bool open = end == p.range->lo ? p.range->loOpen : p.range->hiOpen;
            if (std::isinf(end) || open) continue;
            Scene s;
            std::vector<double> v(size_t(numericWidth(p.kind)), end);
            setNumeric(s, ParamTarget{&p, -1, p.path}, v);
            if (p.path == "march.near") s.march.farPlane.reset();
            CHECK_NOTHROW(validateScene(s, [](const std::string&) { return SourceLoc{"s", 1, 1}; }));
        }
    }
}

TEST_CASE("yaml writer: nested maps, lists and numbers that read back exactly", "[timeline][registry]") {
    YamlWriter w;
    w.comment("a comment");
    w.entry("fps", "30");
    w.beginMap("tracks");
    w.beginMap("fractal.mu");
    w.item(yamlFlowMap({{"frame", yamlNumber(0)}, {"value", yamlList({0.1, -1e100, 3})}}));
    w.endMap();
    w.endMap();
    w.entry("frames", yamlNumber(1e6));
    CHECK(w.text() == "# a comment\nfps: 30\ntracks:\n  fractal.mu:\n    - {frame: 0, value: [0.1, -1e+100, 3]}\n"
                      "frames: 1000000\n");
    for (double x : {0.1, 1.0 / 3, 5e-324, 1.7976931348623157e308, -0.0})
        CHECK(std::strtod(yamlNumber(x).c_str(), nullptr) == x);
}

TEST_CASE("registry: a width mismatch or a numeric write to a choice is an invariant failure", "[scene][check]") {
    Scene s;
    auto mu = resolveParam("fractal.mu");
    REQUIRE(mu);
    CHECK_THROWS_AS(setNumeric(s, *mu, {1, 2}), InvariantError);
    auto algebra = resolveParam("fractal.algebra");
    REQUIRE(algebra);
    CHECK_THROWS_AS(setNumeric(s, *algebra, {1}), InvariantError);
    CHECK_THROWS_AS(getNumeric(s, *algebra), InvariantError);
    ParamInfo stray{"fractal.nothing", ParamKind::Number, {}, ""};
    CHECK_THROWS_AS(getNumeric(s, ParamTarget{&stray, -1, stray.path}), InvariantError);
}

TEST_CASE("the choice names are the constexpr tables, and toString agrees", "[scene][registry]") {
    static_assert(ALGEBRA_NAMES[0] == "quaternion" && METHOD_NAMES[3] == "hybrid" && NORMALS_NAMES[1] == "zbuffer4");
    CHECK(std::string(toString(Algebra::CQuat)) == "cquat");
    CHECK(std::string(toString(Method::PostStep)) == "poststep");
    CHECK(std::string(toString(Normals::Gradient)) == "gradient");
    CHECK(resolveParam("march.method")->param->choices == Choices(METHOD_NAMES));
}

TEST_CASE("camera frame: validation and the render camera share one construction", "[scene][camera]") {
    CameraParams p;
    p.position = {1, 2, 3, 0.5};
    p.rotate.xw = 30;
    std::string key, why;
    REQUIRE_FALSE(cameraProblem(p, key, why));
    CameraFrame fr = cameraFrame(applyRotation(p));
    // Orthonormal, and R is the paper's cross4(U, F, L).
    const Vec4 axes[4] = {fr.forward, fr.limbo, fr.up, fr.right};
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) CHECK(glm::dot(axes[a], axes[b]) == Approx(a == b ? 1.0 : 0.0).margin(1e-12));
    Vec4 r = glm::normalize(cross4(fr.up, fr.forward, fr.limbo));
    for (int c = 0; c < 4; ++c) CHECK(fr.right[c] == r[c]);
    p.rotate = {};
    p.target = p.position;
    CHECK(cameraProblem(p, key, why));
    CHECK(key == "camera.position");
}
