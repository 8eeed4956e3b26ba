// How the multiple-contact model couples contacts: γ = 0 is the classical model bit for bit, a
// pair that does not touch becomes a contact through a third contact, the iterated mode reaches
// its fixed point, lagged and iterated agree as dt → 0, and threads change nothing.
#include "support/model_choices.hpp"
#include "tests/multi_contact/reference_sums.hpp"
#include "tests/multi_contact/scenes.hpp"

#include "kernel/laws/hertz.hpp"
#include "kernel/parallel.hpp"
#include "support/random_packing.hpp"
#include "support/thread_count.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <utility>

using namespace mcdem;
using namespace mcdem::testing;

namespace {

bool same_bits(const AlignedVector<double>& a, const AlignedVector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_identical_state(const Simulation& a, const Simulation& b) {
  const Particles &p = a.particles(), &q = b.particles();
  EXPECT_TRUE(p.tag == q.tag);
  for (auto member : {&Particles::x, &Particles::y, &Particles::z, &Particles::vx, &Particles::vy,
                      &Particles::vz, &Particles::wx, &Particles::wy, &Particles::wz,
                      &Particles::fx, &Particles::fy, &Particles::fz})
    EXPECT_TRUE(same_bits(p.*member, q.*member));
  for (std::size_t w = 0; w < a.walls().size(); ++w)
    EXPECT_TRUE(a.walls()[w].force == b.walls()[w].force) << a.walls()[w].name;
}

SimulationSetup compressed_lattice(int per_side, ModelChoice effects,
                                   const MultiContactSettings& mc) {
  SimulationSetup s = dense_lattice(per_side, 0.01, 0.08, 7);
  s.model = effects;
  s.multi_contact = mc;
  // The top plate comes down at 5 mm/s, compressing the packing as in the hydrogel case.
  s.walls[5].motion = WallMotion::constant_velocity({0, 0, -5e-3});
  return s;
}

} // namespace

TEST(Coupling, ZeroGeometricFactorIsTheClassicalModelBitForBit) {
  ModelChoice classical = support::model_with(true, true, false, false),
              multi = support::model_with(true, true, false, true);
  Simulation reference(compressed_lattice(6, classical, {}));
  reference.run(300);
  ASSERT_GT(reference.rebuild_count(), 1u) << "the comparison should span a rebuild";
  ASSERT_GT(reference.contact_count(), 200u);
  for (const SumPrecision precision : {SumPrecision::double_precision, SumPrecision::mixed}) {
    MultiContactSettings mc = lagged(0.0, 0.05 * 0.01);
    mc.precision = precision;
    Simulation zero(compressed_lattice(6, multi, mc));
    zero.run(300);
    expect_identical_state(reference, zero);
  }
}

TEST(Coupling, APairAtASmallGapBecomesAContactThroughAThirdContact) {
  // Grain A presses on the floor; grain B sits above A with a gap. The floor contact raises the
  // surface of A at its top pole by δ_{w→c} (opposite poles), which closes the gap.
  const double r = 0.01, floor_overlap = 8e-4, gap = 1e-6;
  SimulationSetup s;
  s.materials = grain_and_plate_materials(hydrogel_modulus, hydrogel_poisson, 0.9, 0.0);
  const double za = r - floor_overlap, zb = za + 2 * r + gap;
  s.particles.add({{0, 0, za}, {}, {}, r, hydrogel_density, 0, 1});
  s.particles.add({{0, 0, zb}, {}, {}, r, hydrogel_density, 0, 2});
  s.walls = {plane("floor", {0, 0, 0}, {0, 0, 1})};
  s.model = support::model_with(false, false, false, true);
  s.multi_contact = iterated(1.125, 0.05 * r, 1e-14);
  s.dt = 1e-6;
  s.skin = 0.1 * r;
  Simulation sim(std::move(s));

  const auto& rows = sim.contact_state().multi;
  const auto& list = sim.neighbor_list();
  const std::size_t a = sim.particles().tag[0] == 1 ? 0 : 1;
  const std::uint32_t pair_entry = list.offsets[a];
  ASSERT_EQ(list.offsets[a + 1] - pair_entry, 1u);
  const double pair_geometric = rows.overlap[pair_entry];
  ASSERT_LT(pair_geometric, 0.0);

  // Independent fixed point of the two contacts of A (B has no other contact, so S_B = 0):
  // δ_w = δ_L,w + k_w F(δ_AB), δ_AB = δ_L,AB + k_AB F(δ_w), both opposite-pole terms.
  const double nu = hydrogel_poisson;
  const auto pole_factor = [&](double distance) {
    return 1.125 * (1 + nu) * (3 - 2 * nu) / (2 * std::numbers::pi * hydrogel_modulus * distance);
  };
  const double lever_floor = r - 0.5 * floor_overlap, lever_pair = r; // B is not touched yet
  const double k = pole_factor(lever_floor + lever_pair);
  const double e_wall = sim.materials().pair(0, 1).effective_modulus;
  const double e_pair = sim.materials().pair(0, 0).effective_modulus;
  const auto hertz = [](double e, double radius, double d) {
    return d > 0 ? 4.0 / 3.0 * e * std::sqrt(radius) * std::pow(d, 1.5) : 0.0;
  };
  double d_wall = floor_overlap, d_pair = pair_geometric;
  for (int sweep = 0; sweep < 200; ++sweep) {
    const double f_wall = hertz(e_wall, r, d_wall), f_pair = hertz(e_pair, 0.5 * r, d_pair);
    d_pair = pair_geometric + k * f_wall;
    d_wall = floor_overlap + k * f_pair;
  }
  ASSERT_GT(d_pair, 0.0) << "the scene should close the gap";
  EXPECT_NEAR(rows.effective_overlap[pair_entry], d_pair, 1e-9 * d_pair);
  // B is pushed up although the grains do not overlap.
  const std::size_t b = 1 - a;
  EXPECT_GT(sim.particles().fz[b], 0.0);
  EXPECT_NEAR(sim.particles().fz[b], hertz(e_pair, 0.5 * r, d_pair),
              1e-8 * hertz(e_pair, 0.5 * r, d_pair));
}

TEST(Coupling, IteratedForcesSatisfyTheFixedPointOnADensePacking) {
  const double tolerance = 1e-9;
  SimulationSetup s = compressed_lattice(5, support::model_with(true, true, false, true),
                                         iterated(1.125, 0.05 * 0.01, tolerance));
  Simulation sim(std::move(s));
  sim.run(20);
  const auto& report = sim.last_report().multi;
  ASSERT_LE(report.residual, tolerance);
  ASSERT_LT(report.sweeps, 200) << "did not converge";
  ASSERT_EQ(report.denominator_floors, 0u);

  // Recompute every grain's sums from the stored forces with the component-form field and
  // check δ_eff = δ_L + S_i + S_j. One more sweep would move δ_eff by at most the contraction
  // factor (< 1) times the last change (≤ tolerance · r), so that bounds the mismatch.
  const Particles& p = sim.particles();
  const NeighborList& list = sim.neighbor_list();
  const auto& rows = sim.contact_state().multi;
  const double gap = sim.multi_contact().gap;
  const ReferenceSums reference = reference_sums(sim, rows);
  const std::vector<double>&sums = reference.grain, &wall_sums = reference.wall;
  std::size_t contacts = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (auto e = list.offsets[i]; e < list.offsets[i + 1]; ++e) {
      if (!(rows.overlap[e] > -gap)) continue;
      const double target = rows.overlap[e] + sums[e] + sums[rows.mirror[e]];
      // 1e-12 r of slack for the rounding of the two evaluations.
      EXPECT_NEAR(rows.effective_overlap[e], target, (tolerance + 1e-12) * p.radius[i]);
      contacts += rows.effective_overlap[e] > 0;
    }
    for (auto w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w)
      if (rows.wall_overlap[w] > -gap) {
        EXPECT_NEAR(rows.wall_effective_overlap[w], rows.wall_overlap[w] + wall_sums[w],
                    (tolerance + 1e-12) * p.radius[i]);
      }
  }
  EXPECT_GT(contacts, 2 * p.size()) << "a dense packing has several contacts per grain";
}

