// One interrupt model (core/interrupt.h): every command stops within about a second of its
// first SIGINT/SIGTERM with status 130, whatever phase it is in: validating a long timeline,
// analysing a soundtrack, rendering thumbnails, decoding a video. Each case sends the signal
// while the command is inside its long phase and measures how long it takes to exit.

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>

#include "util.h"

using namespace j4d;

namespace {

using Clock = std::chrono::steady_clock;

struct Stopped {
    int status = -1;
    double seconds = 0;  // from the signal to the exit
    std::string log;
};

/// Starts julia4d, waits `delayMs`, sends `sig`, waits at most `limit` seconds for the exit
/// (then SIGKILLs it: a command that ignores the signal fails, it does not hang the suite).
Stopped signalDuring(const std::vector<std::string>& args, const test::TempDir& dir, int delayMs, int sig,
                     double limit = 6) {
    const std::string log = dir / "log";
    pid_t pid = test::spawnJulia(args, log);
    // From when julia4d catches the signal (its handler installed: /proc/PID/status's SigCgt),
    // so a slow start (a sanitizer build, a busy machine) does not meet the default action.
    auto catches = [&] {
        std::istringstream status(test::readText("/proc/" + std::to_string(pid) + "/status"));
        for (std::string line; std::getline(status, line);)
            if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1;
        return 0ull;
    };
    REQUIRE(test::waitUntil([&] { return catches() != 0; }, 30000));
    std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
    Stopped s;
    REQUIRE(::waitpid(pid, nullptr, WNOHANG) == 0);  // still in its long phase
    ::kill(pid, sig);
    auto t = Clock::now();
    int st = 0;
    while (::waitpid(pid, &st, WNOHANG) == 0) {
        if (std::chrono::duration<double>(Clock::now() - t).count() > limit) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &st, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    s.seconds = std::chrono::duration<double>(Clock::now() - t).count();
    s.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    s.log = test::readText(log);
    return s;
}

// The promise is one second; the margin covers a loaded machine and ASan. Under ThreadSanitizer
// the process's own exit takes seconds (its shadow memory and report pass, after the watchdog's
// _exit at 0.9 s: 3.7 s for sheet's million frames), so there the bound only tells a stop from a
// hang; the exit status and what is left on disk are checked the same.
#if defined(__SANITIZE_THREAD__)
constexpr double BOUND = 10;
#else
constexpr double BOUND = 1.5;
#endif

/// A million frames whose scene comes from formulas: validating them takes seconds.
std::string formulaTimeline(const test::TempDir& dir) {
    std::string f = "0.3*sin(t)";
    while (f.size() < 1500) f += "+0.001*sin(" + std::to_string(f.size()) + "*t+noise(t))";
    std::string tl = dir / "long.yaml";
    test::writeText(tl, "image: {width: 64, height: 48}\nfps: 1000\nframes: 1000000\ntracks:\n  fractal.mu.j: {expr: \"" +
                            f + "\"}\n  fractal.mu.k: {expr: \"" + f + "\"}\n");
    return tl;
}

/// Ten minutes of an 8 kHz tone as a WAV, and a timeline at 1000 fps whose tracks follow its
/// bands: the analysis (one spectrum per frame) takes seconds.
std::string audioTimeline(const test::TempDir& dir) {
    const int rate = 8000, seconds = 600;
    test::writeWav(dir / "long.wav", test::sineWave(220, 8000.0 / 32767, rate, seconds), 1, rate);
    std::string tl = dir / "music.yaml";
    test::writeText(tl, "image: {width: 64, height: 48}\naudio: long.wav\nfps: 1000\nduration: audio\ntracks:\n"
                        "  fractal.mu.j: {audio: {band: [100, 400], range: [0, 0.2]}}\n"
                        "  fractal.mu.k: {audio: {band: [1000, 3000], range: [0, 0.2]}}\n");
    return tl;
}

void requireStoppedPromptly(const Stopped& s) {
    INFO(s.log);
    INFO("exited " << s.seconds << " s after the signal");
    CHECK(s.status == 130);
    CHECK(s.seconds < BOUND);
}

}  // namespace

TEST_CASE("SIGTERM stops validate of a million formula frames within a second, exit 130", "[interrupt][cli]") {
    test::TempDir dir("int-validate");
    Stopped s = signalDuring({"validate", formulaTimeline(dir)}, dir, 400, SIGTERM);
    requireStoppedPromptly(s);
    CHECK(s.log.find(": ok:") == std::string::npos);
}

TEST_CASE("SIGINT stops animate while it validates the frames it will render, exit 130, nothing written",
          "[interrupt][cli]") {
    test::TempDir dir("int-animate");
    Stopped s = signalDuring({"animate", formulaTimeline(dir), "-q", "-o", dir / "out/f_%07d.png"}, dir, 400, SIGINT);
    requireStoppedPromptly(s);
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("SIGTERM stops sample while it analyses a long soundtrack, exit 130", "[interrupt][cli]") {
    test::TempDir dir("int-sample");
    Stopped s = signalDuring({"sample", audioTimeline(dir), "--frame", "0"}, dir, 300, SIGTERM);
    requireStoppedPromptly(s);
    CHECK(s.log.find("fractal:") == std::string::npos);  // no scene printed
}

TEST_CASE("SIGTERM stops encode while it reads a timeline's soundtrack, exit 130, no video", "[interrupt][cli]") {
    test::TempDir dir("int-encode");
    std::string tl = audioTimeline(dir);
    Stopped s = signalDuring({"encode", dir / "f_%05d.png", "--timeline", tl, "-q", "-o", dir / "v.mp4"}, dir, 300,
                             SIGTERM);
    requireStoppedPromptly(s);
    CHECK_FALSE(std::filesystem::exists(dir / "v.mp4"));
}

TEST_CASE("SIGINT stops sheet of a million-frame timeline within a second, exit 130, no sheet", "[interrupt][cli]") {
    test::TempDir dir("int-sheet");
    // Before it renders, sheet validated every frame (seconds); now only the thumbnails' frames,
    // and the thumbnails' render stops on the flag.
    std::string tl = formulaTimeline(dir);
    Stopped s = signalDuring({"sheet", tl, "-o", dir / "s.png", "--count", "40", "--thumb-width", "600", "--threads", "1"},
                             dir, 400, SIGINT);
    requireStoppedPromptly(s);
    CHECK_FALSE(std::filesystem::exists(dir / "s.png"));
}

TEST_CASE("SIGTERM stops render within a second, exit 130, no image", "[interrupt][cli]") {
    test::TempDir dir("int-render");
    // Every pixel at 16 samples (adaptive off): seconds on one thread even on a fast machine, so the
    // signal lands in the render, not after it (adaptive, this frame took 0.5 s and CI's machine
    // finished it, image written, before the signal).
    test::writeText(dir / "s.yaml",
                    "image: {width: 2400, height: 1800, samples: 16, adaptive: false}\nmarch: {z_resolution: 4000}\n");
    Stopped s = signalDuring({"render", dir / "s.yaml", "-o", dir / "r.png", "--threads", "1"}, dir, 400, SIGTERM);
    requireStoppedPromptly(s);
    CHECK_FALSE(std::filesystem::exists(dir / "r.png"));
}
