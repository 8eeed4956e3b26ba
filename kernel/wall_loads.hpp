#pragma once
// Each wall's total force and torque from the grains that touch it, gathered by the contact loop
// as it evaluates each grain's wall contacts: every contact block (kernel/contact_blocks.hpp) sums
// its own grains' loads per wall in grain order, and the blocks are then added in block order.
// The grouping depends on the grain index only, so the totals have the same bits for any thread
// count; against one running sum over all grains they differ by rounding only. Gathered there,
// not in a pass of their own, they cost neither a pass over every grain nor a parallel loop.
#include "kernel/vec3.hpp"
#include "kernel/walls.hpp"

#include <cstddef>
#include <vector>

namespace mcdem {

class WallLoads {
public:
  WallLoads(std::size_t blocks, std::size_t walls) : walls_(walls), partial_(blocks * walls) {}

  // The load on wall `wall` of a grain (centre, radius) pushed by it with force_on_grain: the
  // opposite force at the contact point, halfway across the overlap, and its torque about the
  // wall's point. Only the block's own thread adds to its row.
  void add(std::size_t block, std::size_t wall, const Wall& geometry, const Vec3& centre,
           double radius, const Vec3& force_on_grain) {
    const Vec3 on_wall = -force_on_grain;
    const double h = geometry.signed_distance(centre);
    const Vec3 contact_point = centre - 0.5 * (radius + h) * geometry.normal;
    Load& load = partial_[block * walls_ + wall];
    load.force += on_wall;
    load.torque += cross(contact_point - geometry.point, on_wall);
  }

  // Sets each wall's force and torque (about its point) to the blocks' sums.
  void total(std::vector<Wall>& walls) const;

private:
  struct Load {
    Vec3 force, torque;
  };
  std::size_t walls_;
  std::vector<Load> partial_;
};

} // namespace mcdem
