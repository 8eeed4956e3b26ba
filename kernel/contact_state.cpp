#include "kernel/contact_state.hpp"

#include "kernel/first_touch.hpp"
#include "kernel/parallel.hpp"
#include "kernel/prefix_sum.hpp"

#include <algorithm>
#include <cstring>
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
    free_storage(values);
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

// Whether a value has a bit set: a pair whose carried values are all +0 is left out, and gets
// exactly those zeros back (−0 is kept). Word by word, without a branch: a byte loop that stops
// at the first set byte runs all 24 bytes of every zero spring, the most common value.
template <class T> bool has_bits(const T& value) {
  static_assert(sizeof(T) % sizeof(std::uint64_t) == 0, "whole words");
  std::uint64_t words[sizeof(T) / sizeof(std::uint64_t)];
  std::memcpy(words, &value, sizeof(T));
  std::uint64_t any = 0;
  for (const std::uint64_t word : words)
    any |= word;
  return any != 0;
}

// Where the carried pair of old grains a and b is, or no_entry.
std::uint32_t carried_pair(const CarriedHistory& h, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lower = std::min(a, b), upper = std::max(a, b);
  return find_entry(h.offsets, h.upper, lower, upper, true);
}

// The carried pairs of one new grain's old grain, looked up by the row's partners in turn. Its
// pairs towards higher old grains are its own ascending run of the history, and the partners of
// a new row, ascending, are mostly ascending in the old numbering too (the reorder moves few
// grains): a place that moves forward through the run finds them, back to the run's start only
// where the old numbering turns back. A pair of a lower old grain is in that grain's run.
class CarriedRow {
public:
  CarriedRow(const CarriedHistory& h, std::uint32_t old_grain) : h_(h), grain_(old_grain) {
    if (h.offsets.empty() || old_grain + 1 >= h.offsets.size()) return;
    first_ = at_ = h.offsets[old_grain], last_ = h.offsets[old_grain + 1];
  }
  std::uint32_t find(std::uint32_t old_partner) {
    if (old_partner < grain_) return carried_pair(h_, grain_, old_partner);
    if (old_partner < previous_) at_ = first_;
    previous_ = old_partner;
    while (at_ < last_ && h_.upper[at_] < old_partner)
      ++at_;
    return at_ < last_ && h_.upper[at_] == old_partner ? at_ : no_entry;
  }

private:
  const CarriedHistory& h_;
  std::uint32_t grain_, first_ = 0, at_ = 0, last_ = 0, previous_ = 0;
};
} // namespace

