// Checkpoints: a run checkpointed, read back and continued is bit-identical to the run that never
// stopped, across neighbour-list rebuilds and for every contact model; a checkpoint of another
// scene, or a file that is none, is refused; replacing a checkpoint leaves no temporary behind.
#include "io/checkpoint.hpp"
#include "io/input_error.hpp"
#include "io/scratch_folder.hpp"
#include "packing.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

using namespace mcdem;
using namespace mcdem::io;

namespace {

template <class Vector> bool same_bits(const Vector& a, const Vector& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

void expect_same_state(const Simulation& a, const Simulation& b) {
  const SimulationState x = a.state(), y = b.state();
  EXPECT_EQ(x.step, y.step);
  EXPECT_EQ(x.rebuilds, y.rebuilds);
  EXPECT_TRUE(same_bits(std::vector<double>{x.time}, std::vector<double>{y.time}));
  const Particles &p = x.particles, &q = y.particles;
  for (auto member :
       {&Particles::x, &Particles::y, &Particles::z, &Particles::vx, &Particles::vy, &Particles::vz,
        &Particles::wx, &Particles::wy, &Particles::wz, &Particles::fx, &Particles::fy,
        &Particles::fz, &Particles::tx, &Particles::ty, &Particles::tz})
    EXPECT_TRUE(same_bits(p.*member, q.*member));
  EXPECT_TRUE(same_bits(p.tag, q.tag));
  EXPECT_TRUE(same_bits(x.neighbor_list.partners, y.neighbor_list.partners));
  EXPECT_TRUE(same_bits(x.contacts.grain_springs, y.contacts.grain_springs));
  EXPECT_TRUE(same_bits(x.contacts.wall_forces, y.contacts.wall_forces));
  EXPECT_TRUE(same_bits(x.contacts.multi.effective_overlap, y.contacts.multi.effective_overlap));
  for (std::size_t w = 0; w < x.walls.size(); ++w) {
    EXPECT_EQ(x.walls[w].force.x, y.walls[w].force.x);
    EXPECT_EQ(x.walls[w].force.z, y.walls[w].force.z);
  }
}

class Restart : public ::testing::TestWithParam<ModelChoice> {};

} // namespace

TEST_P(Restart, ContinuedRunIsBitIdenticalToTheUninterruptedOne) {
  io::testing::ScratchFolder folder;
  const SimulationSetup setup = hdf5_testing::dense_setup(GetParam());
  Simulation uninterrupted{SimulationSetup(setup)};
  uninterrupted.run(150);

  Simulation first{SimulationSetup(setup)};
  first.run(70);
  const auto file = folder.path() / checkpoint_file_name;
  write_checkpoint(file, first, scene_fingerprint(setup), new_run_identity("scene.toml"));
  const std::uint64_t rebuilds_before = first.rebuild_count();
  Simulation continued(SimulationSetup(setup), read_checkpoint(file, setup));
  expect_same_state(first, continued);
  continued.run(80);
  ASSERT_GT(continued.rebuild_count(), rebuilds_before) << "no rebuild after the restart";
  expect_same_state(uninterrupted, continued);
  EXPECT_EQ(continued.last_report().multi.sweeps, uninterrupted.last_report().multi.sweeps);
}

INSTANTIATE_TEST_SUITE_P(Effects, Restart,
                         ::testing::Values(hdf5_testing::classical(), hdf5_testing::with_rolling(),
                                           hdf5_testing::multi_contact()));

TEST(Checkpoint, OfAnotherSceneIsRefused) {
  io::testing::ScratchFolder folder;
  const SimulationSetup setup = hdf5_testing::dense_setup(hdf5_testing::classical());
  const auto file = folder.path() / checkpoint_file_name;
  write_checkpoint(file, Simulation(SimulationSetup(setup)), scene_fingerprint(setup),
                   new_run_identity("scene.toml"));

  SimulationSetup other_dt = setup;
  other_dt.dt *= 0.5;
  EXPECT_THROW(read_checkpoint(file, other_dt), InputError);
  SimulationSetup other_effects = setup;
  other_effects.model.tangential = "none";
  EXPECT_THROW(read_checkpoint(file, other_effects), InputError);
  SimulationSetup other_walls = setup;
  other_walls.walls.pop_back();
  EXPECT_THROW(read_checkpoint(file, other_walls), InputError);

  SimulationSetup more_grains = hdf5_testing::dense_setup(hdf5_testing::classical(), 216);
  more_grains.dt = setup.dt;
  EXPECT_THROW(read_checkpoint(file, more_grains), InputError)
      << "same dt, effects and walls, other grains: the state does not fit";
}

TEST(Checkpoint, AFileThatIsNoneIsRefused) {
  io::testing::ScratchFolder folder;
  const SimulationSetup setup = hdf5_testing::dense_setup(hdf5_testing::classical());
  EXPECT_THROW(read_checkpoint(folder.write("garbage.h5", "not hdf5"), setup), InputError);
  EXPECT_THROW(read_checkpoint(folder.path() / "missing.h5", setup), InputError);
}

TEST(Checkpoint, ReplacesTheOldOneThroughATemporaryName) {
  io::testing::ScratchFolder folder;
  const SimulationSetup setup = hdf5_testing::dense_setup(hdf5_testing::classical());
  const auto file = folder.path() / checkpoint_file_name;
  Simulation simulation{SimulationSetup(setup)};
  write_checkpoint(file, simulation, scene_fingerprint(setup), new_run_identity("scene.toml"));
  simulation.run(5);
  // What a crash during an earlier write would have left.
  folder.write(std::string(checkpoint_file_name) + ".tmp", "half a file");
  write_checkpoint(file, simulation, scene_fingerprint(setup), new_run_identity("scene.toml"));
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  EXPECT_EQ(read_checkpoint(file, setup).step, 5u);
}
