#pragma once
// A small valid scene the io tests vary one key at a time: eight glass grains on a lattice
// between a floor and a lid.
#include <string_view>

namespace mcdem::io::testing {

inline constexpr std::string_view base_scene = R"(gravity = [0.0, 0.0, -9.81]

[model]
damping = true
friction = true
rolling = false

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
origin = [0.01, 0.01, 0.011]
counts = [2, 2, 2]
spacing = 0.021
radius = 0.01

[[walls]]
name = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "glass"

[[walls]]
name = "lid"
point = [0.0, 0.0, 0.1]
normal = [0.0, 0.0, -1.0]
material = "glass"

[time]
dt = "auto"
steps = 100

[output]
every = 10
)";

} // namespace mcdem::io::testing