// A spring is ξ of its pair in canonical order (the lower index first,
// kernel/model/contact_model.hpp), and the lower grain's entry always holds a current copy (its
// grain evaluates the pair): that copy is carried. The multiple-contact values of both twins
// are carried, each to the new entry of the same direction.
CarriedHistory ContactState::release(NeighborList old_list, const ContactHistory& kept) {
  CarriedHistory h;
  const std::size_t n = old_list.size();
  const bool springs = kept.springs && !grain_springs.empty();
  const bool states = kept.normal_states && !grain_normal_states.empty();
  const bool mc = kept.induced_overlap && !multi.effective_overlap.empty();
  // What no carried value is read from goes first: the pairs are then made beside less of the old
  // state. The items' offsets stay, they place each entry's spring.
  for (auto* v : {&items.grain, &items.partner, &items.entry, &grain_contacts, &wall_contacts})
    free_storage(*v);
  for (auto* v : {&wall_forces, &multi.normal})
    free_storage(*v);
  for (auto* v : {&multi.overlap, &multi.induced_sum, &multi.wall_overlap, &multi.wall_induced_sum})
    free_storage(*v);
  // Calls visit(s, slot) for each entry s of old grain q's row towards a higher grain, with the
  // slot of its spring and normal state, and counts the entries that carry something. Those
  // entries end the sorted row, just after the run its partners evaluate, and their grain
  // evaluates them (the lower grain of a pair inside a block does), so their slots end the grain's.
  const bool slots = springs || states;
  const auto carried_entries = [&, springs, states, mc, slots](std::size_t q, auto&& visit) {
    const std::uint32_t row_end = old_list.offsets[q + 1];
    const std::uint32_t first_upper = old_list.first_upper_entry(q);
    const std::size_t slot_end = slots ? items.offsets[q + 1] : row_end;
    std::uint32_t count = 0;
    for (std::uint32_t s = first_upper; s < row_end; ++s) {
      const std::size_t slot = slot_end - (row_end - s);
      bool any = springs && has_bits(grain_springs[slot]);
      any = any || (states && has_bits(grain_normal_states[slot]));
      if (mc) {
        const std::uint32_t twin = multi.mirror[s];
        any = any || has_bits(multi.effective_overlap[s]) ||
              has_bits(multi.effective_overlap[twin]) || has_bits(multi.elastic_force[s]) ||
              has_bits(multi.elastic_force[twin]);
      }
      if (any) visit(s, slot), ++count;
    }
    return count;
  };
  if (n > 0 && (slots || mc)) {
    resize_for_parallel_fill(h.offsets, n + 1);
    h.offsets[0] = 0;
    parallel_for(n, [&](std::size_t q) {
      h.offsets[q + 1] = carried_entries(q, [](std::uint32_t, std::size_t) {});
    });
    inclusive_scan_in_parallel(h.offsets);
    const std::size_t pairs = h.offsets[n];
    resize_for_parallel_fill(h.upper, pairs);
    if (springs) resize_for_parallel_fill(h.springs, pairs);
    if (states) resize_for_parallel_fill(h.normal_states, pairs);
    if (mc)
      for (auto* v : {&h.lower_effective, &h.upper_effective, &h.lower_force, &h.upper_force})
        resize_for_parallel_fill(*v, pairs);
    parallel_for(n, [&](std::size_t q) {
      std::uint32_t c = h.offsets[q];
      carried_entries(q, [&](std::uint32_t s, std::size_t slot) {
        h.upper[c] = old_list.partners[s];
        if (springs) h.springs[c] = grain_springs[slot];
        if (states) h.normal_states[c] = grain_normal_states[slot];
        if (mc) {
          const std::uint32_t twin = multi.mirror[s];
          h.lower_effective[c] = multi.effective_overlap[s];
          h.upper_effective[c] = multi.effective_overlap[twin];
          h.lower_force[c] = multi.elastic_force[s];
          h.upper_force[c] = multi.elastic_force[twin];
        }
        ++c;
      });
    });
  }
  h.wall_offsets = std::move(old_list.wall_offsets);
  h.walls = std::move(old_list.walls);
  if (kept.springs) h.wall_springs = std::move(wall_springs);
  if (kept.normal_states) h.wall_normal_states = std::move(wall_normal_states);
  if (kept.induced_overlap) {
    h.wall_effective = std::move(multi.wall_effective_overlap);
    h.wall_force = std::move(multi.wall_elastic_force);
  }
  free_storage(grain_springs);
  free_storage(wall_springs);
  free_storage(grain_normal_states);
  free_storage(wall_normal_states);
  items = ContactItems{};
  multi = MultiContactRows{};
  return h;
}

