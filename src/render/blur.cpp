#include "render/blur.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "math/round.h"
#include "render/pixel_passes.h"
#include "render/sampling.h"
#include "render/shading.h"
#include "render/tiles.h"
#include "scene/params.h"

namespace j4d {

namespace {

/// 8x8 blocks: the unit of the marks' dilation (a block's largest motion or circle of confusion).
constexpr int BLOCK = 8;

/// |(x, y)|: screen motions of a few pixels, where std::hypot's care for overflow costs 1% of a
/// blurred frame.
double length(double x, double y) {
    return std::sqrt(x * x + y * y);
}

bool sameBits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Raises mark m to v (a level with or without BLUR_GUARD): a higher level wins, and at the
/// same level a mark without the guard flag (it needs all its samples) wins over one with it.
inline void raise(uint8_t& m, uint8_t v) {
    const uint8_t a = blurLevel(m), b = blurLevel(v);
    if (a < b || (a == b && !(v & BLUR_GUARD))) m = v;
}

/// Marks every pixel within r pixels of a pixel of row cy's run [cx0, cx1] (the union of their
/// discs) at least `level`.
void growRun(std::vector<uint8_t>& marks, int w, int h, int cx0, int cx1, int cy, double r, uint8_t level) {
    const int g = int(r);
    for (int y = std::max(0, cy - g); y <= std::min(h - 1, cy + g); ++y) {
        const int dy = y - cy, half = int(std::sqrt(r * r - double(dy * dy)));
        uint8_t* row = marks.data() + size_t(y) * size_t(w);
        for (int x = std::max(0, cx0 - half); x <= std::min(w - 1, cx1 + half); ++x) raise(row[x], level);
    }
}

/// The growth around edges: every pixel within grow(reach of its block) of an edge pixel (edge[i]
/// set) becomes an edge, marked `level` (none where grow gives 0 or less). Discs around the edge pixels
/// themselves: a whole 8x8 block grown by its reach marked up to twice as many, away from them.
/// Beyond a block's size of growth the discs' union is about that square, which costs less to
/// paint once than the discs one by one (a wide lens: circles of tens of pixels).
template <class Grow>
void growEdges(std::vector<uint8_t>& marks, const std::vector<uint8_t>& edge, const std::vector<double>& reach, int w,
               int h, Grow grow, uint8_t level = uint8_t(Refine::Edge)) {
    const int bw = (w + BLOCK - 1) / BLOCK, bh = (h + BLOCK - 1) / BLOCK;
    for (int by = 0; by < bh; ++by)
        for (int bx = 0; bx < bw; ++bx) {
            const double r = std::min(grow(reach[size_t(by) * size_t(bw) + size_t(bx)]), double(w + h));
            if (!(r > 0)) continue;
            const int x0 = bx * BLOCK, y0 = by * BLOCK, x1 = std::min(w, x0 + BLOCK), y1 = std::min(h, y0 + BLOCK);
            bool any = false;
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    if (!edge[size_t(y) * size_t(w) + size_t(x)]) continue;
                    any = true;
                    int end = x;  // a run of edge pixels in the row: one span a row for all their discs
                    while (end + 1 < x1 && edge[size_t(y) * size_t(w) + size_t(end + 1)]) ++end;
                    if (r <= BLOCK) growRun(marks, w, h, x, end, y, r, level);
                    x = end;
                }
            if (!any || r <= BLOCK) continue;
            const int g = int(std::ceil(r));
            for (int y = std::max(0, y0 - g); y < std::min(h, y1 + g); ++y)
                for (int x = std::max(0, x0 - g); x < std::min(w, x1 + g); ++x) {
                    raise(marks[size_t(y) * size_t(w) + size_t(x)], level);
                }
        }
}

/// A pixel's depth footprint (render/sampling.h's jump) times `pixels` of motion or blur: how
/// far its depth may move while it stays on its surface.
double surfaceJump(const Camera& cam, double t, double pixels) {
    return BLUR_DEPTH_FOOTPRINTS * t * 2.0 * cam.tanHalfFov / cam.height * std::max(1.0, pixels);
}

/// Whether the centre image at (x, y) + each of the N offsets is on pixel (x, y)'s surface (its
/// depth within `jump`; misses fail) and within `contrast` of it in every gamma-2 channel, read at
/// the nearest pixel. With `mean`, adds weights[k] times the colour at offset k to it: the
/// nearest pixel's, or with `bilinear` the 4 pixels' around the offset where all are on the
/// surface; and into mean[3 ..) the first `passes` shading passes alike (shadePassesOf).
/// N is the caller's count (evenPath's 4, evenDisc's 8): the colour test's lanes are the offsets'.
template <int N>
bool evenAt(const Image& centre, int x, int y, const std::pair<double, double>* offsets, double jump, double contrast,
            const double* weights = nullptr, float* mean = nullptr, bool bilinear = false, int passes = 0) {
    constexpr int n = N;
    const int w = centre.width, h = centre.height;
    const float* depth = centre.depth.data();
    const double t = depth[centre.index(x, y)];
    const float* own = centre.pixel(x, y);
    auto near = [&](size_t i) { return std::abs(depth[i] - t) <= jump; };      // NaN-safe
    const float ownEnc[3] = {gamma2(own[0]), gamma2(own[1]), gamma2(own[2])};  // once, not once an offset
    int us[N], vs[N];  // the offsets' nearest pixels, for the mean's fallback
    // The test's conditions for all offsets at once (one branch for the bounds, one for the rest):
    // a conjunction of comparisons without side effects gives the same answer in any order.
    bool inside = true;
    for (int k = 0; k < n; ++k) {
        const int u = int(roundToLong(x + offsets[k].first)), v = int(roundToLong(y + offsets[k].second));
        inside &= (u >= 0) & (v >= 0) & (u < w) & (v < h);
        us[k] = u, vs[k] = v;
    }
    if (!inside) return false;
    bool even = true;
    float enc[3][N];  // channel-major: the square roots in whole vectors
    for (int k = 0; k < n; ++k) {
        const size_t i = centre.index(us[k], vs[k]);
        even &= near(i);
        const float* c = centre.pixel(us[k], vs[k]);
        for (int ch = 0; ch < 3; ++ch) enc[ch][k] = c[ch];
    }
    for (int ch = 0; ch < 3; ++ch)
        for (int k = 0; k < N; ++k) even &= !(std::abs(gamma2(enc[ch][k]) - ownEnc[ch]) > float(contrast));
    if (!even) return false;
    // The mean only once all are even: a pixel that fails reads no more than its test.
    if (!mean) return true;
    auto passesAt = [&](int u, int v) { return shadePassesOf(centre, centre.index(u, v)); };
    float sum[3] = {mean[0], mean[1], mean[2]};  // in registers: mean might alias the image's floats
    for (int k = 0; k < n; ++k) {
        const double fx = x + offsets[k].first, fy = y + offsets[k].second;
        // Their nearest pixels are in the image (above), so a truncation corrected below finds the floor.
        const int tx = int(fx), ty = int(fy);
        const int u0 = tx - int(fx < tx), v0 = ty - int(fy < ty);
        // All 4 pixels around the offset on the surface: the bounds first, then the depths at once.
        const size_t i00 = centre.index(std::max(u0, 0), std::max(v0, 0));
        const bool around = bilinear && u0 >= 0 && v0 >= 0 && u0 + 1 < w && v0 + 1 < h;
        if (around && (near(i00) & near(i00 + 1) & near(i00 + size_t(w)) & near(i00 + size_t(w) + 1))) {
            const double ax = fx - u0, ay = fy - v0;
            const float *c00 = centre.pixel(u0, v0), *c10 = centre.pixel(u0 + 1, v0);
            const float *c01 = centre.pixel(u0, v0 + 1), *c11 = centre.pixel(u0 + 1, v0 + 1);
            // All 4 channels, alpha's dropped: whole vectors for the compiler, the same RGB bits.
            double lerp[4];
            for (int ch = 0; ch < 4; ++ch)
                lerp[ch] = weights[k] *
                           ((1 - ay) * ((1 - ax) * c00[ch] + ax * c10[ch]) + ay * ((1 - ax) * c01[ch] + ax * c11[ch]));
            for (int ch = 0; ch < 3; ++ch) sum[ch] += float(lerp[ch]);
            if (passes > 0) {
                const float *p00 = passesAt(u0, v0), *p10 = passesAt(u0 + 1, v0);
                const float *p01 = passesAt(u0, v0 + 1), *p11 = passesAt(u0 + 1, v0 + 1);
                for (int ch = 0; ch < passes; ++ch)
                    mean[3 + ch] += float(weights[k] * ((1 - ay) * ((1 - ax) * p00[ch] + ax * p10[ch]) +
                                                        ay * ((1 - ax) * p01[ch] + ax * p11[ch])));
            }
        } else {
            const int u = us[k], v = vs[k];
            const float* c = centre.pixel(u, v);
            for (int ch = 0; ch < 3; ++ch) sum[ch] += float(weights[k] * c[ch]);
            if (passes > 0) {
                const float* p = passesAt(u, v);
                for (int ch = 0; ch < passes; ++ch) mean[3 + ch] += float(weights[k] * p[ch]);
            }
        }
    }
    std::copy_n(sum, 3, mean);
    return true;
}

/// What the centre image says of a pixel's path over the shutter (evenPath).
enum class Path {
    Even,     // on its surface, over an even image: it takes that image's mean
    Uneven,   // on its surface at both ends, over an uneven image (a shading edge, a fold crossing it)
    Stepped,  // its own depth at an end steps off its surface (by less than a slide)
};

/// Whether, the camera alone moving, pixel (x, y) sees over the shutter what the centre image
/// shows along its path: at time t it sees about what the centre shows at (x, y) - m(t), where
/// m is its hit point's screen motion ((ax, ay) at the first slot, (bx, by) at the last). That
/// holds on one surface: the pixel's depths at the first and the last slot (d0, d1) and the
/// centre's along the path stay within surfaceJump of its own (another surface sliding over
/// it, as at a fold's rim, shows as a jump). When the centre image there (both ends and
/// half-way) is also even (evenAt, within BLUR_PATH_CONTRAST), its blurred value is the mean of
/// the centre image along the path, written to mean[0 .. 3) (linear RGB), and its first `passes`
/// shading passes to mean[3 ..).
Path evenPath(const Image& centre, const Image& d0, const Image& d1, const Camera& cam, int x, int y, double ax,
              double ay, double bx, double by, float* mean, int passes) {
    const size_t i = centre.index(x, y);
    const double t = centre.depth[i];
    const double jump = surfaceJump(cam, t, std::max(length(ax, ay), length(bx, by)));
    if (!(std::abs(d0.depth[i] - t) <= jump && std::abs(d1.depth[i] - t) <= jump)) return Path::Stepped;  // NaN-safe
    // Both ends, both halves and the pixel itself: five instants equally spaced over the
    // shutter (the motion is about linear in it), weighed as the trapezoid rule does.
    const std::pair<double, double> path[4] = {{-ax, -ay}, {-bx, -by}, {-0.5 * ax, -0.5 * ay}, {-0.5 * bx, -0.5 * by}};
    const double weights[4] = {0.125, 0.125, 0.25, 0.25};
    const float* own = centre.pixel(x, y);
    for (int ch = 0; ch < 3; ++ch) mean[ch] = 0.25f * own[ch];
    for (int ch = 0; ch < passes; ++ch) mean[3 + ch] = 0.25f * shadePassesOf(centre, i)[ch];
    return evenAt<4>(centre, x, y, path, jump, BLUR_PATH_CONTRAST, weights, mean, false, passes) ? Path::Even
                                                                                                 : Path::Uneven;
}

/// Whether pixel (x, y), a hit blurred by the lens over a circle of `coc` pixels, sees about
/// the centre image over that circle: its lens rays meet its surface within it, so where the
/// centre image there (a ring of 8 points at 3/4 of its radius) is on its surface and even
/// (evenAt), their mean is that image's mean over the disc, written to mean[0 .. 3) (linear RGB;
/// its first `passes` shading passes to mean[3 ..)):
/// a ninth each to the pixel itself and the ring's points, read bilinearly (a disc's mean, exact
/// for a quadratic image: 8/9 (3/4)^2 = 1/2, with little weight on a thin crease through the pixel).
/// Under 4/3 px the ring's nearest pixels lie in the 3x3 whose colours the antialiasing's marks
/// already held within REFINE_CONTRAST (< BLUR_DISC_CONTRAST) of the pixel's: there the test adds
/// only its depth check to a pixel those marks left unrefined (under 2/3 px the ring rounds to the
/// pixel itself).
bool evenDisc(const Image& centre, const Camera& cam, int x, int y, double coc, float* mean, int passes) {
    const double r = 0.75 * coc, d = r * std::sqrt(0.5);
    const std::pair<double, double> ring[8] = {{r, 0}, {-r, 0}, {0, r}, {0, -r}, {d, d}, {-d, d}, {d, -d}, {-d, -d}};
    const double weights[8] = {1.0 / 9, 1.0 / 9, 1.0 / 9, 1.0 / 9, 1.0 / 9, 1.0 / 9, 1.0 / 9, 1.0 / 9};
    const float* own = centre.pixel(x, y);
    for (int ch = 0; ch < 3; ++ch) mean[ch] = float(1.0 / 9) * own[ch];
    for (int ch = 0; ch < passes; ++ch) mean[3 + ch] = float(1.0 / 9) * shadePassesOf(centre, centre.index(x, y))[ch];
    return evenAt<8>(centre, x, y, ring, surfaceJump(cam, centre.depth[centre.index(x, y)], coc), BLUR_DISC_CONTRAST,
                     weights, mean, true, passes);
}

}  // namespace

