// Cut planes (scene.cut): 4D half-spaces that cut the set open. Real renders of the mu = 0 set,
// the ball |q| <= 4^(1/256) at n = 8, whose cut faces are known in closed form.

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"
#include "fractal/queries.h"
#include "render/camera.h"
#include "render/cuts.h"
#include "render/march.h"
#include "render/renderer.h"
#include "render/shading.h"
#include "scene/params.h"
#include "timeline/scene_doc.h"
#include "timeline/timeline.h"
#include "timeline/yaml_writer.h"
#include "util.h"

using namespace j4d;

namespace {

/// The depth pass's cut codes per pixel (render/cuts.h), which core::Image does not carry.
std::vector<uint8_t> cutCodes(const Scene& s, const RenderOptions& opt = {}) {
    ByteBuffer codes;
    renderDepth(s, opt, nullptr, &codes);
    return {codes.begin(), codes.end()};
}

const double BALL = std::pow(4.0, 1.0 / 256);  // radius of the mu = 0, n = 8 set

Scene ballScene(int w, int h) {
    Scene s = loadSceneText("fractal: {mu: [0, 0, 0, 0]}\nshading: {preset: paper}\n", "test").scene;
    s.image.width = w, s.image.height = h, s.image.samples = 1;
    return s;
}

void setPlane(Scene& s, int slot, Vec4 normal, double offset) {
    s.cut.planes[size_t(slot)] = {normal, offset};
}

/// Where the ray of pixel (x, y) meets the plane dot(n, p) = offset (n unit), in double.
double planeT(const Camera& cam, int x, int y, const Vec4& n, double offset) {
    Vec4 d = cam.ray(x, y);
    return (offset - glm::dot(n, cam.eye)) / glm::dot(n, d);
}

constexpr size_t N_X = 0, SHADOW = 14, AO = 15;  // passChannels(): N.x .. N.w, P, diffuse, specular, shadow.Y, ao.Y

}  // namespace

TEST_CASE("cut: a plane through the ball's centre facing the camera leaves a flat disc", "[cut]") {
    const int W = 48, H = 36;
    for (Method m : {Method::Hybrid, Method::PostStep, Method::Fixed, Method::DE}) {
        INFO(toString(m));
        Scene s = ballScene(W, H);
        s.march.method = m;
        Image whole = renderDepth(s);
        setPlane(s, 0, {0, 0, 2, 0}, 0);  // removes z > 0, the half facing the eye; any length
        RenderOptions opt;
        opt.passes = true;
        RenderStats stats;
        Image img = render(s, opt, &stats);
        const std::vector<uint8_t> imgCuts = cutCodes(s, opt);
        Camera cam = makeCamera(s.camera, W, H);
        const Vec4 n(0, 0, 1, 0);
        int hits = 0, disc = 0, wholeHits = 0, badDepth = 0, badNormal = 0, notCap = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const size_t i = img.index(x, y);
                wholeHits += std::isfinite(whole.depth[i]);
                const double t = planeT(cam, x, y, n, 0);
                const Vec4 p = cam.eye + t * cam.ray(x, y);
                // Pixels whose disc point is clearly inside or outside the ball (not on its rim;
                // de stops within de_epsilon footprints of J, the unit sphere, so its rim is wider).
                const double r = glm::length(p);
                if (std::abs(r - BALL) < (m == Method::DE ? 0.02 : 1e-3)) continue;
                disc += r < BALL;
                if (!std::isfinite(img.depth[i])) continue;
                ++hits;
                notCap += imgCuts[i] != cutPlaneCode(0);
                badDepth += img.depth[i] != Approx(t).epsilon(2e-7);  // float precision
                const float* aux = img.auxPixel(x, y);
                badNormal += aux[N_X] != 0 || aux[N_X + 1] != 0 || aux[N_X + 2] != 1 || aux[N_X + 3] != 0;
            }
        CHECK(disc > 200);
        CHECK(hits == disc);
        CHECK(notCap == 0);
        CHECK(badDepth == 0);
        CHECK(badNormal == 0);
        // The disc is narrower than the ball's silhouette (atan(R/3) < asin(R/3)).
        CHECK(int(stats.hits) < wholeHits);
        CHECK(int(stats.hits) > wholeHits * 3 / 4);
    }
}

