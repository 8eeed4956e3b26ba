// A material table with one Young's modulus changed, against a table made with it from the
// start: what `mcdem fit --fit-modulus` runs each trial modulus with.
#include "kernel/materials.hpp"

#include <gtest/gtest.h>

namespace mcdem {
namespace {

TEST(MaterialTable, AChangedModulusGivesTheTableMadeWithIt) {
  const std::vector<PairInteraction> pairs{{0, 0, 0.5, 0.3, 0.0}, {0, 1, 0.8, 0.2, 0.01}};
  const NormalLawConstants law{"hertz", [](double e) { return -e; }, {}};
  const auto table = [&](double grain_modulus) {
    return MaterialTable({{"gel", grain_modulus, 0.5, 1000.0}, {"wall", 5e7, 0.3, 0.0}}, pairs,
                         law);
  };
  const MaterialTable changed = table(1e5).with_youngs_modulus(0, 3.7e5);
  const MaterialTable made = table(3.7e5);
  EXPECT_EQ(changed.material(0).youngs_modulus, 3.7e5);
  for (std::uint32_t a = 0; a < 2; ++a)
    for (std::uint32_t b = 0; b < 2; ++b) {
      // The same formulas of the same values: the same bits.
      const PairConstants &c = changed.pair(a, b), &m = made.pair(a, b);
      EXPECT_EQ(c.effective_modulus, m.effective_modulus);
      EXPECT_EQ(c.effective_shear_modulus, m.effective_shear_modulus);
      EXPECT_EQ(c.damping_factor, m.damping_factor);
      EXPECT_EQ(c.friction, m.friction);
      const std::size_t k = changed.pair_index(a, b);
      EXPECT_EQ(changed.columns().effective_modulus[k], m.effective_modulus);
      EXPECT_EQ(changed.columns().effective_shear_modulus[k], m.effective_shear_modulus);
    }
}

} // namespace
} // namespace mcdem
