#pragma once
// The small dense packing these tests run: grains that start slightly overlapping in a box, so
// the first steps have grain and wall contacts, move the grains far enough to rebuild the list
// and reorder them, and exercise every effect a scene can turn on.
#include "support/model_choices.hpp"
#include "support/random_packing.hpp"

namespace mcdem::hdf5_testing {

inline SimulationSetup dense_setup(ModelChoice effects, std::size_t grains = 125) {
  support::PackingScene scene;
  scene.model = effects;
  scene.skin_in_radii = 0.02; // a thin skin rebuilds often
  SimulationSetup setup = support::packing_setup(support::PackingOptions::dense(grains), scene);
  if (effects.induced_overlap()) setup.multi_contact.gap = 0.05e-3;
  return setup;
}

inline ModelChoice classical() {
  return support::model_with(true, true, false, false);
}
inline ModelChoice undamped() {
  return support::model_with(false, true, false, false);
}
inline ModelChoice frictionless() {
  return support::model_with(true, false, false, false);
}
inline ModelChoice undamped_multi_contact() {
  return support::model_with(false, true, true, true);
}
inline ModelChoice with_rolling() {
  return support::model_with(true, true, true, false);
}
inline ModelChoice multi_contact() {
  return support::model_with(true, true, false, true);
}

} // namespace mcdem::hdf5_testing
