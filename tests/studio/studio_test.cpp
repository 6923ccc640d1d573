// The studio's parts in-process: the folder wall, the token, the timeline it edits and writes
// (round trip through the real loader, bit for bit), key editing, the in-memory PNG, and the
// session's render slot. The page itself is tested in Chromium by tests/studio/studio_browser.py.

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <future>
#include <thread>
#include <nlohmann/json.hpp>
#include <set>
#include <sys/stat.h>

#include "core/error.h"
#include "io/audio_decode.h"
#include "io/image_io.h"
#include "io/image_memory.h"
#include "render/renderer.h"
#include "scene/params.h"
#include "studio/assets.h"
#include "studio/edit_timeline.h"
#include "studio/request_guard.h"
#include "studio/security.h"
#include "studio/server.h"
#include "timeline/scene_doc.h"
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

}  // namespace

TEST_CASE("resolveUnder keeps paths inside the folder", "[studio]") {
    test::TempDir dir("studio-paths");
    fs::create_directories(dir.path / "root" / "sub");
    test::writeText(dir / "root/a.yaml", "fps: 30\n");
    test::writeText(dir / "secret.txt", "x");
    fs::create_directory_symlink(dir.path, dir.path / "root" / "out");                // a folder link out
    fs::create_symlink(dir.path / "secret.txt", dir.path / "root" / "s.txt");         // a file link out
    fs::create_symlink(dir.path / "root" / "a.yaml", dir.path / "root" / "in.yaml");  // a link inside
    fs::path root = dir.path / "root";
    fs::path canon = fs::canonical(root);

    CHECK(resolveUnder(root, "a.yaml") == canon / "a.yaml");
    CHECK(resolveUnder(root, "sub/new.yaml") == canon / "sub" / "new.yaml");  // need not exist
    CHECK(resolveUnder(root, "./a.yaml") == canon / "a.yaml");
    CHECK(resolveUnder(root, "in.yaml") == canon / "a.yaml");
    const std::vector<std::string> refused = {"../secret.txt",
                                              "sub/../../secret.txt",
                                              "sub/..",
                                              "..",
                                              "/etc/passwd",
                                              (dir.path / "secret.txt").string(),
                                              "out/secret.txt",
                                              "s.txt",
                                              "out",
                                              "",
                                              ".",
                                              std::string("a.yaml\0x", 8)};
    for (const std::string& bad : refused) {
        INFO("path \"" << bad << "\"");
        CHECK_THROWS_AS(resolveUnder(root, bad), PathRefused);
    }
}

TEST_CASE("the session token is random hex and compared exactly", "[studio]") {
    std::set<std::string> seen;
    for (int i = 0; i < 20; ++i) {
        std::string t = makeToken();
        REQUIRE(t.size() == 32);
        REQUIRE(t.find_first_not_of("0123456789abcdef") == std::string::npos);
        seen.insert(t);
    }
    CHECK(seen.size() == 20);
    std::string t = makeToken();
    CHECK(tokenMatches(t, t));
    CHECK_FALSE(tokenMatches("", t));
    CHECK_FALSE(tokenMatches(t.substr(0, 31), t));
    CHECK_FALSE(tokenMatches(t + "0", t));
    std::string other = t;
    other[31] = other[31] == '0' ? '1' : '0';
    CHECK_FALSE(tokenMatches(other, t));
    CHECK_FALSE(tokenMatches("", ""));
    CHECK(isLoopback("127.0.0.1"));
    CHECK(isLoopback("::1"));
    CHECK(isLoopback("localhost"));
    CHECK_FALSE(isLoopback("0.0.0.0"));
    CHECK_FALSE(isLoopback("192.168.1.2"));
}

