#include "settled_packing.hpp"

#include "support/random_packing.hpp"

#include <map>
#include <mutex>

namespace mcdem::bench {

namespace {

constexpr double mean_radius = 1e-3;
constexpr double rolling_friction = 0.05;

// Spacing 0.99 of the mean diameter: with radii in [0.8, 1.2] r̄ about half the lattice
// neighbours overlap, by a few percent of a radius, the coordination of a dense frictional
// packing (about 6) rather than of an over-compressed crystal.
support::PackingOptions packing_options(std::size_t grain_count) {
  support::PackingOptions options = support::PackingOptions::dense(grain_count, 2015);
  options.mean_radius = mean_radius;
  options.spacing = 0.99;
  return options;
}

support::PackingScene scene_with(const EffectFlags& effects, double restitution) {
  support::PackingScene scene;
  scene.effects = effects;
  scene.restitution = restitution;
  scene.gravity = {};
  return scene;
}

const Particles& settled_particles(std::size_t grain_count) {
  static std::map<std::size_t, Particles> cache;
  static std::mutex guard;
  const std::lock_guard lock(guard);
  auto found = cache.find(grain_count);
  if (found != cache.end()) return found->second;
  const support::PackingOptions options = packing_options(grain_count);
  // Strong damping (e = 0.05) and a quench every 100 steps (velocities set to zero) bring the
  // packing to rest within a few hundred steps, the state a slow compression leaves behind.
  Simulation relax(support::packing_setup(options, scene_with({true, true, false, false}, 0.05)));
  for (int quench = 0; quench < 6; ++quench) {
    relax.run(100);
    Particles quenched = relax.particles();
    for (auto* v :
         {&quenched.vx, &quenched.vy, &quenched.vz, &quenched.wx, &quenched.wy, &quenched.wz})
      std::fill(v->begin(), v->end(), 0.0);
    SimulationSetup next =
        support::packing_setup(options, scene_with({true, true, false, false}, 0.05));
    next.particles = std::move(quenched);
    relax = Simulation(std::move(next));
  }
  Particles settled = relax.particles();
  return cache.emplace(grain_count, std::move(settled)).first->second;
}

} // namespace

double benchmark_gap() {
  return 0.05 * mean_radius;
}

SimulationSetup settled_setup(std::size_t grain_count, const EffectFlags& effects,
                              const MultiContactSettings& multi_contact) {
  const support::PackingScene scene = scene_with(effects, 0.5);
  SimulationSetup setup = support::packing_setup(packing_options(grain_count), scene);
  setup.materials = MaterialTable({scene.material},
                                  {{0, 0, scene.restitution, scene.friction, rolling_friction}});
  setup.particles = settled_particles(grain_count);
  setup.multi_contact = multi_contact;
  return setup;
}

Simulation settled_simulation(std::size_t grain_count, const EffectFlags& effects,
                              const MultiContactSettings& multi_contact) {
  Simulation sim(settled_setup(grain_count, effects, multi_contact));
  sim.run(5);
  return sim;
}

} // namespace mcdem::bench
