#pragma once
// Particle and contact arrays start on a cache line, so vector loads never straddle two lines
// and per-thread blocks of an array never share a line at their start.
#include <cstddef>
#include <new>
#include <vector>

namespace mcdem {

inline constexpr std::size_t cache_line_bytes = 64;

template <class T> struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U> constexpr CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}

  T* allocate(std::size_t count) {
    return static_cast<T*>(::operator new (count * sizeof(T), std::align_val_t{cache_line_bytes}));
  }
  void deallocate(T* pointer, std::size_t) noexcept {
    ::operator delete (pointer, std::align_val_t{cache_line_bytes});
  }
  template <class U> bool operator==(const CacheAlignedAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T> using AlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

template <class T> std::size_t capacity_bytes(const AlignedVector<T>& v) {
  return v.capacity() * sizeof(T);
}

} // namespace mcdem
