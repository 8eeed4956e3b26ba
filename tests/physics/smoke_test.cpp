#include "integrator/simulation.hpp"

#include <gtest/gtest.h>
#include <cstdio>

using namespace mcdem;

TEST(Smoke, HeadOn) {
  SimulationSetup s;
  s.materials = MaterialTable({{"glass", 1e7, 0.3, 2500}}, {{0, 0, 0.5, 0.0, 0.0}});
  const double r = 0.005, v = 0.5;
  s.particles.add({{-r * 1.01, 0, 0}, {v, 0, 0}, {}, r, 2500, 0, 1});
  s.particles.add({{r * 1.01, 0, 0}, {-v, 0, 0}, {}, r, 2500, 0, 2});
  s.effects = {true, false, false, false};
  s.dt = 1e-7;
  s.skin = 0.1 * r;
  Simulation sim(std::move(s));
  sim.run(20000);
  const auto& p = sim.particles();
  double va = p.vx[0], vb = p.vx[1];
  std::printf("v %g %g rebuilds %llu\n", va, vb, (unsigned long long)sim.rebuild_count());
  EXPECT_NEAR(std::abs(vb - va) / (2 * v), 0.5, 0.01);
}
