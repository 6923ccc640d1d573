// loadTimelineText (the fuzz targets' entry point) loads exactly what loadTimeline loads.

#include <catch2/catch.hpp>
#include <filesystem>

#include "scene/params.h"
#include "timeline/timeline.h"
#include "timeline/yaml_writer.h"
#include "util.h"

using namespace j4d;
using namespace j4d::test;

TEST_CASE("loadTimelineText of a file's text is loadTimeline of the file", "[timeline]") {
    int checked = 0;
    for (const auto& e : std::filesystem::directory_iterator(sourcePath("timelines"))) {
        if (e.path().extension() != ".yaml") continue;
        const std::string path = e.path().string();
        INFO(path);
        const Timeline a = loadTimeline(path);
        const Timeline b = loadTimelineText(readText(path), path);
        CHECK(b.file == a.file);
        CHECK(b.hash == a.hash);
        CHECK(b.fps == a.fps);
        CHECK(b.frameCount == a.frameCount);
        CHECK(b.tracks.size() == a.tracks.size());
        CHECK(b.warnings == a.warnings);
        for (int f : {0, a.frameCount / 2, a.frameCount - 1})
            CHECK(sceneToYaml(b.frameScene(f)) == sceneToYaml(a.frameScene(f)));
        ++checked;
    }
    CHECK(checked >= 6);
}

TEST_CASE("loadTimelineText names its virtual file in errors and resolves scene: beside it", "[timeline]") {
    const std::string name = sourcePath("timelines/virtual.yaml");
    try {
        loadTimelineText("fps: 24\nframes: 3\ntracks:\n  camera.fvo: [{time: 0, value: 1}]\n", name);
        FAIL("an unknown track key must be an error");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) ==
              name + ":4:3: error: tracks.camera.fvo: unknown track key (did you mean camera.fov?)");
    }
    const Timeline tl = loadTimelineText("scene: ../examples/fig6.yaml\nframes: 2\n", name);
    CHECK(tl.frameCount == 2);
    CHECK(sceneToYaml(tl.base.scene) == sceneToYaml(loadSceneFile(sourcePath("examples/fig6.yaml")).scene));
}
