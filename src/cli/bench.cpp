// julia4d bench: fixed benchmark scenes, timed, beside the machine's own kernel rate and,
// when asked, POV-Ray's julia_fractal on the same set. --json keeps a run; --compare prints each
// row's speed-up against a kept run, so every change is measured against the last; --ab times
// this build and another one in turn, for machines whose speed drifts between two runs.

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sys/resource.h>
#include <thread>
#include <unistd.h>

#include "cli/bench.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/process.h"
#include "io/image_io.h"
#include "povray_scene.h"
#include "render/kernel_rate.h"
#include "render/renderer.h"
#include "render/simd_target.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double spawnMs(const std::vector<std::string>& args) {
    auto t = Clock::now();
    const int status = runProcess(args, {.nullOutput = true, .nullErrors = true});
    double ms = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    if (status != 0) throw RuntimeError("benchmark command failed: " + commandLine(args));
    return ms;
}

int benchThreads(const BenchArgs& a) {
    return a.threads > 0 ? a.threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

ScratchDir::ScratchDir(const std::string& prefix)
    : path(fs::temp_directory_path() / (prefix + std::to_string(::getpid()))) {
    fs::create_directories(path);
}

ScratchDir::~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
}

namespace {

/// Seconds from starting `args` (no shell in between) to its exit; throws when it fails.
double runSeconds(const std::vector<std::string>& args, const SpawnOptions& options = {}) {
    auto t = Clock::now();
    if (runProcess(args, options) != 0) throw RuntimeError("benchmark command failed: " + commandLine(args));
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// CPU seconds (user and system) used so far by this process (RUSAGE_SELF) or by its waited-for
/// children (RUSAGE_CHILDREN): unlike wall time, time the machine gave to others does not count.
double cpuSeconds(int who) {
    rusage u{};
    getrusage(who, &u);
    auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
    return sec(u.ru_utime) + sec(u.ru_stime);
}

/// The rows of an earlier --json run, by name: seconds per frame.
std::map<std::string, double> earlierRun(const std::string& file) {
    std::map<std::string, double> out;
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(readInputFile(file, CMDLINE, "--compare"));
        for (const auto& row : j.at("rows")) out[row.at("scene").get<std::string>()] = row.at("seconds").get<double>();
        if (j.contains("animation"))
            for (const auto& [name, v] : j.at("animation").items())
                if (v.is_number()) out["animation: " + name] = v.get<double>();
    } catch (const nlohmann::json::exception& e) {
        throw InputError(CMDLINE, "--compare", file + " is not a julia4d bench --json file (" + e.what() + ")");
    }
    return out;
}

/// " 1.23x" (old / new seconds: above 1 is faster now) or blanks when the row is new.
std::string speedup(const std::map<std::string, double>& old, const std::string& name, double seconds) {
    auto it = old.find(name);
    if (it == old.end() || !(seconds > 0)) return "";
    return fmt::format(" {:>7.2f}x", it->second / seconds);
}

/// The median of 5 runs of `args`, after one to warm the page cache.
double startupMs(const std::vector<std::string>& args) {
    spawnMs(args);
    std::vector<double> ms;
    for (int i = 0; i < 5; ++i) ms.push_back(spawnMs(args));
    std::sort(ms.begin(), ms.end());
    return ms[2];
}

}  // namespace

