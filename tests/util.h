#pragma once
// Helpers shared by the tests: scenes from YAML text, temporary folders, running the julia4d
// binary, reading and writing files.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <functional>
#include <random>
#include <thread>
#include <vector>

#include "math/algebra.h"
#include "math/vec4.h"
#include "scene/scene.h"
#include "timeline/scene_doc.h"

namespace j4d::test {

namespace fs = std::filesystem;

/// A uniformly random point of the 4-ball of radius r about c.
inline Vec4 inBall(std::mt19937_64& rng, const Vec4& c, double r) {
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0, 1);
    Vec4 d(g(rng), g(rng), g(rng), g(rng));
    return c + glm::normalize(d) * (r * std::pow(u(rng), 0.25));
}

/// A linear value as sRGB encodes it (0..1), for errors measured as a viewer sees them.
inline double srgb(double v) {
    v = std::clamp(v, 0.0, 1.0);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

/// Every algebra, for the tests that run in each.
inline constexpr Algebra ALGEBRAS[] = {Algebra::Quaternion, Algebra::Hypercomplex, Algebra::CQuat, Algebra::Commutative};

/// The scene a YAML text describes, read as a scene file named `name` would be.
inline Scene sceneFrom(const std::string& yaml, const std::string& name = "test") {
    return loadSceneText(yaml, name).scene;
}

/// A fresh folder, made by mkdtemp (a unique name that no other process or run can hold), and
/// removed at the end of the test.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& tag = "t") {
        std::string pattern = (fs::temp_directory_path() / ("julia4d-test-" + tag + "-XXXXXX")).string();
        if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp " + pattern + " failed");
        path = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

struct RunResult {
    int status = -1;     // exit status
    std::string output;  // stdout and stderr together
};

/// Runs a shell command line as it is (no julia4d prefix), capturing output.
inline RunResult runShell(const std::string& cmd) {
    RunResult r;
    FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    int st = ::pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return r;
}

/// Runs `julia4d ARGS` through the shell, capturing output.
inline RunResult runJulia(const std::string& args) {
    return runShell(std::string(J4D_BINARY) + " " + args);
}

/// Starts `julia4d ARGS...` as a child process (output to `log`); returns its pid.
inline pid_t spawnJulia(const std::vector<std::string>& args, const std::string& log) {
    pid_t pid = ::fork();
    if (pid == 0) {
        FILE* f = std::fopen(log.c_str(), "w");
        if (f) {
            ::dup2(fileno(f), 1);
            ::dup2(fileno(f), 2);
        }
        std::vector<char*> argv;
        std::string bin = J4D_BINARY;
        argv.push_back(bin.data());
        std::vector<std::string> copy = args;
        for (auto& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execv(bin.c_str(), argv.data());
        ::_exit(127);
    }
    return pid;
}

/// Waits for a child; returns its exit status (128 + signal if it was killed).
inline int waitChild(pid_t pid) {
    int st = 0;
    ::waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/// Polls `done` every 10 ms for at most `ms` milliseconds; returns its last answer.
inline bool waitUntil(const std::function<bool()>& done, int ms = 10000) {
    for (int waited = 0; waited < ms; waited += 10) {
        if (done()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return done();
}

inline std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Writes 16-bit PCM as a RIFF WAV: each of `mono` (in [-1, 1]) repeated on `channels`
/// interleaved channels. The header claims `claimedBytes` of data when given (a lying header),
/// else what the file holds.
inline void writeWav(const std::string& path, const std::vector<double>& mono, int channels = 2, int rate = 44100,
                     uint32_t claimedBytes = 0xffffffffu) {
    std::ofstream out(path, std::ios::binary);
    auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    auto u16 = [&](uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
    const uint32_t held = uint32_t(mono.size() * size_t(channels) * 2);
    const uint32_t data = claimedBytes == 0xffffffffu ? held : claimedBytes;
    out.write("RIFF", 4);
    u32(36 + data);
    out.write("WAVEfmt ", 8);
    u32(16);
    u16(1);
    u16(uint16_t(channels));
    u32(uint32_t(rate));
    u32(uint32_t(rate * channels * 2));
    u16(uint16_t(channels * 2));
    u16(16);
    out.write("data", 4);
    u32(data);
    for (double v : mono)
        for (int c = 0; c < channels; ++c)
            u16(uint16_t(int16_t(std::lround(std::max(-1.0, std::min(1.0, v)) * 32767))));
}

/// `seconds` of a sine of `hz` at amplitude `amp`, sampled at `rate`.
inline std::vector<double> sineWave(double hz, double amp, int rate, double seconds) {
    std::vector<double> s(size_t(rate * seconds));
    for (size_t i = 0; i < s.size(); ++i) s[i] = amp * std::sin(2 * M_PI * hz * double(i) / rate);
    return s;
}

inline void writeText(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

inline std::string sourcePath(const std::string& rel) {
    return std::string(J4D_SOURCE_DIR) + "/" + rel;
}

}  // namespace j4d::test
