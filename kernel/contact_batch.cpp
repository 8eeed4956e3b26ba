#include "contact_batch.hpp"

#include <algorithm>
#include <cmath>

namespace mcdem {

namespace {

// Restrict parameters, because GCC honours restrict only there. One scalar loop: it loads each
// pair's centres and radii once and writes, for every item at the next place (only one within
// reach advances it, so there is no branch), what the law needs of them in canonical order: the
// separation b − a and both radii. The vector loop then reads those in order instead of
// gathering eight values per item, and gathers are slow on this machine's cores (a vectorised
// version of this test with gathers was slower too, README "Performance"). The test is the
// item loop's first one, on the same bits (the separation's sign does not change its square),
// so that loop still decides which of the kept items touch.
std::size_t compact_within_reach(std::size_t items, const std::uint32_t* __restrict grain,
                                 const std::uint32_t* __restrict partner,
                                 const double* __restrict x, const double* __restrict y,
                                 const double* __restrict z, const double* __restrict radius,
                                 std::uint32_t* __restrict near_grain,
                                 std::uint32_t* __restrict near_partner,
                                 std::uint32_t* __restrict near_slot, NearGeometry& near) {
  double* __restrict sx = near.sx.data();
  double* __restrict sy = near.sy.data();
  double* __restrict sz = near.sz.data();
  double* __restrict ra = near.ra.data();
  double* __restrict rb = near.rb.data();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < items; ++k) {
    const std::uint32_t i = grain[k], j = partner[k];
    const bool i_is_a = i < j;
    const std::uint32_t a = i_is_a ? i : j, b = i_is_a ? j : i;
    const double dx = x[b] - x[a], dy = y[b] - y[a], dz = z[b] - z[a];
    const double radius_a = radius[a], radius_b = radius[b];
    const double reach = radius_a + radius_b;
    near_grain[kept] = i, near_partner[kept] = j;
    near_slot[kept] = static_cast<std::uint32_t>(k);
    sx[kept] = dx, sy[kept] = dy, sz[kept] = dz, ra[kept] = radius_a, rb[kept] = radius_b;
    kept += dx * dx + dy * dy + dz * dz < reach * reach;
  }
  return kept;
}

// δ_eff of every item, as the law will see it, and whether it touches; under lagged coupling
// also the probes' change of δ_eff and induced overlap, stored for every item so that no load
// sits behind the candidate test (GCC cannot vectorise a masked gather).
template <bool lagged>
void item_effective_overlaps(std::size_t items, const std::uint32_t* __restrict grain,
                             const std::uint32_t* __restrict partner,
                             const std::uint32_t* __restrict entry, const double* __restrict radius,
                             const double* __restrict stage_overlap,
                             const double* __restrict induced_sum,
                             const std::uint32_t* __restrict mirror,
                             const double* __restrict last_effective, double gap,
                             double* __restrict effective, double* __restrict induced,
                             double* __restrict overlap_change, std::uint32_t* __restrict touches) {
  for (std::size_t k = 0; k < items; ++k) {
    const std::uint32_t s = entry[k];
    double overlap = last_effective[s];
    if constexpr (lagged) {
      const std::uint32_t i = grain[k], j = partner[k];
      const double geometric = stage_overlap[s];
      const double own = induced_sum[s], partners = induced_sum[mirror[s]];
      const double induced_overlap = i < j ? own + partners : partners + own;
      const double target = geometric + induced_overlap;
      const bool candidate = geometric > -gap;
      const double smaller_radius = radius[i] < radius[j] ? radius[i] : radius[j];
      induced[k] = candidate ? induced_overlap : 0.0; // 0 cannot raise the probes' maximum
      overlap_change[k] = candidate ? std::abs(target - overlap) / smaller_radius : 0.0;
      overlap = candidate ? target : geometric;
    }
    effective[k] = overlap;
    touches[k] = overlap > 0.0;
  }
}

// Branch-free, as in compact_within_reach.
std::size_t
compact_touching(std::size_t items, const std::uint32_t* __restrict grain,
                 const std::uint32_t* __restrict partner, const std::uint32_t* __restrict entry,
                 const std::uint32_t* __restrict touches, const double* __restrict effective,
                 std::uint32_t* __restrict near_grain, std::uint32_t* __restrict near_partner,
                 std::uint32_t* __restrict near_slot, std::uint32_t* __restrict near_entry,
                 double* __restrict near_effective) {
  std::size_t kept = 0;
  for (std::size_t k = 0; k < items; ++k) {
    near_grain[kept] = grain[k], near_partner[kept] = partner[k];
    near_slot[kept] = static_cast<std::uint32_t>(k);
    near_entry[kept] = entry[k];
    near_effective[kept] = effective[k];
    kept += touches[k];
  }
  return kept;
}

// The kept items' springs move to near_spring and every slot is cleared: an item not kept has no
// spring, and restore_kept puts the evaluated ones back.
void move_kept_springs(std::size_t items, std::size_t kept, const std::uint32_t* near_slot,
                       Vec3* springs, Vec3* near_spring) {
  if (!springs) return;
  for (std::size_t k = 0; k < kept; ++k)
    near_spring[k] = springs[near_slot[k]];
  for (std::size_t k = 0; k < items; ++k)
    springs[k] = Vec3{};
}

} // namespace

// The kept items' springs move to near_spring and every slot is cleared: an entry out of reach
// has no spring, and evaluate_batch puts the evaluated ones back.
void ContactBatch::keep_within_reach(const Particles& p, Vec3* springs) {
  const std::size_t kept = compact_within_reach(
      size, row_grain, partner, p.x.data(), p.y.data(), p.z.data(), p.radius.data(),
      near_grain.data(), near_partner.data(), near_slot.data(), near_geometry);
  move_kept_springs(size, kept, near_slot.data(), springs, near_spring.data());
  size = kept;
  row_grain = near_grain.data(), partner = near_partner.data();
}

void ContactBatch::keep_touching(const Particles& p, const MultiContactRows& rows, bool lagged,
                                 double gap, Vec3* springs) {
  // Under iterated coupling the sweeps have set δ_eff already: the items read it as it is.
  const auto set_effective =
      lagged ? item_effective_overlaps<true> : item_effective_overlaps<false>;
  set_effective(size, row_grain, partner, entry, p.radius.data(), rows.overlap.data(),
                rows.induced_sum.data(), rows.mirror.data(), rows.effective_overlap.data(), gap,
                effective.data(), induced.data(), overlap_change.data(), within.data());
  const std::size_t kept = compact_touching(
      size, row_grain, partner, entry, within.data(), effective.data(), near_grain.data(),
      near_partner.data(), near_slot.data(), near_entry.data(), near_effective.data());
  move_kept_springs(size, kept, near_slot.data(), springs, near_spring.data());
  size = kept;
  row_grain = near_grain.data(), partner = near_partner.data(), entry = near_entry.data();
}

void ContactBatch::restore_kept(Vec3* springs, bool with_elastic) {
  if (springs)
    for (std::size_t k = 0; k < size; ++k)
      springs[near_slot[k]] = near_spring[k];
  if (!with_elastic) return;
  std::fill_n(elastic.data(), taken.size, 0.0);
  for (std::size_t k = 0; k < size; ++k)
    elastic[near_slot[k]] = near_elastic[k];
}

} // namespace mcdem
