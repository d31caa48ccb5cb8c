#pragma once

#include <cstddef>
#include <vector>

namespace floorscan {

// Asks for transparent huge pages on the whole 2 MiB pages inside [data, data + bytes). Most of a
// large binary load is otherwise the kernel faulting the destination in 4 KiB pages (measured in
// BENCHMARKS.md, "Readers"). A hint only: without THP it changes nothing.
void advise_huge_pages(void* data, std::size_t bytes);

// Reserves `count` elements and advises huge pages on the new buffer.
template <typename T>
void reserve_huge(std::vector<T>& v, std::size_t count) {
    v.reserve(count);
    advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace floorscan
