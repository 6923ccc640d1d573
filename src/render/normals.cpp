// Surface normals: from the depth buffer (central differences, ZBuffer4 rows) or from the
// gradient of the potential (render/field_simd.h).
#include "render/shading.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/check.h"
#include "core/clones.h"
#include "render/field_simd.h"
#include "render/precision.h"

namespace j4d {

namespace {

/// A depth-buffer neighbour further than this many pixel footprints (at the pixel's depth) from
/// the pixel lies on another shelf and is not used for its normal.
constexpr double MAX_SLOPE = 12.0;

/// inv[i] = 1 / |(sx[i], sy, 1)|, as glm::normalize takes it: 1 / sqrt((sx^2 + sy^2) + 1^2).
J4D_VECTOR_CLONES
void inverseLengths(int n, const double* sx, double sy, double* inv) {
    for (int i = 0; i < n; ++i) inv[i] = 1.0 / std::sqrt((sx[i] * sx[i] + sy * sy) + 1.0 * 1.0);
}

}  // namespace

TileRays::TileRays(const Camera& cam, int tx0, int ty0, int tx1, int ty1) : x0(tx0 - 1), y0(ty0 - 1) {
    J4D_CHECK(tx1 - tx0 <= SHADE_TILE && ty1 - ty0 <= SHADE_TILE);
    // glm::normalize(cam.screen(x, y)) term by term: v * (1 / sqrt((sx^2 + sy^2) + 1^2)), with
    // the square roots in a loop of their own, which the compiler vectorises (inverseLengths).
    const int n = tx1 - x0 + 1;
    double sx[SIDE], inv[SIDE];
    for (int i = 0; i < n; ++i) sx[i] = cam.screen(x0 + i, 0).x;
    for (int y = y0; y <= ty1; ++y) {
        const double sy = cam.screen(0, y).y;
        inverseLengths(n, sx, sy, inv);
        Vec3* row = unit + (y - y0) * SIDE;
        for (int i = 0; i < n; ++i) row[i] = {sx[i] * inv[i], sy * inv[i], 1.0 * inv[i]};
    }
}

/// Normal from the depth buffer, in camera space (right, up, forward), facing the camera.
/// This is eqs. 7-9 done in camera space: the tangents are differences of neighbouring hit
/// points, so perspective and the pixel spacing (the paper's epsilon) are exact. A neighbour
/// that missed, or lies on another shelf (depth jump beyond MAX_SLOPE pixel footprints), is
/// replaced by the one on the other side, or by a flat step.
Vec3 depthNormal(const Image& img, const Camera& cam, const TileRays& rays, int x, int y, Normals mode) {
    double t = img.depth[img.index(x, y)];
    Vec3 p = rays.hitPoint(x, y, t);
    const double shelf = MAX_SLOPE * (t * (cam.yScale * cam.tanHalfFov));  // MAX_SLOPE pixel footprints at t
    auto at = [&](int dx, int dy, Vec3& q) {
        int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= img.width || ny >= img.height) return false;
        double tn = img.depth[img.index(nx, ny)];
        // !(<=) also refuses a neighbour that missed (tn = +inf).
        if (!(std::abs(tn - t) <= shelf * std::max(std::abs(dx), std::abs(dy)))) return false;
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
    n *= 1.0 / len;
    if (glm::dot(n, p) > 0) n = -n;
    return n;
}

namespace {

/// The body of depthNormal for ZBuffer4 over n pixels of a row, without branches (the choices
/// are selects), so the compiler vectorises it: d* are the depths of the pixels (C), their left
/// (L), right (R), upper (U) and lower (D) neighbours (+inf off the image), u* their unit rays.
J4D_VECTOR_CLONES
void zbuffer4Row(int n, const float* __restrict dC, const float* __restrict dL, const float* __restrict dR,
                 const float* __restrict dU, const float* __restrict dD, const Vec3* __restrict uC,
                 const Vec3* __restrict uL, const Vec3* __restrict uR, const Vec3* __restrict uU,
                 const Vec3* __restrict uD, double footprint, double* __restrict nx, double* __restrict ny,
                 double* __restrict nz) {
    // Every value a select may take is computed before it: a select between computed values
    // vectorises, an arithmetic operand taken only on one side would have to be speculated.
    auto pick = [](bool a, bool b, double both, double onlyA, double onlyB, double neither) {
        const double one = a ? onlyA : neither;
        const double two = b ? both : onlyA;
        const double three = b ? onlyB : one;
        return a ? two : three;
    };
    for (int i = 0; i < n; ++i) {
        const double t = dC[i];
        const double px = t * uC[i].x, py = t * uC[i].y, pz = t * uC[i].z;
        const double shelf = MAX_SLOPE * (t * footprint);
        // The tangents from the neighbours on either side, as depthNormal's tangent(.., true):
        // along +x (A right, B left) and along +y (A below, B above).
        const double tR = dR[i], tL = dL[i], tD = dD[i], tU = dU[i];
        const bool okR = std::abs(tR - t) <= shelf, okL = std::abs(tL - t) <= shelf;
        const bool okD = std::abs(tD - t) <= shelf, okU = std::abs(tU - t) <= shelf;
        const double rx = tR * uR[i].x, ry = tR * uR[i].y, rz = tR * uR[i].z;
        const double lx = tL * uL[i].x, ly = tL * uL[i].y, lz = tL * uL[i].z;
        const double dx = tD * uD[i].x, dy = tD * uD[i].y, dz = tD * uD[i].z;
        const double ux = tU * uU[i].x, uy = tU * uU[i].y, uz = tU * uU[i].z;
        const double txx = pick(okR, okL, (rx - lx) * 0.5, rx - px, px - lx, t * uR[i].x - px);
        const double txy = pick(okR, okL, (ry - ly) * 0.5, ry - py, py - ly, t * uR[i].y - py);
        const double txz = pick(okR, okL, (rz - lz) * 0.5, rz - pz, pz - lz, t * uR[i].z - pz);
        const double tyx = -pick(okD, okU, (dx - ux) * 0.5, dx - px, px - ux, t * uD[i].x - px);
        const double tyy = -pick(okD, okU, (dy - uy) * 0.5, dy - py, py - uy, t * uD[i].y - py);
        const double tyz = -pick(okD, okU, (dz - uz) * 0.5, dz - pz, pz - uz, t * uD[i].z - pz);
        // glm::cross, glm::length, n *= 1 / len, and the facing test.
        const double cx = txy * tyz - tyy * txz, cy = txz * tyx - tyz * txx, cz = txx * tyy - tyx * txy;
        const double len = std::sqrt(cx * cx + cy * cy + cz * cz);
        const double inv = 1.0 / len;
        const double mx = cx * inv, my = cy * inv, mz = cz * inv;
        const double sign = mx * px + my * py + mz * pz > 0 ? -1.0 : 1.0;
        const bool flat = !(len > 0);
        const double sx = mx * sign, sy = my * sign, sz = mz * sign;
        nx[i] = flat ? 0.0 : sx;
        ny[i] = flat ? 0.0 : sy;
        nz[i] = flat ? -1.0 : sz;
    }
}

}  // namespace

void depthNormalsRow(const Image& img, const Camera& cam, const TileRays& rays, int y, int x0, int x1, Vec3* out) {
    const int n = x1 - x0;
    J4D_CHECK(n >= 0 && n <= SHADE_TILE);
    // The three rows' depths with one pixel either side, +inf off the image.
    float rowsBuf[3][SHADE_TILE + 2];
    const int from = std::max(x0 - 1, 0), to = std::min(x1 + 1, img.width);  // on the image
    for (int r = 0; r < 3; ++r) {
        const int yy = y - 1 + r;
        float* row = rowsBuf[r];
        std::fill_n(row, n + 2, INFINITY);
        if (yy < 0 || yy >= img.height) continue;
        const float* src = img.depth.data() + img.index(from, yy);
        std::copy(src, src + (to - from), row + (from - (x0 - 1)));
    }
    double nx[SHADE_TILE], ny[SHADE_TILE], nz[SHADE_TILE];
    const Vec3* uC = &rays(x0, y);
    zbuffer4Row(n, rowsBuf[1] + 1, rowsBuf[1], rowsBuf[1] + 2, rowsBuf[0] + 1, rowsBuf[2] + 1, uC, uC - 1, uC + 1,
                &rays(x0, y - 1), &rays(x0, y + 1), cam.yScale * cam.tanHalfFov, nx, ny, nz);
    for (int i = 0; i < n; ++i) out[i] = {nx[i], ny[i], nz[i]};
}

FieldPacket fieldPacket(const FractalParams& f) {
    FieldPacket fp;
    fp.algebra = f.algebra;
    for (int c = 0; c < 4; ++c) fp.mu[c] = float(f.mu[c]);
    fp.maxIterations = f.maxIterations;
    fp.bailout = float(f.bailout);
    return fp;
}

namespace {

/// The six taps of `samples` samples in tap-major rows, tap 2a + s (s = 0: +h, 1: -h along axis
/// a) of sample k at (2a + s) samples + k: p + (+-h) a in double (the operations of one sample's
/// glm expression), rounded to float, in loops the compiler vectorises.
J4D_VECTOR_CLONES
void gradientTaps(size_t samples, const double* const p[4], const double* h, const Vec4 axes[3], float* const out[4]) {
    for (int a = 0; a < 3; ++a)
        for (int s = 0; s < 2; ++s)
            for (int c = 0; c < 4; ++c) {
                float* o = out[c] + size_t(2 * a + s) * samples;
                const double ac = axes[a][c], sign = s ? -1.0 : 1.0;
                for (size_t k = 0; k < samples; ++k) o[k] = float(p[c][k] + (sign * h[k]) * ac);
            }
}

}  // namespace

void gradientNormals(const FractalParams& f, const Camera& cam, ShadeInput* in, size_t n, const uint8_t* need,
                     uint64_t& iters) {
    const Vec4 axes[3] = {cam.right, cam.up, cam.forward};
    // Six taps per sample, structure of arrays, tap-major: +right, -right, +up, -up, +forward,
    // -forward, each a run of the samples.
    thread_local std::vector<float> x, y, z, w, g;
    thread_local std::vector<uint32_t> its;
    thread_local std::vector<size_t> owner, closeUps;
    thread_local std::vector<double> rows[5];  // the samples' points and tap distances
    for (auto* v : {&x, &y, &z, &w, &g})
        if (v->size() < 6 * n) v->resize(6 * n);  // only grow: kept per thread
    if (owner.size() < n) owner.resize(n);
    for (auto& r : rows)
        if (r.size() < n) r.resize(n);
    size_t samples = 0;
    closeUps.clear();
    for (size_t i = 0; i < n; ++i) {
        if (need && !need[i]) continue;
        if (doubleGradient(in[i].t, in[i].point, cam)) {  // close-ups: float taps would not resolve half a footprint
            closeUps.push_back(i);
            continue;
        }
        for (int c = 0; c < 4; ++c) rows[c][samples] = in[i].point[c];
        rows[4][samples] = gradientTapDistance(in[i].t, cam);
        owner[samples++] = i;
    }
    gradientNormalsDouble(f, cam, in, closeUps.data(), closeUps.size(), iters);
    const size_t taps = 6 * samples;
    const double* const p[4] = {rows[0].data(), rows[1].data(), rows[2].data(), rows[3].data()};
    float* const out[4] = {x.data(), y.data(), z.data(), w.data()};
    gradientTaps(samples, p, rows[4].data(), axes, out);
    // fieldPotential stores every tap's potential (no clearing of g) and adds to its counts.
    its.assign(taps, 0);
    fieldPotential(fieldPacket(f), taps, x.data(), y.data(), z.data(), w.data(), g.data(), its.data());
    for (size_t k = 0; k < samples; ++k) {
        ShadeInput& s = in[owner[k]];
        Vec4 grad(0);
        for (int a = 0; a < 3; ++a)
            grad += double(g[size_t(2 * a) * samples + k] - g[size_t(2 * a + 1) * samples + k]) * axes[a];
        for (int t = 0; t < 6; ++t) iters += its[size_t(t) * samples + k];
        const double len = glm::length(grad);
        if (!(len > 0) || !std::isfinite(len)) {
            s.normal = -s.dir;
            continue;
        }
        grad /= len;
        s.normal = glm::dot(grad, s.dir) > 0 ? -grad : grad;
    }
}

}  // namespace j4d
