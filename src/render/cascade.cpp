#include "render/cascade.h"

#include <cmath>

#include "render/sampling.h"

namespace j4d {

RefineCounts refineCascade(const Scene& scene, const Camera& cam, const ShadingContext& ctx, Image& img,
                           const ByteBuffer& refine, const uint8_t* skip, std::vector<MovedPixel> moved, bool passes,
                           const RenderOptions& opt, uint64_t& cascaded) {
    RefineCounts total;
    cascaded = 0;
    if (moved.empty()) return total;
    const size_t n = size_t(cam.width) * cam.height;
    // This round's marks and the pixels the cascade refined: all 0 between frames (each frame
    // clears what it set, also when it is cancelled), so a frame costs no pass over them.
    thread_local ByteBuffer marks, done;
    if (marks.size() != n) marks.assign(n, 0), done.assign(n, 0);
    std::vector<uint32_t> marked, all;
    struct Clear {
        ByteBuffer &marks, &done;
        const std::vector<uint32_t>& all;
        ~Clear() {
            for (uint32_t q : all) marks[q] = 0, done[q] = 0;
        }
    } clear{marks, done, all};
    for (int round = 0; round < CASCADE_ROUNDS && !moved.empty(); ++round) {
        marked.clear();
        for (const MovedPixel& m : moved) {
            const int x = int(m.index % uint32_t(cam.width)), y = int(m.index / uint32_t(cam.width));
            const double len = std::hypot(double(m.dx), double(m.dy));
            // Samples that moved to one side of the pixel (a step, not a thin line through it):
            // its neighbours behind them lie in the even stretch it borders.
            const bool oneSided = len > CASCADE_ONE_SIDED;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int qx = x + dx, qy = y + dy;
                    if ((!dx && !dy) || qx < 0 || qy < 0 || qx >= cam.width || qy >= cam.height) continue;
                    const size_t q = img.index(qx, qy);
                    if (marks[q] || done[q] || refine[q] || (skip && skip[q]) || !std::isfinite(img.depth[q])) continue;
                    if (oneSided && dx * m.dx + dy * m.dy < 0) continue;
                    marks[q] = uint8_t(Refine::Edge);
                    marked.push_back(uint32_t(q));
                }
        }
        if (marked.empty()) break;
        all.insert(all.end(), marked.begin(), marked.end());
        cascaded += marked.size();
        moved.clear();
        const RefineCounts r =
            marked.size() <= CASCADE_FEW
                ? refineFew(scene, cam, ctx, img, marks, marked, passes, &moved, CASCADE_CONTRAST, opt.cancel)
                : refinePixels(scene, cam, ctx, img, marks, passes, nullptr, nullptr, opt, nullptr, &moved,
                               CASCADE_CONTRAST);
        total += r;
        for (uint32_t q : marked) marks[q] = 0, done[q] = 1;  // (Clear resets both)
    }
    return total;
}

}  // namespace j4d
