#pragma once
// The geometry of a grain pair, MODEL.md §1, computed in canonical order (a the lower index) so
// that both grains of the pair obtain bit-identical values.
#include "vec3.hpp"

#include <cmath>

namespace mcdem {

struct PairGeometry {
  Vec3 normal;    // unit, from a to b
  double overlap; // δ_L = r_a + r_b − |x_b − x_a|
  bool coincident_centres;
};

// Pairs farther apart than reach = r_a + r_b + margin are rejected without a square root.
inline bool pair_within(const Vec3& separation, double reach) {
  return squared_norm(separation) < reach * reach;
}

inline PairGeometry pair_geometry(const Vec3& separation, double radius_sum) {
  const double distance = std::sqrt(squared_norm(separation));
  // Centres closer than this have no usable direction; any fixed one keeps the force finite and
  // pushes the pair apart along a reproducible axis.
  if (distance <= 1e-12 * radius_sum) return {{1.0, 0.0, 0.0}, radius_sum - distance, true};
  return {(1.0 / distance) * separation, radius_sum - distance, false};
}

} // namespace mcdem