TEST_CASE("cut: two planes cut a wedge, each cap carrying its plane's code, depth and normal", "[cut]") {
    const int W = 64, H = 48;
    Scene s = ballScene(W, H);
    const Vec4 a = glm::normalize(Vec4(1, 0, 1, 0)), b = glm::normalize(Vec4(-1, 0, 1, 0));
    setPlane(s, 0, a, 0.1);
    setPlane(s, 2, b, -0.2);  // slot 3: slots need not be filled in order
    RenderOptions opt;
    opt.passes = true;
    Image img = render(s, opt);
    const std::vector<uint8_t> imgCuts = cutCodes(s, opt);
    Camera cam = makeCamera(s.camera, W, H);
    int caps[2] = {0, 0}, wrong = 0, other = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = img.index(x, y);
            if (!std::isfinite(img.depth[i])) continue;
            const uint8_t code = imgCuts[i];
            if (code != cutPlaneCode(0) && code != cutPlaneCode(2)) {
                ++other;
                continue;
            }
            const int k = code == cutPlaneCode(0) ? 0 : 1;
            const Vec4& n = k == 0 ? a : b;
            ++caps[k];
            const float* aux = img.auxPixel(x, y);
            wrong += img.depth[i] != Approx(planeT(cam, x, y, n, k == 0 ? 0.1 : -0.2)).epsilon(2e-7);
            for (int c = 0; c < 4; ++c) wrong += aux[N_X + size_t(c)] != Approx(n[c]).margin(1e-6);
            // The cap point is on the kept side of the other plane.
            const Vec4 p = cam.eye + double(img.depth[i]) * cam.ray(x, y);
            wrong += glm::dot(k == 0 ? b : a, p) > (k == 0 ? -0.2 : 0.1) + 1e-5;
        }
    CHECK(caps[0] > 100);
    CHECK(caps[1] > 100);
    CHECK(wrong == 0);
    CHECK(other == 0);  // from (0, 0, 3, 0) the wedge shows only its two faces
}

TEST_CASE("cut: a plane that is off, or keeps the whole set, changes nothing bit for bit", "[cut]") {
    Scene base;
    base.fractal.mu = {-0.2, 0.8, 0, 0};
    base.image.width = 64, base.image.height = 36;  // studio: soft shadows, AO, AA
    RenderOptions opt;
    opt.passes = true;
    Image ref = render(base, opt);
    const std::vector<uint8_t> refCuts = cutCodes(base, opt);
    Scene off = base;
    setPlane(off, 1, {0, 0, 0, 0}, 0.4);  // zero normal: off, whatever the offset
    Scene beyond = base;
    setPlane(beyond, 0, {0.3, -0.2, 1, 0.1}, 50);  // far outside the bounding sphere
    for (const Scene* s : {&off, &beyond}) {
        Image img = render(*s, opt);
        const std::vector<uint8_t> imgCuts = cutCodes(*s, opt);
        CHECK(img.rgba == ref.rgba);
        CHECK(img.depth == ref.depth);
        CHECK(img.aux == ref.aux);
        CHECK(imgCuts == refCuts);
    }
}

