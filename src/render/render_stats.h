#pragma once
// The renderer's statistics (RenderStats, render/renderer.h) from its passes. Internal to the
// renderer.

#include <chrono>
#include <cstdint>

#include "render/camera.h"
#include "render/depth_pass.h"
#include "render/renderer.h"

namespace j4d {

double secondsSince(std::chrono::steady_clock::time_point start);

/// A frame's statistics from its depth pass and what shading added.
RenderStats makeStats(const Camera& cam, const DepthPass& pass, const RenderOptions& opt, uint64_t shadeIterations,
                      double marchSeconds, double seconds);

}  // namespace j4d