TEST_CASE("every shipped timeline survives the studio's YAML round trip bit for bit", "[studio]") {
    test::TempDir dir("studio-roundtrip");
    for (const auto& e : fs::directory_iterator(test::sourcePath("timelines"))) {
        if (e.path().extension() != ".yaml") continue;
        INFO(e.path().string());
        // Formula, add and audio tracks and the soundtrack too (music.yaml): they are kept.
        Timeline original = loadTimeline(e.path().string(), decodeAudioMono);
        EditTimeline edit = EditTimeline::fromTimeline(original);
        std::string yaml = edit.toYaml();
        Timeline compiled = compileTimeline(yaml, "studio.yaml");
        requireSameFrames(original, compiled);
        // What save writes, loaded from the disk as `julia4d animate` would.
        std::string saved = dir / e.path().filename().string();
        writeFileAtomic(saved, yaml);
        requireSameFrames(original, loadTimeline(saved, decodeAudioMono));
        // And a second round trip writes the same text.
        CHECK(EditTimeline::fromTimeline(compiled).toYaml() == yaml);
    }
}

TEST_CASE("bezier controls and choice tracks survive the round trip", "[studio]") {
    test::TempDir dir("studio-bezier");
    std::string file = dir / "t.yaml";
    test::writeText(file,
                    "fps: 24\nframes: 48\nimage: {width: 64, height: 48}\ntracks:\n"
                    "  camera.target.w:\n    - {time: 0, value: -1, interp: bezier, out: 0.25}\n"
                    "    - {time: 1.3, value: 1, in: 0.7}\n"
                    "  march.method:\n    - {frame: 0, value: hybrid}\n    - {frame: 20, value: poststep}\n");
    Timeline original = loadTimeline(file, decodeAudioMono);
    EditTimeline edit = EditTimeline::fromTimeline(original);
    requireSameFrames(original, compileTimeline(edit.toYaml(), "t.yaml"));
    CHECK(edit.toYaml().find("interp: bezier, out: 0.25") != std::string::npos);
    CHECK(edit.toYaml().find("value: poststep, interp: step") != std::string::npos);
}

TEST_CASE("setKeys, deleteKeys and moveKeys edit tracks the loader then interpolates", "[studio]") {
    EditTimeline e = EditTimeline::fromScene(Scene{}, 10, 30);
    e.setKeys(0, {{"camera.position", "[0, 0, 3, 0]"}, {"mu", "[-0.2, 0.8, 0, 0]"}, {"march.method", "hybrid"}},
              Interp::Linear);
    e.setKeys(20, {{"camera.position", "[0, 0, 5, 0]"}, {"fractal.mu", "[-0.4, 0.6, 0, 0]"}, {"march.method", "fixed"}},
              Interp::Linear);
    REQUIRE(e.tracks.size() == 3);
    CHECK(e.tracks[1].path == "fractal.mu");  // the short form is stored canonically
    CHECK(e.keyFrames() == std::vector<double>{0, 20});
    Timeline tl = compileTimeline(e.toYaml(), "t.yaml");
    CHECK(tl.frameScene(0).camera.position == Vec4(0, 0, 3, 0));
    CHECK(tl.frameScene(10).camera.position == Vec4(0, 0, 4, 0));
    CHECK(tl.frameScene(20).fractal.mu == Vec4(-0.4, 0.6, 0, 0));
    CHECK(tl.frameScene(19).march.method == Method::Hybrid);
    CHECK(tl.frameScene(20).march.method == Method::Fixed);

    // Replacing a key keeps one key per frame; a key in between lands in order.
    e.setKeys(20, {{"camera.position", "[0, 0, 6, 0]"}}, Interp::Smooth);
    e.setKeys(5, {{"camera.position", "[0, 1, 3, 0]"}}, Interp::Smooth);
    REQUIRE(e.tracks[0].keys.size() == 3);
    CHECK(e.tracks[0].keys[1].frame == 5);
    CHECK(e.tracks[0].keys[2].value == std::vector<double>{0, 0, 6, 0});

    CHECK_THROWS_AS(e.moveKeys(5, 20), InputError);  // a key already sits there
    CHECK(e.moveKeys(5, 25));
    CHECK(e.keyFrames() == std::vector<double>{0, 20, 25});
    CHECK(e.tracks[0].keys.back().frame == 25);
    CHECK(e.deleteKeys(25));
    CHECK_FALSE(e.deleteKeys(25));
    CHECK(e.deleteKeys(0));
    CHECK(e.deleteKeys(20));
    CHECK(e.tracks.empty());  // tracks without keys go

    CHECK_THROWS_AS(e.setKeys(0, {{"camera.positon", "[0, 0, 3, 0]"}}, Interp::Linear), InputError);
    CHECK_THROWS_AS(e.setKeys(0, {{"camera.position", "[0, 0, 3]"}}, Interp::Linear), InputError);
    CHECK_THROWS_AS(e.setKeys(0, {{"march.near", "auto"}}, Interp::Linear), InputError);
    CHECK_THROWS_AS(e.setKeys(-1, {{"camera.fov", "30"}}, Interp::Linear), InputError);
    CHECK(e.tracks.empty());  // a bad value adds nothing, not even the good ones before it
    try {
        e.setKeys(0, {{"fov", "30"}, {"camera.fov", "abc"}}, Interp::Linear);
        FAIL("a bad value was accepted");
    } catch (const InputError& err) {
        CHECK(std::string(err.what()) == "request:2:12: error: camera.fov: expected a number, got \"abc\"");
    }
    CHECK_THROWS_AS(parseInterpName("cubic"), InputError);
    CHECK(parseInterpName("ease") == Interp::Ease);
}

