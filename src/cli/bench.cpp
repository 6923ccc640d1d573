// julia4d bench: fixed benchmark scenes, timed, beside the machine's own kernel rate and,
// when asked, POV-Ray's julia_fractal on the same set. --json keeps a run; --compare prints each
// row's speed-up against a kept run, so every change is measured against the last; --ab times
// this build and another one in turn, for machines whose speed drifts between two runs.

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "cli/commands.h"
#include "core/error.h"
#include "core/input_file.h"
#include "io/image_io.h"
#include "render/kernel_rate.h"
#include "render/renderer.h"
#include "render/simd_target.h"
#include "timeline/timeline.h"

namespace j4d::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BenchScene {
    std::string name;
    Scene scene;
    std::function<Scene(double)> sceneAt = {};  // a timeline's motion around the frame (motion blur)
};

/// The scene turned about the target in the x-z plane by `degrees` per frame: an orbit's frame
/// and its motion (the issue's: 90 degrees in 30 frames).
std::function<Scene(double)> orbit(const Scene& s, double degrees) {
    return [s, degrees](double dt) {
        Scene o = s;
        o.camera.rotate.xz += degrees * dt;
        return o;
    };
}

std::vector<BenchScene> benchScenes(bool quick) {
    std::vector<BenchScene> v;
    Scene a;  // the comparison scene: POV-Ray's bench/povray-julia.pov is the same set
    a.fractal.mu = {-0.2, 0.8, 0, 0};
    a.image = {1280, 720};
    a.shading.applyPreset(Preset::Paper);  // the rows before the presets measured this look
    v.push_back({"mu=(-0.2,0.8) n=8, hybrid z1000", a});
    Scene studio = a;  // the same frame with the studio lighting: shadows, AO, colouring
    studio.shading.applyPreset(Preset::Studio);
    v.push_back({"the same, studio lighting", studio});
    Scene b;  // paper figure 5 at a fine scan
    b.fractal.mu = {-0.803762, -0.40615, 0, 0};
    b.march.zResolution = 2000;
    b.image = {1280, 720};
    b.shading.applyPreset(Preset::Paper);
    v.push_back({"paper fig. 5, hybrid z2000", b});
    Scene c = b;
    c.march.method = Method::PostStep;
    c.march.zResolution = 250;
    v.push_back({"paper fig. 5, poststep z250 (paper)", c});
    Scene d;  // a frame of timelines/w-sweep.yaml (frame 120: target w = 0.5)
    d.fractal.mu = {-0.7323, -0.2179, 0, 0};
    d.camera.target = {0, 0, 0, 0.5};
    d.camera.fov = 45;
    d.image = {1280, 720};
    d.shading.applyPreset(Preset::Paper);
    v.push_back({"w-sweep frame 120", d});
    // The rows above are the paper's look: one sample a pixel, depth-buffer normals.
    for (auto& s : v) {
        s.scene.image.samples = 1;
        s.scene.shading.normals = Normals::ZBuffer4;
    }
    // The defaults (studio look, gradient normals), at 1 sample and with adaptive antialiasing.
    Scene e = studio;
    e.shading.normals = Normals::Gradient;
    e.image.samples = 1;
    v.push_back({"studio, gradient normals, 1 spp", e});
    Scene f = e;
    f.image.samples = 16;
    f.image.filter = Filter::Box;
    v.push_back({"the same, AA 16 spp adaptive, box", f});
    f.image.filter = Filter::Gaussian;
    v.push_back({"the same, AA 16 gaussian (all defaults)", f});
    // Another algebra: its shadow rays take shorter steps (shadowSafety) and AO its own distances.
    Scene h = e;
    h.fractal.algebra = Algebra::Hypercomplex;
    v.push_back({"hypercomplex, studio, 1 spp", h});
    // Motion blur and depth of field on the defaults (render/blur.h): against the row "the same,
    // AA 16 gaussian (all defaults)", which is the orbit's frame with the shutter closed.
    Scene m = f;
    m.camera.shutter = 0.5;
    v.push_back({"defaults, orbit 3 deg/frame, shutter 0.5", m, orbit(m, 3)});
    Scene l = f;  // focused on the set's near side: its far half blurs (circles of 2-6 px)
    l.camera.aperture = 0.03;
    l.camera.focusDistance = 2.3;
    v.push_back({"defaults, depth of field (far half)", l});
    if (quick) {
        for (auto& s : v) s.scene.image.width = 320, s.scene.image.height = 180;
        return v;
    }
    Scene k = f;  // the defaults at 3840x2160
    k.image = {3840, 2160};
    v.push_back({"all defaults, 4K", k});
    return v;
}

