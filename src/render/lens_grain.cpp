#include "render/lens_grain.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/pixel_passes.h"
#include "render/tiles.h"

namespace j4d {

namespace {

/// Whether the 8 marks from m on are all 0 (no refinement, so no lens samples), in one load.
inline bool noneMarked(const uint8_t* m) {
    uint64_t word;
    std::memcpy(&word, m, sizeof word);
    return word == 0;
}

}  // namespace

void shrinkLensGrain(Image& img, const FloatBuffer& coc, const std::vector<float>& spread, const uint8_t* refine,
                     const uint8_t* blurMarks, int threads, const std::atomic<bool>* cancel) {
    const int w = img.width, h = img.height;
    // The shading passes, when the image has them, are pulled alike, so that they still add up to
    // the beauty (docs/rendering.md, "Compositing passes").
    const size_t passN = size_t(shadePassCount(img));
    const bool passes = passN > 0;
    // The pulled values first, then written back: every pixel's neighbours are their samples'
    // means whichever tile runs first. Kept per calling thread; only the pulled pixels' entries
    // are touched (FloatBuffers: a first resize leaves them unwritten, not zeroed).
    static thread_local FloatBuffer kept, keptPasses;
    kept.resize(img.rgba.size());
    if (passes) keptPasses.resize(size_t(w) * size_t(h) * passN);
    // The tiles run on other threads: they must reach these through references, not by their
    // names (which would be each worker's own, empty, thread_local).
    FloatBuffer& pulled = kept;
    FloatBuffer& pulledPasses = keptPasses;
    forTiles(w, h, threads, cancel, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const size_t i = img.index(x, y);
                if (x + 8 <= x1 && noneMarked(refine + i)) {  // most pixels take no samples
                    x += 7;
                    continue;
                }
                if (!refine[i] || !blurMarks[i]) continue;  // no lens samples
                const float* own = &img.rgba[i * 4];
                float* out = &pulled[i * 4];
                std::copy_n(own, 4, out);
                if (passes) std::copy_n(shadePassesOf(img, i), passN, &pulledPasses[i * passN]);
                if (!(coc[i] >= GRAIN_MIN_COC)) continue;
                // The 8 neighbours row by row (tent weights: 2 beside, 1 across), those inside
                // the image with a circle as wide.
                constexpr int DU[8] = {-1, 0, 1, -1, 1, -1, 0, 1}, DV[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
                constexpr double WEIGHT[8] = {1, 2, 1, 2, 2, 1, 2, 1};
                const bool inside = x > 0 && y > 0 && x + 1 < w && y + 1 < h;
                size_t near[8];
                double nearWeight[8], mean[4] = {0, 0, 0, 0}, weight = 0;
                int count = 0;
                for (int k = 0; k < 8; ++k) {
                    const int u = x + DU[k], v = y + DV[k];
                    if (!inside && (u < 0 || v < 0 || u >= w || v >= h)) continue;
                    const size_t j = img.index(u, v);
                    if (!(coc[j] >= GRAIN_MIN_COC)) continue;
                    const float* n = &img.rgba[j * 4];
                    for (int c = 0; c < 4; ++c) mean[c] += WEIGHT[k] * n[c];
                    weight += WEIGHT[k];
                    near[count] = j, nearWeight[count++] = WEIGHT[k];
                }
                if (!(weight > 0)) continue;
                double d2 = 0;
                for (int c = 0; c < 4; ++c) mean[c] /= weight;
                for (int c = 0; c < 3; ++c) d2 += (mean[c] - own[c]) * (mean[c] - own[c]);
                const double pull = GRAIN_PULL * (d2 > 0 ? std::min(1.0, double(spread[i]) / d2) : 1.0);
                for (int c = 0; c < 4; ++c) out[c] = float(own[c] + pull * (mean[c] - own[c]));
                if (passes) {
                    const float* ownPasses = shadePassesOf(img, i);
                    float* outPasses = &pulledPasses[i * passN];
                    for (size_t c = 0; c < passN; ++c) {
                        double m = 0;
                        for (int k = 0; k < count; ++k) m += nearWeight[k] * shadePassesOf(img, near[k])[c];
                        outPasses[c] = float(ownPasses[c] + pull * (m / weight - ownPasses[c]));
                    }
                }
            }
    });
    // The write-back in the calling thread: a pass's arena costs more than these copies.
    const size_t n = size_t(w) * size_t(h);
    for (size_t i = 0; i < n; ++i) {
        if (i + 8 <= n && noneMarked(refine + i)) {
            i += 7;
            continue;
        }
        if (!refine[i] || !blurMarks[i]) continue;
        std::copy_n(&pulled[i * 4], 4, &img.rgba[i * 4]);
        if (passes) std::copy_n(&pulledPasses[i * passN], passN, shadePassesOf(img, i));
    }
}

}  // namespace j4d
