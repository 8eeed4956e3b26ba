// `mcdem analyze` on frames written by hand with the layout `mcdem run` writes, against the
// measures computed here independently: P(f/⟨f⟩), the coordination with and without rattlers,
// the fabric and its anisotropy, the tail exponent of an exactly exponential histogram, the
// Hertz exponent 3/2, and β and the overlap link of a plate whose force and overlaps follow
// chosen power laws; then on frames of a run of the engine at rest under the Hertz law alone.
#include "tests/hdf5/hand_made_frames.hpp"
#include "tests/io/mcdem_process.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <sstream>

using namespace mcdem;
using namespace mcdem::io::testing;

namespace {

// A CSV written by mcdem analyze, by column name.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& column) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == column) return rows.at(row)[c];
    ADD_FAILURE() << "no column " << column;
    return std::nan("");
  }
};

Table read_table(const std::filesystem::path& file) {
  std::istringstream in(contents(file));
  Table t;
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  while (std::getline(header, cell, ','))
    t.columns.push_back(cell);
  while (std::getline(in, line)) {
    std::istringstream row(line);
    t.rows.emplace_back();
    while (std::getline(row, cell, ','))
      t.rows.back().push_back(std::strtod(cell.c_str(), nullptr));
  }
  return t;
}

// Grains of radii in [0.8, 1.2] mm joined by random pairs, each pushed by the Hertz law
// f = E* √R* δ^{3/2} of its own overlap along a random direction.
constexpr double youngs = 2e4; // E* [Pa]

HandFrames hertz_network(std::size_t grains, std::size_t pairs, std::uint32_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  HandFrames h;
  for (std::size_t i = 0; i < grains; ++i)
    h.radius.push_back(0.8e-3 + 0.4e-3 * uniform(random));
  std::set<std::pair<std::uint32_t, std::uint32_t>> chosen;
  std::vector<HandContact> frame;
  while (chosen.size() < pairs) {
    auto a = static_cast<std::uint32_t>(uniform(random) * grains);
    auto b = static_cast<std::uint32_t>(uniform(random) * grains);
    if (a == b || !chosen.insert({std::min(a, b), std::max(a, b)}).second) continue;
    const double r = h.radius[a] * h.radius[b] / (h.radius[a] + h.radius[b]);
    const double delta = r * (1e-3 + 2e-2 * uniform(random));
    Vec3 n{uniform(random) - 0.5, uniform(random) - 0.5, uniform(random) - 0.5};
    n = (1.0 / norm(n)) * n;
    const double f = youngs * std::sqrt(r) * std::pow(delta, 1.5);
    frame.push_back({std::min(a, b), std::max(a, b), f * n, delta, delta});
  }
  h.frames.push_back(frame);
  // Every fifth grain on a wall, some twice: walls hold grains the pairs alone would not.
  h.wall_contacts.push_back({});
  for (std::uint32_t i = 0; i < grains; i += 5)
    h.wall_contacts[0].insert(h.wall_contacts[0].end(), i % 2 ? 1 : 2, i);
  h.walls.push_back({"top", {0, 0, -1}, {{0, 0, 1}}, {{0, 0, 0}}});
  return h;
}

std::vector<double> forces_of(const std::vector<HandContact>& frame) {
  std::vector<double> f;
  for (const HandContact& c : frame)
    f.push_back(norm(c.normal_force));
  return f;
}

// The rattlers by another route than the code's: every grain below 4 contacts among those left
// (its wall contacts included) is removed at once, round after round, until a round removes
// none.
std::pair<double, std::size_t> rattler_free(const std::vector<HandContact>& frame,
                                            const std::vector<std::uint32_t>& on_walls,
                                            std::size_t grains) {
  std::vector<bool> kept(grains, true);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> degree(grains, 0);
    for (std::uint32_t i : on_walls)
      ++degree[i];
    for (const HandContact& c : frame)
      if (kept[c.a] && kept[c.b]) ++degree[c.a], ++degree[c.b];
    for (std::size_t i = 0; i < grains; ++i)
      if (kept[i] && degree[i] < 4) kept[i] = false, changed = true;
  }
  std::size_t left = 0, ends = 0;
  for (std::size_t i = 0; i < grains; ++i)
    left += kept[i];
  for (const HandContact& c : frame)
    ends += 2 * (kept[c.a] && kept[c.b]);
  return {left ? static_cast<double>(ends) / static_cast<double>(left) : 0.0, grains - left};
}

