// The studio editors' server side in-process: key edits from the graph editor, formula tracks
// (their syntax errors at the formula's own column), the curves the graph draws (equal to the
// timeline's frames), the key registry the look panel is built from, and the soundtrack kept on
// saving. The page itself is tested in Chromium by tests/studio_graph_browser.py.

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/audio_decode.h"
#include "scene/params.h"
#include "studio/edit_timeline.h"
#include "studio/session.h"
#include "studio/track_edits.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;
using namespace j4d::studio;
namespace fs = std::filesystem;

namespace {

const char* KEYED =
    "fps: 10\nframes: 20\nimage: {width: 32, height: 18}\ntracks:\n"
    "  camera.fov:\n    - {frame: 0, value: 40, interp: linear}\n"
    "    - {frame: 10, value: 50, interp: bezier, out: 58}\n    - {frame: 19, value: 45}\n"
    "  camera.position:\n    - {frame: 0, value: [0, 0, 3, 0]}\n    - {frame: 19, value: [0, 1, 3, 0]}\n";

double fovAt(const Timeline& tl, int frame) {
    return tl.frameScene(frame).camera.fov;
}

}  // namespace

TEST_CASE("editKey moves a key in time and value and sets its interp and bezier controls", "[studio]") {
    test::TempDir dir("studio-editkey");
    test::writeText(dir / "t.yaml", KEYED);
    EditTimeline e = EditTimeline::fromTimeline(loadTimeline(dir / "t.yaml", decodeAudioMono));
    KeyChange c;
    c.frame = 14;
    c.value = std::vector<double>{56};
    editKey(e, "fov", 10, c);
    Timeline tl = compileTimeline(e.toYaml(), "t.yaml");
    CHECK(fovAt(tl, 14) == 56);
    // The bezier segment from 14 to 19 keeps its control: a third of the way it is not linear.
    CHECK(fovAt(tl, 16) != 56 + (45 - 56) * 0.4);
    KeyChange lin;
    lin.interp = Interp::Linear;
    lin.out = std::vector<double>{};
    editKey(e, "camera.fov", 14, lin);
    tl = compileTimeline(e.toYaml(), "t.yaml");
    CHECK(fovAt(tl, 16) == Approx(56 + (45 - 56) * 0.4).epsilon(1e-15));
    // A key onto another key's frame, a wrong width, no key there, a choice's value: refused.
    KeyChange onto;
    onto.frame = 19;
    CHECK_THROWS_AS(editKey(e, "camera.fov", 14, onto), InputError);
    KeyChange wide;
    wide.value = std::vector<double>{1, 2};
    CHECK_THROWS_AS(editKey(e, "camera.fov", 14, wide), InputError);
    CHECK_THROWS_AS(editKey(e, "camera.fov", 10, lin), InputError);
    KeyChange comp;
    comp.value = std::vector<double>{0, 2, 3, 0};
    editKey(e, "camera.position", 19, comp);
    CHECK(compileTimeline(e.toYaml(), "t.yaml").frameScene(19).camera.position.y == 2);
}

TEST_CASE("setFormulas makes formula tracks and reports a syntax error at the formula's column", "[studio]") {
    EditTimeline e = EditTimeline::fromScene(Scene{}, 10, 20);
    setFormulas(e, "camera.rotate.xw", "expr", {"360*t/T"});
    Timeline tl = compileTimeline(e.toYaml(), "t.yaml");
    CHECK(tl.frameScene(5).camera.rotate.xw == 90);
    try {
        setFormulas(e, "camera.rotate.xw", "expr", {"20*sin(2*pi*t/8))"});
        FAIL("a syntax error was accepted");
    } catch (const FormulaError& x) {
        CHECK(x.component == 0);
        CHECK(x.column == 17);  // the extra ')'
    }
    try {
        setFormulas(e, "camera.target", "expr", {"0", "0", "0", "sin(t"});
        FAIL("a syntax error was accepted");
    } catch (const FormulaError& x) {
        CHECK(x.component == 3);
    }
    CHECK_THROWS_AS(setFormulas(e, "camera.target", "expr", {"0"}), InputError);  // one per component
    setFormulas(e, "camera.target", "expr", {"0", "0", "0", "0.2*sin(t)"});
    setFormulas(e, "camera.target", "add", {"0", "0.1", "0", "0"});
    tl = compileTimeline(e.toYaml(), "t.yaml");
    CHECK(tl.frameScene(10).camera.target.w == 0.2 * std::sin(1.0));
    CHECK(tl.frameScene(10).camera.target.y == 0.1);
    // A formula track takes no keys; removing it removes it.
    e.setKeys(3, {{"camera.rotate.xw", "12"}}, Interp::Linear);
    CHECK(compileTimeline(e.toYaml(), "t.yaml").frameScene(5).camera.rotate.xw == 90);
    CHECK(removeTrack(e, "camera.rotate.xw"));
    CHECK(compileTimeline(e.toYaml(), "t.yaml").frameScene(5).camera.rotate.xw == 0);
}

