// The soundtrack: decoding with libav, band envelopes driving tracks, the audio stream in the
// video, and determinism across shards. Every signal is generated here and written as a WAV.

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "io/audio_decode.h"
#include "io/video.h"
#include "timeline/audio_track.h"
#include "timeline/timeline.h"
#include "util.h"

using namespace j4d;
using test::runJulia;
using test::writeWav;

namespace {

const double RATE = 44100;

/// Silence, then a 100 Hz tone from exactly 1.0 s, then a 2 kHz tone added from exactly 2.0 s;
/// each tone fades in over 5 ms (a raised cosine) so its onset is not a broadband click.
std::vector<double> testSignal(double seconds, double rate = RATE) {
    std::vector<double> s(size_t(seconds * rate));
    auto fade = [](double t) { return t >= 0.005 ? 1.0 : 0.5 - 0.5 * std::cos(M_PI * t / 0.005); };
    for (size_t i = 0; i < s.size(); ++i) {
        double t = double(i) / rate;
        if (i >= size_t(rate)) s[i] += 0.4 * std::sin(2 * M_PI * 100 * (t - 1)) * fade(t - 1);
        if (i >= size_t(2 * rate)) s[i] += 0.4 * std::sin(2 * M_PI * 2000 * (t - 2)) * fade(t - 2);
    }
    return s;
}

const char* SMALL = "fractal: {mu: [-0.2, 0.8, 0, 0]}\nmarch: {z_resolution: 200}\nimage: {width: 48, height: 36}\n";

std::string reactiveTimeline(const test::TempDir& dir, int fps = 25) {
    writeWav(dir / "signal.wav", testSignal(3.0));
    std::string tl = dir / "music.yaml";
    test::writeText(tl, std::string(SMALL) + "audio: signal.wav\nfps: " + std::to_string(fps) + "\nduration: audio\n" +
                            "tracks:\n"
                            "  fractal.mu.j: {audio: {band: [50, 200], attack: 0.05, release: 0.3, range: [0, 0.3]}}\n"
                            "  fractal.mu.k: {audio: {band: [1500, 2500], attack: 0.05, release: 0.3, range: [0, "
                            "0.3]}}\n"
                            "  camera.fov: {audio: {band: [400, 800], attack: 0.05, range: [40, 50]}}\n");
    return tl;
}

double valueOf(const Timeline& tl, const std::string& key, int frame) {
    return getNumeric(tl.frameScene(frame), *resolveParam(key))[0];
}

}  // namespace

TEST_CASE("audio: a WAV decodes to its samples, channels averaged", "[audio]") {
    test::TempDir dir("wav");
    std::vector<double> s = testSignal(1.5, 22050);
    writeWav(dir / "a.wav", s, 2, 22050);
    AudioClip clip = decodeAudioMono(dir / "a.wav");
    CHECK(clip.rate == 22050);
    REQUIRE(clip.samples.size() == s.size());
    for (size_t i = 0; i < s.size(); i += 97)
        CHECK(clip.samples[i] == float(double(int16_t(std::lround(s[i] * 32767))) / 32768.0));
    CHECK(clip.duration() == Approx(1.5));

    test::writeText(dir / "junk.wav", "this is not a sound file");
    CHECK_THROWS_AS(decodeAudioMono(dir / "junk.wav"), RuntimeError);
}

TEST_CASE("the timeline loader decodes a soundtrack with the decoder it is given, and only then", "[audio][timeline]") {
    test::TempDir dir("decoder");
    const std::string file = reactiveTimeline(dir);
    // No decoder: refused at the audio key, as a bad input.
    try {
        loadTimeline(file);
        FAIL("a soundtrack loaded without a decoder");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Catch::Contains("error: audio: cannot decode") && Catch::Contains("no audio decoder"));
    }
    // Another decoder is the one used: a second of silence at 8 kHz.
    std::vector<std::string> asked;
    const Timeline tl = loadTimeline(file, [&](const std::string& path) {
        asked.push_back(path);
        AudioClip c;
        c.rate = 8000;
        c.samples.assign(8000, 0.0f);
        return c;
    });
    REQUIRE(asked.size() == 1);
    CHECK(asked[0] == tl.audioFile);
    CHECK(tl.audioDuration == 1.0);
}

