// The studio's editing, in-process: keying sets that pin what was keyed before, one render
// counter per page load, undo and redo across saves, and saves that patch the user's text
// (comments, order, formula and audio tracks kept). The page is tested in Chromium by
// tests/studio_keys_browser.py.

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "io/audio_decode.h"
#include "io/image_io.h"
#include "io/image_memory.h"
#include "render/renderer.h"
#include "scene/params.h"
#include "studio/edit_timeline.h"
#include "studio/session.h"
#include "timeline/timeline.h"
#include "timeline/yaml_writer.h"
#include "studio/same_frames.h"
#include "util.h"

using namespace j4d;
using namespace j4d::studio;
namespace fs = std::filesystem;
using test::requireSameFrames;

namespace {

/// The text with a comment line after every line and one at the end of the first `fps:` line.
std::string withComments(const std::string& text) {
    std::istringstream in(text);
    std::string out, line;
    for (int n = 0; std::getline(in, line); ++n) {
        if (line.rfind("fps:", 0) == 0) line += "   # the rate, commented";
        out += line + "\n";
        int indent = int(line.find_first_not_of(' '));
        out += std::string(size_t(std::max(indent, 0)), ' ') + "# studio round-trip comment " + std::to_string(n) + "\n";
    }
    return out;
}

std::vector<std::string> commentLines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        if (line.find("# ") != std::string::npos) out.push_back(line.substr(line.find("# ")));
    return out;
}

}  // namespace

TEST_CASE("Add key on an untouched camera keeps frame 0 and a new track is pinned at the frames keyed before",
          "[studio]") {
    test::TempDir dir("studio-keys");
    test::writeText(dir / "t.yaml", "fps: 30\nframes: 60\nfractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 48, height: 27}\n");
    Session session(dir.path, dir / "t.yaml", J4D_BINARY, 1);
    const Scene at0 = session.frameScene(0);
    // The camera set at 0, untouched: every camera key is keyed, rotations at 0 included.
    session.setKeys(0, {{"camera.position", "[0, 0, 3, 0]"}, {"camera.rotate.xz", "0"}}, Interp::Smooth);
    // A track the set at 0 did not have (fov), first keyed at 30 after a change...
    session.setKeys(30, {{"camera.rotate.xz", "24"}, {"camera.fov", "30"}}, Interp::Smooth);
    session.setKeys(59, {{"camera.rotate.xz", "24"}, {"camera.fov", "30"}, {"camera.rotate.xw", "-16"}}, Interp::Smooth);
    session.save("saved.yaml");
    Timeline saved = loadTimeline(dir / "saved.yaml", decodeAudioMono);
    // ...is pinned at 0 with what frame 0 showed, so frame 0 renders as it was keyed.
    CHECK(saved.frameScene(0).camera.fov == at0.camera.fov);
    CHECK(saved.frameScene(0).camera.rotate.xz == 0);
    CHECK(saved.frameScene(0).camera.rotate.xw == 0);
    CHECK(saved.frameScene(30).camera.rotate.xw == 0);  // pinned at 30 as well
    CHECK(saved.frameScene(30).camera.fov == 30);
    CHECK(saved.frameScene(59).camera.rotate.xw == -16);
    CHECK(encodePng(render(saved.frameScene(0))) == encodePng(render(at0)));
    // Without `before` (a timeline edited in memory) nothing is pinned: the track holds its value.
    EditTimeline e = EditTimeline::fromScene(Scene{}, 30, 60);
    e.setKeys(0, {{"camera.rotate.xz", "0"}}, Interp::Smooth);
    e.setKeys(30, {{"camera.fov", "30"}}, Interp::Smooth);
    CHECK(compileTimeline(e.toYaml(), "t.yaml").frameScene(0).camera.fov == 30);
}

TEST_CASE("each page load has its own render counter and a stale or bad one does not poison the session", "[studio]") {
    test::TempDir dir("studio-clients");
    test::writeText(dir / "t.yaml", "fps: 10\nframes: 4\nimage: {width: 32, height: 18}\n");
    Session session(dir.path, dir / "t.yaml", J4D_BINARY, 1);
    const Scene s = session.frameScene(0);
    REQUIRE_FALSE(session.renderView("page-a", 40, s, true).stale);
    // A reload (a new id) starts again at 1 and draws at once; so does a second tab.
    CHECK_FALSE(session.renderView("page-b", 1, s, true).stale);
    CHECK_FALSE(session.renderView("page-c", 1, s, false).stale);
    // The old page's late request is refused, and its next one still draws.
    CHECK_THROWS_AS(session.renderView("page-a", 39, s, true), InputError);
    CHECK_FALSE(session.renderView("page-a", 41, s, true).stale);
    CHECK_FALSE(session.renderView("page-b", 2, s, true).stale);
}

