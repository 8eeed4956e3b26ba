// Checkpoints: a run checkpointed, read back and continued is bit-identical to the run that never
// stopped, across neighbour-list rebuilds and for every contact model; a checkpoint of another
// scene, of another format version, or a file that is none, is refused for that reason;
// replacing a checkpoint leaves no temporary behind.
#include "io/checkpoint/checkpoint.hpp"
#include "io/files/hdf5_file.hpp"
#include "io/files/input_error.hpp"
#include "io/scratch_folder.hpp"
#include "kernel/contact_blocks.hpp"
#include "tests/hdf5/packing.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

// `before` steps, a checkpoint and a restart from it, then `after` steps with a rebuild among
// them: the same state as `before + after` steps without the restart.
void expect_restart_continues_bit_for_bit(const SimulationSetup& setup, std::uint64_t before,
                                          std::uint64_t after) {
  io::testing::ScratchFolder folder;
  Simulation uninterrupted{SimulationSetup(setup)};
  uninterrupted.run(before + after);

  Simulation first{SimulationSetup(setup)};
  first.run(before);
  const auto file = folder.path() / checkpoint_file_name;
  write_checkpoint(file, first, scene_fingerprint(setup), new_run_identity("scene.toml"));
  const std::uint64_t rebuilds_before = first.rebuild_count();
  Simulation continued(SimulationSetup(setup), read_checkpoint(file, setup));
  expect_same_state(first, continued);
  continued.run(after);
  ASSERT_GT(continued.rebuild_count(), rebuilds_before) << "no rebuild after the restart";
  expect_same_state(uninterrupted, continued);
  EXPECT_EQ(continued.last_report().multi.sweeps, uninterrupted.last_report().multi.sweeps);
}

class Restart : public ::testing::TestWithParam<ModelChoice> {};

} // namespace

TEST_P(Restart, ContinuedRunIsBitIdenticalToTheUninterruptedOne) {
  expect_restart_continues_bit_for_bit(hdf5_testing::dense_setup(GetParam()), 70, 80);
}

INSTANTIATE_TEST_SUITE_P(Effects, Restart,
                         ::testing::Values(hdf5_testing::classical(), hdf5_testing::with_rolling(),
                                           hdf5_testing::multi_contact()));