TEST_CASE("cut: the removed part casts no shadow and occludes nothing", "[cut][shading]") {
    // Every cap point's shadow ray, and every AO tap, would start inside the removed half of the
    // ball (the set goes on there), so without the cut they would be black and fully occluded.
    const int W = 40, H = 30;
    for (Shadows mode : {Shadows::Hard, Shadows::Soft}) {
        INFO(int(mode));
        Scene s = ballScene(W, H);
        s.shading.shadows = mode;
        s.shading.ao = 1;
        s.shading.aoRadius = 0.2;
        setPlane(s, 0, {0, 0, 1, 0}, 0);  // the light (-1, 1, 1, 0) faces the cap
        RenderOptions opt;
        opt.passes = true;
        Image img = render(s, opt);
        const std::vector<uint8_t> imgCuts = cutCodes(s, opt);
        Camera cam = makeCamera(s.camera, W, H);
        int caps = 0, shadowed = 0, occluded = 0, wouldBlock = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const size_t i = img.index(x, y);
                if (imgCuts[i] != cutPlaneCode(0)) continue;
                ++caps;
                const float* aux = img.auxPixel(x, y);
                shadowed += aux[SHADOW] != 1.0f;
                occluded += aux[AO] < 0.999f;
                const Vec4 p = cam.eye + double(img.depth[i]) * cam.ray(x, y);
                const Vec4 first = p + 2e-3 * double(img.depth[i]) * Vec4(0, 0, 1, 0);  // the shadow ray's start
                wouldBlock += insideSet(s.fractal, first);
            }
        CHECK(caps > 300);
        CHECK(wouldBlock > caps * 9 / 10);  // the test has teeth
        CHECK(shadowed == 0);
        CHECK(occluded == 0);
    }
}

TEST_CASE("cut: the default scene cut open is lit where the removed part shadowed it", "[cut][shading]") {
    // The default set lit from the removed side: the part a plane cuts away shadowed parts of
    // the rest. Cut it away and those shadows go; nothing kept gets darker.
    struct Case {
        Vec4 normal, light;
    };
    for (const Case& c : {Case{{1, 0, 0, 0}, {1, 0, 0, 0}}, Case{{0, -1, 0, 0}, {1, -1, 0, 0}}}) {
        Scene s;
        s.fractal.mu = {-0.2, 0.8, 0, 0};
        s.image.width = 64, s.image.height = 36, s.image.samples = 1;
        s.shading.shadows = Shadows::Hard;
        s.shading.ao = 0;
        s.shading.light.direction = c.light;
        RenderOptions opt;
        opt.passes = true;
        Image whole = render(s, opt);
        setPlane(s, 0, c.normal, 0.1);
        Image cut = render(s, opt);
        const std::vector<uint8_t> cutCuts = cutCodes(s, opt);
        int lit = 0, darker = 0, compared = 0;
        for (int y = 0; y < 36; ++y)
            for (int x = 0; x < 64; ++x) {
                const size_t i = cut.index(x, y);
                if (cutCuts[i] || !std::isfinite(cut.depth[i]) || cut.depth[i] != whole.depth[i]) continue;
                ++compared;  // the same surface point, kept
                const float a = whole.auxPixel(x, y)[SHADOW], b = cut.auxPixel(x, y)[SHADOW];
                lit += a < 0.5f && b == 1.0f;
                darker += b < a;
            }
        CHECK(compared > 300);
        CHECK(lit > 15);
        CHECK(darker == 0);
    }
}

TEST_CASE("cut: bit-identical across thread counts, with antialiasing, hybrid and de, each and overlap", "[cut]") {
    Scene s;
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    s.image.width = 72, s.image.height = 40;
    setPlane(s, 0, {0.2, 0.1, 1, 0}, 0.05);
    setPlane(s, 1, {0, 1, 0, 0.3}, 0.1);
    for (CutRemove mode : {CutRemove::Each, CutRemove::Overlap})
        for (Method m : {Method::Hybrid, Method::DE}) {
            s.cut.remove = mode;
            s.march.method = m;
            RenderOptions o1, o2;
            o1.threads = 1, o2.threads = 2;
            o1.passes = o2.passes = true;
            Image a = render(s, o1), b = render(s, o2);
            const std::vector<uint8_t> aCuts = cutCodes(s, o1), bCuts = cutCodes(s, o2);
            INFO(toString(m) << (mode == CutRemove::Overlap ? " overlap" : " each"));
            CHECK(a.rgba == b.rgba);
            CHECK(a.depth == b.depth);
            CHECK(a.aux == b.aux);
            CHECK(aCuts == bCuts);
        }
}

