// `mcdem fit` as a user runs it, on tests/fit/column.toml (27 grains, 177 steps, a few
// milliseconds a run): curves that `mcdem run` made at a known γ, with and without noise, the
// fit's folder (continuing, refusing another fit's), and refused curves.
#include "io/folder_snapshot.hpp"
#include "io/mcdem_process.hpp"
#include "io/scratch_folder.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace mcdem::io::testing {
namespace {

const std::filesystem::path column_scene =
    std::filesystem::path(MCDEM_SOURCE_DIR) / "tests" / "fit" / "column.toml";

std::string column_with_gamma(double gamma) {
  return replaced(contents(column_scene), "geometric_factor = 1.0",
                  fmt::format("geometric_factor = {}", gamma));
}

// A fixed pseudo-random sequence, so the noise is the same on every platform.
class Noise {
public:
  explicit Noise(std::uint64_t seed) : state_(seed) {}
  double normal() { // Box–Muller
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

private:
  double uniform() {
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(state_ >> 11) + 0.5) / 9007199254740992.0;
  }
  std::uint64_t state_;
};

struct Curve {
  std::vector<double> time, displacement, force;
};

// The lid's curve of `mcdem run` of `scene` in the folder `name`: the time, the lid's
// displacement down from where it starts, and wall.lid.fz, the grains' push on it (the lid's
// normal is −z).
Curve curve_of_a_run(const ScratchFolder& folder, const std::string& name,
                     const std::string& scene) {
  folder.write(name + ".toml", scene);
  const Outcome run = run_mcdem(folder, fmt::format("run {0}.toml --out {0} --threads 1", name));
  EXPECT_EQ(run.status, 0) << run.err;
  std::istringstream probes(contents(folder.path() / name / "probes.csv"));
  std::string line;
  std::getline(probes, line);
  std::vector<std::string> columns;
  for (std::stringstream header(line); std::getline(header, line, ',');)
    columns.push_back(line);
  const auto column = [&](const std::string& wanted) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), wanted) -
                                    columns.begin());
  };
  const std::size_t t = column("time"), z = column("wall.lid.z"), fz = column("wall.lid.fz");
  Curve curve;
  double z0 = 0.0;
  while (std::getline(probes, line)) {
    std::vector<double> values;
    for (std::stringstream row(line); std::getline(row, line, ',');)
      values.push_back(std::stod(line));
    if (curve.force.empty()) z0 = values[z];
    curve.time.push_back(values[t]);
    curve.displacement.push_back(z0 - values[z]);
    curve.force.push_back(values[fz]);
  }
  return curve;
}

// The curve of tests/fit/column.toml at γ.
Curve curve_of_a_run(const ScratchFolder& folder, double gamma) {
  return curve_of_a_run(folder, fmt::format("truth_{}", gamma), column_with_gamma(gamma));
}

// Written with 17 digits, so the file holds the run's values exactly.
void write_curve(const ScratchFolder& folder, const std::string& name, const Curve& curve,
                 bool against_time = false) {
  std::string text = against_time ? "time,force\n" : "displacement,force\n";
  for (std::size_t i = 0; i < curve.force.size(); ++i)
    text += fmt::format("{:.17g},{:.17g}\n", against_time ? curve.time[i] : curve.displacement[i],
                        curve.force[i]);
  folder.write(name, text);
}

struct FitResult {
  double gamma = 0.0, sigma = 0.0;
  std::size_t runs = 0, points = 0;
  double modulus = NAN; // with --fit-modulus
};

FitResult result_in(const std::filesystem::path& directory) {
  const std::string text = contents(directory / "fit_result.toml");
  const auto number = [&](const std::string& key, std::string_view from = {}) {
    std::smatch match;
    const std::string part(text.substr(from.empty() ? 0 : text.find(from)));
    EXPECT_TRUE(std::regex_search(part, match, std::regex(key + " = ([^ \\n]+)"))) << key;
    return match.empty() ? NAN : std::stod(match[1]);
  };
  FitResult result{number("value"), number("sigma"), static_cast<std::size_t>(number("runs")),
                   static_cast<std::size_t>(number("points"))};
  if (text.find("[youngs_modulus]") != std::string::npos)
    result.modulus = number("value", "[youngs_modulus]");
  return result;
}

// Without the figure, which takes python3 longer than the fit takes.
Outcome fit(const ScratchFolder& folder, const std::string& arguments) {
  return run_mcdem(folder, "fit " + column_scene.string() + " --no-figure " + arguments);
}

// A fit from 0.3 below or above the true γ ends within 1e-3 of it: the curve is the scene's
// own, so the misfit is 0 at the true γ and Levenberg–Marquardt's last step is far shorter
// than the 1e-5 tolerance. Four iterations of two runs each and the last point's run: 9; a
// few more are allowed for a change of the engine that makes the curve less smooth in γ.
constexpr std::size_t most_runs_without_noise = 12;

