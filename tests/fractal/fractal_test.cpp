// The fractal's point queries against analytic truths, and the empty-space certificate that
// hybrid skips by: no certified ball may hold a point the membership test calls inside.

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "fractal/queries.h"
#include "render/cert_probe.h"
#include "render/march_simd.h"
#include "render/simd_target.h"
#include "util.h"

using namespace j4d;

namespace {

/// With mu = 0 and quaternions |q_k| = |p|^(2^k): the n-iteration set is the ball of radius
/// bailout^(2^-n).
double zeroMuRadius(const FractalParams& f) {
    return std::pow(f.bailout, std::pow(2.0, -f.maxIterations));
}

/// A random point on the sphere of radius r about c (the ball's worst points).
Vec4 onSphere(std::mt19937_64& rng, const Vec4& c, double r) {
    std::normal_distribution<double> g;
    return c + glm::normalize(Vec4(g(rng), g(rng), g(rng), g(rng))) * r;
}

bool insideFloat(const FractalParams& f, const Vec4& p) {
    return withAlgebra(f.algebra, [&](auto alg) {
        JuliaConst<float> c{{float(f.mu.x), float(f.mu.y), float(f.mu.z), float(f.mu.w)},
                            f.maxIterations,
                            float(f.bailout),
                            float(f.bailout * f.bailout)};
        uint64_t it = 0;
        return escapeIteration<decltype(alg)>(Q4<float>{float(p.x), float(p.y), float(p.z), float(p.w)}, c, it) == 0;
    });
}

}  // namespace

TEST_CASE("mu = 0: membership, potential, distance estimate and bounds are the analytic ones", "[fractal]") {
    FractalParams f;
    f.mu = {0, 0, 0, 0};
    for (int n : {4, 8, 12}) {
        f.maxIterations = n;
        const double rho = zeroMuRadius(f);
        INFO("n = " << n << ", radius " << rho);
        CHECK(insideSet(f, {rho * (1 - 1e-9), 0, 0, 0}));
        CHECK_FALSE(insideSet(f, {0, 0, rho * (1 + 1e-6), 0}));
        CHECK(boundingRadius(f) >= rho);
        std::mt19937_64 rng(n);
        for (int i = 0; i < 200; ++i) {
            Vec4 p = onSphere(rng, Vec4(0), rho * 1.01 + 2.0 * i / 200);
            double len = glm::length(p);
            // G = 2^-m ln|q_m| = ln|p|, whichever m the orbit stops at.
            CHECK(smoothPotential(f, p) == Approx(std::log(len)).epsilon(1e-12));
            // Hart's estimate: |q_m| ln|q_m| / (2 |q'_m|) with |q'_m| = 2^m |p|^(2^m - 1).
            CHECK(distanceEstimate(f, p, DEForm::Hart) == Approx(len * std::log(len) / 2).epsilon(1e-9));
            // The certificate never claims more than the true distance to the ball.
            double r = certifiedEmptyRadius(f, p);
            CHECK(r <= len - rho);
            if (len > 1.3) CHECK(r > 0.02 * (len - rho));
        }
        CHECK(smoothPotential(f, {0.5, 0, 0, 0}) == 0);  // inside
    }
}

TEST_CASE("certificate: one step of ball arithmetic, inverted exactly", "[fractal]") {
    // n = 1, mu = 0: B(p, r) maps into B(p^2, 2|p| r + r^2), which lies beyond the bailout b
    // when |p|^2 - 2|p| r - r^2 > b, i.e. r < sqrt(2|p|^2 - b) - |p|. The true empty radius is
    // |p| - sqrt(b) (the enclosure is not tight), which the certificate must not exceed.
    FractalParams f;
    f.mu = {0, 0, 0, 0};
    f.maxIterations = 1;
    for (double len : {2.5, 3.0, 4.0}) {
        double r = certifiedEmptyRadius(f, {0, len, 0, 0});
        CHECK(r <= len - 2);
        CHECK(r == Approx(std::sqrt(2 * len * len - 4) - len).epsilon(1e-9));
    }
}

TEST_CASE("the certificates' reciprocal-root estimates stay within the error they allow for", "[fractal][simd]") {
    // The float certificate bounds |c| from the instruction set's estimate of 1 / sqrt, widened by
    // its documented error (vrsqrt14ps: 2^-14; rsqrtps: 1.5 2^-12): on a machine whose estimate
    // were coarser, certified balls could hold inside points. Every normal input is measured.
    for (int64_t target : simdTargets()) {
        forceSimdTarget(target);
        const RootEstimate e = rootEstimate();
        INFO(simdTargetName(target) << ": assumed " << e.assumed << ", measured " << e.measured);
        CHECK(e.assumed >= 0);
        CHECK(e.assumed < 1e-3);
        CHECK(e.measured <= e.assumed);
        if (e.assumed > 0) CHECK(e.measured > 0);  // it measured something
    }
    forceSimdTarget(0);
}