TEST_CASE("audio tracks: each band rises when its tone starts, a band between stays low", "[audio][timeline]") {
    test::TempDir dir("bands");
    Timeline tl = loadTimeline(reactiveTimeline(dir), decodeAudioMono);
    const double fps = 25, attack = 0.05, hi = 0.3;
    REQUIRE(tl.frameCount == 75);  // duration: audio, 3 s
    CHECK(tl.audioDuration == Approx(3.0));
    // Frames before each tone sit at the range's low end.
    for (int f = 0; f < 25; ++f) {
        CHECK(valueOf(tl, "fractal.mu.j", f) == 0.0);
        CHECK(valueOf(tl, "fractal.mu.k", f) == 0.0);
    }
    for (int f = 25; f < 50; ++f) CHECK(valueOf(tl, "fractal.mu.k", f) < 0.01 * hi);
    // Within attack + one frame of its tone, each value reaches 90% of the high end, and stays.
    const int riseFrames = int(std::ceil((attack + 1 / fps) * fps));
    for (int f = 25 + riseFrames; f < 75; ++f) CHECK(valueOf(tl, "fractal.mu.j", f) >= 0.9 * hi);
    for (int f = 50 + riseFrames; f < 75; ++f) CHECK(valueOf(tl, "fractal.mu.k", f) >= 0.9 * hi);
    // 400-800 Hz holds neither tone.
    for (int f = 0; f < 75; ++f) CHECK(valueOf(tl, "camera.fov", f) <= 40 + 0.05 * 10);
}

TEST_CASE("audio tracks: attack and release shape the envelope", "[audio]") {
    // A 1 kHz burst from 0.5 s to 1.0 s.
    AudioClip clip;
    clip.rate = 48000;
    clip.samples.resize(96000);
    for (int i = 24000; i < 48000; ++i) clip.samples[size_t(i)] = float(0.5 * std::sin(2 * M_PI * 1000 * i / 48000.0));
    auto env = bandEnvelopes(clip, 100, 200, {{800, 1200, 0.0, 0.0}, {800, 1200, 0.2, 0.4}});
    // Instant attack and release: the value follows the windowed level.
    CHECK(env[0][40] == 0.0);
    CHECK(env[0][75] == Approx(1.0).margin(0.02));
    CHECK(env[0][110] == 0.0);
    // Slow: 90% of the way up 0.2 s after the burst is fully in the window, down 0.4 s after it.
    CHECK(env[1][53] < 0.6);
    CHECK(env[1][75] >= 0.9);
    CHECK(env[1][105] > 0.5);
    CHECK(env[1][145] <= 0.1 + 1e-9);
    // The same audio gives the same values, whatever else is asked for at the same time.
    auto again = bandEnvelopes(clip, 100, 120, {{800, 1200, 0.2, 0.4}});
    for (int f = 0; f < 120; ++f) CHECK(again[0][size_t(f)] == env[1][size_t(f)]);
}

TEST_CASE("audio: the video carries the soundtrack, from time 0, as long as the video", "[audio][video]") {
    test::TempDir dir("mux");
    std::string tl = reactiveTimeline(dir, 10);
    for (std::string ext : {".mp4", ".webm", ".mkv"}) {
        INFO(ext);
        std::string out = dir / ("v" + ext);
        auto r = runJulia("animate " + tl + " -q -o " + out + (ext == ".webm" ? " --preset 8" : ""));
        INFO(r.output);
        REQUIRE(r.status == 0);
        VideoInfo v = readVideo(out);
        AudioStreamInfo a = probeAudio(out);
        REQUIRE(a.present);
        CHECK(a.codec == (ext == ".mp4" ? "aac" : "opus"));
        CHECK(v.frames == 30);
        const double videoSeconds = v.frames / 10.0;
        CHECK(std::abs(a.duration() - videoSeconds) <= 1 / 10.0);
        CHECK(a.firstSampleTime == Approx(0.0).margin(1e-9));
        // In sync: the 100 Hz tone is heard from 1.0 s, within a frame.
        AudioClip back = decodeAudioMono(out);
        size_t onset = 0;
        while (onset < back.samples.size() && std::abs(back.samples[onset]) < 0.1) ++onset;
        CHECK(double(onset) / back.rate == Approx(1.0).margin(1 / 10.0));
    }
    // A --frames range: the audio starts at the first frame's time.
    REQUIRE(runJulia("animate " + tl + " -q --frames 4-24 -o " + (dir / "part.mp4")).status == 0);
    AudioClip part = decodeAudioMono(dir / "part.mp4");
    size_t onset = 0;
    while (onset < part.samples.size() && std::abs(part.samples[onset]) < 0.1) ++onset;
    CHECK(double(onset) / part.rate == Approx(0.6).margin(1 / 10.0));
    CHECK(std::abs(probeAudio(dir / "part.mp4").duration() - 21 / 10.0) <= 1 / 10.0);
    // --no-audio: a silent video.
    REQUIRE(runJulia("animate " + tl + " -q --frames 0-3 --no-audio -o " + (dir / "silent.mp4")).status == 0);
    CHECK_FALSE(probeAudio(dir / "silent.mp4").present);
    // A codec the container cannot hold is refused before anything renders.
    auto bad = runJulia("animate " + tl + " -q --audio-codec opus -o " + (dir / "bad.mp4"));
    CHECK(bad.status == 2);
    CHECK_THAT(bad.output,
               Catch::Contains("command line: error: --audio-codec: audio codec opus cannot go into a .mp4"));
    CHECK_FALSE(std::filesystem::exists(dir / "bad.mp4"));
}

