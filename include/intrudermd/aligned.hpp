#pragma once
// Cache-line aligned storage for the structure-of-arrays particle data: aligned loads in the
// kernels, and per-thread slices that never share a line (no false sharing).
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
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{kCacheLine}));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t{kCacheLine}); }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const noexcept { return true; }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;
using Array = AlignedVector<double>;

// Pads a count so that consecutive slices of doubles start on separate cache lines.
inline std::size_t padded(std::size_t n) {
  constexpr std::size_t per_line = kCacheLine / sizeof(double);
  return (n + per_line - 1) / per_line * per_line;
}

}  // namespace imd