TEST_CASE("compileTimeline names the studio's file in errors", "[studio]") {
    EditTimeline e = EditTimeline::fromScene(Scene{}, 10, 30);
    e.setKeys(10, {{"camera.position", "[0, 0, 0, 0]"}}, Interp::Linear);  // eye on the target
    try {
        compileTimeline(e.toYaml(), "orbit.yaml");
        FAIL("a degenerate camera was accepted");
    } catch (const InputError& err) {
        std::string what = err.what();
        CHECK(what.rfind("orbit.yaml:", 0) == 0);
        CHECK(what.find("/proc/self") == std::string::npos);
        CHECK(what.find("at frame") != std::string::npos);
    }
}

TEST_CASE("encodePng holds the pixels writeImage puts in a .png", "[studio]") {
    test::TempDir dir("studio-png");
    Scene s;
    s.image = {96, 54};
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    Image img = render(s);
    std::vector<unsigned char> png = encodePng(img);
    REQUIRE(png.size() > 8);
    CHECK(std::string(png.begin() + 1, png.begin() + 4) == "PNG");
    std::string mem = dir / "mem.png", file = dir / "file.png";
    test::writeText(mem, std::string(png.begin(), png.end()));
    writeImage(img, file);
    LoadedImage a = readImage(mem), b = readImage(file);
    REQUIRE(a.width == 96);
    REQUIRE(a.height == 54);
    REQUIRE(a.channels == 3);
    CHECK(a.pixels == b.pixels);
}

TEST_CASE("the session renders timeline frames exactly and answers stale requests", "[studio]") {
    test::TempDir dir("studio-session");
    test::writeText(dir / "t.yaml",
                    "fps: 10\nframes: 10\nfractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 64, height: 36}\n"
                    "tracks:\n  camera.rotate.xw:\n    - {frame: 0, value: 0}\n    - {frame: 9, value: 90}\n");
    Session session(dir.path, dir / "t.yaml", J4D_BINARY, 1);
    Timeline tl = loadTimeline(dir / "t.yaml", decodeAudioMono);
    CHECK(sceneToYaml(session.frameScene(4)) == sceneToYaml(tl.frameScene(4)));
    CHECK_THROWS_AS(session.frameScene(10), InputError);

    ViewImage full = session.renderView(5, session.frameScene(4), false);
    REQUIRE_FALSE(full.stale);
    CHECK(full.width == 64);
    CHECK(full.png == encodePng(render(tl.frameScene(4)), PngCompression::zlib(0)));
    Scene one = tl.frameScene(4);
    one.image.samples = 1;
    ViewImage first = session.renderView(5, session.frameScene(4), Session::Quality::First);
    REQUIRE_FALSE(first.stale);
    CHECK(first.png == encodePng(render(one), PngCompression::zlib(0)));  // the full frame's first step: one ray a pixel
    CHECK(first.png != full.png);
    ViewImage draft = session.renderView(5, session.frameScene(4), true);  // same generation: allowed
    REQUIRE_FALSE(draft.stale);
    CHECK(draft.width == previewScene(tl.frameScene(4)).image.width);
    // The session renders every view into one kept image: the full view again, after the
    // smaller draft, has the full view's bits.
    ViewImage again = session.renderView(5, session.frameScene(4), false);
    REQUIRE_FALSE(again.stale);
    CHECK(again.png == full.png);
    CHECK_THROWS_AS(session.renderView(4, session.frameScene(4), false), InputError);  // older than the latest

    session.setKeys(3, {{"camera.rotate.xw", "10"}}, Interp::Linear);
    CHECK(session.frameScene(3).camera.rotate.xw == 10);
    CHECK_THROWS_AS(session.open("../t.yaml"), PathRefused);
    CHECK(session.save("saved.yaml") == "saved.yaml");
    requireSameFrames(loadTimeline(dir / "saved.yaml", decodeAudioMono), compileTimeline(test::readText(dir / "saved.yaml"), "x"));
    CHECK_THROWS_AS(session.save("saved.txt"), InputError);
    CHECK(nlohmann::json::parse(session.stateJson())["keyFrames"] == nlohmann::json::parse("[0, 3, 9]"));
}