TEST(FitCommand, RecoversGammaOneFromAStartThreeTenthsAbove) {
  const ScratchFolder folder;
  write_curve(folder, "curve.csv", curve_of_a_run(folder, 1.0));
  // /usr/bin first: its python3 has matplotlib for the figure.
  const Outcome outcome = run_mcdem(folder,
                                    "fit " + column_scene.string() +
                                        " --curve curve.csv --start 1.3 --out fit "
                                        "--threads 1",
                                    "PATH=/usr/bin:$PATH");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const FitResult result = result_in(folder.path() / "fit");
  EXPECT_NEAR(result.gamma, 1.0, 1e-3);
  EXPECT_LE(result.runs, most_runs_without_noise);
  EXPECT_NE(outcome.out.find("fit converged"), std::string::npos) << outcome.out;
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "fit" / "fit_curve.png")) << outcome.out;
}

TEST(FitCommand, RecoversGammaOnePointOneTwoFiveFromAStartBelow) {
  const ScratchFolder folder;
  write_curve(folder, "curve.csv", curve_of_a_run(folder, 1.125));
  const Outcome outcome = fit(folder, "--curve curve.csv --start 0.8 --out fit --threads 1");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const FitResult result = result_in(folder.path() / "fit");
  EXPECT_NEAR(result.gamma, 1.125, 1e-3);
  EXPECT_LE(result.runs, most_runs_without_noise);
}

// Noise of 2 % of the peak force, normal and independent from point to point, as the
// uncertainty assumes.
Curve with_noise(Curve curve, std::uint64_t seed) {
  const double peak = *std::max_element(curve.force.begin(), curve.force.end());
  Noise noise(seed);
  for (double& f : curve.force)
    f += 0.02 * peak * noise.normal();
  return curve;
}

TEST(FitCommand, TheUncertaintyCoversTheTrueGammaUnderTwoPercentNoise) {
  const ScratchFolder folder;
  write_curve(folder, "curve.csv", with_noise(curve_of_a_run(folder, 1.125), 1));
  const Outcome outcome = fit(folder, "--curve curve.csv --start 0.8 --out fit --threads 1");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const FitResult result = result_in(folder.path() / "fit");
  // Two standard errors: a 95 % interval, which a correct σ misses for one noise draw in 20
  // (this draw is fixed). σ itself is checked against the spread of many draws below.
  EXPECT_LE(std::abs(result.gamma - 1.125), 2.0 * result.sigma)
      << result.gamma << " +- " << result.sigma;
  EXPECT_GT(result.sigma, 0.0);
}

TEST(FitCommand, TheUncertaintyIsTheSpreadOfTheFitsOverNoiseDraws) {
  // σ from the curvature should be the standard deviation of γ̂ over independent noise draws.
  // Over 16 draws the sample deviation is within ±35 % of the true one with 95 % probability
  // (its relative error is about 1/√(2·15) = 18 %), and the mean σ reported is
  // steadier; the fit is nonlinear in γ, so the two agree to first order only: within a
  // factor 1.6 either way.
  const ScratchFolder folder;
  const Curve truth = curve_of_a_run(folder, 1.125);
  constexpr int draws = 16;
  double sum = 0.0, sum_of_squares = 0.0, sigma_sum = 0.0;
  for (int draw = 0; draw < draws; ++draw) {
    write_curve(folder, "curve.csv", with_noise(truth, 100 + draw));
    const std::string out = fmt::format("fit_{}", draw);
    const Outcome outcome =
        fit(folder, fmt::format("--curve curve.csv --start 0.8 --out {} --threads 1", out));
    ASSERT_EQ(outcome.status, 0) << outcome.err;
    const FitResult result = result_in(folder.path() / out);
    sum += result.gamma, sum_of_squares += result.gamma * result.gamma;
    sigma_sum += result.sigma;
  }
  const double mean = sum / draws;
  const double spread = std::sqrt((sum_of_squares - draws * mean * mean) / (draws - 1));
  const double sigma = sigma_sum / draws;
  EXPECT_GT(sigma, spread / 1.6) << "spread " << spread;
  EXPECT_LT(sigma, spread * 1.6) << "spread " << spread;
}

