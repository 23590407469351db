#pragma once
// Cache-line aligned storage for the structure-of-arrays particle data: aligned loads in the
// kernels, and arrays that share no line with other data (no false sharing). Arrays of 2 MB and
// more are aligned to 2 MB and offered to the kernel as transparent huge pages (madvise): the
// force loop's gathers from a million particles otherwise miss the TLB on most partners.
#include <sys/mman.h>

#include <cstddef>
#include <new>
#include <vector>

namespace imd {

inline constexpr std::size_t kCacheLine = 64;

template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) noexcept {}
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  static std::align_val_t alignment(std::size_t bytes) {
    return std::align_val_t{bytes >= kHugePage ? kHugePage : kCacheLine};
  }
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    void* p = ::operator new(bytes, alignment(bytes));
    if (bytes >= kHugePage)
      ::madvise(p, bytes / kHugePage * kHugePage, MADV_HUGEPAGE);  // a hint: failure is harmless
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept { ::operator delete(p, alignment(n * sizeof(T))); }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;
using Array = AlignedVector<double>;

}  // namespace imd
