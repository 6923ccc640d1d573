// The centres' shadow rays at a coarser rate (render/shadow_lattice.h): the lattice, the centres
// between that still trace (creases, silhouettes), and frames within 2/255 of the full-rate ones
// with the same bits on any thread count.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

#include "core/image.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/shading.h"
#include "render/shadow_lattice.h"

using namespace j4d;

namespace {

/// The default scene (mu = -0.2 + 0.8i from (0, 0, 3, 0)), its centres alone: soft shadows,
/// with the thin dark lines along its creases.
Scene centres(int w, int h) {
    Scene s;
    s.fractal.mu = {-0.2, 0.8, 0, 0};
    s.image.width = w, s.image.height = h;
    s.image.samples = 1;
    return s;
}

/// The largest difference of two frames' 8-bit sRGB channels.
int largestStep(const Image& a, const Image& b) {
    const auto pa = toSrgb8(a, false), pb = toSrgb8(b, false);
    int most = 0;
    for (size_t i = 0; i < pa.size(); ++i) most = std::max(most, std::abs(int(pa[i]) - int(pb[i])));
    return most;
}

}  // namespace

TEST_CASE("shadow lattice: lattice points and the tile's edge trace, the centres between name their neighbours",
          "[shadows][render]") {
    // A 6x5 tile at (32, 64) (even, like every shading tile's corner), all hits but (34, 68).
    std::vector<std::pair<int, int>> where;
    for (int y = 64; y < 69; ++y)
        for (int x = 32; x < 38; ++x)
            if (!(x == 34 && y == 68)) where.push_back({x, y});
    auto at = [&](int x, int y) {
        return int32_t(std::find(where.begin(), where.end(), std::make_pair(x, y)) - where.begin());
    };
    std::vector<ShadowNeighbours> nb(where.size());
    shadowLattice(where.data(), where.size(), 32, 64, 38, 69, nb.data());
    auto of = [&](int x, int y) { return nb[size_t(at(x, y))]; };
    CHECK(of(32, 64).count == 0);  // lattice points trace
    CHECK(of(36, 66).count == 0);
    // Between two of a row, of a column, and four diagonal ones.
    CHECK(of(33, 64).count == 2);
    CHECK(of(33, 64).index[0] == at(32, 64));
    CHECK(of(33, 64).index[1] == at(34, 64));
    CHECK(of(36, 65).count == 2);
    CHECK(of(36, 65).index[0] == at(36, 64));
    CHECK(of(36, 65).index[1] == at(36, 66));
    CHECK(of(33, 65).count == 4);
    CHECK(of(33, 65).index[0] == at(32, 64));
    CHECK(of(33, 65).index[3] == at(34, 66));
    // A neighbour past the tile's last column (x = 38) or a miss (34, 68): the centre traces.
    CHECK(of(37, 64).count == 0);
    CHECK(of(37, 65).count == 0);
    CHECK(of(33, 68).count == 0);
    CHECK(of(34, 67).count == 0);
    CHECK(of(33, 67).count == 0);
    CHECK(of(35, 67).count == 0);
    CHECK(of(35, 65).count == 4);
}

TEST_CASE("shadow lattice: a centre between takes the mean on a smooth surface and traces at a crease or a step",
          "[shadows][render]") {
    // Three centres on the unit ball (mu = 0) facing the light: (0, 0) and (2, 0) are lattice
    // points, (1, 0) lies between them.
    Scene s = centres(64, 48);
    s.fractal.mu = {0, 0, 0, 0};
    s.fractal.maxIterations = 12;
    s.shading.ao = 0;  // the secondary rays are then the shadow rays alone
    s.shading.light.direction = {0, 0, 1, 0};
    const Camera cam = makeCamera(s.camera, 64, 48);
    const ShadingContext ctx(s, cam);
    auto centre = [&](double a, double bend, double depth) {
        ShadeInput in;
        in.point = Vec4(std::sin(a), 0, std::cos(a), 0);
        in.normal = glm::normalize(Vec4(std::sin(a + bend), 0, std::cos(a + bend), 0));
        in.dir = Vec4(0, 0, -1, 0);
        in.t = 3 - in.point.z + depth;
        return in;
    };
    const std::pair<int, int> where[3] = {{0, 0}, {1, 0}, {2, 0}};
    ShadowNeighbours nb[3];
    shadowLattice(where, 3, 0, 0, 3, 1, nb);
    REQUIRE(nb[1].count == 2);
    const double step = 2 * cam.tanHalfFov / cam.height * 2;  // about a footprint apart on the ball
    auto middle = [&](double bend, double depth) {
        const ShadeInput in[3] = {centre(-step, 0, 0), centre(0, bend, depth), centre(step, 0, 0)};
        ShadeResult lattice[3], full[3];
        shadeHits(ctx, in, 3, lattice, nb);
        shadeHits(ctx, in, 3, full);
        CHECK(lattice[0].secondary == 1);
        CHECK(lattice[0].color == full[0].color);
        return std::make_pair(lattice[1], full[1]);
    };
    const auto [smooth, smoothFull] = middle(0, 0);
    CHECK(smooth.secondary == 0);
    CHECK(smoothFull.secondary == 1);
    CHECK(std::abs(smooth.shadow - smoothFull.shadow) <= 2.0 / 255);
    // A crease: its normal 10 degrees off its neighbours'. A step: 3 footprints behind them.
    const auto [crease, creaseFull] = middle(10 * M_PI / 180, 0);
    CHECK(crease.secondary == 1);
    CHECK(crease.color == creaseFull.color);
    const auto [behind, behindFull] = middle(0, 3 * 2 * cam.tanHalfFov / cam.height * 3);
    CHECK(behind.secondary == 1);
    CHECK(behind.color == behindFull.color);
}

TEST_CASE("shadow lattice: the default scene's centres within 2/255 of full rate for a at least 5% fewer iterations",
          "[shadows][render]") {
    const Scene s = centres(320, 180);
    RenderOptions full;
    full.fullRateShadows = true;
    RenderStats coarse, traced;
    const Image a = render(s, {}, &coarse), b = render(s, full, &traced);
    INFO("secondary rays " << coarse.secondary << " against " << traced.secondary << " at full rate");
    CHECK(largestStep(a, b) <= 2);
    CHECK(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0);
    // At full rate (the code before the lattice) both are the same.
    CHECK(coarse.secondary < traced.secondary);
    CHECK(coarse.iterations < traced.iterations * 95 / 100);
}

TEST_CASE("shadow lattice: frames keep their bits across thread counts", "[shadows][render][threads]") {
    Scene s = centres(200, 150);
    s.image.samples = 4;
    RenderOptions one, three;
    one.threads = 1, three.threads = 3;
    const Image a = render(s, one), b = render(s, three);
    CHECK(a.rgba == b.rgba);
}
