#pragma once
// Random centres for grains of given radii in a box, each the best of a few uniform candidates:
// the one that overlaps the grains placed before it least (sum of squared overlaps). A dense
// start has to overlap, but spreading the overlap evenly spares the minimisation that follows
// the grains thrown far by a few deep overlaps, and with them neighbour rebuilds. The draws are
// in a fixed order (per grain, per candidate: x, y, z), so a seed gives the same centres
// everywhere.
#include "kernel/vec3.hpp"

#include <random>
#include <vector>

namespace mcdem {

// Centres inside [low + r, high − r] along each axis where the box leaves room, else on the
// box's middle plane of that axis.
std::vector<Vec3> random_centres(const std::vector<double>& radii, Vec3 low, Vec3 high,
                                 int candidates, std::mt19937_64& engine);

} // namespace mcdem
