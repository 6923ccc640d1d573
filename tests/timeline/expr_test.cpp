// Expression tracks: formulas of t, f, T and fps, added formulas, and their errors.

#include <catch2/catch.hpp>
#include <cmath>

#include "timeline/expr.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;

namespace {

std::string writeTimeline(const std::string& yaml) {
    static test::TempDir dir("expr");
    static int n = 0;
    std::string name = "e";  // appended, not "e" + ...: GCC 12's -Wrestrict misfires on that
    name += std::to_string(n++);
    name += ".yaml";
    std::string path = dir / name;
    test::writeText(path, yaml);
    return path;
}

/// The InputError message that loading and validating `yaml` raises ("" if none).
std::string errorOf(const std::string& yaml) {
    try {
        loadTimeline(writeTimeline(yaml)).validateAllFrames();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

double valueOf(const Timeline& tl, const std::string& key, int frame) {
    return getNumeric(tl.frameScene(frame), *resolveParam(key))[0];
}

}  // namespace

TEST_CASE("expr: the usual functions and the frame's variables", "[expr]") {
    ExprVars v{1.25, 30, 8, 24};
    CHECK(Expr("20*sin(2*pi*t/8)").eval(v) == 20 * std::sin(2 * M_PI * 1.25 / 8));
    CHECK(Expr("f + T*fps").eval(v) == 30 + 8 * 24);
    CHECK(Expr("clamp(t, 0, 1)").eval(v) == 1.0);
    CHECK(Expr("smoothstep(1, 2, t)").eval(v) == Approx(0.15625));
    CHECK(Expr("mix(10, 20, 0.25)").eval(v) == 12.5);
    CHECK(Expr("pow(2, 10) + abs(-1) + min(3, 4) + max(3, 4) + exp(0)").eval(v) == 1024 + 1 + 3 + 4 + 1);
    CHECK(Expr("7 % 4 + mod(-1, 4) + floor(t) + fract(t)").eval(v) == 3 - 1 + 1 + 0.25);
    CHECK(Expr("t > 1 ? 5 : 6").eval(v) == 5);
}

TEST_CASE("expr: noise is deterministic, bounded and smooth", "[expr]") {
    Expr e("noise(t)");
    for (double t = -3; t < 3; t += 0.0137) {
        double a = e.eval({t, 0, 0, 30}), b = valueNoise(t);
        CHECK(a == b);
        CHECK(std::abs(a) <= 1.0);
        CHECK(std::abs(valueNoise(t + 1e-6) - a) < 1e-5);
    }
    // Not a constant: it varies from one whole number to the next.
    CHECK(valueNoise(0) != valueNoise(1));
    CHECK(valueNoise(0.5) != valueNoise(7.5));
}

TEST_CASE("expr: syntax errors give the offset of the bad token", "[expr][errors]") {
    auto offsetOf = [](const std::string& text) {
        try {
            Expr e(text);
        } catch (const ExprError& e) {
            return e.offset();
        }
        return -1;
    };
    CHECK(offsetOf("1 + foo") == 4);
    CHECK(offsetOf("sin(t))") == 6);
    CHECK(offsetOf("2 * * t") == 4);
    CHECK(offsetOf("") == 0);
    CHECK(offsetOf("1 + t") == -1);
}

TEST_CASE("expression tracks: values at sampled frames equal the formula", "[expr][timeline]") {
    Timeline tl = loadTimeline(writeTimeline(R"Y(fps: 24
duration: 8
tracks:
  camera.rotate.xw: {expr: "20*sin(2*pi*t/8)"}
  camera.fov: {expr: "30 + f/fps + T"}
  fractal.mu.j:
    keys:
      - {time: 0, value: 0, interp: linear}
      - {time: 8, value: 0.8}
    add: "0.02*sin(2*pi*t)"
  camera.target: {expr: ["0", "0", "0", "t/100"]}
)Y"));
    for (int f : {0, 1, 17, 48, 100, 191}) {
        double t = f / 24.0;
        CHECK(valueOf(tl, "camera.rotate.xw", f) == 20 * std::sin(2 * M_PI * t / 8));
        CHECK(valueOf(tl, "camera.fov", f) == 30 + f / 24.0 + 8);
        CHECK(valueOf(tl, "fractal.mu.j", f) == Approx(0.1 * t + 0.02 * std::sin(2 * M_PI * t)).margin(1e-12));
        CHECK(valueOf(tl, "camera.target.w", f) == t / 100);
    }
}

TEST_CASE("expression tracks: a syntax error reports the column of the bad token", "[expr][errors]") {
    // Double-quoted: the column counts the quote.
    std::string e = errorOf("fps: 10\nduration: 2\ntracks:\n  camera.fov: {expr: \"40 + 2*sin(t))\"}\n");
    CHECK_THAT(e, Catch::Matches(R"(.*e\d+\.yaml:4:36: error: tracks\.camera\.fov\.expr: unexpected parenthesis.*)"));
    // Plain scalar in block style.
    e = errorOf("fps: 10\nduration: 2\ntracks:\n  camera.fov:\n    expr: 40 + wobble*2\n");
    CHECK_THAT(e, Catch::Matches(R"(.*:5:16: error: tracks\.camera\.fov\.expr: .*"wobble".*)"));
    // Escapes before the bad token take two characters in the source.
    e = errorOf("fps: 10\ntracks:\n  camera.fov: {expr: \"40 + \\t zz\"}\n");
    CHECK_THAT(e, Catch::Matches(R"(.*:3:31: error: .*"zz".*)"));
    // An added formula is checked the same way; a formula cut short points past its end.
    e = errorOf("fps: 10\ntracks:\n  camera.fov: {keys: [{time: 0, value: 40}], add: \"1 +\"}\n");
    CHECK_THAT(e, Catch::Matches(R"(.*:3:55: error: tracks\.camera\.fov\.add: unexpected end of expression)"));
}

TEST_CASE("expression tracks: a division by zero is caught with its frame", "[expr][errors]") {
    std::string e = errorOf("fps: 10\nduration: 2\ntracks:\n  camera.fov: {expr: \"40 + 1/(f - 13)\"}\n");
    CHECK_THAT(
        e, Catch::Matches(R"(.*:4:22: error: tracks\.camera\.fov\.expr: .* is infinite at frame 13 \(t = 1\.3 s\).*)"));
    e = errorOf("fps: 10\nduration: 2\ntracks:\n  camera.fov: {expr: \"40 + sqrt(1.5 - t)\"}\n");
    CHECK_THAT(e, Catch::Matches(R"(.* is not a number at frame 16 .*)"));
}

TEST_CASE("expression tracks: malformed forms are rejected", "[expr][errors]") {
    CHECK_THAT(errorOf("tracks:\n  camera.fov: {expr: \"t\", keys: [{time: 0, value: 1}]}\n"),
               Catch::Contains("exactly one of keys, expr or audio"));
    CHECK_THAT(errorOf("tracks:\n  camera.fov: {exp: \"t\"}\n"), Catch::Contains("did you mean expr?"));
    CHECK_THAT(errorOf("tracks:\n  camera.position: {expr: \"t\"}\n"),
               Catch::Contains("expected a list of 4 formulas"));
    CHECK_THAT(errorOf("tracks:\n  fractal.algebra: {expr: \"t\"}\n"), Catch::Contains("a choice can only be keyed"));
    CHECK_THAT(errorOf("tracks:\n  camera.fov: {audio: {band: [50, 200]}}\n"), Catch::Contains("add `audio: FILE`"));
}

TEST_CASE("sample shows each formula track's value at the frame", "[expr][cli]") {
    std::string tl = writeTimeline("fps: 10\nduration: 2\ntracks:\n  camera.fov: {expr: \"40 + f/2\"}\n");
    auto r = test::runJulia("sample " + tl + " --frame 5");
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("# tracks.camera.fov: 42.5 (expr)"));
    CHECK_THAT(r.output, Catch::Contains("fov: 42.5"));
}