TEST(Coupling, LaggedAndIteratedAgreeAsTheStepShrinks) {
  // Lagging uses forces one step old, an O(dt) error in a compression that changes the forces
  // steadily, so the difference of the plate force between the modes should halve with dt.
  const double end_time = 4e-3;
  std::vector<double> differences;
  for (double dt : {4e-5, 2e-5, 1e-5}) {
    double plate_force[2];
    for (int mode = 0; mode < 2; ++mode) {
      SimulationSetup s =
          compressed_lattice(4, support::model_with(true, false, false, true),
                             mode == 0 ? lagged(1.125, 5e-4) : iterated(1.125, 5e-4, 1e-12));
      s.materials = grain_and_plate_materials(hydrogel_modulus, hydrogel_poisson, 0.3, 0.0);
      s.dt = dt;
      s.gravity = {};
      Simulation sim(std::move(s));
      sim.run(static_cast<std::uint64_t>(std::llround(end_time / dt)));
      plate_force[mode] = sim.walls()[5].force.z;
    }
    differences.push_back(std::abs(plate_force[0] - plate_force[1]) / std::abs(plate_force[1]));
  }
  EXPECT_LT(differences[2], 1e-2);
  for (std::size_t k = 1; k < differences.size(); ++k) {
    // First order: each halving divides the difference by about 2; allow 1.5–3 for the
    // higher-order terms at these step sizes.
    EXPECT_GT(differences[k - 1] / differences[k], 1.5) << k;
    EXPECT_LT(differences[k - 1] / differences[k], 3.0) << k;
  }
}

