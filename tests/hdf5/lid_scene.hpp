#pragma once
// 27 grains dropped on a floor under a lid that comes down: contacts, wall forces and rebuilds
// within a few hundred steps. The scene up to [time]'s step count, which each test adds with its
// [output].
#include <string_view>

namespace mcdem::hdf5_testing {

inline constexpr std::string_view lid_scene = R"(gravity = [0.0, 0.0, -9.81]
[model]
damping = true
friction = true
[[materials]]
name = "glass"
youngs_modulus = 1e7
poisson_ratio = 0.3
density = 2500.0
[[interactions]]
materials = ["glass", "glass"]
restitution = 0.5
friction = 0.3
[particles]
material = "glass"
[particles.lattice]
origin = [0.011, 0.011, 0.0105]
counts = [3, 3, 3]
spacing = 0.0205
radius_range = [0.0095, 0.0102]
[[walls]]
name = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "glass"
[[walls]]
name = "lid"
point = [0.0, 0.0, 0.064]
normal = [0.0, 0.0, -1.0]
material = "glass"
[walls.motion]
velocity = [0.0, 0.0, -0.02]
[time]
dt = "auto"
)";

} // namespace mcdem::hdf5_testing
