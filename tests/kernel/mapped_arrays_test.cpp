// Large arrays mapped on their own (kernel/mapped_arrays.hpp): where they start, that they hold
// their values across a vector's growth from the heap into a mapping, and that freeing one gives
// its memory back to the system, which is why they are mapped.
#include "kernel/aligned_vector.hpp"
#include "kernel/mapped_arrays.hpp"
#include "kernel/tuning.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <unistd.h>
#include <vector>

using namespace mcdem;

namespace {
constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

// The process's resident memory now [bytes], from /proc/self/statm (Linux).
std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t total_pages = 0, resident_pages = 0;
  statm >> total_pages >> resident_pages;
  return resident_pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}
} // namespace

TEST(MappedArrays, StartOnAHugePageBoundaryAndAreZeroAndWritableToTheEnd) {
  // An odd length: the last small page is partly used.
  const std::size_t bytes = 3 * huge_page_bytes + 12345;
  auto* array = static_cast<unsigned char*>(map_array(bytes));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(array) % huge_page_bytes, 0u);
  std::size_t nonzero = 0;
  for (std::size_t k = 0; k < bytes; k += 4096)
    nonzero += array[k] != 0;
  EXPECT_EQ(nonzero + array[bytes - 1], 0u);
  array[0] = 1, array[bytes - 1] = 2; // would fault if the mapping were cut short
  EXPECT_EQ(array[0] + array[bytes - 1], 3);
  unmap_array(array, bytes);
}

TEST(MappedArrays, OnlyWhereTheSystemGivesHugePagesOnRequest) {
  // The three settings of /sys/kernel/mm/transparent_hugepage/enabled, and a system without it.
  EXPECT_TRUE(huge_pages_on_request("[always] madvise never\n"));
  EXPECT_TRUE(huge_pages_on_request("always [madvise] never\n"));
  EXPECT_FALSE(huge_pages_on_request("always madvise [never]\n"));
  EXPECT_FALSE(huge_pages_on_request(""));
}

TEST(MappedArrays, AVectorKeepsItsValuesWhenItGrowsIntoAMapping) {
  // Below the threshold the vector is on the heap; each growth past it moves the values into a
  // larger mapping and frees the smaller one with the size it was made with.
  const std::size_t heap_count = tuning::mapped_array_bytes / sizeof(double) / 4;
  AlignedVector<double> values(heap_count);
  std::iota(values.begin(), values.end(), 0.0);
  for (std::size_t k = heap_count; k < 5 * heap_count; ++k)
    values.push_back(static_cast<double>(k));
  ASSERT_GE(values.capacity() * sizeof(double), tuning::mapped_array_bytes);
  std::size_t wrong = 0;
  for (std::size_t k = 0; k < values.size(); ++k)
    wrong += values[k] != static_cast<double>(k);
  EXPECT_EQ(wrong, 0u);
}

TEST(MappedArrays, FreeingThemGivesTheirMemoryBack) {
  if (!large_arrays_mapped())
    GTEST_SKIP() << "transparent huge pages are off: arrays stay on the heap";
  // glibc maps a large block itself, and once such a block (up to 32 MiB) is freed serves blocks
  // up to its size from the heap, whose freed pages it keeps: what a rebuild's arrays met.
  {
    std::vector<char> large(24 << 20);
    large[0] = 1;
  }
  constexpr std::size_t bytes = 8 << 20, count = 4;
  const std::size_t before = resident_bytes();
  {
    std::vector<AlignedVector<char>> arrays(count);
    for (auto& array : arrays) {
      array.resize(bytes);
      for (std::size_t k = 0; k < bytes; k += 4096)
        array[k] = 1;
    }
    // Every page was touched: all of them are resident (a few MB of slack for the rest of the
    // process, which may free or touch memory of its own meanwhile).
    EXPECT_GT(resident_bytes(), before + count * bytes - (4 << 20));
  }
  // Kept on the heap, all 32 MiB would stay. AddressSanitizer keeps the shadow it wrote for the
  // mappings, an eighth of their size.
  EXPECT_LT(resident_bytes(), before + (4 << 20) + count * bytes / 8);
}
