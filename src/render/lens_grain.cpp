#include "render/lens_grain.h"

#include <algorithm>
#include <cmath>

#include "render/tiles.h"

namespace j4d {

void shrinkLensGrain(Image& img, const std::vector<float>& coc, const std::vector<float>& spread, const uint8_t* refine,
                     const uint8_t* blurMarks, int threads, const std::atomic<bool>* cancel) {
    const int w = img.width, h = img.height;
    // The pulled values first, then written back: every pixel's neighbours are their samples'
    // means whichever tile runs first. Kept per calling thread; only the pulled pixels' entries
    // are touched.
    static thread_local std::vector<float> kept;
    kept.resize(img.rgba.size());
    std::vector<float>& pulled = kept;
    forTiles(w, h, threads, cancel, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const size_t i = img.index(x, y);
                const float* own = &img.rgba[i * 4];
                float* out = &pulled[i * 4];
                if (!refine[i] || !blurMarks[i]) continue;  // no lens samples
                std::copy_n(own, 4, out);
                if (!(coc[i] >= GRAIN_MIN_COC)) continue;
                double mean[4] = {0, 0, 0, 0}, weight = 0;
                for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1); ++v)
                    for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1); ++u) {
                        const size_t j = img.index(u, v);
                        if ((u == x && v == y) || !(coc[j] >= GRAIN_MIN_COC)) continue;
                        const double wt =
                            double(2 - std::abs(u - x)) * double(2 - std::abs(v - y));  // 2 beside, 1 across
                        for (int c = 0; c < 4; ++c) mean[c] += wt * img.rgba[j * 4 + c];
                        weight += wt;
                    }
                if (!(weight > 0)) continue;
                double d2 = 0;
                for (int c = 0; c < 4; ++c) mean[c] /= weight;
                for (int c = 0; c < 3; ++c) d2 += (mean[c] - own[c]) * (mean[c] - own[c]);
                const double pull = GRAIN_PULL * (d2 > 0 ? std::min(1.0, double(spread[i]) / d2) : 1.0);
                for (int c = 0; c < 4; ++c) out[c] = float(own[c] + pull * (mean[c] - own[c]));
            }
    });
    forTiles(w, h, threads, cancel, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const size_t i = img.index(x, y);
                if (refine[i] && blurMarks[i]) std::copy_n(&pulled[i * 4], 4, &img.rgba[i * 4]);
            }
    });
}

}  // namespace j4d
