#pragma once
// The one parallel idiom of the renderer: square tiles of pixels on a TBB arena.

#include <algorithm>
#include <atomic>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"

// Under ThreadSanitizer: oneTBB's libtbb.so is not instrumented, so TSan cannot see that a tile
// task starts after parallel_for is called and ends before it returns, and it reports every
// read of the caller's captured state. forTiles says so at the fork and at the join, through two
// addresses, so that tiles are never ordered against each other: races between tiles stay visible.
#if defined(__SANITIZE_THREAD__)
#define J4D_TSAN_FORK_JOIN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define J4D_TSAN_FORK_JOIN 1
#endif
#endif
#ifdef J4D_TSAN_FORK_JOIN
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace j4d {

constexpr int TILE = 16;  // pixels per tile side: small enough to balance, big enough to amortise

/// Runs fn(x0, y0, x1, y1) over tiles of at most side x side pixels (TILE unless given) on
/// `threads` threads (0 = all cores). Throws Interrupted when `cancel` is set.
template <class Fn>
void forTiles(int width, int height, int threads, const std::atomic<bool>* cancel, Fn&& fn, int side = TILE) {
    // More threads than TBB's workers (the cores) cannot run anyway; asking only earns a warning.
    int cores = tbb::this_task_arena::max_concurrency();
    int n = threads > 0 ? std::min(threads, cores) : cores;
    tbb::task_arena arena(n);
#ifdef J4D_TSAN_FORK_JOIN
    char fork = 0, join = 0;
    __tsan_release(&fork);
#endif
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range2d<int>(0, height, side, 0, width, side),
            [&](const tbb::blocked_range2d<int>& r) {
#ifdef J4D_TSAN_FORK_JOIN
                __tsan_acquire(&fork);
#endif
                if (!(cancel && cancel->load(std::memory_order_relaxed)))
                    fn(r.cols().begin(), r.rows().begin(), r.cols().end(), r.rows().end());
#ifdef J4D_TSAN_FORK_JOIN
                __tsan_release(&join);
#endif
            },
            tbb::simple_partitioner());  // chunks never exceed side x side
    });
#ifdef J4D_TSAN_FORK_JOIN
    __tsan_acquire(&join);
#endif
    if (cancel && cancel->load()) throw Interrupted();
}

}  // namespace j4d
