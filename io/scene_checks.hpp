#pragma once
// The consistency checks of a scene that look at more than one key: walls against each other,
// grains against the walls, and the material pairs that can meet against the interactions the
// scene lists.
#include "kernel/walls.hpp"
#include "particle_records.hpp"

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace mcdem::io {

// Reports an error at the scene key that defines the thing at fault.
using FailAtKey = std::function<void(std::string_view message)>;

// Refuses two walls on the same plane, and two facing walls that leave no room between them at
// any of `times` (t = 0 and the knots of the walls' motion programs: between knots a wall moves
// in a straight line, so the gap is smallest at a knot).
void check_wall_layout(const std::vector<Wall>& walls, const std::vector<double>& times,
                       const std::vector<FailAtKey>& fail_at_wall);

// Refuses a grain whose centre lies on the wrong side of a wall plane at t = 0, i.e. one that
// overlaps the wall by more than its radius. Grains from a file are named by their line.
void check_grains_inside_walls(const ParticleRecords& grains, const std::vector<Wall>& walls,
                               const FailAtKey& fail_for_generated);

} // namespace mcdem::io
