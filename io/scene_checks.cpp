#include "scene_checks.hpp"

#include "input_error.hpp"

#include <fmt/format.h>

#include <cmath>

namespace mcdem::io {

namespace {
// Normals are unit vectors from the scene; two planes are "the same" to rounding of the input.
constexpr double parallel_tolerance = 1e-9;
} // namespace

void check_wall_layout(const std::vector<Wall>& walls, const std::vector<double>& times,
                       const std::vector<FailAtKey>& fail_at_wall) {
  for (std::size_t a = 0; a < walls.size(); ++a)
    for (std::size_t b = a + 1; b < walls.size(); ++b) {
      const double alignment = dot(walls[a].normal, walls[b].normal);
      if (std::abs(std::abs(alignment) - 1.0) > parallel_tolerance) continue;
      for (const double t : times) {
        const Vec3 point_a = walls[a].initial_point + walls[a].motion.displacement(t);
        const Vec3 point_b = walls[b].initial_point + walls[b].motion.displacement(t);
        const double offset = dot(point_b - point_a, walls[a].normal);
        if (alignment > 0.0 && std::abs(offset) <= parallel_tolerance * (1.0 + norm(point_a)))
          fail_at_wall[b](fmt::format("wall '{}' lies on the same plane as wall '{}' at t = {} s",
                                      walls[b].name, walls[a].name, t));
        if (alignment < 0.0 && offset <= 0.0)
          fail_at_wall[b](fmt::format("walls '{}' and '{}' face each other with no room between "
                                      "them at t = {} s (gap {} m): they enclose nothing",
                                      walls[a].name, walls[b].name, t, offset));
      }
    }
}

void check_grains_inside_walls(const ParticleRecords& grains, const std::vector<Wall>& walls,
                               const FailAtKey& fail_for_generated) {
  for (const ParticleRecord& grain : grains.records)
    for (const Wall& wall : walls) {
      const double height = dot(
          grain.init.position - wall.initial_point - wall.motion.displacement(0.0), wall.normal);
      if (height >= 0.0) continue;
      const Vec3& x = grain.init.position;
      const std::string message = fmt::format(
          "grain {} at ({}, {}, {}) is outside wall '{}': its centre lies {} m on the wrong side "
          "of the plane (it overlaps the wall by more than its radius {} m)",
          grain.init.tag, x.x, x.y, x.z, wall.name, -height, grain.init.radius);
      if (grains.source.empty()) fail_for_generated(message);
      fail_at_line(grains.source, grain.line, message);
    }
}

} // namespace mcdem::io
