#include "contact_state.hpp"

#include "first_touch.hpp"
#include "parallel.hpp"

#include <algorithm>
#include <limits>

namespace mcdem {

namespace {
// Entries are 32-bit like the list's offsets; half the bytes of a signed 64-bit index, and a
// rebuild holds one per entry of the new list.
constexpr std::uint32_t no_entry = std::numeric_limits<std::uint32_t>::max();
using OldEntries = AlignedVector<std::uint32_t>;

// Where old grain q's row holds old partner p, or no_entry.
std::uint32_t find_entry(const AlignedVector<std::uint32_t>& offsets,
                         const AlignedVector<std::uint32_t>& entries, std::uint32_t q,
                         std::uint32_t p, bool sorted) {
  if (offsets.empty() || q + 1 >= offsets.size()) return no_entry;
  const auto first = entries.begin() + offsets[q];
  const auto last = entries.begin() + offsets[q + 1];
  const auto it = sorted ? std::lower_bound(first, last, p) : std::find(first, last, p);
  if (it == last || *it != p) return no_entry;
  return static_cast<std::uint32_t>(it - entries.begin());
}

template <class T> void carry(AlignedVector<T>& values, const OldEntries& old_entry, bool wanted) {
  if (!wanted) {
    AlignedVector<T>().swap(values);
    return;
  }
  AlignedVector<T> carried;
  resize_for_parallel_fill(carried, old_entry.size());
  const bool have_old = !values.empty();
  parallel_for(old_entry.size(), [&](std::size_t s) {
    carried[s] = have_old && old_entry[s] != no_entry ? values[old_entry[s]] : T{};
  });
  values.swap(carried);
}

// A spring is ξ of its pair in canonical order (the lower index first,
// kernel/model/contact_model.hpp), and the lower grain's entry always holds a current copy (its
// grain evaluates the pair). Every new slot gets that copy, and −ξ when the reorder gives the other
// grain of the pair the lower index (ξ_ba = −ξ_ab). Without old_entry (the classical model keeps
// no other value per entry) each slot finds its old entry here instead.
AlignedVector<Vec3> carry_springs(const AlignedVector<Vec3>& springs,
                                  const AlignedVector<std::uint32_t>& old_offsets,
                                  const OldEntries& old_entry, const NeighborList& old_list,
                                  const NeighborList& new_list,
                                  const AlignedVector<std::uint32_t>& new_offsets,
                                  const AlignedVector<std::uint32_t>& new_to_old) {
  AlignedVector<Vec3> carried;
  resize_for_parallel_fill(carried, new_offsets.back());
  // Grain i's slots are new_offsets[i] .. new_offsets[i+1], each written once below.
  parallel_for(new_list.size(), [&](std::size_t i) {
    for (std::uint32_t s = new_list.offsets[i]; s < new_list.offsets[i + 1]; ++s) {
      const std::size_t slot = spring_slot(new_list, new_offsets, i, s);
      if (slot == no_spring) continue;
      carried[slot] = Vec3{};
      if (springs.empty()) continue;
      const std::uint32_t j = new_list.partners[s];
      const std::uint32_t old_i = new_to_old[i], old_j = new_to_old[j];
      const std::uint32_t entry =
          old_entry.empty() ? find_entry(old_list.offsets, old_list.partners, old_i, old_j, true)
                            : old_entry[s];
      if (entry == no_entry) continue;
      const std::uint32_t old_lower = std::min(old_i, old_j), old_upper = std::max(old_i, old_j);
      const std::uint32_t lower_entry =
          old_i < old_j
              ? entry
              : find_entry(old_list.offsets, old_list.partners, old_lower, old_upper, true);
      const Vec3& old = springs[spring_slot(old_list, old_offsets, old_lower, lower_entry)];
      const bool swapped = (i < j) != (old_i < old_j);
      carried[slot] = swapped ? -old : old;
    }
  });
  return carried;
}
} // namespace

void ContactState::rebuild(const NeighborList& old_list, const NeighborList& new_list,
                           const AlignedVector<std::uint32_t>& new_to_old,
                           const ContactHistory& kept) {
  const std::size_t n = new_list.size();
  const bool mc = kept.induced_overlap;
  // What the next evaluation recomputes goes first, so that it is not held beside the new arrays
  // (the peak of a rebuild, docs/performance.md).
  AlignedVector<std::uint32_t>().swap(multi.mirror);
  for (auto* per_entry :
       {&multi.overlap, &multi.induced_sum, &multi.wall_overlap, &multi.wall_induced_sum})
    AlignedVector<double>().swap(*per_entry);
  AlignedVector<Vec3>().swap(multi.normal);
  AlignedVector<Vec3>().swap(wall_forces);
  const AlignedVector<std::uint32_t> old_item_offsets = std::move(items.offsets);
  items = ContactItems{};

  // The multiple-contact rows carry four arrays by entry and keep the old entry of each new one;
  // the classical model carries only the springs, which look theirs up as they go.
  OldEntries old_grain_entry(mc ? new_list.partners.size() : 0);
  OldEntries old_wall_entry(new_list.walls.size());
  parallel_for(n, [&](std::size_t p) {
    const std::uint32_t q = new_to_old[p];
    if (mc)
      for (std::uint32_t s = new_list.offsets[p]; s < new_list.offsets[p + 1]; ++s)
        old_grain_entry[s] = find_entry(old_list.offsets, old_list.partners, q,
                                        new_to_old[new_list.partners[s]], true);
    for (std::uint32_t s = new_list.wall_offsets[p]; s < new_list.wall_offsets[p + 1]; ++s)
      old_wall_entry[s] =
          find_entry(old_list.wall_offsets, old_list.walls, q, new_list.walls[s], false);
  });

  AlignedVector<std::uint32_t> new_offsets = spring_offsets(new_list);
  if (kept.springs)
    grain_springs = carry_springs(grain_springs, old_item_offsets, old_grain_entry, old_list,
                                  new_list, new_offsets, new_to_old);
  else
    AlignedVector<Vec3>().swap(grain_springs);
  items = contact_items(new_list, mc, std::move(new_offsets));
  carry(wall_springs, old_wall_entry, kept.springs);
  assign_in_parallel(wall_forces, new_list.walls.size(), Vec3{});
  assign_in_parallel(grain_contacts, n, 0u);
  assign_in_parallel(wall_contacts, n, 0u);

  // The forces and effective overlaps seed the next step's sums (lagged) or sweeps (iterated).
  carry(multi.effective_overlap, old_grain_entry, mc);
  carry(multi.elastic_force, old_grain_entry, mc);
  carry(multi.wall_effective_overlap, old_wall_entry, mc);
  carry(multi.wall_elastic_force, old_wall_entry, mc);
  if (mc) {
    multi.mirror = mirror_entries(new_list);
    assign_in_parallel(multi.normal, new_list.partners.size(), Vec3{});
    assign_in_parallel(multi.overlap, new_list.partners.size(), 0.0);
    assign_in_parallel(multi.induced_sum, new_list.partners.size(), 0.0);
    assign_in_parallel(multi.wall_overlap, new_list.walls.size(), 0.0);
    assign_in_parallel(multi.wall_induced_sum, new_list.walls.size(), 0.0);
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