double runSeconds(const std::string& cmd) {
    auto t = Clock::now();
    int rc = std::system(cmd.c_str());
    if (rc != 0) throw RuntimeError("benchmark command failed: " + cmd);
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

/// Milliseconds from starting `args` (output to /dev/null, no shell in between) to its exit.
double spawnMs(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    std::string line;
    for (const auto& s : args) {
        argv.push_back(const_cast<char*>(s.c_str()));
        line += (line.empty() ? "" : " ") + s;
    }
    argv.push_back(nullptr);
    posix_spawn_file_actions_t io;
    posix_spawn_file_actions_init(&io);
    posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&io, 2, "/dev/null", O_WRONLY, 0);
    auto t = Clock::now();
    pid_t pid = -1;
    int err = ::posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&io);
    if (err != 0) throw RuntimeError("cannot start " + line + ": " + std::strerror(err));
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    double ms = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw RuntimeError("benchmark command failed: " + line);
    return ms;
}

/// The median of 5 runs of `args`, after one to warm the page cache.
double startupMs(const std::vector<std::string>& args) {
    spawnMs(args);
    std::vector<double> ms;
    for (int i = 0; i < 5; ++i) ms.push_back(spawnMs(args));
    std::sort(ms.begin(), ms.end());
    return ms[2];
}

