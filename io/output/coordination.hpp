#pragma once
// The coordination of a contact network with and without its rattlers, for the cell's probes
// (io/output/cell_measures) and `mcdem analyze` (io/analysis): one definition for both.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mcdem::io {

// Grains with fewer contacts than this carry no stable load (d + 1 in three dimensions), as is
// usual in jamming studies: removed one after the other with their contacts until none is left.
inline constexpr std::uint32_t fewest_load_bearing_contacts = 4;

struct Coordination {
  double all = 0.0;          // contact ends per grain: 2 × touching pairs / grains
  double rattler_free = 0.0; // the same over the grains left once the rattlers are removed
  std::size_t rattlers = 0;
};

// Each grain's touching partners, grain i's at partners[first[i] .. first[i + 1]) (first has
// one entry more than there are grains); a touching pair is listed from both of its grains.
// `held[i]`, when given, counts contacts of grain i that are never removed (with walls) towards
// its fewest_load_bearing_contacts, not towards the coordination. The rattlers removed do not
// depend on the order they are found in: what is left is the largest part of the network in
// which every grain keeps fewest_load_bearing_contacts.
Coordination coordination(const std::vector<std::uint32_t>& first,
                          const std::vector<std::uint32_t>& partners,
                          const std::vector<std::uint32_t>& held = {});

} // namespace mcdem::io