TEST(FitCommand, FitsTheModulusWithGamma) {
  // A curve made at γ = 1.125 and E = 1.3e5 Pa, fitted from γ = 0.8 and the scene's 1e5 Pa.
  // The scene's dt of 4e-4 s is below the safe bound up to E = 2e5 Pa (the automatic one is
  // the bound at 1e5 Pa, which every stiffer trial would exceed). Without noise the misfit is
  // 0 at the truth, so both come back to far better than 1e-3.
  const ScratchFolder folder;
  const std::string scene = replaced(contents(column_scene), "dt = \"auto\"", "dt = 4e-4");
  folder.write("start.toml", scene);
  const std::string truth =
      replaced(replaced(scene, "geometric_factor = 1.0", "geometric_factor = 1.125"),
               "youngs_modulus = 1e5", "youngs_modulus = 1.3e5");
  write_curve(folder, "curve.csv", curve_of_a_run(folder, "truth", truth));
  const Outcome outcome =
      run_mcdem(folder, "fit start.toml --no-figure --curve curve.csv --start 0.8 --fit-modulus "
                        "--out fit --threads 1");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const FitResult result = result_in(folder.path() / "fit");
  EXPECT_NEAR(result.gamma, 1.125, 1e-3);
  EXPECT_NEAR(result.modulus, 1.3e5, 1e-3 * 1.3e5);
}

TEST(FitCommand, FitsOneBranchOfACurveAgainstTime) {
  // The whole curve against time, of which --branch unloading takes the points whose time lies
  // in the lid's way up, from its lowest row (t = 0.05 s lies between two rows) to the end.
  const ScratchFolder folder;
  const Curve curve = curve_of_a_run(folder, 1.125);
  write_curve(folder, "curve.csv", curve, true);
  const Outcome outcome = fit(folder, "--curve curve.csv --abscissa time --branch unloading "
                                      "--start 0.8 --out fit --threads 1");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto lowest = std::max_element(curve.displacement.begin(), curve.displacement.end());
  const auto unloading = static_cast<std::size_t>(curve.displacement.end() - lowest);
  const FitResult result = result_in(folder.path() / "fit");
  EXPECT_EQ(result.points, unloading);
  EXPECT_NEAR(result.gamma, 1.125, 1e-3);
}

TEST(FitCommand, TheSameFitOnOneAndTwoThreadsGivesTheSameBits) {
  const ScratchFolder folder;
  write_curve(folder, "curve.csv", with_noise(curve_of_a_run(folder, 1.125), 7));
  for (int threads : {1, 2})
    ASSERT_EQ(fit(folder,
                  fmt::format("--curve curve.csv --start 0.8 --out fit_{0} --threads {0}", threads))
                  .status,
              0);
  for (const char* file : {"fit_result.toml", "fit_curve.csv"})
    EXPECT_EQ(contents(folder.path() / "fit_1" / file), contents(folder.path() / "fit_2" / file))
        << file;
}

TEST(FitCommand, AStoppedFitContinuesFromTheRunsInItsFolder) {
  const ScratchFolder folder;
  write_curve(folder, "curve.csv", curve_of_a_run(folder, 1.125));
  const std::string arguments = "--curve curve.csv --start 0.8 --out fit --threads 1";
  ASSERT_EQ(fit(folder, arguments).status, 0);
  const std::string whole = contents(folder.path() / "fit" / "fit_result.toml");
  // As a fit killed during its fifth run leaves it: four rows, and the fifth cut short.
  const std::filesystem::path runs = folder.path() / "fit" / "fit_runs.csv";
  std::istringstream rows(contents(runs));
  std::string kept, line;
  for (int k = 0; k < 5 && std::getline(rows, line); ++k)
    kept += line + "\n";
  std::getline(rows, line);
  folder.write("fit/fit_runs.csv", kept + line.substr(0, line.size() / 2));
  std::filesystem::remove(folder.path() / "fit" / "fit_result.toml");

  const Outcome again = fit(folder, arguments);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("4 from the folder"), std::string::npos) << again.out;
  EXPECT_EQ(contents(folder.path() / "fit" / "fit_result.toml"), whole);
}

std::size_t lines_in(const std::filesystem::path& file) {
  const std::string text = contents(file);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(FitCommand, CtrlCStopsAFitThatTheSameCommandContinues) {
  // The lid's program stretched to 2 s (3520 steps, tens of milliseconds a run), so that the
  // signal comes during a run: after the second has its row.
  const ScratchFolder folder;
  const std::string slow = replaced(
      replaced(contents(column_scene), "times = [0.0, 0.05, 0.1]", "times = [0.0, 1.0, 2.0]"),
      "duration = 0.1", "duration = 2.0");
  folder.write("slow.toml", slow);
  write_curve(folder, "curve.csv", curve_of_a_run(folder, "truth", slow));
  const std::string arguments = "--no-figure --curve curve.csv --start 0.8 --threads 1 --out";
  ASSERT_EQ(run_mcdem(folder, "fit slow.toml " + arguments + " whole").status, 0);

  const std::string command =
      fmt::format("cd '{}' && exec '{}' fit slow.toml {} parts > parts.log 2>&1",
                  folder.path().string(), MCDEM_EXECUTABLE, arguments);
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  const auto runs = folder.path() / "parts" / "fit_runs.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (lines_in(runs) < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  kill(pid, SIGINT);
  int raw = 0;
  waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 4) << contents(folder.path() / "parts.log");
  EXPECT_NE(contents(folder.path() / "parts.log").find("the same command continues the fit"),
            std::string::npos);
  const std::size_t kept = lines_in(runs) - 1;
  EXPECT_GE(kept, 2u);

  const Outcome again = run_mcdem(folder, "fit slow.toml " + arguments + " parts");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find(fmt::format("{} from the folder", kept)), std::string::npos)
      << again.out;
  EXPECT_EQ(contents(folder.path() / "parts" / "fit_result.toml"),
            contents(folder.path() / "whole" / "fit_result.toml"));
}