TEST_CASE("the studio's full view of a timeline frame is motion-blurred as render --frame blurs it", "[studio][blur]") {
    test::TempDir dir("studio-shutter");
    test::writeText(dir / "t.yaml",
                    "fps: 10\nframes: 10\nfractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 64, height: 36}\n"
                    "camera: {shutter: 0.5}\n"
                    "tracks:\n  camera.rotate.xz:\n    - {frame: 0, value: 0}\n    - {frame: 9, value: 90}\n");
    Session session(dir.path, dir / "t.yaml", J4D_BINARY, 2);
    ViewImage full = session.renderFrame("page", 1, 4, Session::Quality::Full);
    REQUIRE_FALSE(full.stale);
    test::writeText(dir / "view.png", std::string(full.png.begin(), full.png.end()));
    REQUIRE(test::runJulia("render " + (dir / "t.yaml") + " --frame 4 --threads 1 -o " + (dir / "cli.png")).status == 0);
    const LoadedImage view = readImage(dir / "view.png"), cli = readImage(dir / "cli.png");
    REQUIRE(view.width == cli.width);
    CHECK(view.pixels == cli.pixels);  // the CLI's bits, motion blur included
    // ... and the shutter is open: the frame's scene alone renders sharp.
    Timeline tl = loadTimeline(dir / "t.yaml", decodeAudioMono);
    CHECK(full.png != encodePng(render(tl.frameScene(4)), PngCompression::zlib(0)));
    // The earlier steps stay unblurred (First has one ray a pixel; Draft is the preview).
    const ViewImage first = session.renderFrame("page", 2, 4, Session::Quality::First);
    CHECK(first.png == session.renderView("page", 3, tl.frameScene(4), Session::Quality::First).png);
}

TEST_CASE("julia4d studio: bad input exits 2 with one line, a non-loopback host warns, SIGINT stops it", "[studio]") {
    test::TempDir dir("studio-cli");
    auto r = test::runJulia("studio " + (dir / "missing.yaml"));
    CHECK(r.status == 2);
    CHECK(r.output == dir / "missing.yaml" + ": error: no such file\n");
    test::writeText(dir / "bad.yaml", "fps: 30\nframes: 5\ncamera: {fov: wide}\n");
    r = test::runJulia("studio " + (dir / "bad.yaml"));
    CHECK(r.status == 2);
    CHECK(r.output == dir / "bad.yaml" + ":3:15: error: camera.fov: expected a number, got \"wide\"\n");
    r = test::runJulia("studio --port 70000");
    CHECK(r.status == 2);
    CHECK(r.output == "command line: error: --port: expected 0-65535\n");

    std::string log = dir / "log.txt";
    pid_t pid = test::spawnJulia({"studio", "--host", "0.0.0.0", "--port", "0"}, log);
    bool up = test::waitUntil([&] { return test::readText(log).find("?token=") != std::string::npos; });
    ::kill(pid, SIGINT);
    int status = test::waitChild(pid);
    REQUIRE(up);
    std::string out = test::readText(log);
    CHECK(out.find("warning: --host 0.0.0.0 is not a loopback address") != std::string::npos);
    CHECK(out.find("julia4d studio: stopped") != std::string::npos);
    CHECK(status == 0);
}

