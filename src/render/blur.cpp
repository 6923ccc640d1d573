#include "render/blur.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/sampling.h"
#include "scene/params.h"

namespace j4d {

namespace {

/// 8x8 blocks: the unit of the marks' dilation (a block's largest motion or circle of confusion).
constexpr int BLOCK = 8;

bool sameBits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Marks every pixel of block (bx, by) grown by r pixels at least `level`.
void growBlock(std::vector<uint8_t>& marks, int w, int h, int bx, int by, double r, Refine level) {
    const int g = int(std::ceil(r));
    const int x0 = std::max(0, bx * BLOCK - g), x1 = std::min(w, (bx + 1) * BLOCK + g);
    const int y0 = std::max(0, by * BLOCK - g), y1 = std::min(h, (by + 1) * BLOCK + g);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            uint8_t& m = marks[size_t(y) * size_t(w) + size_t(x)];
            m = std::max(m, uint8_t(level));
        }
}

}  // namespace

bool sameScene(const Scene& a, const Scene& b) {
    for (const ParamInfo& p : sceneParams()) {
        if (p.kind == ParamKind::Enum) {
            if (getEnum(a, p) != getEnum(b, p)) return false;
            continue;
        }
        if (isAuto(a, p) != isAuto(b, p)) return false;
        if (isAuto(a, p)) continue;
        const ParamTarget t{&p, -1, p.path};
        const std::vector<double> x = getNumeric(a, t), y = getNumeric(b, t);
        if (std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0) return false;
    }
    return true;
}

double focusDistance(const Scene& scene, const Camera& cam, const Image& centre) {
    const CameraParams& c = scene.camera;
    if (c.focusPixel.x >= 0 && c.focusPixel.y >= 0) {
        const int x = int(c.focusPixel.x), y = int(c.focusPixel.y);
        if (x < centre.width && y < centre.height) {
            const float t = centre.depth[centre.index(x, y)];
            if (std::isfinite(t)) return double(t) * glm::dot(cam.ray(x, y), cam.forward);
        }
    }
    if (c.focusDistance) return *c.focusDistance;
    return glm::length(c.target - c.position);
}

BlurFrame makeBlurFrame(const Scene& scene, const Camera& cam, const SceneAt& sceneAt, const Image& centre) {
    BlurFrame b;
    const CameraParams& c = scene.camera;
    if (scene.image.samples < 2) return b;  // one sample a pixel: its centre, never blurred
    std::vector<Scene> scenes;
    const bool shutter = c.shutter > 0 && sceneAt;
    b.slots = blurSlots(c, shutter, true);
    scenes.reserve(b.slots.size());
    bool moves = false, lens = c.aperture > 0;
    for (const BlurSlot& s : b.slots) {
        scenes.push_back(shutter ? sceneAt(s.time) : scene);
        if (shutter && !moves) moves = !sameScene(scenes.back(), scene);
        lens = lens || scenes.back().camera.aperture > 0;
    }
    b.motion = moves, b.lens = lens;
    if (!b.active()) {
        b.slots.clear();
        return b;
    }
    if (!b.motion)
        for (BlurSlot& s : b.slots) s.time = 0;
    b.focus = focusDistance(scene, cam, centre);
    const bool pixelFocus = c.focusPixel.x >= 0 && c.focusPixel.y >= 0;
    const double nearest = nearestDepth(centre.depth);  // the slots shade the frame's set (fractal.detail)
    for (size_t k = 0; k < b.slots.size(); ++k) {
        auto v = std::make_unique<BlurView>();
        v->scene = b.motion ? std::move(scenes[k]) : scene;
        v->cam = makeCamera(v->scene.camera, scene.image.width, scene.image.height);
        const CameraParams& vc = v->scene.camera;
        if (b.lens && vc.aperture > 0) {
            const Vec2 l = vc.aperture * b.slots[k].lens;
            // The slot's own focus (keys may pull it over the shutter); a focus pixel's is the frame's.
            const Image none;
            const double f = pixelFocus ? b.focus : focusDistance(v->scene, v->cam, none);
            v->cam.eye += l.x * v->cam.right + l.y * v->cam.up;
            v->shift = l / f;
        }
        v->setup = makeMarchSetup(v->scene);
        v->ctx = std::make_unique<ShadingContext>(v->scene, v->cam, nearest);
        b.views.push_back(std::move(v));
    }
    return b;
}

