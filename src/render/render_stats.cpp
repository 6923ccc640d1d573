#include "render/render_stats.h"

#include <fmt/format.h>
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

std::string statsJson(const RenderStats& s, const Scene& scene) {
    return fmt::format(
        "{{\n  \"width\": {},\n  \"height\": {},\n  \"rays\": {},\n  \"hits\": {},\n  \"iterations\": {},\n"
        "  \"march_iterations\": {},\n  \"iterations_per_pixel\": {:.3f},\n  \"seconds\": {:.6f},\n"
        "  \"march_seconds\": {:.6f},\n  \"samples\": {},\n  \"refined_fraction\": {:.6f},\n"
        "  \"samples_per_pixel\": {:.3f},\n  \"secondary_rays\": {},\n"
        "  \"method\": \"{}\",\n  \"algebra\": \"{}\",\n  \"z_resolution\": {},\n  \"threads\": {}\n}}\n",
        s.width, s.height, s.rays, s.hits, s.iterations, s.marchIterations,
        s.rays ? double(s.iterations) / double(s.rays) : 0.0, s.seconds, s.marchSeconds, s.samples,
        s.rays ? double(s.refined) / double(s.rays) : 0.0, s.rays ? double(s.samples) / double(s.rays) : 0.0,
        s.secondary, toString(scene.march.method), toString(scene.fractal.algebra), scene.march.zResolution, s.threads);
}

}  // namespace j4d
