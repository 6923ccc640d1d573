#include "core/huge_pages.h"

#include <new>
#include <sys/mman.h>

namespace j4d {

void* allocateHuge(size_t bytes) {
    constexpr size_t HUGE_PAGE = size_t(1) << 21;
    void* p = nullptr;
    if (bytes >= HUGE_MIN_BYTES) {
        size_t rounded = (bytes + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
        p = std::aligned_alloc(HUGE_PAGE, rounded);
        if (p) ::madvise(p, rounded, MADV_HUGEPAGE);
    } else {
        p = std::malloc(bytes ? bytes : 1);
    }
    if (!p) throw std::bad_alloc();
    return p;
}

}  // namespace j4d
