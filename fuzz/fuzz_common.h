#pragma once
// Shared by the libFuzzer targets: only bad-input errors (InputError) are an expected outcome;
// any other exception escapes, and libFuzzer reports it as a crash.

#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/scene.h"

namespace j4d::fuzz {

inline std::string text(const uint8_t* data, size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

/// A valid scene made cheap enough to render many times a second: a tiny image and bounded
/// iteration counts. Everything else (camera, fractal, method, shading) stays as fuzzed.
inline Scene tiny(Scene s) {
    if (s.image.width > 8) s.image.width = 8;
    if (s.image.height > 8) s.image.height = 8;
    if (s.march.zResolution > 200) s.march.zResolution = 200;
    if (s.fractal.maxIterations > 24) s.fractal.maxIterations = 24;
    if (s.march.deMaxSteps > 200) s.march.deMaxSteps = 200;
    return s;
}

}  // namespace j4d::fuzz
