#pragma once
// A parallel loop over an index range on TBB whose fork and join ThreadSanitizer is told about
// (core/tsan.h), for the loops outside the renderer's tiles (render/tiles.h).

#include <cstddef>
#include <type_traits>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/tsan.h"

namespace j4d {

namespace detail {

/// The parallel_for body. TBB copies it into every task it splits off on the splitting thread,
/// and the worker that steals a task reads the copy: the copy constructor releases the new
/// copy's address and every call acquires its own first, the hand-over TBB's deque makes.
template <class Fn>
struct RangeBody {
    Fn* fn;
    const char* fork;
    const char* join;

    RangeBody(Fn* f, const char* fk, const char* jn) : fn(f), fork(fk), join(jn) {
        tsanRelease(this);
    }
    RangeBody(const RangeBody& o) : fn((tsanAcquire(&o), o.fn)), fork(o.fork), join(o.join) {
        tsanRelease(this);
    }
    RangeBody& operator=(const RangeBody&) = delete;

    void operator()(const tbb::blocked_range<size_t>& r) const {
        tsanAcquire(this);
        tsanAcquire(fork);
        struct Done {
            const char* join;
            ~Done() { tsanRelease(join); }  // also when fn throws
        } done{join};
        (*fn)(r.begin(), r.end());
    }
};

}  // namespace detail

/// Runs fn(begin, end) over pieces of [lo, hi) of at most `grain` indices, on TBB's threads.
/// An exception from fn cancels the rest and is rethrown here once every piece has stopped.
template <class Fn>
void parallelRanges(size_t lo, size_t hi, size_t grain, Fn&& fn) {
    char fork = 0, join = 0;  // addresses only (ThreadSanitizer's fork and join)
    detail::tsanRelease(&fork);
    using Body = detail::RangeBody<std::remove_reference_t<Fn>>;
    const Body body(&fn, &fork, &join);
    struct Joined {
        const char* join;
        ~Joined() { detail::tsanAcquire(join); }
    } joined{&join};
    // simple_partitioner (pieces of `grain`, as forTiles takes tiles): the auto partitioner's
    // stealing check reads a counter TBB sets in its uninstrumented library (a TSan report).
    tbb::parallel_for(tbb::blocked_range<size_t>(lo, hi, grain), body, tbb::simple_partitioner());
}

}  // namespace j4d
