#include "io/output/coordination.hpp"

namespace mcdem::io {

Coordination coordination(const std::vector<std::uint32_t>& first,
                          const std::vector<std::uint32_t>& partners,
                          const std::vector<std::uint32_t>& held) {
  Coordination out;
  if (first.size() < 2) return out;
  const std::size_t grains = first.size() - 1;
  // The grains' pairs, and with their held contacts the count the removal tests.
  std::vector<std::uint32_t> count(grains), bearing(grains);
  for (std::size_t i = 0; i < grains; ++i) {
    count[i] = first[i + 1] - first[i];
    bearing[i] = count[i] + (held.empty() ? 0 : held[i]);
  }
  out.all = static_cast<double>(partners.size()) / static_cast<double>(grains);
  std::vector<char> removed(grains, 0);
  std::vector<std::uint32_t> pending;
  for (std::uint32_t i = 0; i < grains; ++i)
    if (bearing[i] < fewest_load_bearing_contacts) pending.push_back(i), removed[i] = 1;
  while (!pending.empty()) {
    const std::uint32_t i = pending.back();
    pending.pop_back();
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) {
      const std::uint32_t j = partners[k];
      if (removed[j]) continue;
      --count[j];
      if (--bearing[j] < fewest_load_bearing_contacts) pending.push_back(j), removed[j] = 1;
    }
  }
  std::uint64_t kept = 0, contacts = 0;
  for (std::size_t i = 0; i < grains; ++i)
    if (!removed[i]) ++kept, contacts += count[i];
  out.rattlers = grains - kept;
  out.rattler_free = kept ? static_cast<double>(contacts) / static_cast<double>(kept) : 0.0;
  return out;
}

} // namespace mcdem::io
