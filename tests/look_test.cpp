// The look: antialiasing (image.samples / adaptive / filter), gradient normals, compositing
// passes and dithered 8-bit output, measured against supersampled references.

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>

#include "render/camera.h"
#include "render/renderer.h"
#include "render/sampling.h"
#include "timeline/scene_doc.h"

using namespace j4d;

namespace {

Scene sceneFrom(const std::string& yaml) {
    return loadSceneText(yaml, "test").scene;
}

double srgb(double v) {
    v = std::clamp(v, 0.0, 1.0);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

/// Box-downsamples linear RGB by k in each direction.
std::vector<double> downsample(const Image& img, int k) {
    int w = img.width / k, h = img.height / k;
    std::vector<double> out(size_t(w) * h * 3, 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                double sum = 0;
                for (int j = 0; j < k; ++j)
                    for (int i = 0; i < k; ++i) sum += img.pixel(x * k + i, y * k + j)[c];
                out[(size_t(y) * w + x) * 3 + c] = sum / (k * k);
            }
    return out;
}

/// PSNR in dB of img against a linear reference, both encoded as sRGB in [0, 1].
double psnr(const Image& img, const std::vector<double>& ref) {
    double se = 0;
    size_t n = size_t(img.width) * img.height;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            double d = srgb(img.rgba[i * 4 + c]) - srgb(ref[i * 3 + c]);
            se += d * d;
        }
    return 10 * std::log10(double(n * 3) / se);
}

Scene defaultScene(int w, int h) {
    Scene s = sceneFrom("fractal: {mu: [-0.2, 0.8, 0, 0]}\n");
    s.image.width = w;
    s.image.height = h;
    return s;
}

}  // namespace

TEST_CASE("antialiasing: the full-size PSNR and iteration table (measurement)", "[.measure]") {
    // The figure: 640x360 against a 2560x1440 1-spp render box-downsampled 4x.
    Scene big = defaultScene(2560, 1440);
    big.image.samples = 1;
    Image ref = render(big);
    std::vector<double> r = downsample(ref, 4);
    Scene s = defaultScene(640, 360);
    s.image.samples = 1;
    RenderStats one;
    render(s, {}, &one);
    for (Filter f : {Filter::Box, Filter::Gaussian})
        for (int n : {1, 4, 16}) {
            s.image.samples = n;
            s.image.filter = f;
            RenderStats st;
            Image img = render(s, {}, &st);
            WARN(fmt::format("{} spp {}: PSNR {:.2f} dB, iterations {} ({:.2f}x), samples {}, refined {:.2f}%", n,
                             toString(f), psnr(img, r), st.iterations, double(st.iterations) / one.iterations,
                             st.samples, 100.0 * st.refined / st.rays));
        }
}
