// The animation pipeline in-process: frame selection, the bounded queue, frame-path patterns,
// shards, resume (what counts as a finished frame), interrupt, temporaries and checked writes.

#include <catch2/catch.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <sys/resource.h>
#include <sys/stat.h>
#include <thread>
#include <random>
#include <fmt/format.h>

#include "core/bounded_queue.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/frame_sequence.h"
#include "io/frame_sink.h"
#include "io/image_io.h"
#include "io/temp_file.h"
#include "pipeline/animation.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;

namespace {

const SourceLoc CMD{"command line", 0, 0};

const char* TIMELINE =
    "fractal: {mu: [-0.2, 0.8, 0, 0]}\nmarch: {z_resolution: 150}\nimage: {width: 40, height: 30}\n"
    "fps: 10\nframes: 9\ntracks:\n  mu.i:\n    - {frame: 0, value: 0.6}\n    - {frame: 8, value: 0.9}\n";

Timeline timelineFrom(const test::TempDir& dir, const std::string& yaml) {
    std::string path = dir / "tl.yaml";
    test::writeText(path, yaml);
    return loadTimeline(path);
}

/// Files in a folder whose names start with '.' (temporaries).
int hiddenFiles(const std::string& dir) {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().filename().string()[0] == '.';
    return n;
}

struct Quiet {
    ProgressReporter progress{0, "test", true};
};

/// A sink that records the order of frames and can fail or cancel after some of them.
struct RecordingSink : FrameSink {
    std::vector<int> order;
    std::vector<bool> existing;
    std::atomic<bool>* cancelAfter = nullptr;
    size_t cancelCount = 0;
    void write(int index, const Image&) override { note(index, false); }
    void writeExisting(int index, const std::vector<uint8_t>&) override { note(index, true); }
    void note(int index, bool e) {
        order.push_back(index);
        existing.push_back(e);
        if (cancelAfter && order.size() >= cancelCount) *cancelAfter = true;
    }
};

}  // namespace