TEST(Coupling, OneAndTwoThreadsGiveTheSameBits) {
  // Mixed sums share every loop but the sums' arithmetic with double, so lagged covers them.
  const std::pair<Coupling, SumPrecision> modes[] = {
      {Coupling::lagged, SumPrecision::double_precision},
      {Coupling::iterated, SumPrecision::double_precision},
      {Coupling::lagged, SumPrecision::mixed}};
  for (const auto& [coupling, precision] : modes) {
    MultiContactSettings mc = iterated(1.125, 5e-4, 1e-10);
    mc.coupling = coupling;
    mc.precision = precision;
    mc.relaxation = coupling == Coupling::iterated ? 0.8 : 1.0;
    std::vector<Simulation> runs;
    for (int threads : test_threads::thread_counts) {
      const test_threads::ScopedThreadCount scoped(threads);
      runs.emplace_back(compressed_lattice(6, support::model_with(true, true, false, true), mc));
      runs.back().run(150);
    }
    for (std::size_t k = 1; k < runs.size(); ++k)
      expect_identical_state(runs[0], runs[k]);
  }
}

TEST(Coupling, SymmetricSqueezeGivesSymmetricOverlaps) {
  // Three equal grains in a row between two plates: the outer two are mirror images.
  const double r = 0.01, squeeze = 2e-4;
  SimulationSetup s;
  s.materials = grain_and_plate_materials(hydrogel_modulus, hydrogel_poisson, 0.9, 0.0);
  const double step = 2 * r - squeeze;
  for (int k = 0; k < 3; ++k)
    s.particles.add({{0, 0, r - squeeze + k * step},
                     {},
                     {},
                     r,
                     hydrogel_density,
                     0,
                     static_cast<std::uint32_t>(k + 1)});
  s.walls = {plane("bottom", {0, 0, 0}, {0, 0, 1}),
             plane("top", {0, 0, 2 * (r - squeeze) + 2 * step}, {0, 0, -1})};
  s.model = support::model_with(false, false, false, true);
  s.multi_contact = iterated(1.125, 0.05 * r, 1e-14);
  s.dt = 1e-6;
  s.skin = 0.1 * r;
  Simulation sim(std::move(s));
  const double bottom = sim.walls()[0].force.z, top = sim.walls()[1].force.z;
  EXPECT_NEAR(-bottom, top, 1e-9 * top); // mirror positions agree to rounding of the placement
  const auto& rows = sim.contact_state().multi;
  for (double d : rows.wall_effective_overlap)
    EXPECT_GT(d, squeeze);
}

