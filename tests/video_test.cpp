// Videos written through libav and decoded back through libav in the test.

#include <catch2/catch.hpp>
#include <cmath>
#include <csignal>
#include <thread>

#include "core/error.h"
#include "io/frame_sink.h"
#include "io/image_io.h"
#include "io/video.h"
#include "render/renderer.h"
#include "timeline/scene_doc.h"
#include "util.h"

using namespace j4d;
using test::runJulia;

namespace {

/// A few small rendered frames of a moving camera (real content, not a test pattern).
std::vector<std::vector<uint8_t>> renderFrames(int n, int w, int h) {
    std::vector<std::vector<uint8_t>> frames;
    for (int i = 0; i < n; ++i) {
        Scene s;
        s.fractal.mu = {-0.2, 0.8, 0, 0};
        s.image = {w, h};
        s.march.zResolution = 300;
        s.camera.rotate.xz = 4.0 * i;
        s.shading.applyPreset(Preset::Paper);  // the codecs were tuned on this content
        s.shading.background = {{0.1, 0.15, 0.3}, {0.1, 0.15, 0.3}};
        frames.push_back(toSrgb8(render(s)));
    }
    return frames;
}

double psnr(const uint8_t* a, const uint8_t* b, size_t n) {
    double se = 0;
    for (size_t i = 0; i < n; ++i) se += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    if (se == 0) return INFINITY;
    return 10 * std::log10(255.0 * 255.0 / (se / double(n)));
}

VideoInfo encodeAndRead(const std::string& path, const std::vector<std::vector<uint8_t>>& frames, int w, int h,
                        VideoOptions o, double* minPsnr = nullptr, bool* exact = nullptr) {
    {
        VideoWriter vw(path, w, h, o);
        for (const auto& f : frames) vw.write(f.data());
        vw.finish();
    }
    double worst = INFINITY;
    bool same = true;
    VideoInfo info = readVideo(path, [&](int64_t i, const uint8_t* rgb, int dw, int dh) {
        REQUIRE(dw == w);
        REQUIRE(dh == h);
        const auto& ref = frames.at(size_t(i));
        worst = std::min(worst, psnr(rgb, ref.data(), ref.size()));
        same = same && std::equal(ref.begin(), ref.end(), rgb);
    });
    if (minPsnr) *minPsnr = worst;
    if (exact) *exact = same;
    return info;
}

}  // namespace

TEST_CASE("H.264 in MP4: exact frame count, size, rate and duration; good quality; BT.709 tags", "[video]") {
    test::TempDir dir("video");
    // 720p, the size the tool is made for: at thumbnail sizes 4:2:0 chroma alone costs more
    // than 40 dB on this detailed, coloured content (about 31 dB at 96x64, 39 dB at 640x360).
    const int w = 1280, h = 720, n = 12;
    auto frames = renderFrames(4, w, h);
    for (int i = 4; i < n; ++i) frames.push_back(frames[size_t(i % 4)]);
    VideoOptions o;
    o.fps = 24;
    o.comment = "julia4d test";
    double worst = 0;
    VideoInfo info = encodeAndRead(dir / "a.mp4", frames, w, h, o, &worst);
    CHECK(info.codec == "h264");
    CHECK(info.frames == n);
    CHECK(info.width == w);
    CHECK(info.height == h);
    CHECK(info.fpsNum == 24);
    CHECK(info.fpsDen == 1);
    CHECK(info.duration == Approx(n / 24.0).margin(1e-3));
    CHECK(info.pixFmt == "yuv420p");
    CHECK(info.colorPrimaries == "bt709");
    CHECK(info.colorTransfer == "bt709");
    CHECK(info.colorSpace == "bt709");
    CHECK(info.colorRange == "tv");
    CHECK(info.comment == "julia4d test");
    INFO("worst PSNR " << worst);
    CHECK(worst > 40);
}

TEST_CASE("FFV1 round-trips bit-exact, and other codecs and containers work", "[video]") {
    test::TempDir dir("codecs");
    const int w = 64, h = 48;
    auto frames = renderFrames(6, w, h);
    VideoOptions o;
    o.fps = 30000.0 / 1001;
    o.codec = "ffv1";
    bool exact = false;
    VideoInfo info = encodeAndRead(dir / "a.mkv", frames, w, h, o, nullptr, &exact);
    CHECK(info.codec == "ffv1");
    CHECK(info.frames == 6);
    CHECK(info.fpsNum == 30000);
    CHECK(info.fpsDen == 1001);
    CHECK(exact);
    struct C {
        std::string file, codec, decoder;
    };
    for (const C& c :
         {C{"b.webm", "", "vp9"}, C{"c.mov", "", "prores"}, C{"d.mp4", "h265", "hevc"}, C{"e.mkv", "av1", ""}}) {
        INFO(c.file << " " << c.codec);
        VideoOptions oc;
        oc.fps = 12;
        oc.codec = c.codec;
        double worst = 0;
        VideoInfo vi = encodeAndRead(dir / c.file, frames, w, h, oc, &worst);
        CHECK(vi.frames == 6);
        CHECK(vi.fps == Approx(12));
        if (!c.decoder.empty()) CHECK(vi.codec.find(c.decoder) != std::string::npos);
        CHECK(worst > 30);
    }
}