TEST_CASE("the graph's curves are the timeline's values at every frame", "[studio]") {
    test::TempDir dir("studio-curves");
    test::writeText(dir / "t.yaml", std::string(KEYED) + "  camera.rotate.xw: {expr: \"20*sin(2*pi*t/8)\"}\n");
    Session s(dir.path, dir / "t.yaml", "julia4d", 1);
    auto j = nlohmann::json::parse(s.curvesJson());
    Timeline tl = loadTimeline(dir / "t.yaml", decodeAudioMono);
    REQUIRE(j["frames"].size() == 20);
    for (int f = 0; f < 20; ++f) {
        Scene sc = tl.frameScene(f);
        CHECK(j["curves"]["camera.fov"][0][f].get<double>() == sc.camera.fov);
        CHECK(j["curves"]["camera.position"][1][f].get<double>() == sc.camera.position.y);
        CHECK(j["curves"]["camera.rotate.xw"][0][f].get<double>() == sc.camera.rotate.xw);
    }
    auto t = nlohmann::json::parse(s.tracksJson());
    CHECK(t["tracks"][0]["keys"][1]["out"][0] == 58);
    CHECK(t["tracks"][2]["form"] == "expr");
}

TEST_CASE("the registry JSON lists every key with its default, range and choices", "[studio]") {
    auto j = nlohmann::json::parse(registryJson());
    REQUIRE(j.size() == sceneParams().size());
    bool exposure = false, tone = false, light = false;
    for (const auto& p : j) {
        if (p["path"] == "shading.exposure") exposure = p["kind"] == "number" && p["section"] == "shading";
        if (p["path"] == "shading.tone") tone = p["kind"] == "enum" && p["choices"].size() >= 2;
        if (p["path"] == "shading.light") light = p["kind"] == "vector4" && p["components"].size() == 4;
        if (p["path"] == "image.samples") {
            CHECK(p["range"]["lo"] == 1);
            CHECK(p["range"]["hi"] == 256);
            CHECK(p["default"] == Scene{}.image.samples);
        }
    }
    CHECK(exposure);
    CHECK(tone);
    CHECK(light);
}

TEST_CASE("a timeline with a soundtrack and an audio track is kept on saving", "[studio]") {
    test::TempDir dir("studio-audio");
    fs::copy_file(test::sourcePath("timelines/music.flac"), dir / "music.flac");
    test::writeText(dir / "song.yaml",
                    "audio: music.flac\nduration: audio\nfps: 10\nimage: {width: 32, height: 18}\ntracks:\n"
                    "  fractal.mu.j: {audio: {band: [30, 90], attack: 0.02, release: 0.2, range: [0, 0.18]}}\n");
    fs::create_directory(dir / "sub");
    Session s(dir.path, dir / "song.yaml", "julia4d", 1);
    s.save("sub/copy.yaml");
    Timeline a = loadTimeline(dir / "song.yaml", decodeAudioMono), b = loadTimeline(dir / "sub/copy.yaml", decodeAudioMono);
    REQUIRE(a.frameCount == b.frameCount);
    for (int f = 0; f < a.frameCount; f += 7) CHECK(a.frameScene(f).fractal.mu.z == b.frameScene(f).fractal.mu.z);
    CHECK(test::readText(dir / "sub/copy.yaml").find("audio: ../music.flac\n") != std::string::npos);
    auto j = nlohmann::json::parse(s.audioJson());
    CHECK(j["duration"].get<double>() == Approx(8.0).margin(0.05));
    CHECK(j["waveMax"].size() == 800);  // 4 pieces a frame, at least 800
    CHECK(j["waveSeconds"].get<double>() * 800 == Approx(a.frameCount / a.fps));
    CHECK(j["envelopes"]["fractal.mu.j"]["envelope"].size() == size_t(a.frameCount));
}