// From 8192 grains on the contact blocks, by which the springs are laid out, are sized from the
// grain count (10⁴ grains: eight blocks of 1250): a restart lays them out the same way.
TEST(Checkpoint, RestartsARunWhoseBlocksAreSizedByItsGrainCountBitForBit) {
  const SimulationSetup setup = hdf5_testing::dense_setup(hdf5_testing::with_rolling(), 10'000);
  ASSERT_NE(ContactBlocks(setup.particles.size()).grains(), 2048u);
  expect_restart_continues_bit_for_bit(setup, 20, 20);
}

// What read_checkpoint refused the file for, or "accepted".
std::string refusal(const std::filesystem::path& file, const SimulationSetup& setup) {
  try {
    read_checkpoint(file, setup);
  } catch (const InputError& error) {
    return error.what();
  }
  return "accepted";
}

// A refusal for another reason (a checkpoint of another dt refused for its walls) would tell the
// user to change what is not wrong: each must name what differs.
void expect_refused_for(const std::filesystem::path& file, const SimulationSetup& setup,
                        std::initializer_list<std::string_view> parts) {
  const std::string why = refusal(file, setup);
  for (std::string_view part : parts)
    EXPECT_NE(why.find(part), std::string::npos) << why << "\nwanted: " << part;
}

TEST(Checkpoint, OfAnotherSceneIsRefused) {
  io::testing::ScratchFolder folder;
  const SimulationSetup setup = hdf5_testing::dense_setup(hdf5_testing::classical());
  const auto file = folder.path() / checkpoint_file_name;
  write_checkpoint(file, Simulation(SimulationSetup(setup)), scene_fingerprint(setup),
                   new_run_identity("scene.toml"));

  SimulationSetup other_dt = setup;
  other_dt.dt *= 0.5;
  expect_refused_for(file, other_dt,
                     {file.string() + ": time.dt: written with a time step of", "the scene's is"});
  SimulationSetup other_effects = setup;
  other_effects.model.tangential = "none";
  expect_refused_for(file, other_effects,
                     {"model: written with effects", "mindlin tangential", "none tangential"});
  SimulationSetup other_walls = setup;
  other_walls.walls.pop_back();
  expect_refused_for(file, other_walls, {"walls: written for other walls than the scene's"});

  SimulationSetup more_grains = hdf5_testing::dense_setup(hdf5_testing::classical(), 216);
  more_grains.dt = setup.dt;
  // Same dt, effects and walls, other grains: the state does not fit.
  expect_refused_for(file, more_grains,
                     {"particles/x: has 125 entries where 216 (one per grain of the scene)"});
}

// A law's own parameter is part of the model the state was made with: continuing it on another
// spring would be another run. The refusal names the key, as for any other scene field.
TEST(Checkpoint, OfAnotherLawParameterIsRefusedNamingItsKey) {
  io::testing::ScratchFolder folder;
  ModelChoice hooke = hdf5_testing::classical();
  hooke.normal = model::HookeNormal::name;
  hooke.normal_parameters = {2.5e3};
  const SimulationSetup setup = hdf5_testing::dense_setup(hooke);
  const auto file = folder.path() / checkpoint_file_name;
  write_checkpoint(file, Simulation(SimulationSetup(setup)), scene_fingerprint(setup),
                   new_run_identity("scene.toml"));
  EXPECT_EQ(refusal(file, setup), "accepted");
  SimulationSetup stiffer = setup;
  stiffer.model.normal_parameters = {std::nextafter(2.5e3, 3e3)}; // one bit is enough
  expect_refused_for(file, stiffer,
                     {file.string() + ": model.stiffness: differs from the scene the checkpoint"});
}

// The hysteretic law keeps a plastic overlap per contact: a restart must carry it, bit for bit,
// through the checkpoint and the rebuilds after it, and refuse a changed spring.
namespace {
SimulationSetup hysteretic_setup(double unloading_stiffness) {
  support::PackingScene scene;
  scene.model = support::model_with(false, true, false, false);
  scene.model.normal = model::WaltonBraunNormal::name;
  scene.model.normal_parameters = {2e3, unloading_stiffness};
  scene.restitution = 1.0; // the law dissipates by itself, and takes no damping
  scene.skin_in_radii = 0.02;
  return support::packing_setup(support::PackingOptions::dense(125), scene);
}
} // namespace

TEST(Checkpoint, KeepsTheHystereticLawsPlasticOverlapsAndRefusesAnotherSpring) {
  io::testing::ScratchFolder folder;
  const SimulationSetup setup = hysteretic_setup(8e3);
  Simulation uninterrupted{SimulationSetup(setup)};
  uninterrupted.run(150);
  Simulation first{SimulationSetup(setup)};
  first.run(70);
  const auto file = folder.path() / checkpoint_file_name;
  write_checkpoint(file, first, scene_fingerprint(setup), new_run_identity("scene.toml"));
  const SimulationState saved = first.state();
  const AlignedVector<double>& plastic = saved.contacts.grain_normal_states;
  ASSERT_TRUE(std::any_of(plastic.begin(), plastic.end(), [](double d) { return d > 0.0; }))
      << "no contact has a plastic overlap to carry";
  const std::uint64_t rebuilds_before = first.rebuild_count();
  Simulation continued(SimulationSetup(setup), read_checkpoint(file, setup));
  expect_same_state(first, continued);
  EXPECT_TRUE(same_bits(first.state().contacts.grain_normal_states,
                        continued.state().contacts.grain_normal_states));
  EXPECT_TRUE(same_bits(first.state().contacts.wall_normal_states,
                        continued.state().contacts.wall_normal_states));
  continued.run(80);
  ASSERT_GT(continued.rebuild_count(), rebuilds_before) << "no rebuild after the restart";
  expect_same_state(uninterrupted, continued);
  EXPECT_TRUE(same_bits(uninterrupted.state().contacts.grain_normal_states,
                        continued.state().contacts.grain_normal_states));
  EXPECT_TRUE(same_bits(uninterrupted.state().contacts.wall_normal_states,
                        continued.state().contacts.wall_normal_states));

  SimulationSetup stiffer = hysteretic_setup(9e3);
  stiffer.dt = setup.dt; // the stiffer spring's bound is smaller: keep the time step as it was
  expect_refused_for(file, stiffer,
                     {file.string() + ": model.unloading_stiffness: differs from the scene"});
}

TEST(Checkpoint, AFileThatIsNoneIsRefused) {
  io::testing::ScratchFolder folder;
  const SimulationSetup setup = hdf5_testing::dense_setup(hdf5_testing::classical());
  const auto garbage = folder.write("garbage.h5", "not hdf5");
  expect_refused_for(garbage, setup, {garbage.string() + ": cannot be read as a checkpoint"});
  const auto missing = folder.path() / "missing.h5";
  expect_refused_for(missing, setup,
                     {missing.string() + ": cannot open the checkpoint: no such file"});
}

// A checkpoint another mcdem wrote in another layout, or an HDF5 file of another kind (frames),
// must be refused for what it is, not for the first dataset that does not fit.
TEST(Checkpoint, OfAnotherVersionOrKindIsRefusedSayingSo) {
  io::testing::ScratchFolder folder;
  const SimulationSetup setup = hdf5_testing::dense_setup(hdf5_testing::classical());
  const auto file = folder.path() / checkpoint_file_name;
  write_checkpoint(file, Simulation(SimulationSetup(setup)), scene_fingerprint(setup),
                   new_run_identity("scene.toml"));
  const auto mark = [&](const auto& change) {
    const auto edited = folder.path() / "edited.h5";
    std::filesystem::copy_file(file, edited, std::filesystem::copy_options::overwrite_existing);
    const hdf5::Handle out = hdf5::open_file(edited, true);
    change(out.get());
    return edited;
  };
  const auto newer = mark([](hid_t root) {
    hdf5::check(H5Adelete(root, "version"), "removing the version");
    hdf5::write_attribute<std::uint32_t>(root, "version", checkpoint_format_version + 1);
  });
  expect_refused_for(newer, setup,
                     {fmt::format("a checkpoint of format version {}; this mcdem reads version {}",
                                  checkpoint_format_version + 1, checkpoint_format_version)});
  const auto frames = mark([](hid_t root) {
    hdf5::check(H5Adelete(root, "format"), "removing the format mark");
    hdf5::write_string_attribute(root, "format", "mcdem frames");
  });
  expect_refused_for(frames, setup, {frames.string() + ": not an mcdem checkpoint"});
  // Written by a build that cuts the grains into other contact blocks: its springs sit in
  // other slots, though their count may match.
  const std::size_t grains = setup.particles.size();
  const std::uint64_t here = ContactBlocks(grains).grains();
  const auto other_cut = mark([&](hid_t root) {
    hdf5::check(H5Adelete(root, "contact_block_grains"), "removing the block size");
    hdf5::write_attribute<std::uint64_t>(root, "contact_block_grains", here + 1);
  });
  expect_refused_for(other_cut, setup,
                     {fmt::format("contact_block_grains: the springs were laid out for blocks of "
                                  "{} grains, this mcdem cuts {} grains into blocks of {}",
                                  here + 1, grains, here)});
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
