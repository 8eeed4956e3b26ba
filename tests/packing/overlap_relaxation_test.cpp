// The FIRE minimisation of the packing generator (packing/overlap_relaxation.hpp) on cases whose
// minimum is known: two overlapping grains between two walls come to rest at the one spacing
// where the Hertz forces of the three contacts balance, and a loose pair is left as it is.
#include "packing/overlap_relaxation.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mcdem;

namespace {

Wall plane(const char* name, Vec3 point, Vec3 normal) {
  Wall w;
  w.name = name;
  w.initial_point = w.point = point;
  w.normal = normal;
  return w;
}

const Material glass{"glass", 63e9, 0.22, 2500.0};

Particles pair_at(double left, double right, double radius) {
  Particles p;
  p.add({{left, 0.0, 0.0}, {}, {}, radius, 1000.0, 0, 1});
  p.add({{right, 0.0, 0.0}, {}, {}, radius, 1000.0, 0, 2});
  return p;
}

} // namespace

TEST(OverlapRelaxation, TwoGrainsBetweenWallsShareTheSqueezeEvenlyInAnyMaterial) {
  // Walls 3.9 r apart squeeze two grains of radius r: by symmetry the three contacts carry the
  // same force, and with R* = r/2 for the pair and r for a wall, √R* δ^{3/2} equal means
  // δ_pair = 2^{1/3} δ_wall, with 2 δ_wall + δ_pair = 4r − 3.9r = 0.1 r. E* drops out of the
  // minimum, and the fictitious masses scale with it: glass and a gel 10⁶ times softer end at the
  // same spacing.
  const double r = 1e-3;
  const Material gel{"gel", 23.3e3, 0.5, 11.5};
  for (const Material& material : {glass, gel}) {
    SCOPED_TRACE(material.name);
    std::vector<Wall> walls{plane("left", {0, 0, 0}, {1, 0, 0}),
                            plane("right", {3.9 * r, 0, 0}, {-1, 0, 0})};
    Particles p = pair_at(1.2 * r, 2.5 * r, r);
    RelaxationSettings settings;
    settings.skin = 0.2 * r;
    settings.force_tolerance = 1e-10;
    const RelaxationReport report = relax_overlaps(p, walls, material, settings);
    ASSERT_TRUE(report.converged);
    const double wall_overlap = 0.1 * r / (2.0 + std::cbrt(2.0));
    const std::size_t left = p.tag[0] == 1 ? 0 : 1, right = 1 - left;
    // The net forces are balanced to 1e-10 of the contact force, F ∝ δ^{3/2}: the positions are
    // found to about 1e-10 of the overlaps, far inside 1e-6.
    EXPECT_NEAR(p.x[left], r - wall_overlap, 1e-6 * wall_overlap);
    EXPECT_NEAR(p.x[right], 3.9 * r - r + wall_overlap, 1e-6 * wall_overlap);
    EXPECT_EQ(p.y[left], 0.0);
    // One touching pair of two grains: one grain contact per grain, the pair's δ / r̄ its mean.
    EXPECT_DOUBLE_EQ(report.coordination, 1.0);
    EXPECT_NEAR(report.mean_overlap, std::cbrt(2.0) * wall_overlap / r, 1e-6 * wall_overlap / r);
  }
}

TEST(OverlapRelaxation, ALooseGrainIsLeftWhereItIs) {
  const double r = 1e-3;
  std::vector<Wall> walls{plane("floor", {0, 0, 0}, {1, 0, 0})};
  Particles p = pair_at(2.0 * r, 5.0 * r, r);
  RelaxationSettings settings;
  settings.skin = 0.2 * r;
  const RelaxationReport report = relax_overlaps(p, walls, glass, settings);
  EXPECT_TRUE(report.converged);
  EXPECT_TRUE(report.loose);
  const std::size_t first = p.tag[0] == 1 ? 0 : 1;
  EXPECT_EQ(p.x[first], 2.0 * r);
  EXPECT_EQ(p.x[1 - first], 5.0 * r);
}