bool sameScene(const Scene& a, const Scene& b, bool butCamera) {
    for (const ParamInfo& p : sceneParams()) {
        if (butCamera && p.path.compare(0, 7, "camera.") == 0) continue;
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
    if (moves) {
        b.cameraOnly = true;
        for (size_t k = 0; k < scenes.size() && b.cameraOnly; ++k) b.cameraOnly = sameScene(scenes[k], scene, true);
    }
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
        // The even-path marks need a rigid motion in the frame's 3-space: a turn through w or a
        // move along it changes the slice seen, the set morphing as under a mu track.
        if (b.cameraOnly && !(std::abs(glm::dot(v->cam.limbo, cam.limbo)) > 1 - 1e-12 &&
                              std::abs(glm::dot(v->cam.eye - cam.eye, cam.limbo)) < 1e-12))
            b.cameraOnly = false;
        v->setup = makeMarchSetup(v->scene);
        v->ctx = std::make_unique<ShadingContext>(v->scene, v->cam, nearest);
        b.views.push_back(std::move(v));
    }
    return b;
}

int gatheredPasses(const Image& centre) {
    static_assert(MAX_GATHERED_PASSES >= 9, "diffuse.RGB, specular.RGB, shadow, ao, fog");
    if (shadePassChannels().size() > size_t(MAX_GATHERED_PASSES))
        throw std::logic_error("more shading passes than a gathered mean holds");
    return shadePassCount(centre);
}

