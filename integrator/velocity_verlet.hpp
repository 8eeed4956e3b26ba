#pragma once
// Velocity Verlet (kick–drift–kick), docs/model.md §3: half a kick of v and ω with the forces of
// the last evaluation, a drift of x, one force evaluation, the second half kick. Spheres have a
// scalar inertia, so the rotational kick needs no orientation.
#include "kernel/particles.hpp"

namespace mcdem {

void half_kick(Particles& particles, double dt);
void drift(Particles& particles, double dt);

} // namespace mcdem
