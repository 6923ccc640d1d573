// Chaos: an animation to MP4 with a soundtrack is killed with SIGKILL at 50 moments and resumed
// each time; every final video must be whole and decode to exactly the frames (and the same
// soundtrack length) of an uninterrupted run, and the kept frames must be its bytes. The
// moments come from a seeded generator, as fractions of the uninterrupted run's wall time.
// The video is H.264 at --crf 0 (lossless): at the default CRF 18, x264's decisions for a video
// resumed from kept frames differ from an uninterrupted run's although its input is the same
// (identical at --crf 0 and with ffv1), so lossy frames may differ by a few levels.

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fstream>
#include <random>

#include "io/audio_decode.h"
#include "io/video.h"
#include "util.h"

using namespace j4d;

namespace {

using Clock = std::chrono::steady_clock;

void writeTone(const std::string& path, int rate, double seconds) {
    test::writeWav(path, test::sineWave(330, 6000.0 / 32767, rate, seconds), 1, rate);
}

/// Every decoded frame's RGB bytes, in order.
std::vector<std::vector<uint8_t>> decodedFrames(const std::string& video) {
    std::vector<std::vector<uint8_t>> out;
    readVideo(video, [&](int64_t, const uint8_t* rgb, int w, int h) { out.emplace_back(rgb, rgb + size_t(w) * h * 3); });
    return out;
}

std::vector<std::string> animateArgs(const test::TempDir& dir, const std::string& tl, const std::string& sub,
                                     bool resume) {
    std::vector<std::string> a = {"animate", tl,           "-q", "--threads",     "1", "--crf", "0",
                                  "-o",      dir / (sub + "/v.mp4"), "--keep-frames", dir / (sub + "/k")};
    if (resume) a.push_back("--resume");
    return a;
}

}  // namespace

TEST_CASE("chaos: 50 SIGKILLs at seeded moments, each resumed, give the uninterrupted video", "[chaos][video]") {
    test::TempDir dir("chaos");
    writeTone(dir / "tone.wav", 8000, 0.5);
    const std::string tl = dir / "tl.yaml";
    test::writeText(tl,
                    "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 32, height: 24}\naudio: tone.wav\nfps: 24\n"
                    "duration: audio\ntracks:\n  camera.rotate.xz:\n    - {frame: 0, value: 0, interp: linear}\n"
                    "    - {frame: 12, value: 45}\n");
    // The run's wall time is the shortest of three uninterrupted runs: one slowed by a busy moment
    // (a build beside the suite) would put most kills after the runs' ends.
    double refSeconds = 1e9;
    for (const char* sub : {"ref", "time1", "time2"}) {
        auto t0 = Clock::now();
        REQUIRE(test::waitChild(test::spawnJulia(animateArgs(dir, tl, sub, false), dir / (std::string(sub) + ".log"))) ==
                0);
        refSeconds = std::min(refSeconds, std::chrono::duration<double>(Clock::now() - t0).count());
        if (std::string(sub) != "ref") std::filesystem::remove_all(dir / sub);
    }
    const auto refFrames = decodedFrames(dir / "ref/v.mp4");
    REQUIRE(refFrames.size() == 12);
    const AudioStreamInfo refAudio = probeAudio(dir / "ref/v.mp4");
    REQUIRE(refAudio.present);

    std::mt19937 rng(34);
    std::uniform_real_distribution<double> moment(0.0, 1.0);
    int killedMidway = 0;
    for (int run = 0; run < 50; ++run) {
        const std::string sub = "run" + std::to_string(run);
        const double at = moment(rng) * refSeconds;
        pid_t pid = test::spawnJulia(animateArgs(dir, tl, sub, false), dir / (sub + ".log"));
        std::this_thread::sleep_for(std::chrono::duration<double>(at));
        ::kill(pid, SIGKILL);
        killedMidway += test::waitChild(pid) == 128 + SIGKILL;
        pid = test::spawnJulia(animateArgs(dir, tl, sub, true), dir / (sub + ".resume.log"));
        INFO("run " << run << ", killed at " << at << " s: " << test::readText(dir / (sub + ".resume.log")));
        REQUIRE(test::waitChild(pid) == 0);
        // Whole and playable: it decodes to the reference's frames, with its soundtrack.
        CHECK(decodedFrames(dir / (sub + "/v.mp4")) == refFrames);
        AudioStreamInfo audio = probeAudio(dir / (sub + "/v.mp4"));
        CHECK(audio.present);
        CHECK(audio.samples == refAudio.samples);
        // The kept frames are the reference's bytes, and no temporary is left.
        int kept = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir / (sub + "/k"))) {
            const std::string name = e.path().filename().string();
            CHECK(name[0] != '.');
            kept += test::readText(e.path().string()) == test::readText(dir / ("ref/k/" + name));
        }
        CHECK(kept == 12);
        for (const auto& e : std::filesystem::directory_iterator(dir / sub))
            CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
        std::filesystem::remove_all(dir / sub);
    }
    // Most moments fall inside the run (the rest kill it before it starts or after it ends).
    CHECK(killedMidway >= 25);
}