TEST_CASE("editKey deletes one key of one track, and a track's last key takes the track", "[studio]") {
    test::TempDir dir("studio-delete-key");
    test::writeText(dir / "t.yaml", KEYED);
    EditTimeline e = EditTimeline::fromTimeline(loadTimeline(dir / "t.yaml", decodeAudioMono));
    KeyChange del;
    del.remove = true;
    editKey(e, "camera.fov", 10, del);
    Timeline tl = compileTimeline(e.toYaml(), "t.yaml");
    CHECK(fovAt(tl, 10) == Approx(40 + (45 - 40) * 10.0 / 19).epsilon(1e-12));  // linear from 0 to 19 now
    // The other track keeps its key at the same frame's neighbours; camera.position is untouched.
    CHECK(tl.frameScene(19).camera.position.y == 1);
    CHECK_THROWS_AS(editKey(e, "camera.fov", 10, del), InputError);  // gone
    KeyChange both = del;
    both.value = std::vector<double>{1};
    CHECK_THROWS_AS(editKey(e, "camera.fov", 0, both), InputError);
    editKey(e, "camera.position", 0, del);
    editKey(e, "camera.position", 19, del);
    CHECK(std::none_of(e.tracks.begin(), e.tracks.end(), [](const EditTrack& t) { return t.path == "camera.position"; }));
    tl = compileTimeline(e.toYaml(), "t.yaml");
    CHECK(tl.frameScene(19).camera.position.z == Scene{}.camera.position.z);
}

TEST_CASE("editAudio sets an audio track's band, attack, release and range, which the loader judges", "[studio]") {
    test::TempDir dir("studio-edit-audio");
    fs::copy_file(test::sourcePath("timelines/music.flac"), dir / "music.flac");
    test::writeText(dir / "song.yaml",
                    "audio: music.flac\nfps: 10\nframes: 40\nimage: {width: 32, height: 18}\ntracks:\n"
                    "  fractal.mu.j: {audio: {band: [30, 90], attack: 0.02, release: 0.2, range: [0, 0.18]}}\n"
                    "  camera.fov:\n    - {frame: 0, value: 40}\n    - {frame: 9, value: 50}\n");
    Session s(dir.path, dir / "song.yaml", "julia4d", 1);
    AudioChange c;
    c.band = std::vector<double>{200, 2000};
    c.release = 0.5;
    c.hi = std::vector<double>{0.3};
    s.edit([&](EditTimeline& e) { editAudio(e, "fractal.mu.j", c); });
    s.save("edited.yaml");
    const std::string text = test::readText(dir / "edited.yaml");
    CHECK(text.find("fractal.mu.j: {audio: {band: [200, 2000], attack: 0.02, release: 0.5, range: [0, 0.3]}}") !=
          std::string::npos);
    // The saved file is what the session renders, and the new band moves the value.
    Timeline saved = loadTimeline(dir / "edited.yaml", decodeAudioMono);
    Timeline old = loadTimeline(dir / "song.yaml", decodeAudioMono);
    bool moved = false;
    for (int f = 0; f < 40; f += 3) {
        CHECK(saved.frameScene(f).fractal.mu.z == s.frameScene(f).fractal.mu.z);
        moved = moved || saved.frameScene(f).fractal.mu.z != old.frameScene(f).fractal.mu.z;
    }
    CHECK(moved);
    // Refused, and the timeline stays: a band past Nyquist or backwards (the loader), a range of
    // the wrong width, a keyed track.
    AudioChange bad;
    bad.band = std::vector<double>{90, 30};
    CHECK_THROWS_AS(s.edit([&](EditTimeline& e) { editAudio(e, "fractal.mu.j", bad); }), InputError);
    bad.band = std::vector<double>{30000, 40000};
    CHECK_THROWS_AS(s.edit([&](EditTimeline& e) { editAudio(e, "fractal.mu.j", bad); }), InputError);
    AudioChange wide;
    wide.lo = std::vector<double>{0, 1};
    CHECK_THROWS_AS(s.edit([&](EditTimeline& e) { editAudio(e, "fractal.mu.j", wide); }), InputError);
    CHECK(s.frameScene(9).fractal.mu.z == saved.frameScene(9).fractal.mu.z);
    CHECK_THROWS_AS(s.edit([&](EditTimeline& e) { editAudio(e, "camera.fov", c); }), InputError);
}