TEST(Analyze, HandMadeNetworkGivesItsDistributionCoordinationFabricAndHertzExponent) {
  ScratchFolder folder;
  const HandFrames h = hertz_network(80, 250, 7);
  write_hand_made_frames(folder.path() / "frames.h5", h);
  const Outcome run = run_mcdem(folder, "analyze . --no-figures");
  ASSERT_EQ(run.status, 0) << run.err;
  const Table table = read_table(folder.path() / "analysis.csv");
  const Table bins = read_table(folder.path() / "analysis-forces.csv");
  ASSERT_EQ(table.rows.size(), 1u);
  const auto& frame = h.frames[0];
  const std::vector<double> f = forces_of(frame);
  double mean = 0.0;
  for (double x : f)
    mean += x / static_cast<double>(f.size());
  // The mean and every bin's count: sums of the same values, to rounding.
  EXPECT_NEAR(table.at(0, "mean_force"), mean, 1e-12 * mean);
  std::map<int, int> count;
  for (double x : f)
    ++count[static_cast<int>(x / mean / 0.1)];
  const std::size_t bins_with_forces = count.size();
  std::size_t filled = 0;
  for (std::size_t k = 0; k < bins.rows.size(); ++k) {
    const int bin = static_cast<int>(std::lround(bins.at(k, "bin_low") / 0.1));
    EXPECT_EQ(bins.at(k, "count"), count[bin]) << "bin " << bin;
    EXPECT_NEAR(bins.at(k, "density"), count[bin] / (0.1 * static_cast<double>(f.size())), 1e-12);
    filled += count[bin] > 0;
  }
  EXPECT_EQ(filled, bins_with_forces) << "every force is in a bin";

  EXPECT_DOUBLE_EQ(table.at(0, "coordination"), 2.0 * 250 / 80);
  const auto [z_free, rattlers] = rattler_free(frame, h.wall_contacts[0], 80);
  const auto [z_free_alone, rattlers_alone] = rattler_free(frame, {}, 80);
  EXPECT_LT(rattlers, rattlers_alone) << "the walls hold grains that would be rattlers";
  EXPECT_GT(rattlers, 0u) << "the network has rattlers to remove";
  EXPECT_LT(rattlers, 80u) << "and a load-bearing core";
  EXPECT_DOUBLE_EQ(table.at(0, "rattler_free_coordination"), z_free);
  EXPECT_EQ(table.at(0, "rattlers"), static_cast<double>(rattlers));

  // The fabric from the chosen directions (the forces' are the same up to rounding).
  double r[3][3] = {};
  for (const HandContact& c : frame) {
    const Vec3 n = (1.0 / norm(c.normal_force)) * c.normal_force;
    const double v[3] = {n.x, n.y, n.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r[i][j] += v[i] * v[j] / static_cast<double>(frame.size());
  }
  const char* names[6] = {"fabric.xx", "fabric.yy", "fabric.zz",
                          "fabric.xy", "fabric.xz", "fabric.yz"};
  const int index[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(table.at(0, names[k]), r[index[k][0]][index[k][1]], 1e-12) << names[k];

  // Hertz with a radius that varies from contact to contact: the exponent of δ once ln R* is
  // regressed out is 3/2 to the rounding of ~1e2 logarithms (1e-12 observed).
  EXPECT_NEAR(table.at(0, "contact_exponent"), 1.5, 1e-6);
  EXPECT_NEAR(table.at(0, "contact_exponent_geometric"), 1.5, 1e-6);
  EXPECT_EQ(table.at(0, "fitted_contacts"), 250.0);
}

// Contacts along x, y and z in the ratio 1 : 1 : 2 give R = diag(1/4, 1/4, 1/2), whose
// anisotropy |R_zz − R_xx| is 1/4; the same along all three axes equally give 0.
TEST(Analyze, FabricAnisotropyOfAxialNetworks) {
  ScratchFolder folder;
  HandFrames h;
  h.radius.assign(8, 1e-3);
  for (const std::vector<int>& per_axis : {std::vector<int>{1, 1, 2}, std::vector<int>{3, 3, 3}}) {
    std::vector<HandContact> frame;
    std::uint32_t a = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < per_axis[static_cast<std::size_t>(axis)]; ++k, ++a) {
        Vec3 force;
        (axis == 0 ? force.x : axis == 1 ? force.y : force.z) = k % 2 ? -0.5 : 0.25;
        frame.push_back({a % 7, a % 7 + 1, force, 1e-5, 1e-5});
      }
    h.frames.push_back(frame);
  }
  h.walls.push_back({"top", {0, 0, -1}, {{0, 0, 1}, {0, 0, 1}}, {{}, {}}});
  write_hand_made_frames(folder.path() / "frames.h5", h);
  const Outcome run = run_mcdem(folder, "analyze frames.h5 --no-figures");
  ASSERT_EQ(run.status, 0) << run.err;
  const Table table = read_table(folder.path() / "analysis.csv");
  EXPECT_NEAR(table.at(0, "fabric.zz"), 0.5, 1e-15);
  EXPECT_NEAR(table.at(0, "fabric_anisotropy"), 0.25, 1e-15);
  EXPECT_NEAR(table.at(1, "fabric_anisotropy"), 0.0, 1e-15);
  EXPECT_NE(run.out.find("carries no force"), std::string::npos) << run.out;
}

// Forces at the centres of the bins from f/⟨f⟩ = 1 up, their counts halving from one bin to the
// next, and below the mean as many forces as make ⟨f⟩ exactly 1 N: ln P falls by ln 2 a bin of
// 0.1, so β_f = 10 ln 2, exactly, whatever the weights of the fit.
TEST(Analyze, ExponentialTailIsFitted) {
  ScratchFolder folder;
  HandFrames h;
  h.radius.assign(4, 1e-3);
  std::vector<HandContact> frame;
  double tail_sum = 0.0;
  int tail_count = 0;
  for (int k = 0; k < 5; ++k)
    for (int copy = 0; copy < (16 >> k); ++copy) {
      const double f = 1.05 + 0.1 * k;
      frame.push_back({0, 1, {0, 0, f}, 1e-5, 1e-5});
      tail_sum += f, ++tail_count;
    }
  const double below = (tail_count - (tail_sum - tail_count)) / tail_count; // 0.866…
  for (int k = 0; k < tail_count; ++k)
    frame.push_back({2, 3, {0, 0, below}, 1e-5, 1e-5});
  h.frames.push_back(frame);
  h.walls.push_back({"top", {0, 0, -1}, {{0, 0, 1}}, {{}}});
  write_hand_made_frames(folder.path() / "frames.h5", h);
  const Outcome run = run_mcdem(folder, "analyze . --no-figures");
  ASSERT_EQ(run.status, 0) << run.err;
  const Table table = read_table(folder.path() / "analysis.csv");
  EXPECT_NEAR(table.at(0, "mean_force"), 1.0, 1e-15);
  EXPECT_EQ(table.at(0, "tail_bins"), 5.0);
  EXPECT_NEAR(table.at(0, "tail_exponent"), 10.0 * std::log(2.0), 1e-10);
}

// A plate that comes down 1 mm a probe row, touches at the second row and then pushes back with
// F = 3 Δ^{1.7}, while the contacts' mean overlap in the frames is ⟨δ⟩ = 2e-3 Δ^{0.8}; after
// nine rows it goes back up. β, its prefactor and the link's exponent come back from the rows
// of the first loading, Δ counted from the last row without force (here the contact itself),
// the force taken along the wall's normal (the plate's sideways force does not count).
TEST(Analyze, PlateExponentFromProbesAndOverlapLink) {
  ScratchFolder folder;
  HandFrames h;
  h.radius.assign(2, 1e-3);
  const double top = 0.05, speed = 1e-3;
  const double contact = top - speed;
  std::string probes = "step,time,kinetic_energy,contacts,wall.top.x,wall.top.y,wall.top.z,"
                       "wall.top.fx,wall.top.fy,wall.top.fz\n";
  HandWall plate{"top", {0, 0, -1}, {}, {}};
  for (int k = 0; k < 12; ++k) {
    const double z = top - speed * (k <= 8 ? k : 16 - k);
    const double advance = contact - z;
    const double force = advance > 0.0 ? 3.0 * std::pow(advance, 1.7) : 0.0;
    probes += fmt::format("{},{},0,1,0,0,{},0.001,0,{}\n", 100 * k, 1e-3 * k, z, force);
    plate.point.push_back({0, 0, z}), plate.force.push_back({1e-3, 0, force});
    const double mean_overlap = advance > 0.0 ? 2e-3 * std::pow(advance, 0.8) : 1e-9;
    h.frames.push_back({{0, 1, {0, 0, 1.0}, mean_overlap, mean_overlap}});
  }
  h.walls.push_back(plate);
  write_hand_made_frames(folder.path() / "frames.h5", h);
  folder.write("probes.csv", probes);
  const Outcome run = run_mcdem(folder, "analyze . --no-figures");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string summary = contents(folder.path() / "analysis.toml");
  EXPECT_NE(summary.find("first_contact_step = 200"), std::string::npos) << summary;
  EXPECT_NE(summary.find("turning_step = 800"), std::string::npos) << summary;
  EXPECT_NE(summary.find("probes.csv"), std::string::npos) << "the source: " << summary;
  const Table plate_rows = read_table(folder.path() / "analysis-plate.csv");
  ASSERT_EQ(plate_rows.rows.size(), 12u);
  for (std::size_t k = 0; k < 12; ++k)
    EXPECT_EQ(plate_rows.at(k, "first_loading"), k >= 2 && k <= 8 ? 1.0 : 0.0) << k;
  // Exact power laws, printed and read back to their last digit: β to the rounding of the
  // positions' differences (1e-13 relative on Δ ≈ 1e-3 m), far inside 1e-9.
  const auto value = [&](const std::string& table, const std::string& key) {
    const std::size_t at = summary.find(key + " = ", summary.find("[" + table + "]"));
    return at == std::string::npos ? std::nan("")
                                   : std::strtod(summary.c_str() + at + key.size() + 3, nullptr);
  };
  EXPECT_NEAR(value("compression", "beta"), 1.7, 1e-9);
  EXPECT_NEAR(value("compression", "prefactor"), 3.0, 1e-8);
  EXPECT_NEAR(value("compression", "rows"), 7.0, 0.0);
  EXPECT_NEAR(value("overlap_link", "exponent"), 0.8, 1e-9);
  EXPECT_NEAR(value("overlap_link", "frames"), 7.0, 0.0);
}

// Frames of a run: grains on a grid, their neighbours along the axes overlapping by 1 to 4 % of
// a radius, under the Hertz law alone (no damping, friction or rolling, no gravity), so every
// recorded force is E* √R* δ^{3/2} of the overlap the law saw: 3/2 to the rounding of the
// logarithms of ~10² contacts. With the multiple-contact model that is the effective overlap.
std::string resting_scene(bool multi_contact) {
  return fmt::format(R"(gravity = [0.0, 0.0, 0.0]

[model]
damping = false
friction = false
rolling = false
{}
[[materials]]
name = "gel"
youngs_modulus = 1e6
poisson_ratio = 0.5
density = 1000.0

[particles]
file = "grains.csv"
material = "gel"

[time]
dt = "auto"
steps = 2

[output]
every = 1

[output.frames]
every = 1
fields = ["position", "contacts"]
)",
                     multi_contact ? "\n[model.multi_contact]\ngeometric_factor = 1.125\n" : "");
}