TEST_CASE("undo and redo step through the edits, across a save, and know what is unsaved", "[studio]") {
    test::TempDir dir("studio-undo");
    test::writeText(dir / "t.yaml", "fps: 10\nframes: 20\nimage: {width: 32, height: 18}\n");
    Session session(dir.path, dir / "t.yaml", J4D_BINARY, 1);
    auto state = [&] { return nlohmann::json::parse(session.stateJson()); };
    CHECK((state()["dirty"] == false && state()["canUndo"] == false && state()["canRedo"] == false));
    session.setKeys(0, {{"camera.fov", "40"}}, Interp::Linear);
    session.setKeys(10, {{"camera.fov", "20"}}, Interp::Linear);
    CHECK(session.frameScene(5).camera.fov == 30);
    CHECK((state()["dirty"] == true && state()["canUndo"] == true));
    session.save("t.yaml");
    CHECK(state()["dirty"] == false);
    REQUIRE(session.undo());  // across the save
    CHECK(session.frameScene(5).camera.fov == 40);
    CHECK(state()["dirty"] == true);
    REQUIRE(session.redo());
    CHECK(session.frameScene(5).camera.fov == 30);
    CHECK(state()["dirty"] == false);
    REQUIRE(session.undo());
    REQUIRE(session.undo());
    CHECK_FALSE(session.undo());
    CHECK(state()["keyFrames"].empty());
    session.setKeys(3, {{"camera.fov", "50"}}, Interp::Linear);  // a new edit drops the redo steps
    CHECK_FALSE(session.redo());
    // Another existing file is not overwritten without asking; the one opened is.
    test::writeText(dir / "other.yaml", "# mine\n");
    CHECK(session.wouldOverwrite("other.yaml"));
    CHECK_FALSE(session.wouldOverwrite("t.yaml"));
    CHECK_FALSE(session.wouldOverwrite("new.yaml"));
}

TEST_CASE("saving every shipped timeline, with comments added, keeps its text and changes only what was edited",
          "[studio]") {
    for (const auto& entry : fs::directory_iterator(test::sourcePath("timelines"))) {
        if (entry.path().extension() != ".yaml") continue;
        INFO(entry.path().string());
        // Compiled as if it lay beside the original, so its `scene:` and `audio:` resolve as there.
        const std::string home = entry.path().string();
        const std::string text = withComments(test::readText(home));
        Timeline original = compileTimeline(text, "t.yaml", home);
        requireSameFrames(loadTimeline(home, decodeAudioMono), original);

        // No edit: the text, byte for byte (formula and audio tracks included).
        EditTimeline edit = EditTimeline::fromTimeline(original, text);
        edit.home = home;
        CHECK(edit.toYaml() == text);

        // A new track holding the base value, and an edited track re-keyed at its own values: every
        // frame stays the same, every comment outside the edited track survives.
        const Scene s0 = original.frameScene(0);
        edit.setKeys(0, {{"shading.ambient", fmt::format("{}", s0.shading.ambient)}}, Interp::Linear);
        std::string rekeyed;
        size_t rekeyedLines = 0;  // the track's lines in the file: its name and one a key
        for (EditTrack& t : edit.tracks)
            if (!t.driven() && !t.isEnum && t.path != "shading.ambient" && rekeyed.empty()) {
                t.edited = true;
                rekeyed = t.path;
                rekeyedLines = 1 + t.keys.size();
            }
        const std::string patched = edit.toYaml();
        CHECK(patched != text);
        requireSameFrames(original, compileTimeline(patched, "t.yaml", home));
        auto before = commentLines(text), after = commentLines(patched);
        size_t kept = 0;
        for (const std::string& c : after) kept += std::count(before.begin(), before.end(), c) > 0;
        CHECK(kept == after.size());  // nothing new among the comments, and in order:
        CHECK(std::is_sorted(after.begin(), after.end(), [&](const std::string& a, const std::string& b) {
            return std::find(before.begin(), before.end(), a) < std::find(before.begin(), before.end(), b);
        }));
        // Comments lost: only those inside the re-keyed track.
        CHECK(before.size() - after.size() <= rekeyedLines);
        CHECK(patched.find("# the rate, commented") != std::string::npos);

        // The length: fps and frames patched in place (a duration becomes frames).
        EditTimeline len = EditTimeline::fromTimeline(original, text);
        len.frames = original.frameCount + 1;
        len.lengthEdited = true;
        Timeline longer = compileTimeline(len.toYaml(), "t.yaml", home);
        CHECK(longer.frameCount == original.frameCount + 1);
        CHECK(longer.fps == original.fps);
        CHECK(len.toYaml().find("# the rate, commented") != std::string::npos);
    }
}

TEST_CASE("a timeline with a soundtrack, formula and audio tracks opens, is keyed and saves them intact", "[studio]") {
    test::TempDir dir("studio-music");
    fs::copy_file(test::sourcePath("timelines/music.yaml"), dir / "music.yaml");
    fs::copy_file(test::sourcePath("timelines/music.flac"), dir / "music.flac");
    fs::create_directory(dir / "sub");
    Session session(dir.path, dir / "music.yaml", J4D_BINARY, 1);
    // (Linear: smooth steps between equal keys may differ from the value in the last bit.)
    auto skipped = session.setKeys(0, {{"camera.fov", "40"}, {"camera.position", "[0, 0, 3.2, 0]"}}, Interp::Linear);
    CHECK(skipped == std::vector<std::string>{"camera.fov"});  // the audio track drives it
    session.save("sub/keyed.yaml");  // elsewhere: `audio:` follows
    const std::string saved = test::readText(dir / "sub/keyed.yaml");
    const std::string original = test::readText(dir / "music.yaml");
    for (const char* kept : {"  camera.rotate.xw: {expr: \"360*t/T\"}\n", "    add: \"0.015*sin(2*pi*2*t)\"\n",
                             "duration: audio                # the song's length: 8 s, 240 frames\n"})
        CHECK(saved.find(kept) != std::string::npos);
    CHECK(saved.find("audio: ../music.flac\n") != std::string::npos);  // relocated, plain as written
    CHECK(saved.find("  camera.position:\n    - {frame: 0, value: [0, 0, 3.2, 0], interp: linear}\n") !=
          std::string::npos);
    Timeline a = loadTimeline(dir / "music.yaml", decodeAudioMono), b = loadTimeline(dir / "sub/keyed.yaml", decodeAudioMono);
    requireSameFrames(a, b);  // the key holds the base value: nothing moved
}
