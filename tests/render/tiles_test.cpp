// The renderer's tile loops (render/tiles.h): forTilesInOrder takes the tiles in the order given,
// each once, on any number of threads.

#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <mutex>
#include <vector>

#include "render/tiles.h"

using namespace j4d;

TEST_CASE("tiles: forTilesInOrder takes every tile once and in the order given", "[render][threads]") {
    // 100x70 in 32-pixel tiles: a grid of 4 x 3, its last column and row short.
    const int width = 100, height = 70, side = 32, columns = 4;
    const std::vector<int> order = {7, 11, 0, 3, 10, 1, 6, 9, 2, 5, 8, 4};
    auto tileOf = [&](int x0, int y0) { return (y0 / side) * columns + x0 / side; };

    std::vector<int> seen;
    forTilesInOrder(width, height, 1, nullptr, order, [&](int x0, int y0, int x1, int y1) {
        seen.push_back(tileOf(x0, y0));
        CHECK(x1 == std::min(x0 + side, width));
        CHECK(y1 == std::min(y0 + side, height));
    }, side);
    CHECK(seen == order);  // one thread: exactly the order

    for (int threads : {2, 3}) {
        std::mutex lock;
        std::vector<int> taken;
        std::atomic<long> pixels{0};
        forTilesInOrder(width, height, threads, nullptr, order, [&](int x0, int y0, int x1, int y1) {
            pixels += long(x1 - x0) * (y1 - y0);
            std::lock_guard<std::mutex> hold(lock);
            taken.push_back(tileOf(x0, y0));
        }, side);
        std::sort(taken.begin(), taken.end());
        std::vector<int> all(order.size());
        for (size_t i = 0; i < all.size(); ++i) all[i] = int(i);
        CHECK(taken == all);
        CHECK(pixels.load() == long(width) * height);
    }
}
