#include "contact_state.hpp"

#include "parallel.hpp"

#include <algorithm>

namespace mcdem {

namespace {
// Where old grain q's row holds old partner p, or none.
std::int64_t find_entry(const AlignedVector<std::uint32_t>& offsets,
                        const AlignedVector<std::uint32_t>& entries, std::uint32_t q,
                        std::uint32_t p, bool sorted) {
  if (offsets.empty() || q + 1 >= offsets.size()) return -1;
  const auto first = entries.begin() + offsets[q];
  const auto last = entries.begin() + offsets[q + 1];
  const auto it = sorted ? std::lower_bound(first, last, p) : std::find(first, last, p);
  if (it == last || *it != p) return -1;
  return it - entries.begin();
}

template <class T>
void carry(AlignedVector<T>& values, const std::vector<std::int64_t>& old_entry, bool wanted) {
  if (!wanted) {
    AlignedVector<T>().swap(values);
    return;
  }
  AlignedVector<T> carried(old_entry.size(), T{});
  const bool have_old = !values.empty();
  if (have_old)
    parallel_for(old_entry.size(), [&](std::size_t s) {
      if (old_entry[s] >= 0) carried[s] = values[static_cast<std::size_t>(old_entry[s])];
    });
  values.swap(carried);
}

// A spring is ξ of its pair in canonical order (the lower index first,
// kernel/model/contact_model.hpp), and the lower grain's entry always holds a current copy (its
// grain evaluates the pair). Every new slot gets that copy, and −ξ when the reorder gives the other
// grain of the pair the lower index (ξ_ba = −ξ_ab).
AlignedVector<Vec3> carry_springs(const AlignedVector<Vec3>& springs,
                                  const AlignedVector<std::uint32_t>& old_offsets,
                                  const std::vector<std::int64_t>& old_entry,
                                  const NeighborList& old_list, const NeighborList& new_list,
                                  const AlignedVector<std::uint32_t>& new_offsets,
                                  const std::vector<std::uint32_t>& new_to_old) {
  AlignedVector<Vec3> carried(new_offsets.back(), Vec3{});
  if (springs.empty()) return carried;
  parallel_for(new_list.size(), [&](std::size_t i) {
    for (std::uint32_t s = new_list.offsets[i]; s < new_list.offsets[i + 1]; ++s) {
      if (old_entry[s] < 0) continue;
      const std::size_t slot = spring_slot(new_list, new_offsets, i, s);
      if (slot == no_spring) continue;
      const std::uint32_t j = new_list.partners[s];
      const std::uint32_t old_i = new_to_old[i], old_j = new_to_old[j];
      const std::uint32_t old_lower = std::min(old_i, old_j), old_upper = std::max(old_i, old_j);
      const auto lower_entry =
          static_cast<std::uint32_t>(old_i < old_j ? old_entry[s]
                                                   : find_entry(old_list.offsets, old_list.partners,
                                                                old_lower, old_upper, true));
      const Vec3& old = springs[spring_slot(old_list, old_offsets, old_lower, lower_entry)];
      const bool swapped = (i < j) != (old_i < old_j);
      carried[slot] = swapped ? -old : old;
    }
  });
  return carried;
}
} // namespace

void ContactState::rebuild(const NeighborList& old_list, const NeighborList& new_list,
                           const std::vector<std::uint32_t>& new_to_old,
                           const ContactHistory& kept) {
  const std::size_t n = new_list.size();
  std::vector<std::int64_t> old_grain_entry(new_list.partners.size(), -1);
  std::vector<std::int64_t> old_wall_entry(new_list.walls.size(), -1);
  parallel_for(n, [&](std::size_t p) {
    const std::uint32_t q = new_to_old[p];
    for (std::uint32_t s = new_list.offsets[p]; s < new_list.offsets[p + 1]; ++s)
      old_grain_entry[s] = find_entry(old_list.offsets, old_list.partners, q,
                                      new_to_old[new_list.partners[s]], true);
    for (std::uint32_t s = new_list.wall_offsets[p]; s < new_list.wall_offsets[p + 1]; ++s)
      old_wall_entry[s] =
          find_entry(old_list.wall_offsets, old_list.walls, q, new_list.walls[s], false);
  });

  ContactItems new_items = contact_items(new_list, kept.induced_overlap);
  if (kept.springs)
    grain_springs = carry_springs(grain_springs, items.offsets, old_grain_entry, old_list, new_list,
                                  new_items.offsets, new_to_old);
  else
    AlignedVector<Vec3>().swap(grain_springs);
  items = std::move(new_items);
  carry(wall_springs, old_wall_entry, kept.springs);
  wall_forces.assign(new_list.walls.size(), Vec3{});
  grain_contacts.assign(n, 0);
  wall_contacts.assign(n, 0);

  const bool mc = kept.induced_overlap;
  // The forces and effective overlaps seed the next step's sums (lagged) or sweeps (iterated).
  carry(multi.effective_overlap, old_grain_entry, mc);
  carry(multi.elastic_force, old_grain_entry, mc);
  carry(multi.wall_effective_overlap, old_wall_entry, mc);
  carry(multi.wall_elastic_force, old_wall_entry, mc);
  if (mc) {
    multi.mirror = mirror_entries(new_list);
    multi.normal.assign(new_list.partners.size(), Vec3{});
    multi.overlap.assign(new_list.partners.size(), 0.0);
    multi.induced_sum.assign(new_list.partners.size(), 0.0);
    multi.wall_overlap.assign(new_list.walls.size(), 0.0);
    multi.wall_induced_sum.assign(new_list.walls.size(), 0.0);
  } else {
    multi = MultiContactRows{};
  }
}

void ContactState::index_springs(const NeighborList& list, const ContactHistory& kept) {
  items = contact_items(list, kept.induced_overlap);
}

std::size_t ContactState::grain_spring_slot(const NeighborList& list, std::size_t i,
                                            std::uint32_t s) const {
  return spring_slot(list, items.offsets, i, s);
}

std::size_t ContactState::bytes() const {
  return items.bytes() + capacity_bytes(grain_springs) + capacity_bytes(wall_springs) +
         capacity_bytes(wall_forces) + capacity_bytes(grain_contacts) +
         capacity_bytes(wall_contacts) + capacity_bytes(multi.mirror) +
         capacity_bytes(multi.normal) + capacity_bytes(multi.overlap) +
         capacity_bytes(multi.induced_sum) + capacity_bytes(multi.effective_overlap) +
         capacity_bytes(multi.elastic_force) + capacity_bytes(multi.wall_overlap) +
         capacity_bytes(multi.wall_induced_sum) + capacity_bytes(multi.wall_effective_overlap) +
         capacity_bytes(multi.wall_elastic_force);
}

} // namespace mcdem