TEST_CASE("julia4d studio stops when asked before its server has begun to listen", "[studio]") {
    // A Ctrl-C right after the URL is printed: the stop is already set when the listening thread
    // starts. This used to hang for good (cpp-httplib's stop() is a no-op until the loop runs).
    test::TempDir dir("studio-early-stop");
    test::writeText(dir / "t.yaml", "fps: 10\nframes: 2\nimage: {width: 32, height: 18}\n");
    StudioOptions o;
    o.file = dir / "t.yaml";
    o.port = 0;
    o.threads = 1;
    o.token = "early";
    for (int attempt = 0; attempt < 5; ++attempt) {
        auto stop = std::make_shared<std::atomic<bool>>(true);
        auto finished = std::make_shared<std::promise<int>>();
        std::future<int> status = finished->get_future();
        std::thread server([o, stop, finished] { finished->set_value(runStudio(o, *stop)); });
        if (status.wait_for(std::chrono::seconds(30)) != std::future_status::ready) {
            server.detach();  // a hang fails this test instead of hanging the whole run
            FAIL("runStudio did not return within 30 s of a stop requested before it listened");
        }
        server.join();  // not left exiting while the process ends (LeakSanitizer's exit check)
        CHECK(status.get() == 0);
    }
}

TEST_CASE("the page's files are embedded in the binary", "[studio]") {
    for (const char* name : {"index.html", "studio.js", "studio.css", "jobs.js", "canvas.js", "keying.js", "undo.js", "shortcuts.js"}) {
        INFO(name);
        const Asset* a = findAsset(name);
        REQUIRE(a != nullptr);
        CHECK(std::string(reinterpret_cast<const char*>(a->data), a->size) ==
              test::readText(test::sourcePath(std::string("src/studio/web/") + name)));
    }
    CHECK(std::string(findAsset("index.html")->mime).rfind("text/html", 0) == 0);
    CHECK(std::string(findAsset("studio.js")->mime).rfind("text/javascript", 0) == 0);
    CHECK(findAsset("secret.txt") == nullptr);
    CHECK(findAsset("../index.html") == nullptr);
}

TEST_CASE("a timeline opened from the page may not pull a base scene from outside the folder", "[studio]") {
    test::TempDir dir("studio-base");
    fs::create_directories(dir.path / "root");
    test::writeText(dir / "outside.yaml", "camera: {fov: 33}\n");
    test::writeText(dir / "root/inside.yaml", "camera: {fov: 44}\n");
    test::writeText(dir / "root/start.yaml", "fps: 10\nframes: 2\n");
    test::writeText(dir / "root/out.yaml", "scene: ../outside.yaml\nfps: 10\nframes: 2\n");
    test::writeText(dir / "root/in.yaml", "scene: inside.yaml\nfps: 10\nframes: 2\n");
    Session session(dir.path / "root", dir / "root/start.yaml", J4D_BINARY, 1);
    CHECK_THROWS_AS(session.open("out.yaml"), PathRefused);
    CHECK(session.frameScene(0).camera.fov == 40);  // still the file opened before
    session.open("in.yaml");
    CHECK(session.frameScene(0).camera.fov == 44);
    // The command line's file may use a base scene anywhere, as animate does.
    Session cli(dir.path / "root", dir / "root/out.yaml", J4D_BINARY, 1);
    CHECK(cli.frameScene(0).camera.fov == 33);
}

TEST_CASE("request lines carry their place into validation errors", "[studio]") {
    SceneDoc doc;
    applyRequestLine(doc, "camera.position", "[0, 0, 3, 0]", 1);
    applyRequestLine(doc, "camera.fov", "500", 2);
    try {
        doc.validate();
        FAIL("fov 500 was accepted");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).rfind("request:2:12: error: camera.fov: ", 0) == 0);
    }
    try {
        applyRequestLine(doc, "camera.fov", "wide", 3);
        FAIL("fov \"wide\" was accepted");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) == "request:3:12: error: camera.fov: expected a number, got \"wide\"");
    }
}