TEST_CASE("cut: the scalar reference and the packets agree on caps", "[cut][march]") {
    Scene s = ballScene(32, 24);
    setPlane(s, 0, {0.3, 0, 1, 0}, 0.2);
    Camera cam = makeCamera(s.camera, 32, 24);
    const MarchSetup setup = makeMarchSetup(s);
    Image img = renderDepth(s);
    const std::vector<uint8_t> imgCuts = cutCodes(s);
    int caps = 0, differ = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 32; ++x) {
            RayHit h = marchRay(setup, cam.eye, cam.ray(x, y));  // what --pixel prints
            const size_t i = img.index(x, y);
            differ += h.hit != std::isfinite(img.depth[i]) || h.cut != imgCuts[i];
            if (h.cut) {
                ++caps;
                differ += float(h.t) != img.depth[i];
            }
        }
    CHECK(caps > 100);
    CHECK(differ == 0);
}

TEST_CASE("cut: an eye on the removed side is not inside the set", "[cut]") {
    Scene s = ballScene(16, 12);
    s.camera.position = {0, 0, 0.5, 0};
    CHECK(eyeInsideSet(s));
    setPlane(s, 0, {0, 0, 1, 0}, 0.2);  // removes z > 0.2, the eye with it
    CHECK_FALSE(eyeInsideSet(s));
    // The rays start at the plane: a cap, not the near clip.
    const std::vector<uint8_t> imgCuts = cutCodes(s);
    for (auto c : imgCuts) CHECK(c == cutPlaneCode(0));
    setPlane(s, 0, {0, 0, 1, 0}, 0.7);  // the eye is kept: inside again
    CHECK(eyeInsideSet(s));
}

