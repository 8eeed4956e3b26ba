#pragma once
// Viscoelastic damping of Tsuji et al. (1992) as used by LIGGGHTS' hertz model, docs/model.md §2:
// γ = −2√(5/6) β √(S m*) with β = ln e / √(ln² e + π²). The damping_factor of PairConstants is
// the −2√(5/6)β part. With the Hertz S_n ∝ √δ the restitution is e for any impact speed.
#include <cmath>

namespace mcdem::laws {

struct ViscousDamping {
  static double coefficient(double damping_factor, double stiffness, double effective_mass) {
    return damping_factor * std::sqrt(stiffness * effective_mass);
  }
};

} // namespace mcdem::laws
