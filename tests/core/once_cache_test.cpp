#include <atomic>
#include <catch2/catch.hpp>
#include <stdexcept>
#include <vector>

#include "core/once_cache.h"
#include "core/parallel.h"

using namespace j4d;

namespace {
bool sameInt(const int& a, const int& b) { return a == b; }

/// Busy work spread over TBB's threads, as a fit's scan is.
int spreadWork() {
    std::atomic<long> sum{0};
    parallelRanges(0, 64, 1, [&](size_t begin, size_t end) {
        volatile long x = 0;
        for (size_t i = begin; i < end; ++i)
            for (int k = 0; k < 20000; ++k) x = x + 1;
        sum += x;
    });
    return int(sum.load() > 0);
}
}  // namespace

TEST_CASE("once cache: callers of one key at once compute it once, even from inside its own parallel loop",
          "[core][threads]") {
    OnceCache<int, int> cache(4);
    std::atomic<int> made{0};
    std::vector<const int*> got(64);
    // Every piece asks for key 7 while its computation spreads over the threads: the computing
    // thread waits in its own loop, where only isolation keeps it from taking up another piece
    // (which would wait for key 7, that is for itself).
    parallelRanges(0, got.size(), 1, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i)
            got[i] = cache.get(7, sameInt, [&] {
                          ++made;
                          return 40 + 2 * spreadWork();
                      }).get();
    });
    CHECK(made == 1);
    for (const int* p : got) {
        CHECK(p == got[0]);
        CHECK(*p == 42);
    }
}

TEST_CASE("once cache: a computation that throws is not kept, and the oldest key goes first", "[core]") {
    OnceCache<int, int> cache(2);
    int made = 0;
    auto value = [&](int key) {
        return *cache.get(key, sameInt, [&] {
            ++made;
            return 10 * key;
        });
    };
    CHECK_THROWS_AS(cache.get(1, sameInt, []() -> int { throw std::runtime_error("no"); }), std::runtime_error);
    CHECK(value(1) == 10);  // computed again
    CHECK(made == 1);
    CHECK(value(2) == 20);
    CHECK(value(1) == 10);
    CHECK(made == 2);
    CHECK(value(3) == 30);  // 1 goes
    CHECK(value(2) == 20);
    CHECK(made == 3);
    CHECK(value(1) == 10);
    CHECK(made == 4);
}
