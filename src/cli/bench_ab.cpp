// julia4d bench --ab: this build and another one timed in turn, row by row.

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "cli/bench.h"
#include "core/error.h"
#include "core/input_file.h"
#include "io/image_io.h"

namespace j4d::cli {

namespace {

namespace fs = std::filesystem;

/// One build's scene rows from a child `bench --json` run: seconds a frame and iterations.
struct AbRow {
    double seconds;
    uint64_t iterations;
};

/// The rows in the child's order.
std::vector<std::pair<std::string, AbRow>> abSide(const std::string& exe, const BenchArgs& a, const std::string& json) {
    std::vector<std::string> args = {exe,
                                     "bench",
                                     "--threads",
                                     std::to_string(a.threads),
                                     "--repeats",
                                     std::to_string(a.repeats),
                                     "--animation-frames",
                                     "0",
                                     "--json",
                                     json};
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

}  // namespace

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
    nlohmann::json report = {
        {"ab", a.ab}, {"rounds", a.rounds}, {"threads", threads}, {"rows", nlohmann::json::array()}};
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

}  // namespace j4d::cli
