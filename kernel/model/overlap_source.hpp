#pragma once
// The overlap slot: where the δ the laws see comes from. Geometric: δ_L of the positions.
// Induced: δ_eff = δ_L plus the induced overlaps of the multiple-contact model
// (kernel/multi_contact.hpp), with the coupling of its implicit equations closed either from
// the previous step's forces (lagged) or by sweeps inside the step (iterated), and the sums
// computed in double or mixed precision.
#include "kernel/multi_contact_coupling.hpp"

#include <string_view>

namespace mcdem::model {

struct GeometricOverlap {
  static constexpr std::string_view name = "geometric";
  static constexpr bool induced = false;
  static constexpr bool lagged = false;
};

// One name for every coupling and precision: those are chosen by their own scene keys.
inline constexpr std::string_view induced_overlap_name = "induced";

template <Coupling closed_by, SumPrecision summed_in> struct InducedOverlap {
  static constexpr std::string_view name = induced_overlap_name;
  static constexpr bool induced = true;
  static constexpr Coupling coupling = closed_by;
  static constexpr bool lagged = closed_by == Coupling::lagged;
  static constexpr SumPrecision precision = summed_in;
  // The sums and, iterated, the sweeps whose forces come from the model's normal law.
  template <class Normal>
  static void overlaps(const MultiContactInputs& in, const MultiContactSettings& settings,
                       MultiContactRows& rows, MultiContactReport& report) {
    multi_contact_overlaps<summed_in, Normal>(in, settings, rows, report);
  }
};

} // namespace mcdem::model
