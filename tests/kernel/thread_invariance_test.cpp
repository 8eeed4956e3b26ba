// Results must not depend on the thread count: every parallel loop gives each index to one
// thread that writes only what it owns (kernel/parallel.hpp). A dense polydisperse packing in a
// box of walls, with gravity, damping and friction, run through neighbour rebuilds and
// reorders, must give the same bits at 1, 2, 3 and 4 threads, on either normal law; 3 threads split
// the blocks of pairs unevenly, where 2 and 4 split them into halves and quarters.
#include "integrator/time_step.hpp"
#include "kernel/model/registry.hpp"
#include "support/model_choices.hpp"
#include "support/random_packing.hpp"
#include "support/thread_count.hpp"

#include <gtest/gtest.h>

#include <cstring>

using namespace mcdem;

namespace {
// More grains than two blocks of the classical loop (2048, kernel/contact_blocks.hpp), so pairs
// inside and across blocks both occur. Under AddressSanitizer (CI builds it unoptimised) a step
// costs ~40 times more; the shorter run still starts dense and still rebuilds and reorders.
// A multiple-contact step costs several classical ones, so that run is shorter; it still
// rebuilds three times.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t grain_count = 4500;
constexpr std::uint64_t steps = 12, multi_contact_steps = 10;
#else
constexpr std::size_t grain_count = 4500;
constexpr std::uint64_t steps = 100, multi_contact_steps = 16;
#endif

template <class T> bool same_bits(const AlignedVector<T>& a, const AlignedVector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

struct Outcome {
  Particles particles;
  std::vector<Wall> walls;
  std::uint64_t rebuilds = 0, contacts = 0;
};

Outcome run_dense_packing(int threads, ModelChoice effects, double rolling_friction,
                          const MultiContactSettings& multi_contact, std::size_t grains) {
  test_threads::ScopedThreadCount scoped(threads);
  support::PackingScene scene;
  scene.model = effects;
  scene.skin_in_radii = 0.2; // the dense packing expands: still a rebuild every few steps
  SimulationSetup setup = support::packing_setup(support::PackingOptions::dense(grains, 7), scene);
  const model::NormalLaw law = normal_law(effects.normal);
  setup.materials = MaterialTable({scene.material}, {{0, 0, 0.5, 0.5, rolling_friction}},
                                  law.constants(effects.normal_parameters));
  setup.dt =
      scene.dt_fraction_of_safe * time_step_bound(setup.particles, setup.materials, law).safe_dt;
  setup.multi_contact = multi_contact;
  Simulation sim(std::move(setup));
  sim.run(effects.induced_overlap() ? multi_contact_steps : steps);
  return {sim.particles(), sim.walls(), sim.rebuild_count(), sim.contact_count()};
}

void expect_same_bits(const Outcome& reference, const Outcome& other) {
  const Particles &a = reference.particles, &b = other.particles;
  EXPECT_TRUE(same_bits(a.tag, b.tag)) << "same reordering";
  for (auto member :
       {&Particles::x, &Particles::y, &Particles::z, &Particles::vx, &Particles::vy, &Particles::vz,
        &Particles::wx, &Particles::wy, &Particles::wz, &Particles::fx, &Particles::fy,
        &Particles::fz, &Particles::tx, &Particles::ty, &Particles::tz})
    EXPECT_TRUE(same_bits(a.*member, b.*member));
  ASSERT_EQ(reference.walls.size(), other.walls.size());
  for (std::size_t w = 0; w < reference.walls.size(); ++w) {
    EXPECT_EQ(reference.walls[w].force, other.walls[w].force) << w;
    EXPECT_EQ(reference.walls[w].torque, other.walls[w].torque) << w;
  }
  EXPECT_EQ(reference.rebuilds, other.rebuilds);
  EXPECT_EQ(reference.contacts, other.contacts);
}

void check_invariance(ModelChoice effects, double rolling_friction,
                      const MultiContactSettings& multi_contact = {},
                      std::size_t grains = grain_count) {
  const Outcome one = run_dense_packing(1, effects, rolling_friction, multi_contact, grains);
  // The run must exercise what the test claims: many contacts, several rebuilds with reorders.
  EXPECT_GT(one.contacts, 2 * one.particles.size());
  EXPECT_GE(one.rebuilds, 3u);
  for (int threads : {2, 3, 4}) {
    SCOPED_TRACE(threads);
    expect_same_bits(one,
                     run_dense_packing(threads, effects, rolling_friction, multi_contact, grains));
  }
}
} // namespace

TEST(ThreadInvariance, DensePackingWithFrictionIsBitIdenticalAt1234Threads) {
  check_invariance(support::model_with(true, true, false, false), 0.0);
}

TEST(ThreadInvariance, DensePackingWithRollingResistanceIsBitIdenticalAt1234Threads) {
  check_invariance(support::model_with(true, true, true, false), 0.05);
}

// From 8192 grains on the blocks are sized from the grain count to make their number a multiple
// of eight: 10⁴ grains give eight blocks of 1250, which 3 threads split 3, 3 and 2.
TEST(ThreadInvariance, TenThousandGrainsInBlocksSizedByTheirCountAreBitIdenticalAt1234Threads) {
  check_invariance(support::model_with(true, true, false, false), 0.0, {}, 10'000);
}

// The linear normal law goes through the same loop with a stiffness of its own: 2.5e3 N/m is about
// the Hertz tangent stiffness 2 E* √(R* δ) at this packing's mean overlap of 0.1 r̄, so the run
// expands and rebuilds like the Hertz ones.
TEST(ThreadInvariance, DensePackingOnTheHookeLawIsBitIdenticalAt1234Threads) {
  ModelChoice hooke = support::model_with(true, true, false, false);
  hooke.normal = model::HookeNormal::name;
  hooke.normal_parameters = {2.5e3};
  check_invariance(hooke, 0.0);
}

// The multiple-contact model's items write δ_eff and the force to both entries of a pair inside a
// block, and its sums read both grains' rows: the same bits at any thread count, both couplings.
TEST(ThreadInvariance, DensePackingWithTheMultipleContactModelIsBitIdenticalAt1234Threads) {
  for (const Coupling coupling : {Coupling::lagged, Coupling::iterated}) {
    SCOPED_TRACE(to_string(coupling));
    MultiContactSettings mc;
    mc.coupling = coupling;
    mc.gap = 0.05 * support::PackingOptions::dense(grain_count, 7).mean_radius;
    // Sweeps capped low: the test is about bits, which an unconverged sweep keeps as well, and
    // the cap bounds the cost of the initial fixed point on this packing's 0.1 r̄ overlaps.
    mc.tolerance = 1e-6;
    mc.max_sweeps = 4;
    check_invariance(support::model_with(true, true, false, true), 0.0, mc);
  }
}
