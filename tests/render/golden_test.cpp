// The render core's depth contract against depths computed by an independent implementation.

#include <catch2/catch.hpp>
#include <cmath>
#include <regex>

#include "render/renderer.h"
#include "timeline/scene_doc.h"
#include "util.h"

using namespace j4d;

namespace {

struct GoldenScene {
    std::string yaml;
    int hits = 0;
    std::vector<std::tuple<int, int, double>> depths;
};

std::vector<GoldenScene> loadGolden(const std::string& path) {
    std::string text = test::readText(path);
    std::vector<GoldenScene> scenes;
    std::regex hitsRe(R"(^# hits: (\d+))"), depthRe(R"(^# depth at \((\d+), (\d+)\): (\S+))");
    std::istringstream in(text);
    std::string line;
    bool started = false;
    while (std::getline(in, line)) {
        if (line == "---") {
            scenes.emplace_back();
            started = true;
            continue;
        }
        if (!started) continue;
        std::smatch m;
        if (std::regex_search(line, m, hitsRe))
            scenes.back().hits = std::stoi(m[1]);
        else if (std::regex_search(line, m, depthRe))
            scenes.back().depths.emplace_back(std::stoi(m[1]), std::stoi(m[2]),
                                              m[3] == "inf" ? INFINITY : std::stod(m[3]));
        else if (line.empty() || line[0] != '#')
            scenes.back().yaml += line + "\n";
    }
    return scenes;
}

void checkGolden(const std::string& path) {
    auto scenes = loadGolden(path);
    REQUIRE(!scenes.empty());
    for (size_t i = 0; i < scenes.size(); ++i) {
        const auto& g = scenes[i];
        INFO("golden scene " << i << ":\n" << g.yaml);
        SceneDoc doc = loadSceneText(g.yaml, "golden");
        RenderStats stats;
        Image img = renderDepth(doc.scene, {}, &stats);
        CHECK(std::abs(int(stats.hits) - g.hits) <= 2);
        for (auto [x, y, t] : g.depths) {
            INFO("pixel " << x << "," << y);
            double got = img.depth[img.index(x, y)];
            if (std::isinf(t))
                CHECK(std::isinf(got));
            else
                CHECK(got == Approx(t).margin(1e-4));
        }
    }
}

}  // namespace

TEST_CASE("golden depths: the shipped copy of the contract", "[golden]") {
    // tests/data/golden-depth.yaml is the contract's copy (../shared/contract/ holds the
    // original), so the test needs nothing outside the checkout. Four scenes of 8 depths each: a
    // truncated or misparsed copy fails here instead of checking less.
    const std::string path = test::sourcePath("tests/data/golden-depth.yaml");
    REQUIRE(std::filesystem::exists(path));
    auto scenes = loadGolden(path);
    REQUIRE(scenes.size() == 4);
    for (const auto& g : scenes) {
        CHECK(g.hits > 0);
        CHECK(g.depths.size() == 8);
    }
    checkGolden(path);
}
