// Videos written through libav and decoded back through libav in the test.

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <csignal>
#include <thread>

#include "core/error.h"
#include "io/frame_sink.h"
#include "io/image_io.h"
#include "io/video.h"
#include "render/renderer.h"
#include "render/simd_target.h"
#include "timeline/scene_doc.h"
#include "curve_values.h"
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

TEST_CASE("H.264 in MP4: exact frame count and size and rate and duration - good quality - BT.709 tags", "[video]") {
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

TEST_CASE("FFV1 round-trips bit-exact and other codecs and containers work", "[video]") {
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

TEST_CASE("odd sizes are padded for 4:2:0 and bad codec choices are clear errors", "[video]") {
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
    CHECK(message("x.mp4", "h264", "rgb48le").find("--pix-fmt: codec h264 does not take rgb48le") != std::string::npos);
    // A failed writer leaves nothing behind.
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path)) files += e.path().filename() != "odd.mp4";
    CHECK(files == 0);
}

TEST_CASE("animate -o video then encode of a sequence - missing frames - bad flags", "[video][cli]") {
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
    // NTSC rates are given as rationals and land in the container exactly.
    r = runJulia("encode '" + (dir / "kept/frame_%05d.png") + "' -q -o " + (dir / "ntsc.mkv") +
                 " --fps 30000/1001 --codec ffv1");
    REQUIRE(r.status == 0);
    VideoInfo vn = readVideo(dir / "ntsc.mkv");
    CHECK(vn.fpsNum == 30000);
    CHECK(vn.fpsDen == 1001);

    // A gap is refused, naming the missing frames.
    std::filesystem::remove(dir / "kept/frame_00007.png");
    std::filesystem::remove(dir / "kept/frame_00008.png");
    r = runJulia("encode '" + (dir / "kept/frame_%05d.png") + "' -q -o " + (dir / "c.mp4"));
    CHECK(r.status == 2);  // a gap is bad input (issue 34: was 1)
    CHECK(r.output.find("2 frame(s) missing between 0 and 29: 7, 8") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "c.mp4"));

    // --resume re-renders only the missing frames and gives the full video again.
    r = runJulia("animate " + tl + " -q --resume -o " + (dir / "d.mp4") + " --keep-frames " + (dir / "kept") +
                 " --stats " + (dir / "d.json"));
    REQUIRE(r.status == 0);
    CHECK(test::readText(dir / "d.json").find("\"rendered\": 2") != std::string::npos);
    CHECK(readVideo(dir / "d.mp4").frames == 30);

    // Unknown codec, a CRF out of the codec's range: a command-line error, checked before
    // anything is created (not even the output's folder).
    r = runJulia("animate " + tl + " -q -o " + (dir / "new/e.mp4") + " --codec mpeg9");
    CHECK(r.status == 2);
    CHECK(r.output.find("command line: error: --codec: unknown --codec \"mpeg9\"") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "new"));
    r = runJulia("animate " + tl + " -q -o " + (dir / "new/e.mp4") + " --crf 60");
    CHECK(r.status == 2);
    CHECK(r.output.find("command line: error: --crf: 60 is out of range for h264 (0-51)") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "new"));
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

TEST_CASE("a SIGKILLed video run's temporary is removed by the next run", "[video][cli]") {
    test::TempDir dir("vkill");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl,
                    "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 320, height: 240}\nmarch: {z_resolution: 2000}\n"
                    "fps: 10\nframes: 50\n");
    pid_t pid = test::spawnJulia({"animate", tl, "-q", "--threads", "1", "-o", dir / "v.mp4"}, dir / "log");
    auto temporaries = [&] {
        int n = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir.path))
            n += e.path().filename().string().rfind(".v.tmp-", 0) == 0;
        return n;
    };
    REQUIRE(test::waitUntil([&] { return temporaries() == 1; }, 30000));
    ::kill(pid, SIGKILL);
    CHECK(test::waitChild(pid) == 128 + SIGKILL);
    REQUIRE(temporaries() == 1);
    // A short run into the same folder finds it dead (this host, the process gone) and removes it.
    auto r = runJulia("animate " + tl + " -q --preview --frames 0-1 -o " + (dir / "v.mp4"));
    REQUIRE(r.status == 0);
    CHECK(temporaries() == 0);
    CHECK(readVideo(dir / "v.mp4").frames == 2);
}