TEST_CASE("odd sizes are padded for 4:2:0, and bad codec choices are clear errors", "[video]") {
    test::TempDir dir("odd");
    auto frames = renderFrames(3, 33, 21);
    VideoWriter vw(dir / "odd.mp4", 33, 21, VideoOptions{});
    CHECK(vw.encodedWidth() == 34);
    CHECK(vw.encodedHeight() == 22);
    for (const auto& f : frames) vw.write(f.data());
    vw.finish();
    VideoInfo vi = readVideo(dir / "odd.mp4");
    CHECK(vi.width == 34);
    CHECK(vi.frames == 3);

    auto message = [&](const std::string& file, const std::string& codec, const std::string& pix = "") {
        VideoOptions o;
        o.codec = codec;
        o.pixFmt = pix;
        try {
            VideoWriter bad(dir / file, 32, 32, o);
        } catch (const RuntimeError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK(message("x.mp4", "mpeg9").find("unknown --codec \"mpeg9\"") != std::string::npos);
    CHECK(message("x.webm", "h264").find("cannot go into a .webm") != std::string::npos);
    CHECK(message("x.mp4", "h264", "rgb48le").find("does not take --pix-fmt rgb48le") != std::string::npos);
    // A failed writer leaves nothing behind.
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path)) files += e.path().filename() != "odd.mp4";
    CHECK(files == 0);
}

TEST_CASE("animate -o video, encode of a sequence, missing frames, interrupt", "[video][cli]") {
    test::TempDir dir("anim");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl,
                    "fractal: {mu: [-0.2, 0.8, 0, 0]}\nmarch: {z_resolution: 200}\nimage: {width: 64, height: 48}\n"
                    "fps: 25\nframes: 30\ntracks:\n  camera.rotate.xz:\n    - {frame: 0, value: 0, interp: linear}\n"
                    "    - {frame: 30, value: 60}\n");
    auto r = runJulia("animate " + tl + " -q -o " + (dir / "a.mp4") + " --keep-frames " + (dir / "kept"));
    REQUIRE(r.status == 0);
    VideoInfo vi = readVideo(dir / "a.mp4");
    CHECK(vi.frames == 30);
    CHECK(vi.fps == Approx(25));
    CHECK(vi.duration == Approx(1.2).margin(1e-3));
    CHECK(vi.comment.find("julia4d") != std::string::npos);
    CHECK(vi.comment.find("hash") != std::string::npos);
    CHECK(std::filesystem::exists(dir / "kept/frame_00029.png"));

    // encode assembles the kept sequence into the same number of frames, losslessly with ffv1.
    r = runJulia("encode '" + (dir / "kept/frame_%05d.png") + "' -q -o " + (dir / "b.mkv") + " --fps 25 --codec ffv1");
    REQUIRE(r.status == 0);
    LoadedImage first = readImage(dir / "kept/frame_00000.png");
    bool exact = true;
    VideoInfo vb = readVideo(dir / "b.mkv", [&](int64_t i, const uint8_t* rgb, int, int) {
        if (i != 0) return;
        for (size_t k = 0; k < first.pixels.size(); ++k) exact = exact && rgb[k] == std::lround(first.pixels[k] * 255);
    });
    CHECK(vb.frames == 30);
    CHECK(exact);

    // A gap is refused, naming the missing frames.
    std::filesystem::remove(dir / "kept/frame_00007.png");
    std::filesystem::remove(dir / "kept/frame_00008.png");
    r = runJulia("encode '" + (dir / "kept/frame_%05d.png") + "' -q -o " + (dir / "c.mp4"));
    CHECK(r.status != 0);
    CHECK(r.output.find("2 frame(s) missing between 0 and 29: 7, 8") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "c.mp4"));

    // --resume re-renders only the missing frames and gives the full video again.
    r = runJulia("animate " + tl + " -q --resume -o " + (dir / "d.mp4") + " --keep-frames " + (dir / "kept") +
                 " --stats " + (dir / "d.json"));
    REQUIRE(r.status == 0);
    CHECK(test::readText(dir / "d.json").find("\"rendered\": 2") != std::string::npos);
    CHECK(readVideo(dir / "d.mp4").frames == 30);

    // Unknown codec: a clear one-line error, no file.
    r = runJulia("animate " + tl + " -q -o " + (dir / "e.mp4") + " --codec mpeg9");
    CHECK(r.status == 1);
    CHECK(r.output.find("unknown --codec") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "e.mp4"));
}

TEST_CASE("SIGINT mid-encode leaves a playable video of the frames done so far", "[video][cli]") {
    test::TempDir dir("sigint");
    std::string tl = dir / "tl.yaml";
    test::writeText(
        tl,
        "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 192, height: 144}\nfps: 30\nframes: 300\n"
        "tracks:\n  camera.rotate.xz:\n    - {frame: 0, value: 0, interp: linear}\n    - {frame: 300, value: 360}\n");
    pid_t pid = test::spawnJulia(
        {"animate", tl, "-q", "--threads", "1", "-o", dir / "v.mp4", "--keep-frames", dir / "k"}, dir / "log");
    // Wait until a few frames are kept, then interrupt.
    test::waitUntil([&] { return std::filesystem::exists(dir / "k/frame_00004.png"); });
    ::kill(pid, SIGINT);
    int status = test::waitChild(pid);
    INFO(test::readText(dir / "log"));
    CHECK(status == 130);
    CHECK(test::readText(dir / "log").find("interrupted after") != std::string::npos);
    REQUIRE(std::filesystem::exists(dir / "v.mp4"));
    int kept = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "k")) kept += e.path().extension() == ".png";
    VideoInfo vi = readVideo(dir / "v.mp4");
    CHECK(vi.frames >= 5);
    CHECK(vi.frames < 300);
    CHECK(vi.frames == kept);
    CHECK(vi.duration == Approx(kept / 30.0).margin(1e-3));
}
