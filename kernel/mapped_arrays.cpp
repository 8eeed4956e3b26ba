#include "kernel/mapped_arrays.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <new>
#include <string>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <sys/mman.h>
#include <unistd.h>

namespace mcdem {

namespace {
constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

std::uintptr_t round_up(std::uintptr_t value, std::size_t multiple) {
  return (value + multiple - 1) / multiple * multiple;
}

std::size_t whole_pages(std::size_t bytes) {
  static const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  return round_up(bytes, page);
}
} // namespace

bool huge_pages_on_request(const char* transparent_hugepage_enabled) {
  // The selected mode is the bracketed one.
  return std::strstr(transparent_hugepage_enabled, "[always]") ||
         std::strstr(transparent_hugepage_enabled, "[madvise]");
}

bool large_arrays_mapped() {
  static const bool mapped = [] {
    std::ifstream file("/sys/kernel/mm/transparent_hugepage/enabled");
    const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    return huge_pages_on_request(text.c_str());
  }();
  return mapped;
}

void* map_array(std::size_t bytes) {
  const std::size_t length = whole_pages(bytes);
  // Over-map by one huge page and cut back to a boundary: mmap aligns to the small page only.
  const std::size_t mapped = length + huge_page_bytes;
  void* base = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (base == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(base);
  const std::uintptr_t aligned = round_up(start, huge_page_bytes);
  if (aligned > start) munmap(base, aligned - start);
  const std::uintptr_t end = start + mapped, used_end = aligned + length;
  if (end > used_end) munmap(reinterpret_cast<void*>(used_end), end - used_end);
  void* array = reinterpret_cast<void*>(aligned);
#ifdef MADV_HUGEPAGE
  // Only advice: where the system gives no such pages the array works in small ones.
  madvise(array, length, MADV_HUGEPAGE);
#endif
#ifdef MADV_POPULATE_WRITE
  // The tail's small pages faulted in by one call rather than one fault each: on a
  // paravirtualised machine a fault is a few microseconds, and a 10⁵-grain rebuild's tails took
  // about a thousand. Where the system lacks the call (Linux before 5.14) they fault as before.
  const std::size_t huge_part = length / huge_page_bytes * huge_page_bytes;
  if (length > huge_part)
    madvise(static_cast<char*>(array) + huge_part, length - huge_part, MADV_POPULATE_WRITE);
#endif
  return array;
}

void unmap_array(void* pointer, std::size_t bytes) noexcept {
  munmap(pointer, whole_pages(bytes));
}

void give_back_free_heap() noexcept {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

} // namespace mcdem
