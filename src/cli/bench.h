#pragma once
// The pieces of `julia4d bench` (bench.cpp): the scene catalogue (bench_scenes.cpp), the A/B
// harness (bench_ab.cpp) and what they share.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "scene/scene.h"

namespace j4d::cli {

struct BenchScene {
    std::string name;
    Scene scene;
    std::function<Scene(double)> sceneAt = {};  // a timeline's motion around the frame (motion blur)
    std::function<Scene(int)> repeat = {};      // repeat r's scene (r >= 1; a new set each: a mu morph)
};

/// The benchmark scenes, in the order the bench times them; quick: small images, no 4K row.
std::vector<BenchScene> benchScenes(bool quick);

/// --ab OTHER: this build's and another build's scene rows, timed in turn (bench_ab.cpp).
int abCommand(const BenchArgs& a);

/// Milliseconds from starting `args` (output to /dev/null, no shell in between) to its exit;
/// throws RuntimeError when it fails.
double spawnMs(const std::vector<std::string>& args);

/// The worker threads a bench runs on: --threads, or every core (0).
int benchThreads(const BenchArgs& a);

/// A scratch directory of this process under the temporary directory, removed with everything in
/// it when the bench ends, also where it fails.
struct ScratchDir {
    std::filesystem::path path;
    explicit ScratchDir(const std::string& prefix);
    ~ScratchDir();
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
};

}  // namespace j4d::cli
