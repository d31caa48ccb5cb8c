#include "floorscan/core/memory.h"

#include <sys/mman.h>

#include <cstdint>

namespace floorscan {

void advise_huge_pages(void* data, std::size_t bytes) {
    constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
    const auto address = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t begin = (address + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t end = (address + bytes) & ~(kHugePage - 1);
    // The pointer as data plus an offset: one made from an integer defeats alias analysis.
    if (end > begin)
        ::madvise(static_cast<char*>(data) + (begin - address), end - begin, MADV_HUGEPAGE);
}

}  // namespace floorscan