TEST_CASE("an exact frame rate ratio survives the round trip", "[studio]") {
    test::TempDir dir("studio-fps");
    test::writeText(dir / "t.yaml",
                    "fps: 30000/1001\nframes: 12\nimage: {width: 32, height: 18}\ntracks:\n"
                    "  camera.fov:\n    - {time: 0, value: 30}\n    - {time: 0.3, value: 50}\n");
    Timeline original = loadTimeline(dir / "t.yaml", decodeAudioMono);
    std::string yaml = EditTimeline::fromTimeline(original).toYaml();
    CHECK(yaml.find("fps: 30000/1001\n") != std::string::npos);
    Timeline back = compileTimeline(yaml, "t.yaml");
    CHECK(back.fpsNum == 30000);
    CHECK(back.fpsDen == 1001);
    requireSameFrames(original, back);
}

TEST_CASE("the studio answers only to its own Host, and only its own page may write", "[studio]") {
    for (const char* ok : {"127.0.0.1:8080", "localhost:8080", "LOCALHOST", "[::1]:8080", "localhost.", "127.0.0.1"})
        CHECK(hostAllowed(ok, "127.0.0.1", "127.0.0.1"));
    for (const char* bad : {"evil.example", "evil.example:8080", "127.0.0.1.evil.example", "localhost.evil", "",
                            "[::1", "localhost:80x", "127.0.0.2:8080"})
        CHECK_FALSE(hostAllowed(bad, "127.0.0.1", "127.0.0.1"));
    CHECK(hostAllowed("192.168.1.5:8080", "0.0.0.0", "192.168.1.5"));  // the address it came in on
    CHECK(hostAllowed("192.168.1.5:8080", "0.0.0.0", "::ffff:192.168.1.5"));
    CHECK_FALSE(hostAllowed("0.0.0.0:8080", "0.0.0.0", "192.168.1.5"));
    CHECK(hostAllowed("studio.lan:8080", "studio.lan", "192.168.1.5"));

    const std::string host = "127.0.0.1:8080";
    CHECK(crossSiteRefusal("POST", "/api/save", host, "", "") == "");  // curl, scripts: the token decides
    CHECK(crossSiteRefusal("POST", "/api/save", host, "http://127.0.0.1:8080", "same-origin") == "");
    CHECK(crossSiteRefusal("POST", "/api/save", host, "http://evil.example", "") != "");
    CHECK(crossSiteRefusal("POST", "/api/save", host, "http://127.0.0.1:9999", "") != "");  // another port
    CHECK(crossSiteRefusal("POST", "/api/save", host, "null", "") != "");
    CHECK(crossSiteRefusal("POST", "/api/save", host, "", "cross-site") != "");
    CHECK(crossSiteRefusal("POST", "/api/save", host, "", "same-site") != "");
    CHECK(crossSiteRefusal("GET", "/", host, "", "cross-site") == "");  // a link to the page
    CHECK(crossSiteRefusal("GET", "/api/state", host, "", "cross-site") != "");
    CHECK(crossSiteRefusal("GET", "/files", host, "", "same-site") != "");
    CHECK(crossSiteRefusal("GET", "/api/state", host, "", "same-origin") == "");

    CHECK(tokenCookie(8080, "abc") == "julia4d_studio_8080=abc; Path=/; HttpOnly; SameSite=Strict");
    CHECK(cookieValue("a=1; julia4d_studio_8080=abc; b=2", "julia4d_studio_8080") == "abc");
    CHECK(cookieValue("julia4d_studio_8080=abc", "julia4d_studio_8080") == "abc");
    CHECK(cookieValue("xjulia4d_studio_8080=abc", "julia4d_studio_8080") == "");
    CHECK(cookieValue("julia4d_studio_9090=abc", "julia4d_studio_8080") == "");
}

