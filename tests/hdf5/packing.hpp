#pragma once
// The small dense packing these tests run: grains that start slightly overlapping in a box, so
// the first steps have grain and wall contacts, move the grains far enough to rebuild the list
// and reorder them, and exercise every effect a scene can turn on.
#include "support/random_packing.hpp"

namespace mcdem::hdf5_testing {

inline SimulationSetup dense_setup(EffectFlags effects, std::size_t grains = 125) {
  support::PackingScene scene;
  scene.effects = effects;
  scene.skin_in_radii = 0.02; // a thin skin rebuilds often
  SimulationSetup setup = support::packing_setup(support::PackingOptions::dense(grains), scene);
  if (effects.multi_contact) setup.multi_contact.gap = 0.05e-3;
  return setup;
}

inline EffectFlags classical() {
  return {true, true, false, false};
}
inline EffectFlags undamped() {
  return {false, true, false, false};
}
inline EffectFlags frictionless() {
  return {true, false, false, false};
}
inline EffectFlags undamped_multi_contact() {
  return {false, true, true, true};
}
inline EffectFlags with_rolling() {
  return {true, true, true, false};
}
inline EffectFlags multi_contact() {
  return {true, true, false, true};
}

} // namespace mcdem::hdf5_testing
