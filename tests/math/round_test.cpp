// roundToLong against std::lround: the halves and their neighbours on both sides of zero, where
// a rounding of v + 0.5 goes wrong, the range's ends, and many seeded values a blur offset takes.

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "math/round.h"

using namespace j4d;

TEST_CASE("roundToLong: std::lround's result at halves, near-halves, negatives and beyond 2^52", "[math][blur]") {
    std::vector<double> values = {0.0,  -0.0,   0.5,     -0.5,       1.5,     -1.5,  2.5,
                                  -2.5, 0x1p52, -0x1p52, 0x1p53 + 2, -0x1p62, 1e300, -1e300};
    for (long n = -1300; n <= 1300; ++n)
        for (double d : {0.0, 0.25, 0.5, 0.75}) {
            const double v = double(n) + d;
            values.push_back(v);
            values.push_back(std::nextafter(v, -INFINITY));
            values.push_back(std::nextafter(v, INFINITY));
        }
    for (double e : {0x1p51, 0x1p52}) {  // where the halves end and the integers' spacing grows
        values.push_back(e - 0.5), values.push_back(-(e - 0.5));
        values.push_back(std::nextafter(e, 0.0)), values.push_back(-std::nextafter(e, 0.0));
    }
    std::mt19937_64 rng(36);
    std::uniform_real_distribution<double> pixel(-2000.0, 2000.0);
    for (int k = 0; k < 100000; ++k) values.push_back(pixel(rng));
    for (double v : values) {
        INFO(v);
        REQUIRE(roundToLong(v) == std::lround(v));
    }
}
