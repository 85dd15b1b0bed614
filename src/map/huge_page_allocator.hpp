#pragma once
// An allocator for the per-cell arrays of the grids (tens of megabytes, written once over
// their whole length). Touching fresh memory costs one page fault per 4 KiB page, and on a
// virtual machine a fault costs more than the writes it serves; asking the kernel for
// transparent huge pages (2 MiB) cuts the faults 512-fold. Small arrays, and systems other
// than Linux, get plain operator new. The advice is per allocation: no process-wide setting
// changes.

#include <cstddef>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace skelgraph::map_detail {

template <class T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  static constexpr std::size_t kHugePage = std::size_t(2) << 20;
  /// Below this an allocation spans too few huge pages to be worth the alignment.
  static constexpr std::size_t kMinBytes = std::size_t(4) << 20;

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kMinBytes) {
      const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
      void* p = ::operator new(rounded, std::align_val_t(kHugePage));
      // Only advice: without transparent huge pages the memory is plain pages.
      ::madvise(p, rounded, MADV_HUGEPAGE);
      return static_cast<T*>(p);
    }
#endif
    return static_cast<T*>(::operator new(bytes, std::align_val_t(alignof(T))));
  }

  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kMinBytes) {
      ::operator delete(p, std::align_val_t(kHugePage));
      return;
    }
#endif
    ::operator delete(p, std::align_val_t(alignof(T)));
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace skelgraph::map_detail
