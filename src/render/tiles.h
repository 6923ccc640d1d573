#pragma once
// The one parallel idiom of the renderer: square tiles of pixels on a TBB arena.

#include <algorithm>
#include <atomic>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <type_traits>
#include <vector>

#include "core/check.h"
#include "core/error.h"
#include "core/tsan.h"

// Under ThreadSanitizer: oneTBB's libtbb.so is not instrumented, so TSan sees none of the
// synchronisation by which a tile task is handed to a worker. It would report (1) every read of
// the caller's captured state (the caller's writes before parallel_for are not ordered before
// the tiles) and (2) every read a tile makes of its own task: TBB copies the body into each split
// task on the thread that splits the range, and the worker that steals the task then reads those
// captures. forTiles tells TSan about both: (1) a release at the fork and an acquire at the join,
// through two addresses that tiles only acquire (fork) or only release (join), so no tile is
// ordered against another through them; (2) TileBody's copy constructor releases the new copy's
// address and every call acquires its own address first, which is exactly the handover TBB makes
// through its task deque (the splitting thread's earlier work is ordered before the stolen task,
// as with an instrumented TBB). Races between tiles that TBB does not order stay visible.

namespace j4d {

constexpr int TILE = 16;  // pixels per tile side: small enough to balance, big enough to amortise
/// The shading pass's tiles: a tile's hits are shaded in one batch, whose shadow rays, occlusion
/// taps and gradient taps fill SIMD packets better in bigger batches.
constexpr int SHADE_TILE = 32;

namespace detail {

/// The parallel_for body: one tile, skipped once `cancel` is set. TBB copies it into every task
/// it splits off; see the ThreadSanitizer note above for the copy constructor.
template <class Fn>
struct TileBody {
    Fn* fn;
    const std::atomic<bool>* cancel;
    const char* fork;
    const char* join;
    // Given an order, each call takes the next tile of it (a queue the threads share), not tile i.
    const int* order;
    std::atomic<int>* next;

    int width, height, side, columns;  // the image and its grid of side x side tiles

    TileBody(Fn* f, const std::atomic<bool>* c, const char* fk, const char* jn, const int* o, std::atomic<int>* nx,
             int w, int h, int s)
        : fn(f), cancel(c), fork(fk), join(jn), order(o), next(nx), width(w), height(h), side(s),
          columns((w + s - 1) / s) {
        tsanRelease(this);
    }
    TileBody(const TileBody& o)
        : fn((tsanAcquire(&o), o.fn)),
          cancel(o.cancel),
          fork(o.fork),
          join(o.join),
          order(o.order),
          next(o.next),
          width(o.width),
          height(o.height),
          side(o.side),
          columns(o.columns) {
        tsanRelease(this);
    }
    TileBody& operator=(const TileBody&) = delete;

    /// Tiles r.begin() .. r.end() - 1 of the grid, row by row (or as many of the order's next).
    void operator()(const tbb::blocked_range<int>& r) const {
        tsanAcquire(this);
        tsanAcquire(fork);
        for (int k = r.begin(); k != r.end(); ++k) {
            if (cancel && cancel->load(std::memory_order_relaxed)) break;
            const int i = order ? order[next->fetch_add(1, std::memory_order_relaxed)] : k;
            const int x0 = (i % columns) * side, y0 = (i / columns) * side;
            (*fn)(x0, y0, std::min(x0 + side, width), std::min(y0 + side, height));
        }
        tsanRelease(join);
    }
};

/// forTiles and forTilesInOrder: the grid's tiles, in the order given or row by row (order null).
template <class Fn>
void runTiles(int width, int height, int threads, const std::atomic<bool>* cancel, Fn& fn, int side, const int* order) {
    // More threads than TBB's workers (the cores) cannot run anyway; asking only earns a warning.
    int cores = tbb::this_task_arena::max_concurrency();
    int n = threads > 0 ? std::min(threads, cores) : cores;
    // An arena a pass, on purpose: its end lets the workers go to sleep, where a kept arena
    // (or the implicit one) keeps them spinning between passes (docs/performance.md, round five).
    tbb::task_arena arena(n);
    char fork = 0, join = 0;  // addresses only (ThreadSanitizer's fork and join)
    tsanRelease(&fork);
    std::atomic<int> next{0};
    using Body = TileBody<Fn>;
    const Body body(&fn, cancel, &fork, &join, order, &next, width, height, side);
    const int tiles = body.columns * ((height + side - 1) / side);
    arena.execute([&] {
        // simple_partitioner with grain 1: one tile a task.
        tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), body, tbb::simple_partitioner());
    });
    tsanAcquire(&join);
    if (cancel && cancel->load()) throw Interrupted();
}

}  // namespace detail

/// Runs fn(x0, y0, x1, y1) over the grid of side x side tiles (TILE unless given; the last
/// column and row are what is left) on `threads` threads (0 = all cores). Throws Interrupted
/// when `cancel` is set. The grid is fixed, so every pass over an image splits it alike.
/// (Halving the image as blocked_range2d does gave tiles of 20 x 22 pixels at 1280x720 for
/// side 32: less than half the rays a depth-pass call was sized for.)
template <class Fn>
void forTiles(int width, int height, int threads, const std::atomic<bool>* cancel, Fn&& fn, int side = TILE) {
    detail::runTiles(width, height, threads, cancel, fn, side, nullptr);
}

/// forTiles with the tiles taken in `order` (every tile index of the grid, row by row, once):
/// the threads take its tiles one after another, so that, the costliest first, the pass does not
/// end on one thread's costly last tile while the others wait. For passes whose tiles are
/// independent of each other (the bits are the same in any order).
template <class Fn>
void forTilesInOrder(int width, int height, int threads, const std::atomic<bool>* cancel, const std::vector<int>& order,
                     Fn&& fn, int side) {
    J4D_CHECK(order.size() == size_t((width + side - 1) / side) * size_t((height + side - 1) / side));
    detail::runTiles(width, height, threads, cancel, fn, side, order.data());
}

/// Runs fn on at most `threads` threads (0 = all cores), as forTiles counts them: the parallel
/// loops it makes outside any tile (the set's fits, core/parallel.h) then take no more cores than
/// the tiles do. At every core it runs fn as it is, in the implicit arena.
template <class Fn>
void onThreads(int threads, Fn&& fn) {
    const int cores = tbb::this_task_arena::max_concurrency();
    if (threads <= 0 || threads >= cores) {
        fn();
        return;
    }
    tbb::task_arena arena(threads);
    arena.execute(fn);
}

}  // namespace j4d