std::string grid_grains() {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> radius(0.99e-3, 1.01e-3);
  std::string csv = "x,y,z,r\n";
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        csv += fmt::format("{},{},{},{}\n", 1.96e-3 * i, 1.96e-3 * j, 1.96e-3 * k, radius(random));
  return csv;
}

TEST(Analyze, HertzExponentOfARunAtRest) {
  for (const bool multi_contact : {false, true}) {
    SCOPED_TRACE(multi_contact ? "multiple-contact model" : "classical");
    ScratchFolder folder;
    folder.write("grains.csv", grid_grains());
    folder.write("scene.toml", resting_scene(multi_contact));
    const Outcome ran = run_mcdem(folder, "run scene.toml --out out --threads 1");
    ASSERT_EQ(ran.status, 0) << ran.err;
    const Outcome analysed = run_mcdem(folder, "analyze out --no-figures");
    ASSERT_EQ(analysed.status, 0) << analysed.err;
    const Table table = read_table(folder.path() / "out" / "analysis.csv");
    ASSERT_EQ(table.rows.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(table.at(k, "contacts"), 144.0) << "the grid's 3 × 4 × 4 pairs along each axis";
      EXPECT_NEAR(table.at(k, "contact_exponent"), 1.5, 1e-6);
      if (!multi_contact) {
        EXPECT_NEAR(table.at(k, "contact_exponent_geometric"), 1.5, 1e-6);
      }
      // Along the axes only, as many along each: R = I/3 before anything moved.
      if (k == 0) {
        EXPECT_NEAR(table.at(k, "fabric_anisotropy"), 0.0, 1e-12);
      }
      EXPECT_DOUBLE_EQ(table.at(k, "coordination"), 2.0 * 144 / 64);
    }
  }
}