void markBlur(const BlurFrame& blur, const Camera& cam, const Image& centre, const Image* d0, const Camera& first,
              const Image* d1, const Camera& last, const ByteBuffer& spatial, std::vector<uint8_t>& marks,
              FloatBuffer& gathered, int threads, const std::atomic<bool>* cancel, FloatBuffer* circles) {
    const int w = cam.width, h = cam.height;
    // The motion's marks and both passes' edges write every pixel: no clearing before them.
    const bool moving = blur.motion && d0 && d1;
    if (moving)
        marks.resize(size_t(w) * h);
    else
        marks.assign(size_t(w) * h, uint8_t(Refine::None));
    const int passes = gatheredPasses(centre), stride = 3 + passes;
    gathered.resize(size_t(w) * h * size_t(stride));
    const int bw = (w + BLOCK - 1) / BLOCK, bh = (h + BLOCK - 1) / BLOCK;
    // Per frame buffers kept per calling thread (frame loops mark one frame after another): fresh
    // ones each frame cost their pages' first touch. The tiles run on other threads, so they see
    // them through these references, not by their names.
    static thread_local std::vector<double> keptReach;
    static thread_local std::vector<uint8_t> keptEdges, keptFlips;
    std::vector<double>& reach = keptReach;    // per block: motion or circle, pixels
    std::vector<uint8_t>& edges = keptEdges;   // per pixel: an edge the growth starts from
    reach.assign(size_t(bw) * bh, 0.0);
    edges.resize(size_t(w) * h);
    auto hit = [](const Image& im, size_t i) { return std::isfinite(im.depth[i]); };
    // The per-pixel marks in tiles of whole 8x8 blocks (each block's reach has one writer); the
    // growth after, which crosses tiles, in turn.
    constexpr int MARK_TILE = 64;
    static_assert(MARK_TILE % BLOCK == 0, "a tile holds whole blocks");
    if (moving) {
        // Per pixel, whether it changes between hit and miss over the three passes: the 3x3 test
        // then reads bytes.
        std::vector<uint8_t>& flips = keptFlips;
        flips.resize(size_t(w) * h);  // every pixel written below
        forTiles(w, h, threads, cancel, [&](int tx0, int ty0, int tx1, int ty1) {
            for (int y = ty0; y < ty1; ++y)
                for (int x = tx0; x < tx1; ++x) {
                    const size_t j = centre.index(x, y);
                    flips[j] = hit(*d0, j) != hit(centre, j) || hit(*d1, j) != hit(centre, j);
                }
        }, MARK_TILE);
        forTiles(w, h, threads, cancel, [&](int tx0, int ty0, int tx1, int ty1) {
        // A row's flips over its 3 rows (column[x - tx0 + 1] for x in [tx0 - 1, tx1]), then the 3x3
        // test reads three of those; the tile row's ray directions at once (rowRays: ray(x, y)'s bits).
        uint8_t column[MARK_TILE + 2];
        alignas(64) double rx[MARK_TILE], ry[MARK_TILE], rz[MARK_TILE], rw[MARK_TILE];
        const int cx0 = std::max(0, tx0 - 1), cx1 = std::min(w - 1, tx1);
        for (int y = ty0; y < ty1; ++y) {
            std::fill_n(column, MARK_TILE + 2, uint8_t(0));
            for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1); ++v) {
                const uint8_t* row = flips.data() + size_t(v) * size_t(w);
                for (int u = cx0; u <= cx1; ++u) column[u - tx0 + 1] |= row[u];
            }
            cam.rowRays(tx0, y, tx1 - tx0, rx, ry, rz, rw);
            for (int x = tx0; x < tx1; ++x) {
                const size_t i = centre.index(x, y);
                const int c = x - tx0 + 1;
                const bool edge = (column[c - 1] | column[c] | column[c + 1]) != 0;
                const bool moved = !sameBits(d0->depth[i], centre.depth[i]) || !sameBits(d1->depth[i], centre.depth[i]);
                uint8_t& m = marks[i];
                const size_t b = size_t(y / BLOCK) * size_t(bw) + size_t(x / BLOCK);
                edges[i] = edge;
                bool still = false;  // the image it sweeps over is even: it takes that image's mean
                uint8_t flag = 0;    // a detail pixel's BLUR_UNEVEN or BLUR_STEPPED (evenPath)
                double motion = 0;   // its own hit point's screen motion, pixels
                if (hit(centre, i)) {
                    // How far the centre's hit point moves on screen over the shutter.
                    const int k = x - tx0;
                    const Vec4 p = cam.eye + double(centre.depth[i]) * Vec4(rx[k], ry[k], rz[k], rw[k]);
                    double ax, ay, bx, by;
                    if (projectPoint(first, p, ax, ay) && projectPoint(last, p, bx, by)) {
                        motion = std::max(length(ax - x, ay - y), length(bx - x, by - y));
                        reach[b] = std::max(reach[b], motion);
                        if (moved && !edge && blur.cameraOnly) {
                            const Path path = evenPath(centre, *d0, *d1, cam, x, y, ax - x, ay - y, bx - x, by - y,
                                                       &gathered[i * size_t(stride)], passes);
                            still = path == Path::Even;
                            flag = path == Path::Uneven ? BLUR_UNEVEN : path == Path::Stepped ? BLUR_STEPPED : 0;
                        }
                    }
                }
                bool slid = false;  // another surface slides over it (a depth jump over the shutter)
                if (moved && !edge && !still && hit(centre, i)) {
                    const double t = centre.depth[i];
                    const double jump = 2 * surfaceJump(cam, t, motion);
                    slid = !(std::abs(d0->depth[i] - t) <= jump && std::abs(d1->depth[i] - t) <= jump);
                }
                if (edge || slid)
                    m = uint8_t(Refine::Edge);
                else if (moved && !still)
                    m = uint8_t(Refine::Detail) | flag;
                else if (still)
                    m = BLUR_GATHERED;
                else
                    m = uint8_t(Refine::None);
            }
        }
        }, MARK_TILE);
        // A part seen at both ends of half the shutter (reach) passed at most reach / 2 from one
        // of them in between. Such a part crosses the pixel for a share of the shutter, which its
        // first stage (one sample in each quarter) sees where it is not thinner than that: the
        // guard band goes on to all its samples only where they disagree with its centre.
        growEdges(marks, edges, reach, w, h, [](double r) { return r > 1 ? r / 2 + 1 : 0; },
                  uint8_t(Refine::Edge) | BLUR_GUARD);
    }
    if (blur.lens) {
        if (circles) circles->resize(size_t(w) * h);
        std::fill(reach.begin(), reach.end(), 0.0);
        double aperture = 0;
        for (const auto& v : blur.views) aperture = std::max(aperture, v->scene.camera.aperture);
        forTiles(w, h, threads, cancel, [&](int tx0, int ty0, int tx1, int ty1) {
        alignas(64) double rx[MARK_TILE], ry[MARK_TILE], rz[MARK_TILE], rw[MARK_TILE];  // rowRays: ray(x, y)'s bits
        for (int y = ty0; y < ty1; ++y) {
            cam.rowRays(tx0, y, tx1 - tx0, rx, ry, rz, rw);
            for (int x = tx0; x < tx1; ++x) {
                const size_t i = centre.index(x, y);
                const int k = x - tx0;
                const double z = hit(centre, i) ? double(centre.depth[i]) *
                                                      glm::dot(Vec4(rx[k], ry[k], rz[k], rw[k]), cam.forward)
                                                : INFINITY;
                edges[i] = Refine(spatial[i]) == Refine::Edge;  // a silhouette (hit/miss)
                if (!edges[i] && hit(centre, i)) {
                    // ... or a rim inside the set (a depth jump to a neighbour): the nearer side's
                    // circle spreads over the farther one.
                    const double t = centre.depth[i], jump = surfaceJump(cam, t, 1);
                    for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1) && !edges[i]; ++v)
                        for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1); ++u)
                            if (centre.depth[centre.index(u, v)] < t - jump) edges[i] = 1;
                }
                // A miss's own lens rays see the background, which depends on the direction alone
                // and varies slowly: only the growth around edges below brings it samples. Nor
                // does the background's circle spread a silhouette: a lens ray from beside it
                // meets the surface within the surface's own circle (the reach is the hits').
                const double coc = cocPixels(aperture, blur.focus, z, cam.tanHalfFov, h);
                if (circles) (*circles)[i] = float(coc);
                if (!std::isfinite(z)) continue;
                const size_t b = size_t(y / BLOCK) * size_t(bw) + size_t(x / BLOCK);
                reach[b] = std::max(reach[b], coc);
                if (!(coc >= 0.5)) continue;
                // Over an even disc it takes the disc's mean (where the shutter is closed: a
                // moving pixel's own mark and mean are the motion's).
                float mean[3 + MAX_GATHERED_PASSES];
                if (!evenDisc(centre, cam, x, y, coc, mean, passes))
                    raise(marks[i], uint8_t(Refine::Detail));
                else if (!blur.motion && marks[i] == uint8_t(Refine::None)) {
                    marks[i] = BLUR_GATHERED;
                    std::copy_n(mean, stride, &gathered[i * size_t(stride)]);
                }
            }
        }
        }, MARK_TILE);
        // An out-of-focus silhouette spreads as far as the largest circle near it.
        growEdges(marks, edges, reach, w, h, [](double r) { return r >= 0.5 ? r + 1 : 0; });
    }
}

}  // namespace j4d