TEST_CASE("certified balls hold no inside point (double and float certificates)", "[fractal][simd]") {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(-1, 1);
    const Vec4 mus[] = {{-0.803762, -0.40615, 0, 0}, {-0.2, 0.8, 0, 0}, {-0.12, 0.74, 0.1, 0}, {0.28, 0.01, 0, 0}};
    // Every instruction set: the float certificate's roots come from each one's own
    // reciprocal-root estimate (or exact roots), with their own error bounds.
    const auto targets = simdTargets();
    const int64_t target = GENERATE_COPY(from_range(targets));
    forceSimdTarget(target);
    INFO("SIMD target " << simdTargetName(target));
    for (Algebra alg : test::ALGEBRAS)
        for (const Vec4& mu : mus)
            for (int n : {8, 20, 32})
                for (double bailout : {4.0, 1e5, PACKET_MAX_BAILOUT}) {
                    FractalParams f;
                    f.algebra = alg;
                    f.mu = mu;
                    f.maxIterations = n;
                    f.bailout = bailout;
                    const double box = std::min(boundingRadius(f), 2.0);
                    // Centres near the set matter most: those whose orbit escapes late.
                    std::vector<Vec4> centres;
                    std::vector<double> radii;
                    for (int tries = 0; tries < 4000 && centres.size() < 60; ++tries) {
                        Vec4 c(u(rng) * box, u(rng) * box, u(rng) * box, u(rng) * box);
                        bool in = false;
                        double r = certifiedEmptyRadius(f, c, &in);
                        if (in) {
                            CHECK(r == 0);
                            continue;
                        }
                        if (r > 0 && (centres.size() < 20 || r < 0.05)) centres.push_back(c), radii.push_back(r);
                    }
                    // The packet marcher's float certificate at the same centres.
                    PacketMarch pm;
                    pm.algebra = alg;
                    for (int i = 0; i < 4; ++i) pm.mu[i] = float(mu[i]);
                    pm.maxIterations = n;
                    pm.bailout2 = float(bailout * bailout);
                    std::vector<float> cx, cy, cz, cw, fr(centres.size());
                    for (auto& c : centres) {
                        cx.push_back(float(c.x)), cy.push_back(float(c.y)), cz.push_back(float(c.z));
                        cw.push_back(float(c.w));
                    }
                    certifyPoints(pm, centres.size(), cx.data(), cy.data(), cz.data(), cw.data(), fr.data());
                    int violations = 0, checked = 0, floatCertified = 0;
                    for (size_t i = 0; i < centres.size(); ++i) {
                        for (int s = 0; s < 40; ++s) {
                            Vec4 p = s % 2 ? test::inBall(rng, centres[i], radii[i])
                                           : onSphere(rng, centres[i], radii[i] * (1 - 1e-12));
                            violations += insideSet(f, p);
                            ++checked;
                        }
                        if (fr[i] <= 0) continue;
                        ++floatCertified;
                        // The float radius is about the float centre, for float and exact membership.
                        Vec4 fc(cx[i], cy[i], cz[i], cw[i]);
                        for (int s = 0; s < 40; ++s) {
                            Vec4 p = s % 2 ? test::inBall(rng, fc, fr[i]) : onSphere(rng, fc, fr[i]);
                            Vec4 pf(float(p.x), float(p.y), float(p.z), float(p.w));
                            if (glm::length(pf - fc) <= fr[i]) violations += insideFloat(f, pf);
                            violations += insideSet(f, p);
                            checked += 2;
                        }
                        // Float and double certificates of one centre agree closely.
                        CHECK(fr[i] <= radii[i] * 1.01 + 1e-5);
                    }
                    INFO(toString(alg) << " mu " << mu.x << "," << mu.y << " n " << n << " bailout " << bailout << ": "
                                       << violations << " inside among " << checked << " points in " << centres.size()
                                       << " balls (" << floatCertified << " float)");
                    CHECK(centres.size() >= 10);
                    // At the packets' largest bailout the float recursion's rounding terms (2 gamma
                    // |c|^2, |c| near 1e18) leave a certificate to 5-40% of these near-set centres
                    // (so it was before the roots were estimated, too); there the test is of the
                    // soundness with norms clamped at 2^127.
                    if (bailout < PACKET_MAX_BAILOUT)
                        CHECK(floatCertified * 2 >= int(centres.size()));
                    else
                        CHECK(floatCertified >= 1);
                    CHECK(violations == 0);
                }
    forceSimdTarget(0);
}