// An analysis describes the run beside it: a new run into that folder refuses it as it refuses
// the run's own files, and with --overwrite replaces it with the rest, so no analysis of an
// earlier run is left beside a later run's frames.
TEST(Analyze, AnAnalysisGoesWithItsRun) {
  ScratchFolder folder;
  folder.write("grains.csv", grid_grains());
  folder.write("scene.toml", resting_scene(false));
  ASSERT_EQ(run_mcdem(folder, "run scene.toml --out out --threads 1").status, 0);
  ASSERT_EQ(run_mcdem(folder, "analyze out --no-figures").status, 0);
  for (const char* file : {"probes.csv", "summary.toml", "frames.h5", "frames.xdmf", "run.toml"})
    std::filesystem::remove(folder.path() / "out" / file);
  const Outcome refused = run_mcdem(folder, "run scene.toml --out out --threads 1");
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("holds the files of another run (analysis"), std::string::npos)
      << refused.err;
  ASSERT_EQ(run_mcdem(folder, "run scene.toml --out out --threads 1 --overwrite").status, 0);
  for (const char* file : {"analysis.csv", "analysis-forces.csv", "analysis.toml"})
    EXPECT_FALSE(std::filesystem::exists(folder.path() / "out" / file)) << file;
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "out" / "frames.h5"));
}

} // namespace
