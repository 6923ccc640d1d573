#include "fractal/queries.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scene/camera_frame.h"

namespace j4d {

namespace {
template <class Fn>
auto counted(uint64_t* iterations, Fn&& fn) {
    uint64_t it = 0;
    auto v = fn(it);
    if (iterations) *iterations += it;
    return v;
}
}  // namespace

bool insideSet(const FractalParams& f, const Vec4& p, uint64_t* iterations) {
    return counted(iterations, [&](uint64_t& it) {
        return withAlgebra(f.algebra,
                           [&](auto alg) { return escapeIteration<decltype(alg)>(toQ(p), juliaConst(f), it) == 0; });
    });
}

double distanceEstimate(const FractalParams& f, const Vec4& p, DEForm form, uint64_t* iterations) {
    return counted(iterations, [&](uint64_t& it) {
        return withAlgebra(f.algebra, [&](auto alg) {
            using A = decltype(alg);
            return form == DEForm::Hart ? distanceEstimate<A, DEForm::Hart>(toQ(p), juliaConst(f), it)
                                        : distanceEstimate<A, DEForm::Level>(toQ(p), juliaConst(f), it);
        });
    });
}

double fieldPotential(const FractalParams& f, const Vec4& p, uint64_t* iterations) {
    return counted(iterations, [&](uint64_t& it) {
        return withAlgebra(f.algebra, [&](auto alg) { return potential<decltype(alg)>(toQ(p), juliaConst(f), it); });
    });
}

double smoothPotential(const FractalParams& f, const Vec4& p, uint64_t* iterations) {
    return counted(iterations, [&](uint64_t& it) {
        return withAlgebra(f.algebra,
                           [&](auto alg) { return smoothPotential<decltype(alg)>(toQ(p), juliaConst(f), it); });
    });
}

double potentialDistance(const FractalParams& f, const Vec4& p, uint64_t* iterations) {
    return counted(iterations, [&](uint64_t& it) {
        return withAlgebra(f.algebra, [&](auto alg) {
            using A = decltype(alg);
            Q4<double> q = toQ(p);
            const Q4<double> mu = toQ(f.mu);
            double dr = 1, r2 = norm2(q);
            for (int k = 1; k <= f.maxIterations + 12 && r2 <= DE_RADIUS2; ++k) {
                dr *= 2 * A::NORM_MUL_BOUND * std::sqrt(r2);
                q = A::sqr(q) + mu;
                r2 = norm2(q);
                ++it;
            }
            const double r = std::sqrt(r2);
            return r > 1 ? r * std::log(r) / dr : 0.0;
        });
    });
}

double trapDistance(const FractalParams& f, const Vec4& trapPoint, const Vec4& p, uint64_t* iterations) {
    return counted(iterations, [&](uint64_t& it) {
        return withAlgebra(f.algebra, [&](auto alg) {
            using A = decltype(alg);
            Q4<double> q = toQ(p);
            const Q4<double> mu = toQ(f.mu), trap = toQ(trapPoint);
            auto dist = [&](const Q4<double>& a) {
                Q4<double> d{a.r - trap.r, a.i - trap.i, a.j - trap.j, a.k - trap.k};
                return std::sqrt(norm2(d));
            };
            double best = dist(q), b2 = f.bailout * f.bailout;
            for (int k = 1; k <= f.maxIterations; ++k) {
                q = A::sqr(q) + mu;
                ++it;
                if (norm2(q) > b2) break;
                best = std::min(best, dist(q));
            }
            return best;
        });
    });
}

double boundingRadius(const FractalParams& f) {
    double m = sqrNormMin(f.algebra);
    // A hair of margin so rounding can never put an inside point outside the sphere.
    return std::sqrt((f.bailout + glm::length(f.mu)) / m) * (1 + 1e-9) + 1e-9;
}

double certifiedEmptyRadius(const FractalParams& f, const Vec4& p, bool* inside, uint64_t* iterations) {
    std::vector<double> orbit(size_t(f.maxIterations) + 1);
    bool in = false;
    double r = counted(iterations, [&](uint64_t& it) {
        return withAlgebra(f.algebra, [&](auto alg) {
            return ballCertificate<decltype(alg)>(toQ(p), juliaConst(f), certConst(f), orbit.data(), in, it);
        });
    });
    if (inside) *inside = in;
    return r;
}

bool eyeInsideSet(const Scene& scene) {
    const Vec4 eye = applyRotation(scene.camera).position;
    // An eye in the region the cut planes remove is not inside the set that is rendered: on the
    // removed side of any plane (cut.remove: each) or of every plane that is on (overlap).
    int on = 0, removedBy = 0;
    for (const CutPlane& c : scene.cut.planes) {
        const double len = glm::length(c.normal);
        if (!(len > 0)) continue;
        ++on;
        removedBy += glm::dot(c.normal / len, eye) > c.offset;
    }
    const bool removed = scene.cut.remove == CutRemove::Overlap ? on > 0 && removedBy == on : removedBy > 0;
    return !removed && insideSet(scene.fractal, eye);
}

}  // namespace j4d