TEST_CASE("cut: keys are listed, keyframeable and validated", "[cut][registry]") {
    for (const char* key : {"cut.plane1.normal", "cut.plane1.offset", "cut.plane2.normal", "cut.plane2.offset",
                            "cut.plane3.normal", "cut.plane3.offset"}) {
        INFO(key);
        CHECK(resolveParam(key));
    }
    CHECK(resolveParam("cut.plane2.normal.w")->component == 3);
    CHECK(resolveParam("plane1.offset")->param->path == "cut.plane1.offset");

    Scene s = loadSceneText("cut:\n  plane1: {normal: [0, 0, 1, 0], offset: 0.25}\n", "cut.yaml").scene;
    CHECK(s.cut.planes[0].normal == Vec4(0, 0, 1, 0));
    CHECK(s.cut.planes[0].offset == 0.25);
    CHECK(s.cut.planes[1].normal == Vec4(0, 0, 0, 0));
    // sample's YAML loads back to the same planes.
    Scene back = loadSceneText(sceneToYaml(s), "back").scene;
    CHECK(back.cut.planes[0].normal == s.cut.planes[0].normal);
    CHECK(back.cut.planes[0].offset == s.cut.planes[0].offset);

    Timeline tl = loadTimelineText(
        "fps: 10\nduration: 2\n"
        "cut: {plane1: {normal: [0, 0, 1, 0]}}\n"
        "tracks:\n"
        "  cut.plane1.offset:\n"
        "    - {time: 0, value: 1, interp: linear}\n"
        "    - {time: 2, value: -1}\n"
        "  cut.plane1.normal.x:\n"
        "    - {time: 0, value: 0, interp: linear}\n"
        "    - {time: 2, value: 1}\n"
        "  cut.remove:\n"
        "    - {time: 0, value: each}\n"
        "    - {time: 1, value: overlap}\n",
        "sweep.yaml");
    CHECK(tl.evaluate(0).cut.planes[0].offset == Approx(1));
    CHECK(tl.evaluate(10).cut.planes[0].offset == Approx(0));
    CHECK(tl.evaluate(10).cut.planes[0].normal.x == Approx(0.5));
    CHECK(tl.evaluate(10).cut.planes[0].normal.z == 1);
    CHECK(tl.evaluate(9).cut.remove == CutRemove::Each);
    CHECK(tl.evaluate(10).cut.remove == CutRemove::Overlap);

    auto error = [](const std::string& yaml) {
        try {
            loadSceneText(yaml, "bad.yaml");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(error("cut:\n  plane1: {normal: [0, .nan, 1, 0]}\n") ==
          "bad.yaml:2:24: error: cut.plane1.normal: expected a finite number, got \".nan\"");
    CHECK(error("cut:\n  plane2:\n    offset: .inf\n") ==
          "bad.yaml:3:13: error: cut.plane2.offset: expected a finite number, got \".inf\"");
    CHECK(error("cut:\n  plane3: {offset: 2e6}\n") ==
          "bad.yaml:2:20: error: cut.plane3.offset: 2000000 is out of range [-1000000, 1000000]");
    CHECK(error("cut:\n  plane1: {normal: [0, 0, 1]}\n") ==
          "bad.yaml:2:20: error: cut.plane1.normal: expected a list of 4 numbers, got a list of 3");
    CHECK(error("cut:\n  plane4: {offset: 1}\n").find("bad.yaml:2:3: error: cut.plane4: unknown key (did you mean") ==
          0);
}

TEST_CASE("cut: render --pixel names the plane that cut the set, validate knows the eye is cut away", "[cut][cli]") {
    test::TempDir dir("cut");
    test::writeText(dir / "ball.yaml",
                    "fractal: {mu: [0, 0, 0, 0]}\n"
                    "cut: {plane2: {normal: [0, 0, 1, 0], offset: 0}}\n"
                    "image: {width: 64, height: 48}\n");
    auto r = test::runJulia("render " + (dir / "ball.yaml") + " -o " + (dir / "x.png") + " --pixel 32,24");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("near end: plane2\n") != std::string::npos);
    CHECK(r.output.find("hit: true\n") != std::string::npos);
    CHECK(r.output.find("cut: plane2\n") != std::string::npos);
    r = test::runJulia("render " + (dir / "ball.yaml") + " -o " + (dir / "x.png") + " --pixel 0,0");
    CHECK(r.output.find("cut: none\n") != std::string::npos);

    // The eye at z = 0.5 is inside the ball unless a plane removes it.
    test::writeText(dir / "in.yaml", "fractal: {mu: [0, 0, 0, 0]}\ncamera: {position: [0, 0, 0.5, 0]}\n");
    test::writeText(dir / "cut-away.yaml",
                    "fractal: {mu: [0, 0, 0, 0]}\ncamera: {position: [0, 0, 0.5, 0]}\n"
                    "cut: {plane1: {normal: [0, 0, 1, 0], offset: 0.25}}\n");
    CHECK(test::runJulia("validate " + (dir / "in.yaml")).output.find("warning") != std::string::npos);
    r = test::runJulia("validate " + (dir / "cut-away.yaml"));
    CHECK(r.status == 0);
    CHECK(r.output.find("warning") == std::string::npos);
}

TEST_CASE("cut: kept spans of a ray, each and overlap", "[cut]") {
    Scene s;
    setPlane(s, 0, {1, 0, 0, 0}, 0);
    setPlane(s, 2, {0, 2, 0, 0}, 0);                                   // slot 3, any length
    const Vec4 o(-2, -1, 0, 0), d = glm::normalize(Vec4(1, 1, 0, 0));  // along the diagonal, through x, y > 0
    KeptSpan spans[2];
    CutSet each = makeCutSet(s.cut);
    REQUIRE(each.keptSpans(o, d, 0, 10, CUT_NEAR, spans) == 1);  // up to y = 0 (x = 0 comes later)
    CHECK(spans[0].t0 == 0);
    CHECK(spans[0].t1 == Approx(std::sqrt(2.0)));
    CHECK(spans[0].code == CUT_NEAR);
    s.cut.remove = CutRemove::Overlap;  // only x > 0 and y > 0 goes: from x = 0 (t = 2 sqrt 2) on
    CutSet overlap = makeCutSet(s.cut);
    REQUIRE(overlap.keptSpans(o, d, 0, 10, CUT_NEAR, spans) == 1);
    CHECK(spans[0].t1 == Approx(2 * std::sqrt(2.0)));
    // Back the other way: out of the removed quadrant through x = 0 (plane1) at t = sqrt 2 ...
    const Vec4 back(1, 2, 0, 0), dir = glm::normalize(Vec4(-1, -1, 0, 0));
    REQUIRE(overlap.keptSpans(back, dir, 0, 10, CUT_NEAR, spans) == 1);
    CHECK(spans[0].t0 == Approx(std::sqrt(2.0)));
    CHECK(spans[0].code == cutPlaneCode(0));
    // ... and across it: kept before, removed inside, kept after, whose start is the face it leaves by.
    const Vec4 across(3, 1, 0, 0), left = Vec4(-1, 0, 0, 0);  // y = 1 > 0 all along: x decides
    REQUIRE(overlap.keptSpans(Vec4(3, -1, 0, 0), glm::normalize(Vec4(-1, 1, 0, 0)), 0, 10, CUT_NEAR, spans) == 2);
    CHECK(spans[0].t1 == Approx(std::sqrt(2.0)));      // (3, -1) -> y = 0 at t = sqrt 2
    CHECK(spans[1].t0 == Approx(3 * std::sqrt(2.0)));  // x = 0 at t = 3 sqrt 2
    CHECK(spans[1].code == cutPlaneCode(0));
    REQUIRE(overlap.keptSpans(across, left, 0, 10, CUT_NEAR, spans) == 1);
    CHECK(spans[0].t0 == 3);
    CHECK(spans[0].code == cutPlaneCode(0));
    // Parallel to a plane on its kept side: that plane removes nothing, so neither does the overlap.
    REQUIRE(overlap.keptSpans(Vec4(3, -1, 0, 0), left, 0, 10, CUT_NEAR, spans) == 1);
    CHECK(spans[0].t0 == 0);
    CHECK(spans[0].t1 == 10);
}

TEST_CASE("cut: three planes with remove: overlap take an octant out of the ball", "[cut]") {
    const int W = 64, H = 48;
    Scene s = ballScene(W, H);
    s.camera.position = {1.8, 1.4, 2.0, 0};  // inside the octant that goes, looking at the centre
    s.cut.remove = CutRemove::Overlap;
    const Vec4 axes[3] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
    for (int k = 0; k < 3; ++k) setPlane(s, k, axes[k], 0);
    RenderOptions opt;
    opt.passes = true;
    Camera cam = makeCamera(s.camera, W, H);
    for (Method m : {Method::Hybrid, Method::PostStep, Method::DE}) {
        INFO(toString(m));
        s.march.method = m;
        const MarchSetup setup = makeMarchSetup(s);
        Image img = render(s, opt);
        const std::vector<uint8_t> imgCuts = cutCodes(s, opt);
        int caps[3] = {0, 0, 0}, wrong = 0, inOctant = 0, differ = 0, shadowed = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const size_t i = img.index(x, y);
                RayHit h = marchRay(setup, cam.eye, cam.ray(x, y));
                differ += h.hit != std::isfinite(img.depth[i]) || h.cut != imgCuts[i];
                if (!std::isfinite(img.depth[i])) continue;
                const Vec4 p = cam.eye + double(img.depth[i]) * cam.ray(x, y);
                const uint8_t code = imgCuts[i];
                if (code < cutPlaneCode(0)) {
                    inOctant += p.x > 1e-4 && p.y > 1e-4 && p.z > 1e-4;  // surface hits are kept
                    continue;
                }
                const int k = code - cutPlaneCode(0);
                ++caps[k];
                wrong += img.depth[i] != Approx(planeT(cam, x, y, axes[k], 0)).epsilon(2e-7);
                const float* aux = img.auxPixel(x, y);
                for (int c = 0; c < 4; ++c) wrong += aux[N_X + size_t(c)] != float(axes[k][c]);
                for (int c = 0; c < 3; ++c) wrong += p[c] < -1e-5;  // a wall of the octant
                shadowed += aux[SHADOW] != 1.0f;                    // the light (-1, 1, 1) cannot reach behind a wall
            }
        for (int k = 0; k < 3; ++k) CHECK(caps[k] > 80);
        CHECK(wrong == 0);
        CHECK(inOctant == 0);
        CHECK(differ == 0);   // the scalar reference (what --pixel prints) agrees
        CHECK(shadowed > 0);  // the walls shadow each other where the light grazes them
    }
}