TEST_CASE("frame selection: ranges and shards and empty shards", "[pipeline]") {
    CHECK(selectFrames(5, "", "", CMD) == std::vector<int>{0, 1, 2, 3, 4});
    CHECK(selectFrames(10, "2-4", "", CMD) == std::vector<int>{2, 3, 4});
    CHECK(selectFrames(10, "7", "", CMD) == std::vector<int>{7});
    CHECK(selectFrames(10, "", "1/3", CMD) == std::vector<int>{1, 4, 7});
    CHECK(selectFrames(10, "2-8", "1/3", CMD) == std::vector<int>{4, 7});
    CHECK(selectFrames(10, "5-9", "0/2", CMD) == std::vector<int>{6, 8});
    // A shard beyond a short timeline is empty, not an error.
    CHECK(selectFrames(3, "", "5/8", CMD).empty());
    CHECK(selectFrames(1, "", "0/1000000", CMD) == std::vector<int>{0});
    // Shards partition every range.
    for (int n = 1; n <= 5; ++n) {
        std::vector<int> all;
        for (int i = 0; i < n; ++i)
            for (int f : selectFrames(17, "3-15", std::to_string(i) + "/" + std::to_string(n), CMD)) all.push_back(f);
        std::sort(all.begin(), all.end());
        CHECK(all == selectFrames(17, "3-15", "", CMD));
    }
    auto message = [](const std::string& range, const std::string& shard) {
        try {
            selectFrames(10, range, shard, CMD);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(message("99999999999", "").find("command line: error: --frames: expected A-B") == 0);
    CHECK(message("3-2", "").find("--frames: 3-2 is outside the timeline's frames 0-9") != std::string::npos);
    CHECK(message("10", "").find("--frames: 10 is outside") != std::string::npos);
    CHECK(message("-3", "").find("--frames: expected") != std::string::npos);
    CHECK(message("1-x", "").find("--frames: expected") != std::string::npos);
    CHECK(message("", "1/99999999999").find("command line: error: --shard: expected I/N") == 0);
    CHECK(message("", "3/3").find("--shard: expected I/N") != std::string::npos);
    CHECK(message("", "0/0").find("--shard") != std::string::npos);
    CHECK(message("", "1").find("--shard") != std::string::npos);
    CHECK(message("", "+1/2").find("--shard") != std::string::npos);
}

TEST_CASE("bounded queue: order and capacity and close", "[pipeline][queue]") {
    BoundedQueue<int> q(2);
    CHECK(q.capacity() == 2);
    REQUIRE(q.push(1));
    REQUIRE(q.push(2));
    // A third push waits until the consumer takes one.
    std::atomic<bool> pushed{false};
    std::thread producer([&] {
        q.push(3);
        pushed = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    CHECK_FALSE(pushed.load());
    CHECK(q.size() == 2);
    CHECK(q.pop() == 1);
    producer.join();
    CHECK(pushed.load());
    CHECK(q.pop() == 2);
    CHECK(q.pop() == 3);
    // Close: what is queued still comes out, then nullopt; push refuses.
    q.push(4);
    q.close();
    CHECK_FALSE(q.push(5));
    CHECK(q.pop() == 4);
    CHECK_FALSE(q.pop().has_value());
    // A producer blocked on a full queue is released by close().
    BoundedQueue<int> full(1);
    full.push(1);
    std::atomic<int> result{-1};
    std::thread blocked([&] { result = full.push(2) ? 1 : 0; });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    full.close();
    blocked.join();
    CHECK(result == 0);
    // Many items through a small queue keep their order.
    BoundedQueue<int> many(3);
    std::thread feed([&] {
        for (int i = 0; i < 1000; ++i) many.push(i);
        many.close();
    });
    int expect = 0;
    bool ordered = true;
    while (auto v = many.pop()) ordered = ordered && *v == expect++;
    feed.join();
    CHECK(ordered);
    CHECK(expect == 1000);
}

TEST_CASE("frame-path patterns: padding and bounds", "[pipeline][patterns]") {
    CHECK(framePath("f_%05d.png", 42) == "f_00042.png");
    CHECK(framePath("out/%d.exr", 7) == "out/7.exr");
    CHECK(framePath("f_%3d.png", 5) == "f_  5.png");
    CHECK(framePath("f_%02d.png", 123) == "f_123.png");
    CHECK(framePath("f_%09d.png", MAX_FRAME_NUMBER) == "f_099999999.png");
    CHECK(isFramePattern("a_%04d.png"));
    CHECK_FALSE(isFramePattern("a.png"));
    CHECK_FALSE(isFramePattern("a_%d_%d.png"));
    CHECK_THROWS_WITH(framePath("f_%0999999999d.png", 1), Catch::Contains("padding is at most 9 digits"));
    CHECK_THROWS_WITH(framePath("f_%010d.png", 1), Catch::Contains("padding is at most 9 digits"));
    CHECK_THROWS_WITH(framePath("f_%05d.png", MAX_FRAME_NUMBER + 1), Catch::Contains("outside 0-99999999"));
    CHECK_THROWS_WITH(framePath("f_%05d.png", -1), Catch::Contains("outside"));
    CHECK_THROWS_WITH(framePath("f.png", 1), Catch::Contains("no frame number"));
    FramePattern p = FramePattern::parse("dir/f_%04d.png");
    CHECK(p.match("f_0012.png") == 12);
    CHECK(p.match("f_12.png") == -1);  // not spelled as the pattern writes it
    CHECK(p.match("f_00012.png") == -1);
    CHECK(p.match("f_0012.jpg") == -1);
    CHECK(p.match("f_2000000000.png") == -2);  // a frame name over the cap
    CHECK(p.match("f_99999999999999999999.png") == -1);

    // A sequence scan is bounded: a stray huge number is an error, not a long loop.
    test::TempDir dir("scan");
    for (int f : {0, 1, 3}) test::writeText(dir / ("f_" + std::to_string(f) + ".png"), "x");
    test::writeText(dir / ".f_2.tmp-host-1-0-0.png", "x");
    CHECK(scanSequence(dir / "f_%d.png") == std::vector<int>{0, 1, 3});
    test::writeText(dir / "f_2000000000.png", "x");
    CHECK_THROWS_WITH(scanSequence(dir / "f_%d.png"), Catch::Contains("f_2000000000.png: error: frame numbers above"));
}

TEST_CASE("animation in-process: shards make the full sequence bit for bit", "[pipeline]") {
    test::TempDir dir("pshard");
    Timeline tl = timelineFrom(dir, TIMELINE);
    Quiet q;
    ImageSequenceSink full(dir / "full/f_%03d.png");
    AnimationOptions opt;
    AnimationStats st = renderAnimation(tl, selectFrames(tl.frameCount, "", "", CMD), full, opt, q.progress);
    CHECK(st.rendered == 9);
    CHECK(st.width == 40);
    for (int i = 0; i < 4; ++i) {
        ImageSequenceSink part(dir / "sh/f_%03d.png");
        AnimationOptions o;
        o.threads = 1 + i % 2;
        renderAnimation(tl, selectFrames(tl.frameCount, "", std::to_string(i) + "/4", CMD), part, o, q.progress);
    }
    for (int f = 0; f < 9; ++f)
        CHECK(test::readText(framePath(dir / "full/f_%03d.png", f)) ==
              test::readText(framePath(dir / "sh/f_%03d.png", f)));
    CHECK(hiddenFiles(dir / "sh") == 0);
    // An empty shard is a no-op.
    ImageSequenceSink none(dir / "none/f_%03d.png");
    st = renderAnimation(tl, selectFrames(tl.frameCount, "", "9/10", CMD), none, opt, q.progress);
    CHECK(st.frames == 0);
    CHECK(st.rendered == 0);
    CHECK_FALSE(std::filesystem::exists(dir / "none"));
}

TEST_CASE("animation in-process: interrupt keeps whole frames and resume completes", "[pipeline]") {
    test::TempDir dir("pint");
    Timeline tl = timelineFrom(dir, TIMELINE);
    Quiet q;
    std::vector<int> all = selectFrames(tl.frameCount, "", "", CMD);
    RecordingSink rec;
    std::atomic<bool> cancel{false};
    rec.cancelAfter = &cancel;
    rec.cancelCount = 1;
    AnimationOptions opt;
    opt.cancel = &cancel;
    AnimationStats st = renderAnimation(tl, all, rec, opt, q.progress);
    CHECK(st.interrupted);
    CHECK(st.rendered < 9);
    CHECK(rec.order.size() == size_t(st.rendered));
    for (size_t i = 0; i < rec.order.size(); ++i) CHECK(rec.order[i] == int(i));  // in order

    // A real sequence: stop after 3 frames, then resume renders only the rest.
    ImageSequenceSink seq(dir / "out/f_%03d.png");
    struct Stopping : FrameSink {
        FrameSink& inner;
        std::atomic<bool>& cancel;
        int n = 0;
        Stopping(FrameSink& i, std::atomic<bool>& c) : inner(i), cancel(c) {}
        void write(int index, const Image& img) override {
            inner.write(index, img);
            if (++n == 3) cancel = true;
        }
        void writeExisting(int index, const std::vector<uint8_t>& rgb) override { inner.writeExisting(index, rgb); }
    } stopping(seq, cancel);
    cancel = false;
    st = renderAnimation(tl, all, stopping, opt, q.progress);
    CHECK(st.interrupted);
    int before = st.rendered;
    CHECK(before >= 3);
    CHECK(before < 9);
    cancel = false;
    AnimationOptions resume = opt;
    resume.resumePattern = dir / "out/f_%03d.png";
    RecordingSink after;
    ImageSequenceSink seq2(dir / "out/f_%03d.png");
    st = renderAnimation(tl, all, seq2, resume, q.progress);
    CHECK(st.resumed == before);
    CHECK(st.rendered == 9 - before);
    CHECK(st.rerendered == 0);
    ImageSequenceSink ref(dir / "ref/f_%03d.png");
    renderAnimation(tl, all, ref, AnimationOptions{}, q.progress);
    for (int f = 0; f < 9; ++f)
        CHECK(test::readText(framePath(dir / "ref/f_%03d.png", f)) ==
              test::readText(framePath(dir / "out/f_%03d.png", f)));
}

TEST_CASE("resume re-renders frames that are empty or truncated or of another size", "[pipeline][resume]") {
    test::TempDir dir("ptrust");
    Timeline tl = timelineFrom(dir, TIMELINE);
    Quiet q;
    std::vector<int> all = selectFrames(tl.frameCount, "0-4", "", CMD);
    std::string pattern = dir / "out/f_%03d.png";
    ImageSequenceSink sink(pattern);
    renderAnimation(tl, all, sink, AnimationOptions{}, q.progress);
    std::string whole = test::readText(framePath(pattern, 1));
    test::writeText(framePath(pattern, 1), whole.substr(0, whole.size() / 2));  // truncated
    test::writeText(framePath(pattern, 2), "");                                 // 0 bytes
    Image small(20, 15);
    writeImage(small, framePath(pattern, 3));  // a --preview frame: another size
    std::string corrupt = test::readText(framePath(pattern, 4));
    corrupt[corrupt.size() / 2] ^= 0x55;  // a flipped byte in the compressed data: the CRC fails
    test::writeText(framePath(pattern, 4), corrupt);

    AnimationOptions opt;
    opt.resumePattern = pattern;
    std::string notesPath = dir / "notes.txt";
    std::FILE* notes = std::fopen(notesPath.c_str(), "w");
    opt.notes = notes;
    ImageSequenceSink again(pattern);
    AnimationStats st = renderAnimation(tl, all, again, opt, q.progress);
    std::fclose(notes);
    CHECK(st.resumed == 1);
    CHECK(st.rerendered == 4);
    CHECK(st.rendered == 4);
    std::string text = test::readText(notesPath);
    INFO(text);
    CHECK(text.find("rendering frame 1 again") != std::string::npos);
    CHECK(text.find("rendering frame 2 again") != std::string::npos);
    CHECK(text.find("rendering frame 3 again: " + framePath(pattern, 3) + ": it is 20x15, the frames are 40x30") !=
          std::string::npos);
    CHECK(text.find("rendering frame 4 again") != std::string::npos);
    CHECK(test::readText(framePath(pattern, 1)) == whole);
    for (int f = 0; f < 5; ++f) CHECK(checkImage(framePath(pattern, f), 40, 30).empty());
}

TEST_CASE("a track on the image size is refused for video at the track", "[pipeline][video]") {
    test::TempDir dir("psize");
    Timeline tl = timelineFrom(dir, std::string(TIMELINE) +
                                        "  image.width:\n    - {frame: 0, value: 40}\n"
                                        "    - {frame: 8, value: 64}\n");
    try {
        requireFixedFrameSize(tl);
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("tl.yaml:10:3: error: image.width: a video has one frame size") !=
              std::string::npos);
    }
    CHECK_NOTHROW(requireFixedFrameSize(timelineFrom(dir, TIMELINE)));
}

TEST_CASE("temporaries carry host and run - only provably dead ones are removed", "[pipeline][temporaries]") {
    test::TempDir dir("ptmp");
    std::string tmp = tempSibling(dir / "frame.png");
    std::string name = std::filesystem::path(tmp).filename().string();
    CHECK(name.rfind(".frame.tmp-" + tempHostName() + "-" + std::to_string(::getpid()) + "-", 0) == 0);
    CHECK(name.substr(name.size() - 4) == ".png");
    CHECK(tempSibling(dir / "frame.png") != tmp);  // two temporaries never collide
    TempOwner me;
    REQUIRE(parseTempName(name, me));
    CHECK(me.host == tempHostName());
    CHECK(me.pid == ::getpid());
    CHECK(tempState(me) == TempState::Live);

    // A dead pid on this host: a child that has exited.
    pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    std::string host = tempHostName();
    auto make = [&](const std::string& n) {
        test::writeText(dir / n, "x");
        return n;
    };
    std::string mine = make(name);
    std::string dead = make(".a.tmp-" + host + "-" + std::to_string(child) + "-" + me.run + "-abc123.png");
    std::string reused = make(".b.tmp-" + host + "-" + std::to_string(::getpid()) + "-deadbeef-abc123.png");
    std::string other = make(".c.tmp-otherhost-" + std::to_string(child) + "-" + me.run + "-abc123.png");
    std::string otherLive = make(".d.tmp-otherhost-1-" + me.run + "-abc123.mp4");
    std::string video = make(".v.tmp-" + host + "-" + std::to_string(child) + "-" + me.run + "-a1b2c3.mp4");
    std::string legacy = make(".e.tmp-" + std::to_string(child) + ".png");
    std::string notOurs = make(".f.png");
    CHECK(removeStaleTemporaries(dir.path.string()) == 3);
    CHECK(std::filesystem::exists(dir / mine));
    CHECK_FALSE(std::filesystem::exists(dir / dead));
    CHECK_FALSE(std::filesystem::exists(dir / reused));  // the pid is alive but another process
    CHECK_FALSE(std::filesystem::exists(dir / video));
    CHECK(std::filesystem::exists(dir / other));  // another host's: never touched
    CHECK(std::filesystem::exists(dir / otherLive));
    CHECK(std::filesystem::exists(dir / legacy));  // no host in the name: cannot be proven dead
    CHECK(std::filesystem::exists(dir / notOurs));

    // A failed rename says why.
    test::writeText(dir / "t", "x");
    CHECK_THROWS_WITH(commitTemporary(dir / "t", dir / "no/such/folder/x.png"),
                      Catch::Contains("No such file or directory"));
    CHECK_FALSE(std::filesystem::exists(dir / "t"));
}

namespace {

/// Runs fn with writes limited to `bytes` per file (EFBIG instead of SIGXFSZ), then restores.
template <class F>
void withFileSizeLimit(rlim_t bytes, F fn) {
    struct rlimit old;
    ::getrlimit(RLIMIT_FSIZE, &old);
    auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit lim = old;
    lim.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
        fn();
    } catch (...) {
        ::setrlimit(RLIMIT_FSIZE, &old);
        std::signal(SIGXFSZ, oldHandler);
        throw;
    }
    ::setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, oldHandler);
}

Image noise(int w, int h) {
    Image img(w, h);
    uint32_t s = 12345;
    for (auto& v : img.rgba) {
        s = s * 1664525u + 1013904223u;
        v = float(s >> 8) / float(1 << 24);
    }
    return img;
}

}  // namespace

TEST_CASE("PNG written with libpng decodes to toSrgb8's bytes, tagged sRGB, at any size", "[pipeline][io]") {
    test::TempDir dir("png");
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(-0.1f, 1.2f);  // out of range too: clamped
    for (auto [w, h] : {std::pair{1, 1}, {3, 2}, {1000, 1}, {1, 700}, {257, 129}}) {
        Image img(w, h);
        for (float& v : img.rgba) v = unit(rng);  // noise: the worst case for deflate's buffer
        const std::vector<unsigned char> want = toSrgb8(img);
        const std::string file = dir / fmt::format("n{}x{}.png", w, h);
        writeImage(img, file);
        int rw = 0, rh = 0;
        INFO(w << "x" << h);
        CHECK(loadRgb8(file, rw, rh, w, h) == want);
        CHECK(rw == w);
        CHECK(rh == h);
        const std::string bytes = test::readText(file);
        CHECK(bytes.find("sRGB") != std::string::npos);
        CHECK(bytes.find(std::string("Software\0julia4d ", 17)) != std::string::npos);
    }
}

TEST_CASE("a full disk fails every write loudly and leaves nothing", "[pipeline][io]") {
    test::TempDir dir("pfull");
    Image img = noise(64, 64);  // incompressible: far more than the limit in every format
    for (const char* ext : {".png", ".jpg", ".tif", ".exr"}) {
        INFO(ext);
        std::string path = dir / (std::string("frame") + ext);
        bool threw = false;
        std::string what;
        withFileSizeLimit(2000, [&] {
            try {
                writeImage(img, path);
            } catch (const RuntimeError& e) {
                threw = true;
                what = e.what();
            }
        });
        CHECK(threw);
        INFO(what);
        CHECK(what.find(path) != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(path));
        CHECK(hiddenFiles(dir.path.string()) == 0);
        // And without the limit the same write works.
        writeImage(img, path);
        CHECK(checkImage(path, 64, 64) == "");
        std::filesystem::remove(path);
    }
    bool threw = false;
    withFileSizeLimit(10, [&] {
        try {
            writeFileAtomic(dir / "stats.json", std::string(100, 'x'));
        } catch (const RuntimeError& e) {
            threw = std::string(e.what()).find("File too large") != std::string::npos;
        }
    });
    CHECK(threw);
    CHECK(std::filesystem::is_empty(dir.path));
}

TEST_CASE("special paths are written in place and never replaced", "[pipeline][io]") {
    test::TempDir dir("pspecial");
    // /dev/full: the error comes through, the device stays a device.
    CHECK_THROWS_WITH(writeFileAtomic("/dev/full", std::string("{}\n")), Catch::Contains("No space left on device"));
    struct stat st;
    REQUIRE(::stat("/dev/full", &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
    writeFileAtomic("/dev/null", std::string("{}\n"));
    REQUIRE(::stat("/dev/null", &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
    // A fifo gets the bytes and stays a fifo.
    std::string fifo = dir / "pipe";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    std::string got;
    std::thread reader([&] { got = test::readText(fifo); });
    writeFileAtomic(fifo, std::string("hello\n"));
    reader.join();
    CHECK(got == "hello\n");
    REQUIRE(::lstat(fifo.c_str(), &st) == 0);
    CHECK(S_ISFIFO(st.st_mode));
    CHECK(hiddenFiles(dir.path.string()) == 0);
    // A link to a plain file: the file is replaced through the link, the link stays.
    test::writeText(dir / "real.json", "old");
    std::filesystem::create_symlink(dir / "real.json", dir / "link.json");
    writeFileAtomic(dir / "link.json", std::string("new"));
    CHECK(std::filesystem::is_symlink(dir / "link.json"));
    CHECK(test::readText(dir / "real.json") == "new");
    CHECK(outputTarget("/dev/stdout").fd == 1);
    CHECK(outputTarget("-").isStdout);
    CHECK_THROWS_WITH(outputTarget(dir.path.string()), Catch::Contains("is a folder"));
}

TEST_CASE("progress is counted from two threads at once", "[pipeline][progress]") {
    ProgressReporter p(2000, "race", true);
    std::thread a([&] {
        for (int i = 0; i < 1000; ++i) p.frameDone(i, 0);
    });
    for (int i = 0; i < 1000; ++i) p.frameDone(i, 0);
    a.join();
    CHECK(p.framesDone() == 2000);
}
