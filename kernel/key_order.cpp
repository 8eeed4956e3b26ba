#include "key_order.hpp"

#include "first_touch.hpp"
#include "parallel.hpp"

#include <algorithm>
#include <vector>

namespace mcdem {

namespace {
// Eleven bits of digit keep a range's histogram (8 KiB) in the L1 cache.
constexpr unsigned largest_digit_bits = 11;
} // namespace

KeyOrder order_by_key(const AlignedVector<std::uint32_t>& keys, unsigned bits) {
  const std::size_t n = keys.size();
  const unsigned passes = std::max(1u, (bits + largest_digit_bits - 1) / largest_digit_bits);
  const unsigned digit_bits = std::max(1u, (bits + passes - 1) / passes);
  const std::size_t buckets = std::size_t{1} << digit_bits;
  const std::size_t range = range_per_thread(n), ranges = (n + range - 1) / range;

  KeyOrder in, out;
  resize_for_parallel_fill(in.index, n), resize_for_parallel_fill(in.key, n);
  resize_for_parallel_fill(out.index, n), resize_for_parallel_fill(out.key, n);
  parallel_for(n, [&](std::size_t i) {
    in.index[i] = static_cast<std::uint32_t>(i);
    in.key[i] = keys[i];
  });
  std::vector<std::uint32_t> start(ranges * buckets);
  for (unsigned pass = 0; pass < passes; ++pass) {
    const unsigned shift = pass * digit_bits;
    const auto digit = [&](std::uint32_t key) { return (key >> shift) & (buckets - 1); };
    parallel_for_ranges(n, range, [&](std::size_t first, std::size_t last) {
      std::uint32_t* count = start.data() + first / range * buckets;
      std::fill(count, count + buckets, 0u);
      for (std::size_t k = first; k < last; ++k)
        ++count[digit(in.key[k])];
    });
    std::uint32_t running = 0;
    for (std::size_t d = 0; d < buckets; ++d)
      for (std::size_t r = 0; r < ranges; ++r) {
        const std::uint32_t count = start[r * buckets + d];
        start[r * buckets + d] = running;
        running += count;
      }
    parallel_for_ranges(n, range, [&](std::size_t first, std::size_t last) {
      std::uint32_t* place = start.data() + first / range * buckets;
      for (std::size_t k = first; k < last; ++k) {
        const std::uint32_t p = place[digit(in.key[k])]++;
        out.key[p] = in.key[k];
        out.index[p] = in.index[k];
      }
    });
    std::swap(in, out);
  }
  return in;
}

} // namespace mcdem
