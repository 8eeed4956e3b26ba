#include "space_filling_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcdem {

namespace {
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x3ff;
  v = (v | (v << 16)) & 0x30000ff;
  v = (v | (v << 8)) & 0x300f00f;
  v = (v | (v << 4)) & 0x30c30c3;
  v = (v | (v << 2)) & 0x9249249;
  return v;
}
} // namespace

std::vector<std::uint32_t> space_filling_order(const Particles& p) {
  const std::size_t n = p.size();
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  const AlignedVector<double>* coords[3] = {&p.x, &p.y, &p.z};
  for (int a = 0; a < 3; ++a)
    for (double v : *coords[a])
      lo[a] = std::min(lo[a], v), hi[a] = std::max(hi[a], v);
  std::vector<std::uint64_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const double span = hi[a] - lo[a];
      const double unit = span > 0.0 ? ((*coords[a])[i] - lo[a]) / span : 0.0;
      const double clamped = std::isfinite(unit) ? std::clamp(unit, 0.0, 1.0) : 0.0;
      const auto q = static_cast<std::uint64_t>(clamped * 1023.0);
      code |= spread_bits(q) << a;
    }
    keys[i] = (code << 32) | i;
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k)
    order[k] = static_cast<std::uint32_t>(keys[k] & 0xffffffffu);
  return order;
}

} // namespace mcdem
