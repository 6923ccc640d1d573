#include "render/render_stats.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <string>

namespace j4d {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RenderStats makeStats(const Camera& cam, const DepthPass& pass, const RenderOptions& opt, uint64_t shadeIterations,
                      double marchSeconds, double seconds) {
    RenderStats s;
    s.width = cam.width;
    s.height = cam.height;
    s.rays = uint64_t(cam.width) * cam.height;
    s.samples = s.rays;
    s.hits = pass.hits;
    s.marchIterations = pass.iterations;
    s.iterations = pass.iterations + shadeIterations;
    s.threads = opt.threads;
    s.marchSeconds = marchSeconds;
    s.seconds = seconds;
    return s;
}

namespace {

/// x as fmt's "{:.Nf}" prints it, read back: the JSON keeps the values the fixed-point text gave.
double fixed(double x, int digits) {
    return std::stod(fmt::format("{:.{}f}", x, digits));
}

}  // namespace

std::string statsJson(const RenderStats& s, const Scene& scene) {
    const double rays = double(s.rays);
    nlohmann::ordered_json j;
    j["width"] = s.width;
    j["height"] = s.height;
    j["rays"] = s.rays;
    j["hits"] = s.hits;
    j["iterations"] = s.iterations;
    j["march_iterations"] = s.marchIterations;
    j["iterations_per_pixel"] = fixed(s.rays ? double(s.iterations) / rays : 0.0, 3);
    j["seconds"] = fixed(s.seconds, 6);
    j["march_seconds"] = fixed(s.marchSeconds, 6);
    j["samples"] = s.samples;
    j["refined_fraction"] = fixed(s.rays ? double(s.refined) / rays : 0.0, 6);
    j["samples_per_pixel"] = fixed(s.rays ? double(s.samples) / rays : 0.0, 3);
    j["secondary_rays"] = s.secondary;
    j["method"] = toString(scene.march.method);
    j["algebra"] = toString(scene.fractal.algebra);
    j["z_resolution"] = scene.march.zResolution;
    j["threads"] = s.threads;
    return j.dump(2) + "\n";
}

}  // namespace j4d
