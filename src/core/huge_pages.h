#pragma once
// Big buffers on transparent huge pages: a fresh 4 KiB page costs a page fault, which a 2 MiB page
// takes once for 512 of them.

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>

namespace j4d {

/// An allocator that asks the kernel for transparent huge pages on big blocks: first touching
/// a fresh 720p frame buffer costs tens of milliseconds in 4 KiB page faults otherwise. Its
/// vectors' resize() leaves new elements uninitialised (default-initialised, as `new float[n]`):
/// the renderer writes every pixel itself, and a memset of a fresh frame only faulted its pages
/// in before the tiles wrote them (on one thread, where the tiles run on all).
template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}
    T* allocate(size_t n);
    void deallocate(T* p, size_t) { std::free(p); }
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const {
        return true;
    }
};

/// The smallest block allocateHuge puts on huge pages (rounded up to 2 MiB): a fresh 4 KiB page
/// costs a fault, and a 720p frame's byte-a-pixel buffers (900 KB) took 225 of them each where one
/// 2 MiB page takes one.
constexpr size_t HUGE_MIN_BYTES = size_t(512) << 10;

void* allocateHuge(size_t bytes);

template <class T>
T* HugePageAllocator<T>::allocate(size_t n) {
    return static_cast<T*>(allocateHuge(n * sizeof(T)));
}

/// This thread's T, value-initialised on first use in memory from allocateHuge and kept for the
/// thread's life: a pass's scratch of some 0.5-2 MB a thread takes one huge-page fault, where a
/// heap block took one a 4 KiB page.
template <class T>
T& threadScratch() {
    static_assert(alignof(T) <= alignof(std::max_align_t) || sizeof(T) >= HUGE_MIN_BYTES,
                  "allocateHuge aligns small blocks as malloc does");
    struct Free {
        void operator()(T* p) const {
            p->~T();
            std::free(p);
        }
    };
    thread_local std::unique_ptr<T, Free> kept;
    if (!kept) kept.reset(::new (allocateHuge(sizeof(T))) T());
    return *kept;
}

}  // namespace j4d
