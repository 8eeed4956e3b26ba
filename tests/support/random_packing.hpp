#pragma once
// A seeded, reproducible packing of spheres for tests and benchmarks: grains on a jittered
// face-centred cubic lattice inside a box of six walls. The same options and seed give the same
// bits on every platform and standard library, because the uniform numbers are mapped from
// std::mt19937_64 by hand (std::uniform_real_distribution is implementation-defined).
#include "integrator/simulation.hpp"
#include "kernel/particles.hpp"
#include "kernel/walls.hpp"

#include <cstdint>
#include <random>
#include <vector>

namespace mcdem::support {

struct PackingOptions {
  std::size_t grain_count = 1000;
  double mean_radius = 1e-3; // r̄ [m]
  // Radii uniform in [(1 − radius_spread) r̄, (1 + radius_spread) r̄]: 0.2 gives [0.8, 1.2] r̄.
  double radius_spread = 0.2;
  // Nearest-neighbour distance of the lattice in units of 2 r̄. Above 1 + radius_spread no two
  // grains touch; below 1 most neighbours overlap (see dense()).
  double spacing = 1.3;
  // Each site moves by up to ± jitter · r̄ along each axis, so no pair is exactly aligned.
  double jitter = 0.05;
  double density = 2500.0;         // [kg/m³]
  std::uint32_t material = 0;      // grains' index in the caller's MaterialTable
  std::uint32_t wall_material = 0; // walls' index
  std::uint64_t seed = 1;

  // Slight initial overlaps everywhere (spacing 0.95, so a mean pair overlaps by 0.1 r̄): a
  // few thousand grains start with a mean coordination above 4, and the grains on the faces
  // press on the walls, so every stage of the contact loop has work from the first step.
  static PackingOptions dense(std::size_t grain_count, std::uint64_t seed = 1);
};

struct Packing {
  Particles particles;     // tags 1 .. grain_count in lattice order, at rest
  std::vector<Wall> walls; // x−, x+, y−, y+, z−, z+ faces, normals into the box, fixed
  Vec3 box_low, box_high;
};

Packing random_packing(const PackingOptions& options);

// A set-up around a packing: one material for grains and walls, the given restitution and
// friction for both grain–grain and grain–wall pairs, dt a fraction of the safe bound
// (integrator/time_step.hpp), skin a fraction of r̄.
struct PackingScene {
  Material material{"grain", 1e7, 0.3, 2500.0};
  double restitution = 0.5;
  double friction = 0.5;
  Vec3 gravity{0.0, 0.0, -9.81};
  ModelChoice model{};
  double dt_fraction_of_safe = 0.5;
  double skin_in_radii = 0.1;
};

SimulationSetup packing_setup(const PackingOptions& options, const PackingScene& scene);

// Touching pairs (δ_L > 0) per grain, each pair counted for both grains: the mean coordination.
double mean_coordination(const Particles& particles);

// Uniform in [0, 1) from the top 53 bits of one draw: the same on every platform.
inline double unit_uniform(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

} // namespace mcdem::support
