// Multiplication tables (paper eqs. 3, 13, 14, 15), squaring, norm bounds, the 4D cross product.

#include <catch2/catch.hpp>
#include <random>

#include "core/image.h"
#include "math/algebra.h"
#include "math/vec4.h"

using namespace j4d;

namespace {

using Qd = Q4<double>;
const Qd E[4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

bool same(const Qd& a, const Qd& b, double eps = 1e-12) {
    return std::abs(a.r - b.r) < eps && std::abs(a.i - b.i) < eps && std::abs(a.j - b.j) < eps &&
           std::abs(a.k - b.k) < eps;
}
Qd signedUnit(int idx, double s) {
    Qd q = {0, 0, 0, 0};
    double* c = &q.r;
    c[idx] = s;
    return q;
}

// table[a][b] = (index, sign) of e_a * e_b, written straight from the paper's equations.
template <class A>
void checkTable(const int (&table)[4][4][2]) {
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            INFO("e" << a << " * e" << b);
            CHECK(same(A::mul(E[a], E[b]), signedUnit(table[a][b][0], table[a][b][1])));
        }
}

template <class A>
void checkSquareAndBounds() {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n;
    double minRatio = 1e9, maxRatio = 0;
    for (int i = 0; i < 200000; ++i) {
        Qd a{n(rng), n(rng), n(rng), n(rng)}, b{n(rng), n(rng), n(rng), n(rng)};
        REQUIRE(same(A::sqr(a), A::mul(a, a), 1e-9));
        double na = std::sqrt(norm2(a)), nb = std::sqrt(norm2(b));
        double mulRatio = std::sqrt(norm2(A::mul(a, b))) / (na * nb);
        double sqrRatio = std::sqrt(norm2(A::sqr(a))) / (na * na);
        REQUIRE(mulRatio <= A::NORM_MUL_BOUND * (1 + 1e-12));
        REQUIRE(sqrRatio >= A::SQR_NORM_MIN * (1 - 1e-12));
        maxRatio = std::max(maxRatio, mulRatio);
        minRatio = std::min(minRatio, sqrRatio);
    }
    // The constants are tight: sampling comes within a few percent of them.
    CHECK(maxRatio > 0.97 * A::NORM_MUL_BOUND);
    CHECK(minRatio < 1.1 * A::SQR_NORM_MIN);
}

}  // namespace

TEST_CASE("quaternion multiplication table (eq. 3)", "[algebra]") {
    // i^2 = j^2 = k^2 = -1, ij = -ji = k, ki = -ik = j, jk = -kj = i
    const int t[4][4][2] = {{{0, 1}, {1, 1}, {2, 1}, {3, 1}},
                            {{1, 1}, {0, -1}, {3, 1}, {2, -1}},
                            {{2, 1}, {3, -1}, {0, -1}, {1, 1}},
                            {{3, 1}, {2, 1}, {1, -1}, {0, -1}}};
    checkTable<Quaternion>(t);
    // Eq. 4, the squaring formula, at one point.
    Qd q{0.3, -0.2, 0.5, 0.7};
    CHECK(same(Quaternion::sqr(q), {0.09 - 0.04 - 0.25 - 0.49, 2 * 0.3 * -0.2, 2 * 0.3 * 0.5, 2 * 0.3 * 0.7}));
    checkSquareAndBounds<Quaternion>();
    // Not commutative.
    CHECK_FALSE(same(Quaternion::mul(E[1], E[2]), Quaternion::mul(E[2], E[1])));
}

TEST_CASE("hypercomplex multiplication table (eq. 13)", "[algebra]") {
    // i^2 = j^2 = -1, k^2 = 1, ij = ji = k, ki = ik = -j, jk = kj = -i
    const int t[4][4][2] = {{{0, 1}, {1, 1}, {2, 1}, {3, 1}},
                            {{1, 1}, {0, -1}, {3, 1}, {2, -1}},
                            {{2, 1}, {3, 1}, {0, -1}, {1, -1}},
                            {{3, 1}, {2, -1}, {1, -1}, {0, 1}}};
    checkTable<Hypercomplex>(t);
    checkSquareAndBounds<Hypercomplex>();
}

TEST_CASE("complexified quaternion multiplication table (eq. 14)", "[algebra]") {
    // i^2 = -1, j^2 = k^2 = 1, ij = ji = -k, ki = ik = -j, jk = kj = i
    const int t[4][4][2] = {{{0, 1}, {1, 1}, {2, 1}, {3, 1}},
                            {{1, 1}, {0, -1}, {3, -1}, {2, -1}},
                            {{2, 1}, {3, -1}, {0, 1}, {1, 1}},
                            {{3, 1}, {2, -1}, {1, 1}, {0, 1}}};
    checkTable<CQuat>(t);
    checkSquareAndBounds<CQuat>();
}

TEST_CASE("naive commutative multiplication table (eq. 15)", "[algebra]") {
    // i^2 = j^2 = k^2 = -1, ij = ji = k, ki = ik = j, jk = kj = i
    const int t[4][4][2] = {{{0, 1}, {1, 1}, {2, 1}, {3, 1}},
                            {{1, 1}, {0, -1}, {3, 1}, {2, 1}},
                            {{2, 1}, {3, 1}, {0, -1}, {1, 1}},
                            {{3, 1}, {2, 1}, {1, 1}, {0, -1}}};
    checkTable<Commutative>(t);
    checkSquareAndBounds<Commutative>();
}

TEST_CASE("cross4 is orthogonal to its three arguments and right-handed", "[math]") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 1000; ++i) {
        Vec4 a(u(rng), u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng), u(rng));
        Vec4 x = cross4(a, b, c);
        double scale = glm::length(a) * glm::length(b) * glm::length(c);
        CHECK(std::abs(glm::dot(x, a)) < 1e-12 * scale);
        CHECK(std::abs(glm::dot(x, b)) < 1e-12 * scale);
        CHECK(std::abs(glm::dot(x, c)) < 1e-12 * scale);
        // Its length is the 3-volume of a, b, c, and det[a b c x] = |x|^2 > 0 for independent a, b, c.
        glm::dmat4 m(a, b, c, x);
        CHECK(glm::determinant(m) == Approx(glm::dot(x, x)).epsilon(1e-9));
    }
    // Orientation on the basis: cross4(y, -z, w) = +x, the look-at camera's right vector.
    Vec4 r = cross4(Vec4(0, 1, 0, 0), Vec4(0, 0, -1, 0), Vec4(0, 0, 0, 1));
    CHECK(r == Vec4(1, 0, 0, 0));
}

TEST_CASE("plane rotations preserve length and turn the first axis toward the second", "[math]") {
    Vec4 v(1, 0, 0, 0);
    Vec4 r = rotatePlane(v, 0, 3, 90);
    CHECK(r.x == Approx(0).margin(1e-15));
    CHECK(r.w == Approx(1));
    Vec4 q(0.3, -1.2, 2.0, 0.5);
    for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) CHECK(glm::length(rotatePlane(q, a, b, 37)) == Approx(glm::length(q)));
}

TEST_CASE("the sRGB lookup table gives exactly the curve's 8-bit values", "[image]") {
    CHECK(srgbTableMatchesCurve());
}