TEST_CASE("encoder options are checked before anything is created", "[video]") {
    auto problem = [](const std::string& path, const std::string& codec, int crf, const std::string& preset,
                      const std::string& pix = "", int64_t bitrate = 0) {
        VideoOptions o;
        o.codec = codec;
        o.crf = crf;
        o.preset = preset;
        o.pixFmt = pix;
        o.bitrate = bitrate;
        VideoOptionProblem p = checkVideoOptions(path, o);
        return p.flag + ": " + p.message;
    };
    CHECK(problem("a.mp4", "", -1, "") == ": ");
    CHECK(problem("a.webm", "", 63, "4") == ": ");
    CHECK(problem("a.mp4", "mpeg9", -1, "").rfind("--codec: unknown --codec \"mpeg9\"", 0) == 0);
    CHECK(problem("a.webm", "h264", -1, "").rfind("--codec: codec h264 cannot go into a .webm", 0) == 0);
    CHECK(problem("a.mp4", "", 52, "") == "--crf: 52 is out of range for h264 (0-51)");
    CHECK(problem("a.webm", "", 64, "") == "--crf: 64 is out of range for vp9 (0-63)");
    CHECK(problem("a.mov", "prores", 10, "").rfind("--crf: does not apply to codec prores", 0) == 0);
    CHECK(problem("a.mp4", "", -1, "warp").rfind("--preset: \"warp\" is not an x264/x265 preset", 0) == 0);
    CHECK(problem("a.webm", "", -1, "fast").rfind("--preset: for vp9 it is the cpu-used speed", 0) == 0);
    CHECK(problem("a.webm", "", -1, "99").rfind("--preset: ", 0) == 0);
    CHECK(problem("a.mp4", "", -1, "", "nope") == "--pix-fmt: unknown pixel format \"nope\"");
    CHECK(problem("a.mp4", "", -1, "", "rgb48le").rfind("--pix-fmt: codec h264 does not take rgb48le", 0) == 0);
    CHECK(problem("a.mp4", "", -1, "", "", -5) == "--bitrate: must be positive");
    CHECK(problem("a.avi", "", -1, "").rfind("--output: unknown video extension", 0) == 0);
}

TEST_CASE("video --quality master writes 10-bit or lossless streams - web is the dithered 8-bit H.264", "[video]") {
    test::TempDir dir("quality");
    // The default look: the studio's dark gradient background, which 8-bit video bands.
    std::vector<Image> frames;
    for (int i = 0; i < 3; ++i) {
        Scene s;
        s.fractal.mu = {-0.2, 0.8, 0, 0};
        s.image = {96, 64};
        s.march.zResolution = 200;
        s.camera.rotate.xz = 4.0 * i;
        frames.push_back(render(s));
    }
    auto write = [&](const std::string& path, const VideoOptions& o, double minPsnr = 27) {
        VideoSink sink(path, 96, 64, o);
        for (size_t i = 0; i < frames.size(); ++i) sink.write(int(i), frames[i]);
        sink.finish();
        double worst = INFINITY;
        VideoInfo info = readVideo(path, [&](int64_t i, const uint8_t* rgb, int, int) {
            std::vector<uint8_t> ref = toSrgb8(frames.at(size_t(i)), false);
            worst = std::min(worst, psnr(rgb, ref.data(), ref.size()));
        });
        CHECK(info.frames == 3);
        CHECK(worst > minPsnr);  // 4:2:0 on a 96x64 fractal, against the undithered frame
        return info;
    };
    VideoOptions master;
    master.quality = "master";
    VideoInfo hevc = write(dir / "m.mp4", master);
    CHECK(hevc.codec == "hevc");
    CHECK(hevc.pixFmt == "yuv420p10le");
    VideoInfo prores = write(dir / "m.mov", master);
    CHECK(prores.codec == "prores");
    CHECK(prores.pixFmt.rfind("yuv444p1", 0) == 0);  // 4444: FFmpeg's decoder gives 12 bits
    master.codec = "ffv1";
    VideoInfo ffv1 = write(dir / "m.mkv", master, 50);  // 16-bit RGB, lossless
    CHECK(ffv1.pixFmt == "gbrp16le");
    // web (the default, also by name): 8-bit H.264, the same bytes every time.
    VideoOptions web;
    VideoInfo h264 = write(dir / "w1.mp4", web);
    CHECK(h264.codec == "h264");
    CHECK(h264.pixFmt == "yuv420p");
    web.quality = "web";
    write(dir / "w2.mp4", web);
    CHECK(test::readText(dir / "w1.mp4") == test::readText(dir / "w2.mp4"));

    // Bad values are flag errors, before anything is created.
    VideoOptions bad;
    bad.quality = "best";
    VideoOptionProblem p = checkVideoOptions(dir / "x.mp4", bad);
    CHECK(p.flag == "--quality");
    CHECK(p.message.rfind("\"best\" is not a quality: web", 0) == 0);
    bad.quality = "master";
    bad.pixFmt = "yuv420p";
    p = checkVideoOptions(dir / "x.mp4", bad);
    CHECK(p.flag + ": " + p.message == "--quality: master is 10 bits or more, and --pix-fmt yuv420p has 8");
    std::string tl = dir / "tl.yaml";
    test::writeText(tl, "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 32, height: 24}\nframes: 2\n");
    auto r = runJulia("animate " + tl + " -q -o " + (dir / "new/q.mp4") + " --quality best");
    CHECK(r.status == 2);
    CHECK(r.output.rfind("command line: error: --quality: \"best\" is not a quality", 0) == 0);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "new"));
}

