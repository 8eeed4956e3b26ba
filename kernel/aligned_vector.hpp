#pragma once
// Particle and contact arrays start on a cache line, so vector loads never straddle two lines
// and per-thread blocks of an array never share a line at their start.
//
// First touch: an operating system places a page of memory on the socket of the thread that
// first writes it, so a large array must be first written by the threads that use it, each its
// own static range of the parallel loops (kernel/parallel.hpp). vector(n) and resize(n) therefore
// leave elements of a trivially copyable type (numbers, Vec3) unwritten here, so the pages stay
// untouched, and the large arrays are filled by a parallel loop afterwards
// (kernel/first_touch.hpp); a serial fill, assign(n, value) or vector(n, value), would place the
// whole array on the socket of the calling thread. Give resize a value where the new elements
// are read before they are written.
//
// Large blocks are mapped from the operating system and unmapped when freed. Through malloc they
// would be heap memory once its adaptive threshold has grown past them (glibc raises it to the
// size of each mapped block freed), and freed heap memory stays resident: a rebuild, which holds
// the old and the new list side by side, would leave the process at its highest footprint for
// good, and reuse pages that one thread first touched for another thread's range. (Not under
// AddressSanitizer, which checks only what malloc hands out.)
#include <cstddef>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__unix__) && !defined(__SANITIZE_ADDRESS__)
#include <sys/mman.h>
#endif

namespace mcdem {

inline constexpr std::size_t cache_line_bytes = 64;
// Blocks from this size on (an array of 32 768 doubles) get a mapping of their own.
inline constexpr std::size_t mapped_block_bytes = std::size_t{256} << 10;

template <class T> struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U> constexpr CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}

  T* allocate(std::size_t count) {
    if (count > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_alloc();
    const std::size_t bytes = count * sizeof(T);
#if defined(__unix__) && !defined(__SANITIZE_ADDRESS__)
    if (bytes >= mapped_block_bytes) {
      void* block =
          mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (block == MAP_FAILED) throw std::bad_alloc();
      return static_cast<T*>(block); // page-aligned
    }
#endif
    return static_cast<T*>(::operator new (bytes, std::align_val_t{cache_line_bytes}));
  }
  void deallocate(T* pointer, std::size_t count) noexcept {
#if defined(__unix__) && !defined(__SANITIZE_ADDRESS__)
    if (count * sizeof(T) >= mapped_block_bytes) {
      munmap(pointer, count * sizeof(T));
      return;
    }
#endif
    ::operator delete (pointer, std::align_val_t{cache_line_bytes});
  }
  // Writes nothing for a trivially copyable type, whose objects the allocation creates
  // (see first touch above).
  template <class U>
  void construct(U* pointer) noexcept(std::is_nothrow_default_constructible_v<U>) {
    if constexpr (!(std::is_trivially_copyable_v<U> && std::is_trivially_destructible_v<U>))
      ::new (static_cast<void*>(pointer)) U;
  }
  template <class U, class... Args> void construct(U* pointer, Args&&... args) {
    ::new (static_cast<void*>(pointer)) U(std::forward<Args>(args)...);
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
