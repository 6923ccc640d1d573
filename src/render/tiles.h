#pragma once
// The one parallel idiom of the renderer: square tiles of pixels on a TBB arena.

#include <algorithm>
#include <atomic>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"

namespace j4d {

constexpr int TILE = 16;  // pixels per tile side: small enough to balance, big enough to amortise

/// Runs fn(x0, y0, x1, y1) over tiles of at most TILE x TILE pixels on `threads` threads
/// (0 = all cores). Throws Interrupted when `cancel` is set.
template <class Fn>
void forTiles(int width, int height, int threads, const std::atomic<bool>* cancel, Fn&& fn) {
    // More threads than TBB's workers (the cores) cannot run anyway; asking only earns a warning.
    int cores = tbb::this_task_arena::max_concurrency();
    int n = threads > 0 ? std::min(threads, cores) : cores;
    tbb::task_arena arena(n);
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range2d<int>(0, height, TILE, 0, width, TILE),
            [&](const tbb::blocked_range2d<int>& r) {
                if (cancel && cancel->load(std::memory_order_relaxed)) return;
                fn(r.cols().begin(), r.rows().begin(), r.cols().end(), r.rows().end());
            },
            tbb::simple_partitioner());  // chunks never exceed TILE x TILE
    });
    if (cancel && cancel->load()) throw Interrupted();
}

}  // namespace j4d