TEST_CASE("cut: with remove: overlap the removed octant casts no shadow and occludes nothing", "[cut][shading]") {
    // The light comes from the removed octant: its cut faces are lit, and AO taps over a face, far
    // from the other walls, find nothing.
    const int W = 48, H = 36;
    Scene s = ballScene(W, H);
    s.camera.position = {1.8, 1.4, 2.0, 0};
    s.cut.remove = CutRemove::Overlap;
    s.shading.shadows = Shadows::Hard;
    s.shading.light.direction = {1, 1.2, 0.8, 0};
    s.shading.ao = 1;
    s.shading.aoRadius = 0.1;
    const Vec4 axes[3] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
    for (int k = 0; k < 3; ++k) setPlane(s, k, axes[k], 0);
    RenderOptions opt;
    opt.passes = true;
    Image img = render(s, opt);
    const std::vector<uint8_t> imgCuts = cutCodes(s, opt);
    Camera cam = makeCamera(s.camera, W, H);
    int caps = 0, open = 0, shadowed = 0, occluded = 0, creases = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = img.index(x, y);
            if (imgCuts[i] < cutPlaneCode(0)) continue;
            ++caps;
            const float* aux = img.auxPixel(x, y);
            shadowed += aux[SHADOW] != 1.0f;
            const Vec4 p = cam.eye + double(img.depth[i]) * cam.ray(x, y);
            const int k = imgCuts[i] - cutPlaneCode(0);
            double wall = 10;  // distance to the nearest other wall
            for (int c = 0; c < 3; ++c)
                if (c != k) wall = std::min(wall, p[c]);
            if (wall > 0.12) {
                ++open;
                occluded += aux[AO] < 0.999f;
            } else if (wall < 0.03) {
                creases += aux[AO] < 0.9f;  // near another wall the kept set does occlude
            }
        }
    CHECK(caps > 500);
    CHECK(open > 300);
    CHECK(shadowed == 0);
    CHECK(occluded == 0);
    CHECK(creases > 10);
}

TEST_CASE("cut: remove: overlap removes the eye only where every plane removes it", "[cut]") {
    Scene s = ballScene(16, 12);
    s.camera.position = {0.3, 0.3, 0.3, 0};  // inside the ball
    s.camera.target = {0, 0, 0, 0};
    for (int k = 0; k < 3; ++k) setPlane(s, k, Vec4(k == 0, k == 1, k == 2, 0), 0);
    CHECK_FALSE(eyeInsideSet(s));  // each: any plane removes it
    s.cut.remove = CutRemove::Overlap;
    CHECK_FALSE(eyeInsideSet(s));       // all three do
    setPlane(s, 2, {0, 0, 1, 0}, 0.5);  // the third keeps it
    CHECK(eyeInsideSet(s));
    CHECK(resolveParam("cut.remove"));
    try {
        loadSceneText("cut: {remove: overlaps}\n", "bad.yaml");
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(
            std::string(e.what()) ==
            "bad.yaml:1:15: error: cut.remove: expected one of each overlap, got \"overlaps\" (did you mean overlap?)");
    }
}
