#pragma once
// What the studio's tests compare timelines by.
#include <catch2/catch.hpp>

#include "timeline/timeline.h"
#include "timeline/yaml_writer.h"

namespace j4d::test {

/// Every frame of two timelines gives the same scene, bit for bit (sceneToYaml prints shortest
/// round-trip numbers, so equal text means equal doubles).
inline void requireSameFrames(const Timeline& a, const Timeline& b) {
    REQUIRE(a.frameCount == b.frameCount);
    REQUIRE(a.fps == b.fps);
    for (int f = 0; f < a.frameCount; ++f) {
        INFO("frame " << f);
        REQUIRE(sceneToYaml(a.frameScene(f)) == sceneToYaml(b.frameScene(f)));
    }
}

}  // namespace j4d::test
