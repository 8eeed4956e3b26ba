#include "kernel/contact_batch.hpp"

#include "kernel/tuning.hpp"

#include <algorithm>
#include <cmath>

namespace mcdem {

namespace {

constexpr std::size_t prefetch_distance = tuning::partner_prefetch_distance;

std::uint32_t partner_ahead(std::size_t k, std::size_t items, const std::uint32_t* partner) {
  return k + prefetch_distance < items ? partner[k + prefetch_distance] : partner[k];
}

template <class... Arrays> void prefetch(std::uint32_t grain, const Arrays*... arrays) {
  (__builtin_prefetch(arrays + grain), ...);
}

// Restrict parameters, because GCC honours restrict only there. One scalar loop (a compaction
// does not vectorise), without branches: it writes every item at the next place and only one
// within reach advances it. It loads each pair's centres and radii once, for the test and for
// the kept pairs. The test is the item loop's first one, on the same bits (the separation's sign
// does not change its square), so that loop still decides which of the kept items touch.
// Items [first, last) are kept from position `kept` on; returns where the next would go.
enum class Image { none, untilted, tilted }; // which nearest image a run of items takes

template <Image image>
std::size_t
compact_within_reach(const Domain& domain, std::size_t first, std::size_t last, std::size_t kept,
                     const std::uint32_t* __restrict grain, const std::uint32_t* __restrict partner,
                     const double* __restrict x, const double* __restrict y,
                     const double* __restrict z, const double* __restrict radius,
                     std::uint32_t* __restrict near_grain, std::uint32_t* __restrict near_partner,
                     std::uint32_t* __restrict near_slot, double* __restrict sx,
                     double* __restrict sy, double* __restrict sz, double* __restrict ra,
                     double* __restrict rb) {
  for (std::size_t k = first; k < last; ++k) {
    const std::uint32_t i = grain[k], j = partner[k];
    prefetch(partner_ahead(k, last, partner), x, y, z, radius);
    const std::uint32_t a = i < j ? i : j, b = i < j ? j : i;
    double dx = x[b] - x[a], dy = y[b] - y[a], dz = z[b] - z[a];
    if constexpr (image != Image::none) {
      const Vec3 shortest = image == Image::tilted ? domain.minimum_image({dx, dy, dz})
                                                   : domain.minimum_image_untilted({dx, dy, dz});
      dx = shortest.x, dy = shortest.y, dz = shortest.z;
    }
    const double radius_a = radius[a], radius_b = radius[b];
    const double reach = radius_a + radius_b;
    near_grain[kept] = i, near_partner[kept] = j;
    near_slot[kept] = static_cast<std::uint32_t>(k);
    sx[kept] = dx, sy[kept] = dy, sz[kept] = dz, ra[kept] = radius_a, rb[kept] = radius_b;
    kept += dx * dx + dy * dy + dz * dz < reach * reach;
  }
  return kept;
}

// The kept pairs' motion, in canonical order. Kept scalar (GCC would gather): see KeptPairs.
[[gnu::optimize("no-tree-vectorize")]] void
copy_kept_motion(std::size_t kept, const std::uint32_t* __restrict grain,
                 const std::uint32_t* __restrict partner, const Particles& p, bool with_velocity,
                 bool with_spin, KeptPairs& pairs) {
  if (!with_velocity && !with_spin) return;
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict vz = p.vz.data();
  const double* __restrict wx = p.wx.data();
  const double* __restrict wy = p.wy.data();
  const double* __restrict wz = p.wz.data();
  const double* __restrict inverse_mass = p.inv_mass.data();
  double* __restrict dvx = pairs.dvx.data();
  double* __restrict dvy = pairs.dvy.data();
  double* __restrict dvz = pairs.dvz.data();
  double* __restrict wax = pairs.wax.data();
  double* __restrict way = pairs.way.data();
  double* __restrict waz = pairs.waz.data();
  double* __restrict wbx = pairs.wbx.data();
  double* __restrict wby = pairs.wby.data();
  double* __restrict wbz = pairs.wbz.data();
  double* __restrict inverse_mass_a = pairs.inverse_mass_a.data();
  double* __restrict inverse_mass_b = pairs.inverse_mass_b.data();
  for (std::size_t k = 0; k < kept; ++k) {
    const std::uint32_t i = grain[k], j = partner[k];
    const std::uint32_t ahead = partner_ahead(k, kept, partner);
    if (with_velocity) prefetch(ahead, vx, vy, vz, inverse_mass);
    if (with_spin) prefetch(ahead, wx, wy, wz);
    const std::uint32_t a = i < j ? i : j, b = i < j ? j : i;
    if (with_velocity) {
      dvx[k] = vx[a] - vx[b], dvy[k] = vy[a] - vy[b], dvz[k] = vz[a] - vz[b];
      inverse_mass_a[k] = inverse_mass[a], inverse_mass_b[k] = inverse_mass[b];
    }
    if (with_spin) {
      wax[k] = wx[a], way[k] = wy[a], waz[k] = wz[a];
      wbx[k] = wx[b], wby[k] = wy[b], wbz[k] = wz[b];
    }
  }
}

// In a deforming cell the velocities are relative to the affine flow, whose share of v_a − v_b is
// −G (x_b − x_a). A pass of its own over the kept pairs, which vectorises: in the scalar copy of
// their motion its arithmetic took a fifth of the copy's time.
void subtract_flow_share(std::size_t kept, const VelocityGradient& flow,
                         const double* __restrict sx, const double* __restrict sy,
                         const double* __restrict sz, double* __restrict dvx,
                         double* __restrict dvy, double* __restrict dvz) {
  for (std::size_t k = 0; k < kept; ++k) {
    const Vec3 flow_share = flow * Vec3{sx[k], sy[k], sz[k]};
    dvx[k] -= flow_share.x, dvy[k] -= flow_share.y, dvz[k] -= flow_share.z;
  }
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

// The kept items' springs (or normal states) move to near_spring and every slot is cleared: an
// item not kept has no spring, and restore_kept puts the evaluated ones back.
template <class T>
void move_kept_springs(std::size_t items, std::size_t kept, const std::uint32_t* near_slot,
                       T* springs, T* near_spring) {
  if (!springs) return;
  for (std::size_t k = 0; k < kept; ++k)
    near_spring[k] = springs[near_slot[k]];
  for (std::size_t k = 0; k < items; ++k)
    springs[k] = T{};
}

} // namespace

// The kept items' springs move to near_spring and every slot is cleared: an entry out of reach
// has no spring, and evaluate_batch puts the evaluated ones back.
void ContactBatch::keep_within_reach(const Particles& p, const Domain& domain,
                                     const BatchGrains& grains, Vec3* springs,
                                     double* normal_states, bool with_velocity, bool with_spin) {
  KeptPairs& pairs = kept.pairs;
  const auto compact = [&]<Image image>(std::size_t first, std::size_t last, std::size_t at) {
    return compact_within_reach<image>(
        domain, first, last, at, taken.grain, taken.partner, p.x.data(), p.y.data(), p.z.data(),
        p.radius.data(), kept.grain.data(), kept.partner.data(), kept.slot.data(), pairs.sx.data(),
        pairs.sy.data(), pairs.sz.data(), pairs.ra.data(), pairs.rb.data());
  };
  if (!grains.across) {
    kept.size = compact.template operator()<Image::none>(0, taken.size, 0);
  } else {
    // Runs of grains that have, or have not, a partner through a face: only the first's items
    // take the nearest image. The runs are found grain by grain, a grain's items being
    // consecutive, rather than item by item.
    const std::uint32_t* offsets = grains.item_offsets;
    const bool tilted = domain.tilted();
    std::size_t at = 0;
    for (std::size_t first = 0; first < grains.count;) {
      const std::uint8_t shifted = grains.across[first];
      std::size_t last = first + 1;
      while (last < grains.count && grains.across[last] == shifted)
        ++last;
      const std::size_t first_item = offsets[first] - offsets[0];
      const std::size_t last_item = offsets[last] - offsets[0];
      if (!shifted)
        at = compact.template operator()<Image::none>(first_item, last_item, at);
      else if (tilted)
        at = compact.template operator()<Image::tilted>(first_item, last_item, at);
      else
        at = compact.template operator()<Image::untilted>(first_item, last_item, at);
      first = last;
    }
    kept.size = at;
  }
  move_kept_springs(taken.size, kept.size, kept.slot.data(), springs, kept.spring.data());
  move_kept_springs(taken.size, kept.size, kept.slot.data(), normal_states,
                    kept.normal_state.data());
  copy_kept_motion(kept.size, kept.grain.data(), kept.partner.data(), p, with_velocity, with_spin,
                   pairs);
  if (with_velocity && domain.deforming())
    subtract_flow_share(kept.size, domain.gradient, pairs.sx.data(), pairs.sy.data(),
                        pairs.sz.data(), pairs.dvx.data(), pairs.dvy.data(), pairs.dvz.data());
}

void ContactBatch::keep_touching(const Particles& p, const MultiContactRows& rows, bool lagged,
                                 double gap, Vec3* springs, double* normal_states,
                                 bool with_velocity, bool with_spin) {
  // Under iterated coupling the sweeps have set δ_eff already: the items read it as it is.
  const auto set_effective =
      lagged ? item_effective_overlaps<true> : item_effective_overlaps<false>;
  set_effective(taken.size, taken.grain, taken.partner, taken.entry, p.radius.data(),
                rows.overlap.data(), rows.induced_sum.data(), rows.mirror.data(),
                rows.effective_overlap.data(), gap, overlaps.effective.data(),
                overlaps.induced.data(), overlaps.overlap_change.data(), overlaps.touches.data());
  kept.size =
      compact_touching(taken.size, taken.grain, taken.partner, taken.entry, overlaps.touches.data(),
                       overlaps.effective.data(), kept.grain.data(), kept.partner.data(),
                       kept.slot.data(), kept.entry.data(), kept.effective.data());
  // The whole batch at once, not a distance ahead: the law is a vector loop, whose gathers
  // then find them in cache (docs/performance.md, "Choices in the contact batch").
  for (std::size_t k = 0; k < kept.size; ++k) {
    const std::uint32_t j = kept.partner[k];
    prefetch(j, p.radius.data());
    if (with_velocity) prefetch(j, p.vx.data(), p.vy.data(), p.vz.data(), p.inv_mass.data());
    if (with_spin) prefetch(j, p.wx.data(), p.wy.data(), p.wz.data());
  }
  move_kept_springs(taken.size, kept.size, kept.slot.data(), springs, kept.spring.data());
  move_kept_springs(taken.size, kept.size, kept.slot.data(), normal_states,
                    kept.normal_state.data());
}

void ContactBatch::restore_kept(Vec3* springs, double* normal_states, bool with_elastic) {
  if (springs)
    for (std::size_t k = 0; k < kept.size; ++k)
      springs[kept.slot[k]] = kept.spring[k];
  if (normal_states)
    for (std::size_t k = 0; k < kept.size; ++k)
      normal_states[kept.slot[k]] = kept.normal_state[k];
  if (!with_elastic) return;
  std::fill_n(overlaps.elastic.data(), taken.size, 0.0);
  for (std::size_t k = 0; k < kept.size; ++k)
    overlaps.elastic[kept.slot[k]] = kept.elastic[k];
}

} // namespace mcdem