TEST_CASE("the studio serves no hidden file and only the kinds its page shows", "[studio]") {
    test::TempDir dir("studio-serve");
    fs::create_directories(dir.path / ".ssh");
    fs::create_directories(dir.path / "clips");
    test::writeText(dir / ".ssh/id_rsa", "key");
    test::writeText(dir / "clips/a.mp4", "x");
    test::writeText(dir / "notes.txt", "x");
    fs::create_symlink(dir.path / ".ssh" / "id_rsa", dir.path / "key.png");
    CHECK(resolveServable(dir.path, "clips/a.mp4") == fs::canonical(dir.path) / "clips" / "a.mp4");
    CHECK(resolveServable(dir.path, "clips/A.PNG").filename() == "A.PNG");  // need not exist (404 later)
    for (const char* bad : {".ssh/id_rsa", "./.ssh/id_rsa", ".env.mp4", "clips/.a.mp4", "notes.txt", "t.yaml", "key.png"}) {
        INFO(bad);
        CHECK_THROWS_AS(resolveServable(dir.path, bad), PathRefused);
    }
}

TEST_CASE("a page's timeline is walled in on its parsed scene: and audio:, FIFOs included", "[studio]") {
    test::TempDir dir("studio-wall");
    fs::create_directories(dir.path / "root");
    test::writeText(dir / "outside.yaml", "camera: {fov: 33}\n");
    test::writeText(dir / "secret.txt", "SECRET");
    REQUIRE(::mkfifo((dir / "fifo.yaml").c_str(), 0600) == 0);
    REQUIRE(::mkfifo((dir / "root/inner.yaml").c_str(), 0600) == 0);
    test::writeText(dir / "root/start.yaml", "fps: 10\nframes: 2\n");
    const std::vector<std::string> outside = {
        "\"scene\": ../outside.yaml\n", "\"scene\": ../missing.yaml\n", "'scene': ../fifo.yaml\n",
        "{scene: " + (dir / "outside.yaml") + "}\n", "audio: ../secret.txt\n", "\"audio\": ../nothing.wav\n",
        "scene: ./.hidden.yaml\n"};
    Session session(dir.path / "root", dir / "root/start.yaml", J4D_BINARY, 1);
    std::set<std::string> messages;
    for (size_t i = 0; i < outside.size(); ++i) {
        std::string name = "t" + std::to_string(i) + ".yaml";
        test::writeText(dir / ("root/" + name), outside[i] + "fps: 10\nframes: 2\n");
        INFO(outside[i]);
        auto t0 = std::chrono::steady_clock::now();
        try {
            session.open(name);
            FAIL("opened");
        } catch (const PathRefused& e) {
            std::string m = e.what();
            m.replace(m.find(name), name.size(), "T");
            messages.insert(m.substr(m.find(": ", m.find("T")) + 2));  // after file:line:col
        }
        CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(1));
    }
    // One message whether the outside file exists, is missing, or is a FIFO (per key).
    CHECK(messages.size() == 2);
    CHECK(session.frameScene(0).camera.fov == 40);  // still the file opened before
    test::writeText(dir / "root/f.yaml", "scene: inner.yaml\nfps: 10\nframes: 2\n");
    auto t0 = std::chrono::steady_clock::now();
    CHECK_THROWS_WITH(session.open("f.yaml"), Catch::Contains("named pipe"));  // refused, not waited on
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(1));
}

TEST_CASE("the studio's JSON is valid for any file name and value", "[studio]") {
    test::TempDir dir("studio-json");
    const std::string odd = "caf\xe9 \"q\"\t.yaml";  // Latin-1, a quote, a tab
    test::writeText(dir / odd, "fps: 10\nframes: 3\ncamera: {fov: 41}\n");
    Session session(dir.path, dir / odd, J4D_BINARY, 1);
    nlohmann::json state = nlohmann::json::parse(session.stateJson());
    CHECK(state["frames"] == 3);
    CHECK(state["file"].get<std::string>().find("caf") == 0);
    nlohmann::json scene = nlohmann::json::parse(session.sceneJson(1));
    CHECK(scene["values"]["camera.fov"] == 41);
    CHECK(nlohmann::json::parse(session.jobsJson()).empty());
    Camera c = makeCamera(session.frameScene(0).camera, 64, 36);
    nlohmann::json cam = nlohmann::json::parse(cameraJson(c));
    CHECK(cam["forward"].size() == 4);
    CHECK(cam["right"][0] == c.right.x);
}
