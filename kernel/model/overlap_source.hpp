#pragma once
// The overlap slot: where the δ the laws see comes from. Geometric: δ_L of the positions.
// Induced: δ_eff = δ_L plus the induced overlaps of the multiple-contact model
// (kernel/multi_contact.hpp), with the coupling of its implicit equations closed either from
// the previous step's forces (lagged) or by sweeps inside the step (iterated).
#include "kernel/multi_contact.hpp"

#include <string_view>

namespace mcdem::model {

struct GeometricOverlap {
  static constexpr std::string_view name = "geometric";
  static constexpr bool induced = false;
  static constexpr bool lagged = false;
};

template <Coupling closed_by> struct InducedOverlap {
  static constexpr std::string_view name = "induced";
  static constexpr bool induced = true;
  static constexpr Coupling coupling = closed_by;
  static constexpr bool lagged = closed_by == Coupling::lagged;
};

} // namespace mcdem::model