TEST_CASE("video input: 8-bit YUV frames (av_dither's SIMD rows) are the same on every instruction set", "[video]") {
    // The default look at an odd size (every packet leaves a remainder, and 4:2:0 pads a row and
    // a column), with black, white and grey blocks, through FFV1 so that the YUV comes back whole.
    test::TempDir dir("yuv-targets");
    Scene s;
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    s.image = {93, 37};
    s.march.zResolution = 200;
    Image img = render(s);
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 40; ++x) {
            float* p = img.pixel(x, y);
            const float v = x < 10 ? 0.0f : x < 20 ? 1.0f : x < 30 ? 0.25f : 0.5f + 0.01f * float(y);
            p[0] = p[1] = p[2] = v;
        }
    for (const char* pix : {"yuv420p", "yuv444p"}) {
        VideoOptions o;
        o.codec = "ffv1";
        o.pixFmt = pix;
        std::vector<std::vector<uint8_t>> decoded;
        const auto targets = simdTargets();
        for (int64_t target : targets) {
            const std::string path = dir / (std::string(pix) + "_" + simdTargetName(target) + ".mkv");
            forceSimdTarget(target);
            {
                VideoSink sink(path, 93, 37, o);
                sink.write(0, img);
                sink.finish();
            }
            forceSimdTarget(0);
            readVideo(path,
                      [&](int64_t, const uint8_t* rgb, int w, int h) { decoded.emplace_back(rgb, rgb + w * h * 3); });
        }
        REQUIRE(decoded.size() == targets.size());
        for (size_t i = 0; i < targets.size(); ++i) {
            INFO(pix << " on " << simdTargetName(targets[i]) << " against " << simdTargetName(targets.back()));
            CHECK(decoded[i] == decoded.back());
        }
    }
}

TEST_CASE("video input: toSrgb16's SIMD rows give the one-value-at-a-time words on the sRGB curve", "[video]") {
    // YUV streams take 16-bit sRGB (VideoSink); widths that leave every remainder of a packet,
    // values across the curve, on the table's bin edges and past both ends, and the odd ones.
    std::mt19937 rng(5);
    size_t checked = 0;
    std::vector<uint16_t> words;
    for (int64_t target : simdTargets())
        for (int w : {1, 3, 7, 15, 16, 17, 31, 33, 64, 1280}) {
            const Image img = j4d::test::curveValuesImage(w, 5, rng);
            forceSimdTarget(target);
            toSrgb16(img, words);
            forceSimdTarget(0);
            REQUIRE(words.size() == size_t(w) * 5 * 3);
            for (size_t i = 0; i < size_t(w) * 5; ++i)
                for (int c = 0; c < 3; ++c) {
                    const float v = img.rgba[i * 4 + c];
                    INFO(simdTargetName(target) << ", width " << w << ", pixel " << i << " channel " << c << ": " << v);
                    REQUIRE(int(words[i * 3 + c]) == int(srgb16(v)));
                    ++checked;
                }
        }
    CHECK(checked > 20000);
    // The words follow the curve within 0.005 of an 8-bit step (plus the rounding).
    for (int i = 0; i <= 100000; ++i) {
        const double v = i / 100000.0;
        const double exact = 65535 * (v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055);
        REQUIRE(std::abs(srgb16(float(v)) - exact) < 0.005 * 257 + 0.5);
    }
}