TEST(FitCommand, RefusesAFolderOfAnotherFitOrOfARun) {
  const ScratchFolder folder;
  const Curve curve = curve_of_a_run(folder, 1.125);
  write_curve(folder, "curve.csv", curve);
  write_curve(folder, "other.csv", with_noise(curve, 3));
  ASSERT_EQ(fit(folder, "--curve curve.csv --out fit --threads 1").status, 0);
  const FolderSnapshot before = snapshot(folder.path() / "fit");
  for (const char* arguments :
       {"--curve other.csv --out fit", "--curve curve.csv --start 2 --out fit",
        "--curve curve.csv --tolerance 1e-6 --out fit", "--curve curve.csv --out truth_1.125"}) {
    const Outcome refused = fit(folder, arguments);
    EXPECT_EQ(refused.status, 2) << arguments;
    EXPECT_NE(refused.err.find("--out"), std::string::npos) << refused.err;
  }
  EXPECT_EQ(snapshot(folder.path() / "fit"), before);
}

// Each refused curve: exit status 2, the file and line named, and no folder made.
struct RefusedCurve {
  const char* name;
  const char* text;
  const char* arguments;
  const char* message;
};

class FitRefusals : public ::testing::TestWithParam<RefusedCurve> {};

TEST_P(FitRefusals, RefusedNamingTheFileAndLine) {
  const RefusedCurve& c = GetParam();
  const ScratchFolder folder;
  folder.write("curve.csv", c.text);
  const Outcome outcome = fit(folder, fmt::format("--curve curve.csv --out fit {}", c.arguments));
  EXPECT_EQ(outcome.status, 2) << outcome.err;
  EXPECT_NE(outcome.err.find(c.message), std::string::npos) << outcome.err;
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "fit"));
}

INSTANTIATE_TEST_SUITE_P(
    Curves, FitRefusals,
    ::testing::Values(
        RefusedCurve{"too_few", "displacement,force\n0,0.07\n1e-4,0.1\n", "",
                     "curve.csv: the file holds 2 points; the fit needs at least 3"},
        RefusedCurve{"nan", "displacement,force\n0,0.07\n1e-4,nan\n2e-4,0.2\n", "",
                     "curve.csv:3: column force is nan; it must be a finite number"},
        RefusedCurve{"not_a_number", "displacement,force\n0,0.07\n1e-4,0.1x\n2e-4,0.2\n", "",
                     "curve.csv:3: column force '0.1x' is not a number"},
        RefusedCurve{"three_columns", "0,0.07\n1e-4,0.1,3\n", "",
                     "curve.csv:2: a row has 2 columns (abscissa, force), this one 3"},
        RefusedCurve{"not_monotonic_on_loading",
                     "displacement,force\n0,0.07\n2e-4,0.1\n1e-4,0.09\n3e-4,0.2\n",
                     "--branch loading",
                     "curve.csv:4: displacement 0.0001 is below the 0.0002 "
                     "of line 3: on the loading branch it must increase"},
        RefusedCurve{"repeated", "0,0.07\n1e-4,0.1\n1e-4,0.1\n", "",
                     "curve.csv:3: displacement 0.0001 repeats that of line 2"},
        RefusedCurve{"beyond_the_lid", "0,0.07\n5e-4,0.1\n2e-3,0.1\n", "--branch loading",
                     // The lid turns between two rows, at 0.001.
                     "curve.csv:3: displacement 0.002 lies outside the scene's loading, from 0 "
                     "to 0.000977768"},
        RefusedCurve{"time_backwards", "0,0.07\n0.02,0.1\n0.01,0.1\n", "--abscissa time",
                     "curve.csv:3: time 0.01 does not follow the 0.02 of line 2"},
        RefusedCurve{"unknown_wall", "0,0.07\n1e-4,0.1\n2e-4,0.2\n", "--wall roof",
                     "--wall roof: " MCDEM_SOURCE_DIR
                     "/tests/fit/column.toml has no wall of that name (its walls: left, right, "
                     "front, back, floor, lid)"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

} // namespace
} // namespace mcdem::io::testing