int benchCommand(const BenchArgs& a) {
    std::regex rows;
    try {
        rows = std::regex(a.rows.empty() ? ".*" : a.rows);
    } catch (const std::regex_error& e) {
        throw InputError(CMDLINE, "--rows", "not a regular expression: " + a.rows);
    }
    if (!a.json.empty()) checkOutputPath(a.json, "--json");
    checkDistinctPaths({{"--compare", a.compare, NamedPath::Input},
                        {"--ab", a.ab, NamedPath::Input},
                        {"--povray", a.povray, NamedPath::Input},
                        {"--json", a.json, NamedPath::Output}});
    if (!a.ab.empty()) return abCommand(a);
    const std::map<std::string, double> old =
        a.compare.empty() ? std::map<std::string, double>{} : earlierRun(a.compare);
    nlohmann::json report;
    int threads = benchThreads(a);
    int repeats = a.quick ? 1 : std::max(1, a.repeats);
    std::cout << fmt::format("julia4d {} bench: {} thread(s), SIMD target {}\n", JULIA4D_VERSION, threads,
                             simdTarget());

    // The machine's own rate for the bare kernel, on every thread at once: taken before the
    // scenes and again after each, and the best kept, as each scene keeps its best frame (on a
    // shared machine a single measurement may fall in another tenant's busy second, which made
    // every share look larger).
    double kernel = 0;
    auto measureKernel = [&](double seconds) {
        std::vector<double> rates(static_cast<size_t>(threads), 0.0);
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t) pool.emplace_back([&, t] { rates[size_t(t)] = kernelRate(seconds); });
        for (auto& t : pool) t.join();
        double sum = 0;
        for (double r : rates) sum += r;
        kernel = std::max(kernel, sum);
    };
    measureKernel(a.quick ? 0.05 : 0.3);
    report["version"] = JULIA4D_VERSION;
    report["threads"] = threads;
    report["simd"] = simdTarget();
    report["rows"] = nlohmann::json::array();

    RenderOptions opt;
    opt.threads = threads;
    opt.cancel = &g_interrupted;
    Image img;
    struct Measured {
        std::string name;
        RenderStats best;  // a row of one scene: its fastest repeat; of a scene per repeat: their sum
        int frames = 1;    // frames summed in `best`
    };
    std::vector<Measured> measured;
    for (const auto& bs : benchScenes(a.quick)) {
        if (!std::regex_search(bs.name, rows)) continue;
        RenderStats st, best;
        best.seconds = bs.repeat ? 0 : 1e30;
        opt.sceneAt = bs.sceneAt;
        renderInto(img, bs.scene, opt, &st);  // warm-up: first touch of the buffers
        for (int r = 0; r < repeats; ++r) {
            renderInto(img, bs.repeat ? bs.repeat(r + 1) : bs.scene, opt, &st);
            if (bs.repeat) {
                // Every build renders the same sets, so the sum's iterations compare exactly; the
                // fastest repeat would be the cheapest set, maybe another one on each side.
                best.width = st.width, best.height = st.height, best.threads = st.threads;
                best.rays += st.rays, best.samples += st.samples, best.refined += st.refined;
                best.hits += st.hits, best.secondary += st.secondary, best.iterations += st.iterations;
                best.marchIterations += st.marchIterations;
                best.seconds += st.seconds, best.marchSeconds += st.marchSeconds;
            } else if (st.seconds < best.seconds) {
                best = st;
            }
        }
        measured.push_back({bs.name, best, bs.repeat ? repeats : 1});
        if (!a.quick) measureKernel(0.1);
    }
    std::cout << fmt::format(
        "kernel: branch-free q^2+mu in float, {:.2f} G iterations/s on {} thread(s) (best of {})\n\n", kernel / 1e9,
        threads, a.quick ? 1 : measured.size() + 1);
    report["kernel_iterations_per_second"] = kernel;
    // Mrays/s: primary samples (pixel centres and antialiasing); Msec/s: shadow rays and AO taps;
    // depth: the share of the frame spent in the depth pass (the centres' march, before shading).
    std::cout << fmt::format("{:<44} {:>9} {:>9} {:>8} {:>8} {:>9} {:>8} {:>7} {:>6} {:>8} {:>6}{}\n", "scene", "size",
                             "s/frame", "Mrays/s", "Msec/s", "Giter/s", "iter/px", "kernel", "spp", "refined", "depth",
                             old.empty() ? "" : fmt::format(" {:>8}", "speed-up"));
    for (const auto& [name, best, frames] : measured) {
        const double rate = double(best.iterations) / best.seconds, perFrame = best.seconds / frames;
        std::cout << fmt::format(
            "{:<44} {:>9} {:>9.4f} {:>8.1f} {:>8.1f} {:>9.2f} {:>8.1f} {:>6.0f}% {:>6.2f} {:>7.1f}% {:>5.0f}%{}\n",
            name, fmt::format("{}x{}", best.width, best.height), perFrame,
            double(best.samples) / best.seconds / 1e6, double(best.secondary) / best.seconds / 1e6, rate / 1e9,
            double(best.iterations) / double(best.rays), 100 * rate / kernel, double(best.samples) / double(best.rays),
            100.0 * best.refined / double(best.rays), 100 * best.marchSeconds / best.seconds,
            speedup(old, name, perFrame));
        report["rows"].push_back({{"scene", name},
                                  {"width", best.width},
                                  {"height", best.height},
                                  {"seconds", perFrame},
                                  {"frames", frames},
                                  {"primary_rays", best.samples},
                                  {"secondary_rays", best.secondary},
                                  {"iterations", best.iterations},
                                  {"iterations_per_pixel", double(best.iterations) / double(best.rays)},
                                  {"kernel_fraction", rate / kernel},
                                  {"samples_per_pixel", double(best.samples) / double(best.rays)},
                                  {"refined_fraction", double(best.refined) / double(best.rays)},
                                  {"depth_pass_fraction", best.marchSeconds / best.seconds}});
    }
    auto finish = [&] {
        if (!a.json.empty()) writeFileAtomic(a.json, report.dump(2) + "\n");
        return 0;
    };

    // Start-up of the commands that touch no images (OpenImageIO and FFmpeg stay unloaded: io/modules.h).
    const ScratchDir scratch("julia4d-bench-");
    const fs::path& dir = scratch.path;
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    double version = 0, validate = 0;
    {
        std::string scene = (dir / "scene.yaml").string();
        writeFileAtomic(scene, "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 1280, height: 720}\n");
        version = startupMs({self, "--version"}), validate = startupMs({self, "validate", scene});
        std::cout << fmt::format(
            "\nstart-up, whole process, median of 5: --version {:.1f} ms, validate SCENE {:.1f} ms\n", version,
            validate);
    }

    report["startup_ms"] = {{"version", version}, {"validate", validate}};
    if (a.quick || a.animationFrames == 0) return finish();
    // Whole animations through the real pipeline (render, PNG or H.264 on the writer thread).
    std::string tl = (dir / "anim.yaml").string();
    // A turn about the set: in the paper's look (one sample, the look POV-Ray's row compares), or
    // in the defaults (the studio look with antialiasing).
    auto writeTimeline = [&](int frames, bool paper) {
        writeFileAtomic(tl,
                        fmt::format("fps: 30\nframes: {}\nfractal: {{mu: [-0.2, 0.8, 0, 0]}}\n"
                                    "image: {{width: 1280, height: 720{}}}\n{}"
                                    "tracks:\n  camera.rotate.xz:\n"
                                    "    - {{frame: 0, value: 0, interp: linear}}\n    - {{frame: {}, value: {}}}\n",
                                    frames, paper ? ", samples: 1" : "",
                                    paper ? "shading: {preset: paper, normals: zbuffer4}\n" : "", frames, frames));
    };
    const std::vector<std::string> animate = {self, "animate", tl, "-q", "--threads", std::to_string(threads), "-o"};
    auto plus = [](std::vector<std::string> v, const std::vector<std::string>& more) {
        v.insert(v.end(), more.begin(), more.end());
        return v;
    };
    writeTimeline(10, true);
    double png10 = runSeconds(plus(animate, {(dir / "f_%03d.png").string()}));
    std::cout << fmt::format("\n10 frames 1280x720, paper look, to PNG:  {:7.2f} s ({:.3f} s a frame){}\n", png10,
                             png10 / 10, speedup(old, "animation: png10_paper", png10));
    const int frames = a.animationFrames;
    writeTimeline(frames, false);
    // The same frames rendered in-process with no output at all, to see what encoding adds: once
    // before the H.264 run and once after, so that a machine getting faster or slower over the
    // minutes (shared machines do) moves both sides alike. CPU time is taken too: the time the
    // machine gave to others does not count in it.
    Timeline anim = loadTimeline(tl);
    struct Timed {
        double wall, cpu;
    };
    auto renderAll = [&] {
        const double c0 = cpuSeconds(RUSAGE_SELF);
        auto t = Clock::now();
        for (int f = 0; f < anim.frameCount; ++f) renderInto(img, anim.frameScene(f), opt);
        return Timed{std::chrono::duration<double>(Clock::now() - t).count(), cpuSeconds(RUSAGE_SELF) - c0};
    };
    const Timed before = renderAll();
    const double c0 = cpuSeconds(RUSAGE_CHILDREN);
    double h264 = runSeconds(plus(animate, {(dir / "a.mp4").string()}));
    const double h264Cpu = cpuSeconds(RUSAGE_CHILDREN) - c0;
    const Timed after = renderAll();
    const double renderOnly = 0.5 * (before.wall + after.wall), renderCpu = 0.5 * (before.cpu + after.cpu);
    std::cout << fmt::format(
        "{} frames 1280x720, defaults, render only: {:7.2f} s ({:.3f} s a frame; {:.2f} and {:.2f} s, "
        "before and after the H.264 run){}\n",
        frames, renderOnly, renderOnly / frames, before.wall, after.wall,
        speedup(old, "animation: render_only", renderOnly));
    const double share = (h264 - renderOnly) / h264, cpuShare = (h264Cpu - renderCpu) / h264Cpu;
    std::cout << fmt::format(
        "{} frames 1280x720, defaults, to H.264:    {:7.2f} s ({:.3f} s a frame){}; encoding "
        "and start-up add {:.1f}%\n",
        frames, h264, h264 / frames, speedup(old, "animation: h264", h264), 100 * share);
    std::cout << fmt::format(
        "  CPU time: render only {:.2f} s, to H.264 {:.2f} s; encoding and start-up take {:.1f}% "
        "of the CPU\n",
        renderCpu, h264Cpu, 100 * cpuShare);
    report["animation"] = {{"frames", frames},    {"png10_paper", png10},          {"render_only", renderOnly},
                           {"h264", h264},        {"encoding_share", share},       {"render_only_cpu", renderCpu},
                           {"h264_cpu", h264Cpu}, {"encoding_cpu_share", cpuShare}};

    if (!a.povray.empty()) {
        // POV-Ray 3.7's julia_fractal on the same set (bench/povray-julia.pov, embedded at build
        // time), same size and threads.
        std::string pov = (dir / "julia.pov").string();
        writeFileAtomic(pov, POVRAY_SCENE);
        const std::vector<std::string> base = {a.povray,
                                               "+I" + pov,
                                               "+W1280",
                                               "+H720",
                                               "+WT" + std::to_string(threads),
                                               "-D",
                                               "-A",
                                               "-GA",
                                               "+O" + (dir / "pov.png").string()};
        const SpawnOptions quiet{.nullOutput = true, .nullErrors = true};
        double one = runSeconds(base, quiet);
        double ten = runSeconds(plus(base, {"+KFI1", "+KFF10"}), quiet);
        std::cout << fmt::format("POV-Ray julia_fractal, 1 frame:  {:7.2f} s (whole process)\n", one);
        std::cout << fmt::format("POV-Ray julia_fractal, 10 frames:{:7.2f} s; julia4d is {:.1f}x faster\n", ten,
                                 ten / png10);
        report["animation"]["povray_1"] = one;
        report["animation"]["povray_10"] = ten;
    }
    return finish();
}

}  // namespace j4d::cli
