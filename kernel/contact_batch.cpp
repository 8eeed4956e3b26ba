#include "contact_batch.hpp"

namespace mcdem {

namespace {

// Restrict parameters, because GCC honours restrict only there. Two loops: the test vectorises
// (gathers), the compaction cannot, and without branches it writes every item at the next place
// and only one within reach advances it. The test is the item loop's own first one, on the same
// bits (the separation's sign does not change its square), so that loop still decides which of
// the kept items touch.
std::size_t compact_within_reach(std::size_t items, const std::uint32_t* __restrict grain,
                                 const std::uint32_t* __restrict partner,
                                 const double* __restrict x, const double* __restrict y,
                                 const double* __restrict z, const double* __restrict radius,
                                 std::uint32_t* __restrict within,
                                 std::uint32_t* __restrict near_grain,
                                 std::uint32_t* __restrict near_partner,
                                 std::uint32_t* __restrict near_slot) {
  for (std::size_t k = 0; k < items; ++k) {
    const std::uint32_t i = grain[k], j = partner[k];
    const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
    const double reach = radius[i] + radius[j];
    within[k] = dx * dx + dy * dy + dz * dz < reach * reach;
  }
  std::size_t kept = 0;
  for (std::size_t k = 0; k < items; ++k) {
    near_grain[kept] = grain[k], near_partner[kept] = partner[k];
    near_slot[kept] = static_cast<std::uint32_t>(k);
    kept += within[k];
  }
  return kept;
}

} // namespace

// The kept items' springs move to near_spring and every slot is cleared: an entry out of reach
// has no spring, and evaluate_batch puts the evaluated ones back.
void ContactBatch::keep_within_reach(const Particles& p, Vec3* springs) {
  const std::size_t kept = compact_within_reach(
      size, row_grain, partner, p.x.data(), p.y.data(), p.z.data(), p.radius.data(), within.data(),
      near_grain.data(), near_partner.data(), near_slot.data());
  if (springs) {
    for (std::size_t k = 0; k < kept; ++k)
      near_spring[k] = springs[near_slot[k]];
    for (std::size_t k = 0; k < size; ++k)
      springs[k] = Vec3{};
  }
  size = kept;
  row_grain = near_grain.data(), partner = near_partner.data();
}

} // namespace mcdem
