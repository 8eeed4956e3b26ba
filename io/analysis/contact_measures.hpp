#pragma once
// The measures of one frame's contact network that `mcdem analyze` writes (definitions:
// docs/user-guide.md, "mcdem analyze"): the distribution of the normal forces over their mean
// and its exponential tail, the coordination with and without rattlers, the fabric tensor and
// its anisotropy, the contact law's exponent and the mean overlaps. Grain–wall contacts are left
// out of all of them.
#include "io/analysis/frames_reader.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace mcdem::io {

// P(f/⟨f⟩) as a histogram: bin k holds the contacts with k w ≤ f/⟨f⟩ < (k + 1) w.
struct ForceHistogram {
  double bin_width = 0.0; // w
  std::vector<std::uint64_t> counts;
  std::uint64_t contacts = 0;
  // The probability density of bin k: counts[k] / (contacts · w), which integrates to 1.
  double density(std::size_t k) const;
};

struct FrameMeasures {
  std::size_t grains = 0, contacts = 0;
  double mean_force = 0.0; // ⟨f⟩ over the pairs, f = |normal force| [N]
  ForceHistogram histogram;
  // β_f of P ∝ exp(−β_f f/⟨f⟩) over the bins at and above the mean (k w ≥ 1), by least
  // squares on ln P at the bins' centres weighted by their counts; NaN with fewer than two
  // such bins holding contacts.
  double tail_exponent = 0.0;
  std::size_t tail_bins = 0;
  double coordination = 0.0, rattler_free_coordination = 0.0;
  std::size_t rattlers = 0;
  // R = ⟨n ⊗ n⟩ over the contacts whose normal force is not zero, n along it: xx, yy, zz, xy,
  // xz, yz; and its anisotropy √(3/2 R′:R′), R′ = R − I/3 (|R_zz − R_xx| for a fabric
  // symmetric about z). NaN without such a contact.
  std::array<double, 6> fabric{};
  double fabric_anisotropy = 0.0;
  // The exponent n of f ∝ δⁿ (R*)ᵐ by least squares on ln f over the contacts with f > 0 and
  // δ > 0: δ the overlap the law saw (effective) or δ_L (geometric), R* = r_a r_b / (r_a + r_b)
  // (partial_slope, least_squares.hpp).
  double contact_exponent = 0.0, contact_exponent_geometric = 0.0;
  std::size_t fitted_contacts = 0, fitted_contacts_geometric = 0;
  double mean_overlap = 0.0, mean_law_overlap = 0.0; // ⟨δ_L⟩, ⟨δ the law saw⟩ [m]
};

FrameMeasures measure_frame(const FrameContacts& contacts, const std::vector<double>& radius,
                            double bin_width);

} // namespace mcdem::io