void ContactState::rebuild(CarriedHistory history, const NeighborList& new_list,
                           const AlignedVector<std::uint32_t>& new_to_old,
                           const ContactHistory& kept) {
  const CarriedHistory& h = history;
  const std::size_t n = new_list.size();
  const bool mc = kept.induced_overlap;
  OldEntries old_wall_entry(new_list.walls.size());
  parallel_for(n, [&](std::size_t p) {
    const std::uint32_t q = new_to_old[p];
    for (std::uint32_t s = new_list.wall_offsets[p]; s < new_list.wall_offsets[p + 1]; ++s)
      old_wall_entry[s] = find_entry(h.wall_offsets, h.walls, q, new_list.walls[s], false);
  });

  AlignedVector<std::uint32_t> new_offsets = spring_offsets(new_list);
  const ContactBlocks blocks(n);
  if (kept.springs) {
    resize_for_parallel_fill(grain_springs, new_offsets.back());
    // Every new slot gets its pair's spring, and −ξ when the reorder gives the other grain of the
    // pair the lower index (ξ_ba = −ξ_ab). Grain i's slots are written by grain i only.
    const bool have_old = !h.springs.empty();
    parallel_for(n, [&](std::size_t i) {
      std::size_t slot = new_offsets[i];
      const std::uint32_t old_i = new_to_old[i];
      CarriedRow carried(h, old_i);
      const ContactBlocks::Row row = blocks.row(i);
      for (std::uint32_t s = new_list.offsets[i]; s < new_list.offsets[i + 1]; ++s) {
        const std::uint32_t j = new_list.partners[s];
        if (row.evaluated_by_partner(j)) continue;
        const std::uint32_t old_j = new_to_old[j];
        const std::uint32_t c = have_old ? carried.find(old_j) : no_entry;
        const bool swapped = (i < j) != (old_i < old_j);
        grain_springs[slot++] = c == no_entry ? Vec3{} : swapped ? -h.springs[c] : h.springs[c];
      }
    });
  } else {
    free_storage(grain_springs);
  }
  wall_springs = std::move(history.wall_springs);
  carry(wall_springs, old_wall_entry, kept.springs);
  if (kept.normal_states) {
    resize_for_parallel_fill(grain_normal_states, new_offsets.back());
    // Every new slot gets its pair's value, whichever grain the reorder made the lower.
    const bool have_old = !h.normal_states.empty();
    parallel_for(n, [&](std::size_t i) {
      std::size_t slot = new_offsets[i];
      CarriedRow carried(h, new_to_old[i]);
      const ContactBlocks::Row row = blocks.row(i);
      for (std::uint32_t s = new_list.offsets[i]; s < new_list.offsets[i + 1]; ++s) {
        const std::uint32_t j = new_list.partners[s];
        if (row.evaluated_by_partner(j)) continue;
        const std::uint32_t c = have_old ? carried.find(new_to_old[j]) : no_entry;
        grain_normal_states[slot++] = c == no_entry ? 0.0 : h.normal_states[c];
      }
    });
  } else {
    free_storage(grain_normal_states);
  }
  wall_normal_states = std::move(history.wall_normal_states);
  carry(wall_normal_states, old_wall_entry, kept.normal_states);
  if (mc) {
    // The forces and effective overlaps seed the next step's sums (lagged) or sweeps (iterated).
    resize_for_parallel_fill(multi.effective_overlap, new_list.partners.size());
    resize_for_parallel_fill(multi.elastic_force, new_list.partners.size());
    const bool have_old = !h.lower_effective.empty();
    parallel_for(n, [&](std::size_t i) {
      const std::uint32_t old_i = new_to_old[i];
      CarriedRow carried(h, old_i);
      for (std::uint32_t s = new_list.offsets[i]; s < new_list.offsets[i + 1]; ++s) {
        const std::uint32_t old_j = new_to_old[new_list.partners[s]];
        const std::uint32_t c = have_old ? carried.find(old_j) : no_entry;
        const bool lower = old_i < old_j;
        multi.effective_overlap[s] = c == no_entry ? 0.0
                                     : lower       ? h.lower_effective[c]
                                                   : h.upper_effective[c];
        multi.elastic_force[s] = c == no_entry ? 0.0 : lower ? h.lower_force[c] : h.upper_force[c];
      }
    });
    multi.wall_effective_overlap = std::move(history.wall_effective);
    multi.wall_elastic_force = std::move(history.wall_force);
    carry(multi.wall_effective_overlap, old_wall_entry, true);
    carry(multi.wall_elastic_force, old_wall_entry, true);
  }
  // Everything carried is in place: the history goes before the items are made (the peak).
  history = CarriedHistory{};
  items = contact_items(new_list, mc, std::move(new_offsets));
  assign_in_parallel(wall_forces, new_list.walls.size(), Vec3{});
  assign_in_parallel(grain_contacts, n, 0u);
  assign_in_parallel(wall_contacts, n, 0u);
  if (!mc) {
    multi = MultiContactRows{};
    return;
  }
  multi.mirror = mirror_entries(new_list);
  assign_in_parallel(multi.normal, new_list.partners.size(), Vec3{});
  assign_in_parallel(multi.overlap, new_list.partners.size(), 0.0);
  assign_in_parallel(multi.induced_sum, new_list.partners.size(), 0.0);
  assign_in_parallel(multi.wall_overlap, new_list.walls.size(), 0.0);
  assign_in_parallel(multi.wall_induced_sum, new_list.walls.size(), 0.0);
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
         capacity_bytes(grain_normal_states) + capacity_bytes(wall_normal_states) +
         capacity_bytes(wall_forces) + capacity_bytes(grain_contacts) +
         capacity_bytes(wall_contacts) + capacity_bytes(multi.mirror) +
         capacity_bytes(multi.normal) + capacity_bytes(multi.overlap) +
         capacity_bytes(multi.induced_sum) + capacity_bytes(multi.effective_overlap) +
         capacity_bytes(multi.elastic_force) + capacity_bytes(multi.wall_overlap) +
         capacity_bytes(multi.wall_induced_sum) + capacity_bytes(multi.wall_effective_overlap) +
         capacity_bytes(multi.wall_elastic_force);
}

} // namespace mcdem
