// cases/hydrogel-compression/multicontact-first-loading.toml, the scene of the `mcdem fit` run
// of docs/validation.md, is the case's multicontact.toml up to the end of its first loading:
// the same grains, walls, materials and model, and the plate on the same path to t = 0.3 s.
#include "io/scene/scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace mcdem::io {
namespace {

const std::filesystem::path case_dir =
    std::filesystem::path(MCDEM_SOURCE_DIR) / "cases" / "hydrogel-compression";

TEST(FirstLoadingScene, IsTheCaseUpToTheEndOfItsFirstLoading) {
  const Scene whole = read_scene(case_dir / "multicontact.toml");
  const Scene first = read_scene(case_dir / "multicontact-first-loading.toml");
  const SimulationSetup &w = whole.setup, &f = first.setup;
  EXPECT_EQ(f.dt, w.dt);
  EXPECT_EQ(first.steps, 30000u); // 0.3 s of the case's 1.2
  EXPECT_EQ(f.model, w.model);
  EXPECT_EQ(f.gravity, w.gravity);
  EXPECT_EQ(f.multi_contact.geometric_factor, w.multi_contact.geometric_factor);
  EXPECT_EQ(f.multi_contact.coupling, w.multi_contact.coupling);
  ASSERT_EQ(f.particles.size(), w.particles.size());
  for (std::size_t i = 0; i < f.particles.size(); ++i) {
    EXPECT_EQ(f.particles.position(i), w.particles.position(i)) << i;
    EXPECT_EQ(f.particles.radius[i], w.particles.radius[i]) << i;
    EXPECT_EQ(f.particles.mass(i), w.particles.mass(i)) << i;
  }
  ASSERT_EQ(f.materials.size(), w.materials.size());
  for (std::uint32_t a = 0; a < f.materials.size(); ++a)
    for (std::uint32_t b = 0; b < f.materials.size(); ++b) {
      EXPECT_EQ(f.materials.pair(a, b).effective_modulus, w.materials.pair(a, b).effective_modulus);
      EXPECT_EQ(f.materials.pair(a, b).damping_factor, w.materials.pair(a, b).damping_factor);
      EXPECT_EQ(f.materials.pair(a, b).friction, w.materials.pair(a, b).friction);
    }
  ASSERT_EQ(f.walls.size(), w.walls.size());
  for (std::size_t k = 0; k < f.walls.size(); ++k) {
    EXPECT_EQ(f.walls[k].name, w.walls[k].name);
    EXPECT_EQ(f.walls[k].normal, w.walls[k].normal);
    for (int step = 0; step <= 30; ++step) { // every 0.01 s of the first loading
      const double t = 0.01 * step;
      EXPECT_EQ(f.walls[k].initial_point + f.walls[k].motion.displacement(t),
                w.walls[k].initial_point + w.walls[k].motion.displacement(t))
          << f.walls[k].name << " at t = " << t;
    }
  }
}

} // namespace
} // namespace mcdem::io