/// The worker threads a bench runs on: --threads, or every core (0).
int benchThreads(const BenchArgs& a) {
    return a.threads > 0 ? a.threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

/// A scratch directory of this process under the temporary directory, removed with everything in
/// it when the bench ends, also where it fails.
struct ScratchDir {
    fs::path path;
    explicit ScratchDir(const std::string& prefix)
        : path(fs::temp_directory_path() / (prefix + std::to_string(::getpid()))) {
        fs::create_directories(path);
    }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
};

/// One build's scene rows from a child `bench --json` run: seconds a frame and iterations.
struct AbRow {
    double seconds;
    uint64_t iterations;
};

/// The rows in the child's order.
std::vector<std::pair<std::string, AbRow>> abSide(const std::string& exe, const BenchArgs& a, const std::string& json) {
    std::vector<std::string> args = {exe, "bench", "--threads", std::to_string(a.threads), "--repeats",
                                     std::to_string(a.repeats), "--animation-frames", "0", "--json", json};
    if (!a.rows.empty()) args.insert(args.end(), {"--rows", a.rows});
    if (a.quick) args.push_back("--quick");
    std::error_code ec;
    fs::remove(json, ec);  // a report left from the round before must not stand in for this one
    spawnMs(args);         // throws where it fails
    if (!fs::exists(json)) throw RuntimeError(exe + " bench --json wrote no report (is it julia4d?)");
    std::vector<std::pair<std::string, AbRow>> out;
    try {
        const nlohmann::json j = nlohmann::json::parse(readInputFile(json, CMDLINE, "--ab"));
        for (const auto& row : j.at("rows"))
            out.push_back({row.at("scene").get<std::string>(),
                           {row.at("seconds").get<double>(), row.at("iterations").get<uint64_t>()}});
    } catch (const nlohmann::json::exception& e) {
        throw RuntimeError(exe + " bench --json wrote no scene rows (" + e.what() + ")");
    }
    return out;
}

/// --ab OTHER: both builds' bench (as child processes, with the same flags) `rounds` times in
/// turn, the first of each round alternating, so that each row's two sides are timed in the
/// same minutes: on a shared machine the speed drifts by more than most changes between two
/// whole runs. Each side keeps its best frame of a row in each round; a round's ratio is OTHER's
/// over this build's (above 1: this build is faster), and the speed-up is the rounds' median,
/// beside their range, the ratio of the two sides' best rounds, and whether both did the same
/// work (the same iterations). Neither figure is exact on a shared machine: identical rendering
/// code gave, in 5 rounds, best over best 0.89x-1.09x and medians 0.98x-1.04x on a busy one,
/// 1.01x-1.06x and 0.86x-1.05x on a quiet one (11 rounds: a median of 0.99x).
int abCommand(const BenchArgs& a) {
    if (::access(a.ab.c_str(), X_OK) != 0)
        throw InputError(CMDLINE, "--ab", a.ab + ": not an executable file (" + std::strerror(errno) + ")");
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const int threads = benchThreads(a);
    BenchArgs child = a;
    child.threads = threads;
    const ScratchDir scratch("julia4d-ab-");
    const fs::path& dir = scratch.path;
    std::cout << fmt::format("julia4d {} bench --ab {}: {} rounds, {} thread(s), the best of {} frame(s) a round\n",
                             JULIA4D_VERSION, a.ab, a.rounds, threads, a.quick ? 1 : std::max(1, a.repeats));
    std::vector<std::string> order;  // the rows in the bench's order (this build's, then the other's)
    std::map<std::string, std::vector<AbRow>> mine, theirs;
    for (int r = 0; r < a.rounds; ++r) {
        for (int side = 0; side < 2; ++side) {
            const bool me = (side == 0) == (r % 2 == 0);
            const auto rows = abSide(me ? self : a.ab, child, (dir / "side.json").string());
            for (const auto& [name, row] : rows) {
                if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
                (me ? mine : theirs)[name].push_back(row);
            }
        }
        if (::isatty(2)) std::cerr << fmt::format("round {} of {} done\r", r + 1, a.rounds) << std::flush;
    }
    if (::isatty(2)) std::cerr << "\n";
    std::cout << fmt::format("\n{:<44} {:>10} {:>10} {:>9} {:>13} {:>10} {:>8}\n", "scene", "this s", "other s",
                             "speed-up", "range", "best/best", "work");
    nlohmann::json report = {{"ab", a.ab}, {"rounds", a.rounds}, {"threads", threads}, {"rows", nlohmann::json::array()}};
    auto best = [](const std::vector<AbRow>& v) {
        double s = 1e30;
        for (const AbRow& x : v) s = std::min(s, x.seconds);
        return s;
    };
    for (const auto& name : order) {
        const auto m = mine.find(name), t = theirs.find(name);
        if (m == mine.end() || t == theirs.end()) {
            const double s = best(m != mine.end() ? m->second : t->second);
            std::cout << fmt::format("{:<44} {:>10} {:>10}\n", name, m != mine.end() ? fmt::format("{:.4f}", s) : "-",
                                     t != theirs.end() ? fmt::format("{:.4f}", s) : "-");
            continue;
        }
        std::vector<double> ratios;
        bool same = true;
        for (size_t i = 0; i < std::min(m->second.size(), t->second.size()); ++i) {
            ratios.push_back(t->second[i].seconds / m->second[i].seconds);
            same = same && t->second[i].iterations == m->second[i].iterations;
        }
        std::sort(ratios.begin(), ratios.end());
        const double mineBest = best(m->second), theirBest = best(t->second), median = ratios[ratios.size() / 2];
        std::cout << fmt::format("{:<44} {:>10.4f} {:>10.4f} {:>8.2f}x {:>13} {:>9.2f}x {:>8}\n", name, mineBest,
                                 theirBest, median, fmt::format("{:.2f}-{:.2f}x", ratios.front(), ratios.back()),
                                 theirBest / mineBest, same ? "same" : "differs");
        report["rows"].push_back({{"scene", name},
                                  {"seconds", mineBest},
                                  {"other_seconds", theirBest},
                                  {"speedup", median},
                                  {"round_ratio_min", ratios.front()},
                                  {"round_ratio_max", ratios.back()},
                                  {"best_over_best", theirBest / mineBest},
                                  {"iterations", m->second.front().iterations},
                                  {"other_iterations", t->second.front().iterations},
                                  {"same_work", same}});
    }
    if (!a.json.empty()) writeFileAtomic(a.json, report.dump(2) + "\n");
    return 0;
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
    const std::map<std::string, double> old = a.compare.empty() ? std::map<std::string, double>{} : earlierRun(a.compare);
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
    std::vector<std::pair<std::string, RenderStats>> measured;
    for (const auto& bs : benchScenes(a.quick)) {
        if (!std::regex_search(bs.name, rows)) continue;
        RenderStats st, best;
        best.seconds = 1e30;
        opt.sceneAt = bs.sceneAt;
        renderInto(img, bs.scene, opt, &st);  // warm-up: first touch of the buffers
        for (int r = 0; r < repeats; ++r) {
            renderInto(img, bs.scene, opt, &st);
            if (st.seconds < best.seconds) best = st;
        }
        measured.push_back({bs.name, best});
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
    for (const auto& [name, best] : measured) {
        const double rate = double(best.iterations) / best.seconds;
        std::cout << fmt::format(
            "{:<44} {:>9} {:>9.4f} {:>8.1f} {:>8.1f} {:>9.2f} {:>8.1f} {:>6.0f}% {:>6.2f} {:>7.1f}% {:>5.0f}%{}\n", name,
            fmt::format("{}x{}", best.width, best.height), best.seconds, double(best.samples) / best.seconds / 1e6,
            double(best.secondary) / best.seconds / 1e6, rate / 1e9, double(best.iterations) / double(best.rays),
            100 * rate / kernel, double(best.samples) / double(best.rays), 100.0 * best.refined / double(best.rays),
            100 * best.marchSeconds / best.seconds, speedup(old, name, best.seconds));
        report["rows"].push_back({{"scene", name},
                                  {"width", best.width},
                                  {"height", best.height},
                                  {"seconds", best.seconds},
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
        std::cout << fmt::format("\nstart-up, whole process, median of 5: --version {:.1f} ms, validate SCENE {:.1f} ms\n",
                                 version, validate);
    }

    report["startup_ms"] = {{"version", version}, {"validate", validate}};
    if (a.quick || a.animationFrames == 0) return finish();
    // Whole animations through the real pipeline (render, PNG or H.264 on the writer thread).
    std::string tl = (dir / "anim.yaml").string();
    // A turn about the set: in the paper's look (one sample, the look POV-Ray's row compares), or
    // in the defaults (the studio look with antialiasing).
    auto writeTimeline = [&](int frames, bool paper) {
        writeFileAtomic(tl, fmt::format("fps: 30\nframes: {}\nfractal: {{mu: [-0.2, 0.8, 0, 0]}}\n"
                                        "image: {{width: 1280, height: 720{}}}\n{}"
                                        "tracks:\n  camera.rotate.xz:\n"
                                        "    - {{frame: 0, value: 0, interp: linear}}\n    - {{frame: {}, value: {}}}\n",
                                        frames, paper ? ", samples: 1" : "",
                                        paper ? "shading: {preset: paper, normals: zbuffer4}\n" : "", frames, frames));
    };
    std::string th = " --threads " + std::to_string(threads);
    writeTimeline(10, true);
    double png10 = runSeconds(self + " animate " + tl + " -q" + th + " -o " + (dir / "f_%03d.png").string());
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
    double h264 = runSeconds(self + " animate " + tl + " -q" + th + " -o " + (dir / "a.mp4").string());
    const double h264Cpu = cpuSeconds(RUSAGE_CHILDREN) - c0;
    const Timed after = renderAll();
    const double renderOnly = 0.5 * (before.wall + after.wall), renderCpu = 0.5 * (before.cpu + after.cpu);
    std::cout << fmt::format("{} frames 1280x720, defaults, render only: {:7.2f} s ({:.3f} s a frame; {:.2f} and {:.2f} s, "
                             "before and after the H.264 run){}\n",
                             frames, renderOnly, renderOnly / frames, before.wall, after.wall,
                             speedup(old, "animation: render_only", renderOnly));
    const double share = (h264 - renderOnly) / h264, cpuShare = (h264Cpu - renderCpu) / h264Cpu;
    std::cout << fmt::format("{} frames 1280x720, defaults, to H.264:    {:7.2f} s ({:.3f} s a frame){}; encoding "
                             "and start-up add {:.1f}%\n",
                             frames, h264, h264 / frames, speedup(old, "animation: h264", h264), 100 * share);
    std::cout << fmt::format("  CPU time: render only {:.2f} s, to H.264 {:.2f} s; encoding and start-up take {:.1f}% "
                             "of the CPU\n",
                             renderCpu, h264Cpu, 100 * cpuShare);
    report["animation"] = {{"frames", frames},        {"png10_paper", png10},        {"render_only", renderOnly},
                           {"h264", h264},            {"encoding_share", share},     {"render_only_cpu", renderCpu},
                           {"h264_cpu", h264Cpu},     {"encoding_cpu_share", cpuShare}};

    if (!a.povray.empty()) {
        // POV-Ray 3.7's julia_fractal on the same set (bench/povray-julia.pov), same size and threads.
        std::string pov = (dir / "julia.pov").string();
        writeFileAtomic(pov, R"(#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { perspective location <0, 0, -3> look_at <0, 0, 0> up y right x*image_width/image_height angle 65.8 }
light_source { <-10, 10, -10> color rgb 1 }
background { color rgb 0 }
julia_fractal { <-0.2, 0.8, 0, 0> quaternion sqr max_iteration 8 precision 15 slice <0, 0, 0, 1>, 0
  pigment { color rgb <0.85, 0.55, 0.3> } finish { ambient 0.1 diffuse 0.9 specular 0.5 } }
)");
        std::string base = a.povray + " +I" + pov + " +W1280 +H720 +WT" + std::to_string(threads) + " -D -A -GA";
        double one = runSeconds(base + " +O" + (dir / "pov.png").string() + " >/dev/null 2>&1");
        double ten = runSeconds(base + " +KFI1 +KFF10 +O" + (dir / "pov.png").string() + " >/dev/null 2>&1");
        std::cout << fmt::format("POV-Ray julia_fractal, 1 frame:  {:7.2f} s (whole process)\n", one);
        std::cout << fmt::format("POV-Ray julia_fractal, 10 frames:{:7.2f} s; julia4d is {:.1f}x faster\n", ten,
                                 ten / png10);
        report["animation"]["povray_1"] = one;
        report["animation"]["povray_10"] = ten;
    }
    return finish();
}

}  // namespace j4d::cli
