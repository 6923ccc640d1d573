#include "render/shading.h"

#include <algorithm>
#include <cmath>

#include "render/march.h"

namespace j4d {

TileRays::TileRays(const Camera& cam, int tx0, int ty0, int tx1, int ty1) : x0(tx0 - 1), y0(ty0 - 1) {
    for (int y = y0; y <= ty1; ++y)
        for (int x = x0; x <= tx1; ++x) unit[(y - y0) * SIDE + (x - x0)] = glm::normalize(cam.screen(x, y));
}

/// Normal from the depth buffer, in camera space (right, up, forward), facing the camera.
/// This is eqs. 7-9 done in camera space: the tangents are differences of neighbouring hit
/// points, so perspective and the pixel spacing (the paper's epsilon) are exact. A neighbour
/// that missed, or lies on another shelf (depth jump beyond MAX_SLOPE pixel footprints), is
/// replaced by the one on the other side, or by a flat step.
Vec3 depthNormal(const Image& img, const Camera& cam, const TileRays& rays, int x, int y, Normals mode) {
    constexpr double MAX_SLOPE = 12.0;
    double t = img.depth[img.index(x, y)];
    Vec3 p = rays.hitPoint(x, y, t);
    double footprint = t * 2.0 * cam.tanHalfFov / cam.height;
    auto at = [&](int dx, int dy, Vec3& q) {
        int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= img.width || ny >= img.height) return false;
        double tn = img.depth[img.index(nx, ny)];
        if (!std::isfinite(tn) || std::abs(tn - t) > MAX_SLOPE * footprint * std::max(std::abs(dx), std::abs(dy)))
            return false;
        q = rays.hitPoint(nx, ny, tn);
        return true;
    };
    // Tangent along +dx (dy = 0) or +up (dx = 0, image rows grow downward).
    auto tangent = [&](int dx, int dy, bool twoSided) {
        Vec3 a(0), b(0);
        bool hasA = at(dx, dy, a), hasB = twoSided && at(-dx, -dy, b);
        if (hasA && hasB) return (a - b) * 0.5;
        if (hasA) return a - p;
        if (hasB) return p - b;
        // Flat: the step a neighbour on the same depth would give.
        return rays.hitPoint(x + dx, y + dy, t) - p;
    };
    Vec3 tx, ty;
    switch (mode) {
        case Normals::ZBuffer2:  // right and below only (Hart et al.)
            tx = tangent(1, 0, false);
            ty = -tangent(0, 1, false);
            break;
        case Normals::ZBuffer8: {  // the four diagonals join the two axes, weighted 1:2 (Sobel)
            tx = 2.0 * tangent(1, 0, true);
            ty = -2.0 * tangent(0, 1, true);
            Vec3 a(0), b(0);
            for (int s : {-1, 1}) {
                tx += at(1, s, a) && at(-1, s, b) ? (a - b) * 0.5 : tangent(1, 0, true);
                ty += at(s, -1, a) && at(s, 1, b) ? (a - b) * 0.5 : -tangent(0, 1, true);
            }
            break;
        }
        default:  // ZBuffer4, eqs. 7-9
            tx = tangent(1, 0, true);
            ty = -tangent(0, 1, true);
            break;
    }
    Vec3 n = glm::cross(tx, ty);  // right x up = toward the camera (-forward)
    double len = glm::length(n);
    if (!(len > 0)) return {0, 0, -1};
    n /= len;
    if (glm::dot(n, p) > 0) n = -n;
    return n;
}

/// Normal from the gradient of the field's potential, in world space, facing the ray's origin.
Vec4 gradientNormal(const FractalParams& f, const Camera& cam, const Vec4& p, const Vec4& dir, double h,
                    uint64_t& iters) {
    Vec4 axes[3] = {cam.right, cam.up, cam.forward};
    Vec4 g(0);
    for (const Vec4& a : axes) {
        double d = fieldPotential(f, p + h * a, &iters) - fieldPotential(f, p - h * a, &iters);
        g += d * a;
    }
    double len = glm::length(g);
    if (!(len > 0) || !std::isfinite(len)) return -dir;
    g /= len;
    if (glm::dot(g, dir) > 0) g = -g;
    return g;
}

ShadingContext::ShadingContext(const Scene& s, const Camera& c)
    : scene(s), cam(c), light(glm::normalize(s.shading.light)) {}

ShadeResult shadeHit(const ShadingContext& ctx, const ShadeInput& in) {
    // Lambert plus Phong in 4D (paper section 5.2).
    const ShadingParams& sh = ctx.scene.shading;
    const Vec4& n = in.normal;
    const Vec4& light = ctx.light;
    double diffuse = std::max(0.0, glm::dot(n, light));
    Vec4 reflected = 2.0 * glm::dot(n, light) * n - light;
    double spec = diffuse > 0 ? std::pow(std::max(0.0, glm::dot(reflected, -in.dir)), sh.shininess) : 0.0;
    ShadeResult r;
    r.diffuse = sh.color * (sh.ambient + (1.0 - sh.ambient) * diffuse);
    r.specular = Vec3(sh.specular * spec);
    r.color = r.diffuse + r.specular;
    return r;
}

const std::vector<std::string>& shadePassChannels() {
    static const std::vector<std::string> names = {"diffuse.R",  "diffuse.G",  "diffuse.B",
                                                   "specular.R", "specular.G", "specular.B"};
    return names;
}

void writeShadePasses(const ShadeResult& r, float* out) {
    for (int c = 0; c < 3; ++c) out[c] = float(r.diffuse[c]);
    for (int c = 0; c < 3; ++c) out[3 + c] = float(r.specular[c]);
}

Vec3 missColor(const ShadingContext& ctx, const Vec4&) {
    return ctx.scene.shading.background;
}

}  // namespace j4d
