#include "settled_packing.hpp"

#include "support/random_packing.hpp"

#include <map>
#include <mutex>

namespace mcdem::bench {

namespace {

constexpr double mean_radius = 1e-3;
constexpr double rolling_friction = 0.05;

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
  support::PackingOptions options = support::PackingOptions::dense(grain_count, 2015);
  options.mean_radius = mean_radius;
  // Restitution 0.05 damps a contact's oscillation within a period; 400 steps at half the safe
  // step leave the kinetic energy orders of magnitude below its start.
  Simulation relax(support::packing_setup(options, scene_with({true, true, false, false}, 0.05)));
  relax.run(400);
  Particles settled = relax.particles();
  for (auto* v : {&settled.vx, &settled.vy, &settled.vz, &settled.wx, &settled.wy, &settled.wz})
    std::fill(v->begin(), v->end(), 0.0);
  return cache.emplace(grain_count, std::move(settled)).first->second;
}

} // namespace

double benchmark_gap() {
  return 0.05 * mean_radius;
}

SimulationSetup settled_setup(std::size_t grain_count, const EffectFlags& effects,
                              const MultiContactSettings& multi_contact) {
  support::PackingOptions options = support::PackingOptions::dense(grain_count, 2015);
  options.mean_radius = mean_radius;
  const support::PackingScene scene = scene_with(effects, 0.5);
  SimulationSetup setup = support::packing_setup(options, scene);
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