TEST_CASE("audio: shards of a reactive timeline are byte-identical to a full run, and encode adds the soundtrack",
          "[audio][animate]") {
    test::TempDir dir("ashard");
    std::string tl = reactiveTimeline(dir, 10);
    REQUIRE(runJulia("animate " + tl + " -q -o " + (dir / "full/f_%03d.png")).status == 0);
    for (int i = 0; i < 3; ++i)
        REQUIRE(runJulia("animate " + tl + " -q --threads 1 --shard " + std::to_string(i) + "/3 -o " +
                         (dir / "sh/f_%03d.png"))
                    .status == 0);
    int differ = 0;
    std::string first, last;
    for (int f = 0; f < 30; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "f_%03d.png", f);
        INFO(name);
        std::string a = test::readText(dir / ("full/" + std::string(name)));
        REQUIRE(!a.empty());
        CHECK(a == test::readText(dir / ("sh/" + std::string(name))));
        if (f == 0) first = a;
        differ += a != first;
    }
    CHECK(differ > 15);  // the music really moves the frames

    auto r = runJulia("encode " + (dir / "sh/f_%03d.png") + " -q --timeline " + tl + " -o " + (dir / "enc.mp4"));
    INFO(r.output);
    REQUIRE(r.status == 0);
    AudioStreamInfo a = probeAudio(dir / "enc.mp4");
    REQUIRE(a.present);
    CHECK(std::abs(a.duration() - 3.0) <= 1 / 10.0);
    CHECK(a.firstSampleTime == Approx(0.0).margin(1e-9));
}

TEST_CASE("audio: bad soundtracks and bands are input errors with their place", "[audio][errors]") {
    test::TempDir dir("aerr");
    writeWav(dir / "s.wav", testSignal(1.0, 8000), 1, 8000);
    test::writeText(dir / "noise.wav", "RIFF nonsense");
    auto run = [&](const std::string& yaml) {
        test::writeText(dir / "t.yaml", yaml);
        return runJulia("validate " + (dir / "t.yaml"));
    };
    auto r = run("audio: missing.flac\nduration: audio\n");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("t.yaml:1:8: error: audio: \"" + dir / "missing.flac" +
                                         "\": cannot open: No such file or directory"));
    // Not files: refused before anything reads them (a device would never end).
    r = run("audio: /dev/zero\n");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("t.yaml:1:8: error: audio: \"/dev/zero\": is a character device, not a sound file"));
    r = run("audio: .\n");
    CHECK(r.status == 2);
    r = run("fps: 10\naudio: noise.wav\n");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("t.yaml:2:8: error: audio: cannot decode"));
    r = run("audio: s.wav\ntracks:\n  camera.fov: {audio: {band: [5000, 6000]}}\n");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("t.yaml:3:30: error: tracks.camera.fov.audio.band: the soundtrack holds "
                                         "frequencies up to 4000 Hz only"));
    r = run("audio: s.wav\ntracks:\n  camera.fov: {audio: {band: [50, 100], atack: 1}}\n");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("did you mean attack?"));
    r = run("duration: audio\n");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("t.yaml:1:11: error: duration: duration: audio needs a soundtrack"));
    r = run(
        "audio: s.wav\nduration: audio\nfps: 10\ntracks:\n  camera.fov: {audio: {band: [50, 200], range: [30, 60]}}\n");
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("ok: timeline, 10 frames at 10 fps"));
}