bool projectPoint(const Camera& c, const Vec4& p, double& px, double& py) {
    const Vec4 d = p - c.eye;
    const double z = glm::dot(d, c.forward);
    if (!(z > 0)) return false;
    const double sx = glm::dot(d, c.right) / z, sy = glm::dot(d, c.up) / z;
    px = (sx / c.aspectTan + 1.0) / c.xScale - 0.5;
    py = (1.0 - sy / c.tanHalfFov) / c.yScale - 0.5;
    return true;
}

void markBlur(const BlurFrame& blur, const Camera& cam, const Image& centre, const Image* d0, const Camera& first,
              const Image* d1, const Camera& last, const std::vector<uint8_t>& spatial, std::vector<uint8_t>& marks) {
    const int w = cam.width, h = cam.height;
    marks.assign(size_t(w) * h, uint8_t(Refine::None));
    const int bw = (w + BLOCK - 1) / BLOCK, bh = (h + BLOCK - 1) / BLOCK;
    std::vector<double> reach(size_t(bw) * bh, 0.0);  // per block: motion or circle, pixels
    std::vector<uint8_t> edgy(size_t(bw) * bh, 0);    // per block: holds an edge
    auto hit = [](const Image& im, size_t i) { return std::isfinite(im.depth[i]); };
    if (blur.motion && d0 && d1) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const size_t i = centre.index(x, y);
                bool edge = false;
                for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1) && !edge; ++v)
                    for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1) && !edge; ++u) {
                        const size_t j = centre.index(u, v);
                        edge = hit(*d0, j) != hit(centre, j) || hit(*d1, j) != hit(centre, j);
                    }
                const bool moved = !sameBits(d0->depth[i], centre.depth[i]) || !sameBits(d1->depth[i], centre.depth[i]);
                uint8_t& m = marks[i];
                if (edge)
                    m = uint8_t(Refine::Edge);
                else if (moved)
                    m = uint8_t(Refine::Detail);
                const size_t b = size_t(y / BLOCK) * size_t(bw) + size_t(x / BLOCK);
                if (edge) edgy[b] = 1;
                if (hit(centre, i)) {
                    // How far the centre's hit point moves on screen over the shutter.
                    const Vec4 p = cam.eye + double(centre.depth[i]) * cam.ray(x, y);
                    double ax, ay, bx, by;
                    if (projectPoint(first, p, ax, ay) && projectPoint(last, p, bx, by))
                        reach[b] = std::max({reach[b], std::hypot(ax - x, ay - y), std::hypot(bx - x, by - y)});
                }
            }
        for (int by = 0; by < bh; ++by)
            for (int bx = 0; bx < bw; ++bx) {
                const size_t b = size_t(by) * size_t(bw) + size_t(bx);
                // A part seen at both ends of half the shutter (reach) passed at most reach / 2
                // from one of them in between.
                if (edgy[b] && reach[b] > 1) growBlock(marks, w, h, bx, by, reach[b] / 2 + 1, Refine::Edge);
            }
    }
    if (blur.lens) {
        std::fill(reach.begin(), reach.end(), 0.0);
        std::fill(edgy.begin(), edgy.end(), 0);
        const double far = cocPixels(1, blur.focus, INFINITY, cam.tanHalfFov, h);  // per unit aperture
        double aperture = 0;
        for (const auto& v : blur.views) aperture = std::max(aperture, v->scene.camera.aperture);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const size_t i = centre.index(x, y);
                const double z =
                    hit(centre, i) ? double(centre.depth[i]) * glm::dot(cam.ray(x, y), cam.forward) : INFINITY;
                const double coc =
                    std::isfinite(z) ? cocPixels(aperture, blur.focus, z, cam.tanHalfFov, h) : aperture * far;
                const size_t b = size_t(y / BLOCK) * size_t(bw) + size_t(x / BLOCK);
                reach[b] = std::max(reach[b], coc);
                if (Refine(spatial[i]) == Refine::Edge) edgy[b] = 1;  // a silhouette (hit/miss)
                // A miss's own lens rays see the background, which depends on the direction alone
                // and varies slowly: only the growth around edges below brings it samples.
                if (coc >= 0.5 && std::isfinite(z)) marks[i] = std::max(marks[i], uint8_t(Refine::Detail));
            }
        for (int by = 0; by < bh; ++by)
            for (int bx = 0; bx < bw; ++bx) {
                const size_t b = size_t(by) * size_t(bw) + size_t(bx);
                if (edgy[b] && reach[b] >= 0.5) growBlock(marks, w, h, bx, by, reach[b] + 1, Refine::Edge);
            }
    }
}

}  // namespace j4d
