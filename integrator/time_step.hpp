#pragma once
// The time-step bound, MODEL.md §3. The Rayleigh time t_R = π r √(ρ/G) / (0.1631 ν + 0.8766) of
// the smallest grain of each material is the time a surface wave takes to cross the grain; a
// step of at most safe_rayleigh_fraction · t_R resolves a Hertz contact with over ten steps per
// oscillation at overlaps up to δ/r ≈ 0.3 (ω t_R ≈ 3.6 there), so Verlet stays well inside its
// stability limit ω dt < 2.
#include "kernel/materials.hpp"
#include "kernel/particles.hpp"

namespace mcdem {

inline constexpr double safe_rayleigh_fraction = 0.2;

double rayleigh_time(const Material& material, double radius);

struct TimeStepBound {
  double rayleigh_time = 0.0; // smallest over the grains
  double safe_dt = 0.0;       // safe_rayleigh_fraction · rayleigh_time
  std::uint32_t limiting_tag = 0;
};

TimeStepBound time_step_bound(const Particles& particles, const MaterialTable& materials);

} // namespace mcdem
