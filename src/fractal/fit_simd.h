#pragma once
// The set's fits' point queries (fractal/palette_fit.h, fractal/light_fit.h) in double SIMD
// lanes, a batch of points at a time (Highway's runtime dispatch, as the marcher): membership,
// the level-set distance estimate and the field of the gradient normals (also the close-up's
// double-precision normals, render/precision.h).
//
// Each lane takes its own point through the operations of the scalar forms in fractal/julia.h
// in the same order (+, -, *, / and exact square roots, never a fused multiply-add; the
// logarithms run lane by lane in scalar code), so every value is the scalar query's bit for bit
// on every instruction set and whatever else shares a batch.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "math/vec4.h"
#include "scene/scene.h"

namespace j4d {

/// Points as structure-of-arrays rows.
struct PointRows {
    std::vector<double> x, y, z, w;
    size_t size() const { return x.size(); }
    void clear() { x.clear(), y.clear(), z.clear(), w.clear(); }
    void push(const Vec4& p) { x.push_back(p.x), y.push_back(p.y), z.push_back(p.z), w.push_back(p.w); }
    void resize(size_t n) { x.resize(n), y.resize(n), z.resize(n), w.resize(n); }
    void set(size_t i, const Vec4& p) { x[i] = p.x, y[i] = p.y, z[i] = p.z, w[i] = p.w; }
};

/// A line o + a d scanned at a = h - s step for s = 1..samples (the palette fit's lines).
struct LineScan {
    Vec4 o, d;
    double h;
    size_t first;  // where its samples' memberships go
    int samples;
};

/// inside[l.first + s - 1] = insideSet(f, l.o + (l.h - s step) l.d) for each line's samples. The
/// lines' samples are consecutive: each line's `first` is the one before's first plus samples.
void scanLanes(const FractalParams& f, const std::vector<LineScan>& lines, double step, uint8_t* inside);

/// Bisections onto the set's boundary along lines o + a d, one a lane: `rounds` times
/// mid = 0.5 (out + in), and in = mid where o + mid d is inside, else out = mid.
struct Bisections {
    std::vector<double> ox, oy, oz, ow, dx, dy, dz, dw, out, in;
    size_t size() const { return out.size(); }
    void clear() {
        for (std::vector<double>* v : {&ox, &oy, &oz, &ow, &dx, &dy, &dz, &dw, &out, &in}) v->clear();
    }
    void push(const Vec4& o, const Vec4& d, double outside, double inside) {
        ox.push_back(o.x), oy.push_back(o.y), oz.push_back(o.z), ow.push_back(o.w);
        dx.push_back(d.x), dy.push_back(d.y), dz.push_back(d.z), dw.push_back(d.w);
        out.push_back(outside), in.push_back(inside);
    }
};
void bisectLanes(const FractalParams& f, Bisections& b, int rounds);

/// inside[i] = insideSet(f, p_i) (fractal/queries.h), 1 or 0.
void insideLanes(const FractalParams& f, const PointRows& p, uint8_t* inside);

/// dist[i] = distanceEstimate(f, p_i, DEForm::Level).
void distanceLanes(const FractalParams& f, const PointRows& p, double* dist);

/// value[i] = fieldPotential(f, p_i), adding the applications of f to `iterations` (if given):
/// the light fit's field and the close-up's double gradient normals (render/normals.cpp).
void potentialLanes(const FractalParams& f, const PointRows& p, double* value, uint64_t* iterations = nullptr);

}  // namespace j4d