TEST(Coupling, TheGapGrowsWithTheInducedOverlapsOrReportsThem) {
  // A grain pressed into the floor lifts its top pole by far more than the 1 nm gap under the
  // grain above it.
  for (bool grow : {true, false}) {
    const double r = 0.01;
    SimulationSetup s;
    s.materials = grain_and_plate_materials(hydrogel_modulus, hydrogel_poisson, 0.9, 0.0);
    s.particles.add({{0, 0, r - 8e-4}, {}, {}, r, hydrogel_density, 0, 1});
    s.particles.add({{0, 0, 3 * r - 8e-4 + 5e-10}, {}, {}, r, hydrogel_density, 0, 2});
    s.walls = {plane("floor", {0, 0, 0}, {0, 0, 1})};
    s.model = support::model_with(false, false, false, true);
    s.multi_contact = lagged(1.125, 1e-9);
    s.multi_contact.grow_gap = grow;
    s.dt = 1e-6;
    s.skin = 0.1 * r;
    Simulation sim(std::move(s));
    const MultiContactReport report = sim.last_report().multi;
    ASSERT_GT(report.largest_induced, 1e-9);
    EXPECT_TRUE(report.gap_exceeded);
    EXPECT_EQ(report.gap, 1e-9);
    const std::uint64_t rebuilds = sim.rebuild_count();
    sim.step();
    if (grow) {
      EXPECT_EQ(sim.last_report().multi.gap,
                MultiContactSettings::gap_headroom * report.largest_induced);
      EXPECT_EQ(sim.rebuild_count(), rebuilds + 1) << "the wider gap needs a wider list";
    } else {
      EXPECT_EQ(sim.multi_contact().gap, 1e-9);
      EXPECT_EQ(sim.rebuild_count(), rebuilds);
    }
  }
}

TEST(Coupling, LaggedStartsFromTheFixedPointOfTheInitialState) {
  // The plate squeeze of plate_squeeze_test: lagged, the very first evaluation already carries
  // the induced overlaps an iterated solve gives, instead of plain Hertz.
  const double r = 0.01, overlap = 5e-4;
  const auto squeezed = [&](Coupling coupling) {
    SimulationSetup s;
    s.materials = grain_and_plate_materials(hydrogel_modulus, hydrogel_poisson, 0.9, 0.0);
    s.particles.add({{0, 0, r - overlap}, {}, {}, r, hydrogel_density, 0, 1});
    s.walls = {plane("bottom", {0, 0, 0}, {0, 0, 1}),
               plane("top", {0, 0, 2 * (r - overlap)}, {0, 0, -1})};
    s.model = support::model_with(false, false, false, true);
    s.multi_contact = iterated(1.125, 0.05 * r, 1e-12);
    s.multi_contact.coupling = coupling;
    s.dt = 1e-6;
    s.skin = 0.1 * r;
    return Simulation(std::move(s));
  };
  const double lagged_force = squeezed(Coupling::lagged).walls()[1].force.z;
  const double iterated_force = squeezed(Coupling::iterated).walls()[1].force.z;
  // The lagged evaluation is one sweep past a state converged to 1e-12 r: the same to ~1e-11.
  EXPECT_NEAR(lagged_force, iterated_force, 1e-9 * iterated_force);
}

TEST(Coupling, BothEntriesOfEveryPairHoldTheSameBitsAcrossBlocks) {
  // 4500 grains, three blocks of the contact loop: a pair inside a block is evaluated once and
  // written to both grains' entries, a pair across blocks by each side. Either way both entries
  // must hold the same δ_L, δ_eff and force, and opposite normals.
  support::PackingScene scene;
  scene.model = support::model_with(true, true, false, true);
  const support::PackingOptions options = support::PackingOptions::dense(4500, 5);
  SimulationSetup setup = support::packing_setup(options, scene);
  setup.multi_contact.gap = 0.05 * options.mean_radius;
  setup.multi_contact.max_sweeps = 4; // the initial fixed point need not converge here
  Simulation sim(std::move(setup));
  sim.run(5);
  const NeighborList& list = sim.neighbor_list();
  const MultiContactRows& rows = sim.contact_state().multi;
  const ContactBlocks blocks(list.size());
  std::size_t mismatches = 0, loaded_inside = 0, loaded_across = 0;
  for (std::size_t i = 0; i < list.size(); ++i)
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      const std::uint32_t twin = rows.mirror[s], j = list.partners[s];
      mismatches += rows.overlap[s] != rows.overlap[twin] ||
                    rows.effective_overlap[s] != rows.effective_overlap[twin] ||
                    rows.elastic_force[s] != rows.elastic_force[twin] ||
                    !(rows.normal[s] == -rows.normal[twin]);
      if (rows.elastic_force[s] > 0.0)
        ++(blocks.index(i) == blocks.index(j) ? loaded_inside : loaded_across);
    }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(loaded_inside, 1000u);
  EXPECT_GT(loaded_across, 100u);
}
