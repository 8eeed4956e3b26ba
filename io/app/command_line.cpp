// The `mcdem` executable: `mcdem run SCENE`, `mcdem check SCENE`, `mcdem pack`,
// `mcdem analyze OUT_DIR`, `mcdem fit SCENE`, --help, --version.
#include "io/app/analyze_command.hpp"
#include "io/app/pack_command.hpp"
#include "io/app/run_driver.hpp"
#include "io/fit/fit_command.hpp"

#include "io/system/memory_limit.hpp"
#include "io/system/wait_policy.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <iostream>

namespace {

// CLI11's own range check prints the whole range of an int as doubles; this says what is wrong.
const CLI::Validator thread_count_check(
    [](std::string& value) -> std::string {
      int threads = 0;
      if (!CLI::detail::lexical_cast(value, threads) || threads < 1)
        return "is " + value + "; it must be a whole number of threads, at least 1";
      return {};
    },
    "THREADS");

const CLI::Validator positive_number_check(
    [](std::string& value) -> std::string {
      double number = 0.0;
      if (!CLI::detail::lexical_cast(value, number) || !(number > 0.0) || !std::isfinite(number))
        return "is " + value + "; it must be a positive number";
      return {};
    },
    "POSITIVE");

// More threads than cores only share the cores; it changes no result, so the run goes on with
// as many threads as there are cores, and says so.
int clamped_thread_count(int threads) {
  const int cores = omp_get_num_procs();
  if (threads <= cores) return threads;
  fmt::print(stderr, "mcdem: --threads {} is more than the {} cores present; using {}\n", threads,
             cores, cores);
  return cores;
}

CLI::App* add_pack_command(CLI::App& app, mcdem::io::PackArguments& a) {
  CLI::App* pack = app.add_subcommand(
      "pack", "make a dense, settled packing of polydisperse spheres in a box and write it as a "
              "LAMMPS data file (atom style sphere) for [particles] file = ...");
  pack->footer(
      "The grains start at random centres, are pushed apart by a frictionless Hertz energy\n"
      "minimisation (FIRE), and the box is resized until the touching pairs overlap by\n"
      "--overlap on average; the engine then runs the packing with the material, friction\n"
      "0.5 and restitution 0.1 for --settle-steps steps. Beside the data file it writes a scene\n"
      "of the same name ending in .toml that runs the packing as is: walls on the box bounds of\n"
      "the header (xlo xhi, ylo yhi, zlo zhi), normals inwards, with the same material. The same\n"
      "options and seed give the same file, byte for byte, on any number of threads.\n\n"
      "Example: mcdem pack --count 100000 --distribution lognormal --sigma 0.25 -o pack.data");
  pack->add_option("--count", a.count, "number of grains (at least 2)")->required();
  pack->add_option("-o,--output", a.output, "the LAMMPS data file to write")->required();
  pack->add_option("--distribution", a.distribution,
                   "radius distribution: uniform, lognormal or bidisperse")
      ->check(CLI::IsMember(mcdem::io::pack_distributions))
      ->capture_default_str();
  const auto radius = [&](const char* name, std::optional<double>& value, const char* what) {
    pack->add_option(name, value, what)->check(positive_number_check);
  };
  radius("--radius-min", a.radius_min, "uniform: smallest radius [m] (default 0.8e-3)");
  radius("--radius-max", a.radius_max, "uniform: largest radius [m] (default 1.2e-3)");
  radius("--median-radius", a.median_radius, "lognormal: median radius [m] (default 1e-3)");
  pack->add_option("--sigma", a.sigma,
                   "lognormal: standard deviation of ln r, in [0, 2] (default 0.2)")
      ->check(CLI::Range(0.0, 2.0));
  pack->add_option("--clip", a.clip,
                   "lognormal: radii kept within median * exp(+-clip * sigma), clip in [0.5, "
                   "10] (default 3)")
      ->check(CLI::Range(0.5, 10.0));
  radius("--small-radius", a.small_radius,
         "bidisperse: radius of the small grains [m] "
         "(default 0.7e-3)");
  pack->add_option("--size-ratio", a.size_ratio,
                   "bidisperse: large over small radius, in [1, 100] (default 1.4)")
      ->check(CLI::Range(1.0, 100.0));
  pack->add_option("--small-fraction", a.small_fraction,
                   "bidisperse: number fraction of small grains, in [0, 1] (default 0.5)")
      ->check(CLI::Range(0.0, 1.0));
  pack->add_option("--material", a.material,
                   "glass (E = 63 GPa, nu = 0.22, 2500 kg/m^3) or hydrogel (E = 23.3 kPa, "
                   "nu = 0.5, 11.5 kg/m^3, the reference case's)")
      ->check(CLI::IsMember(mcdem::io::pack_materials))
      ->capture_default_str();
  pack->add_option("--youngs-modulus", a.youngs_modulus, "E [Pa], instead of the material's")
      ->check(positive_number_check);
  pack->add_option("--poisson-ratio", a.poisson_ratio, "nu in [0, 0.5], instead of the material's")
      ->check(CLI::Range(0.0, 0.5));
  pack->add_option("--density", a.density, "[kg/m^3], instead of the material's")
      ->check(positive_number_check);
  pack->add_option("--seed", a.seed, "seed of the random radii and centres")->capture_default_str();
  pack->add_option("--aspect", a.aspect, "box proportions along x, y, z (within a factor 100)")
      ->expected(3)
      ->delimiter(',')
      ->check(positive_number_check)
      ->capture_default_str();
  auto* overlap =
      pack->add_option("--overlap", a.overlap,
                       "mean overlap of touching pairs over their mean radius, in [1e-5, 0.1]")
          ->check(CLI::Range(1e-5, 0.1))
          ->capture_default_str();
  pack->add_option("--pressure", a.pressure,
                   "[Pa]: pack to this pressure of the contacts instead of a mean overlap "
                   "(within 2 %)")
      ->check(positive_number_check)
      ->excludes(overlap);
  pack->add_option("--tolerance", a.tolerance,
                   "rms net force over the mean contact force at which the minimisation stops, "
                   "in [1e-8, 0.1]")
      ->check(CLI::Range(1e-8, 0.1))
      ->capture_default_str();
  pack->add_option("--settle-steps", a.settle_steps,
                   "engine steps with the material, friction and damping at the end (0: none, "
                   "at most 1e9)")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  pack->add_flag("--periodic", a.periodic,
                 "pack in a periodic cell instead of a box of walls; the scene written beside it "
                 "runs it periodic");
  pack->add_option("--threads", a.threads, "OpenMP threads (default: all cores)")
      ->check(thread_count_check);
  return pack;
}

CLI::App* add_analyze_command(CLI::App& app, mcdem::io::AnalyzeArguments& a) {
  CLI::App* analyze = app.add_subcommand(
      "analyze", "measure a run's contact networks frame by frame and the plate's response, "
                 "writing analysis.csv, analysis-forces.csv, analysis-plate.csv, analysis.toml "
                 "and the analysis-*.png figures");
  analyze->footer(
      "Per frame: P(f/<f>) and its exponential tail, the coordination with and without\n"
      "rattlers, the fabric anisotropy, the exponent of f against the overlap the law saw and\n"
      "against the geometric one, the mean overlaps. From probes.csv (else the frames' walls):\n"
      "the exponent beta of the plate force against its advance since first contact, and the\n"
      "mean overlap against that advance. The frames must hold \"contacts\". Definitions: the\n"
      "user guide's section on mcdem analyze.\n\n"
      "Example: mcdem analyze out --wall top");
  analyze
      ->add_option("target", a.target,
                   "a run's output folder (frames.h5, probes.csv) or a "
                   "frames file")
      ->required();
  analyze->add_option("--frame", a.frame, "only this frame (0 is the first)");
  analyze->add_option("--wall", a.wall, "the plate, by its scene name")
      ->each([&a](const std::string&) { a.wall_given = true; })
      ->capture_default_str();
  analyze->add_option("--bin-width", a.bin_width, "width of the bins of P(f/<f>), in f/<f>")
      ->check(positive_number_check)
      ->capture_default_str();
  analyze->add_option("--out", a.out, "the folder to write into (default: the frames' folder)");
  analyze->add_flag("--overwrite", a.overwrite, "replace an earlier analysis in that folder");
  analyze->add_flag(
      "--no-figures", [&a](std::int64_t) { a.figures = false; }, "write the tables only");
  return analyze;
}

CLI::App* add_fit_command(CLI::App& app, mcdem::io::FitArguments& a) {
  using mcdem::io::Abscissa, mcdem::io::Branch;
  CLI::App* fit = app.add_subcommand(
      "fit", "find the multiple-contact geometric_factor (and optionally a Young's modulus) for "
             "which a scene's wall-force curve best matches a measured one");
  fit->footer("Least squares (Levenberg-Marquardt) over runs of the scene in this process; the\n"
              "runs are kept in DIR/fit_runs.csv, and the same command continues a stopped fit.\n"
              "Writes DIR/fit_curve.csv (measured and fitted force), DIR/fit_result.toml and,\n"
              "with python3 and matplotlib, DIR/fit_curve.png.\n\n"
              "Example: mcdem fit scene.toml --curve measured.csv --wall top --branch loading");
  fit->add_option("scene", a.scene, "scene file (TOML) with [model.multi_contact]")->required();
  fit->add_option("--curve", a.curve,
                  "measured curve: CSV of two columns, the abscissa and the force [N]")
      ->required();
  fit->add_option("--out", a.output, "output directory of the fit")->capture_default_str();
  fit->add_option("--wall", a.wall,
                  "the wall whose force the curve measures (default: the scene's one moving "
                  "wall)");
  fit->add_option_function<std::string>(
         "--abscissa",
         [&a](const std::string& v) {
           a.abscissa = v == "time" ? Abscissa::time : Abscissa::displacement;
         },
         "the curve's first column: displacement (of the wall along its normal from its start "
         "[m]) or time [s] (default: displacement)")
      ->check(CLI::IsMember({"displacement", "time"}));
  fit->add_option_function<std::string>(
         "--branch",
         [&a](const std::string& v) {
           a.branch = v == "loading"     ? Branch::loading
                      : v == "unloading" ? Branch::unloading
                                         : Branch::all;
         },
         "which part of the scene's curve the file measures: loading, unloading or all "
         "(default: all)")
      ->check(CLI::IsMember({"loading", "unloading", "all"}));
  fit->add_option("--start", a.start, "geometric_factor to start from (default: the scene's)")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            double number = 0.0;
            if (!CLI::detail::lexical_cast(value, number) || !(number >= 0.0) ||
                !std::isfinite(number))
              return "is " + value + "; it must be a number of at least 0";
            return {};
          },
          "GAMMA"));
  fit->add_flag("--fit-modulus", a.fit_modulus, "fit a material's Young's modulus as well");
  fit->add_option("--material", a.material,
                  "the material whose modulus is fitted (default: the grains' one material)");
  fit->add_option("--start-modulus", a.start_modulus,
                  "Young's modulus [Pa] to start from (default: the scene's)")
      ->check(positive_number_check);
  fit->add_option("--tolerance", a.tolerance,
                  "the search stops at a step below this in geometric_factor (and in the "
                  "modulus, relative), in [1e-12, 0.1]")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            double number = 0.0;
            if (!CLI::detail::lexical_cast(value, number) || !(number >= 1e-12 && number <= 0.1))
              return "is " + value + "; it must be a number in [1e-12, 0.1]";
            return {};
          },
          "TOLERANCE"))
      ->capture_default_str();
  fit->add_option("--difference-step", a.difference_step,
                  "the step of the forward differences of the Jacobian, in geometric_factor (and "
                  "in the modulus, relative), in [1e-6, 0.1]")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            double number = 0.0;
            if (!CLI::detail::lexical_cast(value, number) || !(number >= 1e-6 && number <= 0.1))
              return "is " + value + "; it must be a number in [1e-6, 0.1]";
            return {};
          },
          "STEP"))
      ->capture_default_str();
  fit->add_option("--max-iterations", a.most_iterations, "iterations of the search, at most")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  fit->add_flag("--figure,!--no-figure", a.figure,
                "draw DIR/fit_curve.png with tools/plot_fit.py (default; needs python3 with "
                "matplotlib)");
  fit->add_option("--threads", a.threads, "OpenMP threads (default: all cores)")
      ->check(thread_count_check);
  return fit;
}

} // namespace

int main(int argc, char** argv) {
  using mcdem::io::ExitStatus;
  mcdem::io::choose_wait_policy(argv);
  CLI::App app{"mcdem: discrete-element simulation of dense packings of elastic spheres"};
  app.set_version_flag("--version", "mcdem " MCDEM_VERSION);
  app.require_subcommand(1);

  std::string scene_file;
  mcdem::io::RunOptions options;
  std::string output_directory;
  std::string restart;

  CLI::App* run = app.add_subcommand("run", "run a scene, writing probes to DIR/probes.csv");
  run->add_option("scene", scene_file, "scene file (TOML)")->required();
  run->add_option("--out", output_directory,
                  "output directory (default: the scene's output.directory, else ./out)");
  run->add_option("--threads", options.threads, "OpenMP threads (default: all cores)")
      ->check(thread_count_check);
  run->add_option("--restart", restart, "continue the run from a checkpoint (DIR/checkpoint.h5)")
      ->check(CLI::ExistingFile);
  run->add_flag("--overwrite", options.overwrite,
                "replace the files of another run in the output directory (a new run refuses "
                "such a folder without it)");

  CLI::App* check = app.add_subcommand(
      "check", "validate a scene and print the resolved set-up without running it");
  check->add_option("scene", scene_file, "scene file (TOML)")->required();
  check->add_option("--threads", options.threads, "OpenMP threads (default: all cores)")
      ->check(thread_count_check);
  check->add_option("--out", output_directory,
                    "output directory to describe (default: the scene's output.directory, else "
                    "./out)");
  check->add_option("--restart", restart, "a checkpoint to check the scene against")
      ->check(CLI::ExistingFile);

  mcdem::io::PackArguments pack_arguments;
  CLI::App* pack = add_pack_command(app, pack_arguments);
  mcdem::io::AnalyzeArguments analyze_arguments;
  CLI::App* analyze = add_analyze_command(app, analyze_arguments);
  mcdem::io::FitArguments fit_arguments;
  CLI::App* fit = add_fit_command(app, fit_arguments);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version are "errors" that exit 0; a bad command line is refused input.
    if (error.get_exit_code() == 0) return app.exit(error);
    fmt::print(stderr,
               "mcdem: {}\nmcdem: run `mcdem --help` (or `mcdem COMMAND --help`) for the "
               "options\n",
               error.what());
    return static_cast<int>(ExitStatus::refused);
  }
  if (analyze->parsed())
    return static_cast<int>(mcdem::io::analyze_frames(analyze_arguments, std::cout));
  options.threads = clamped_thread_count(options.threads);
  pack_arguments.threads = clamped_thread_count(pack_arguments.threads);
  fit_arguments.threads = clamped_thread_count(fit_arguments.threads);
  if (fit->parsed()) return static_cast<int>(mcdem::io::run_fit(fit_arguments, std::cout));
  if (!output_directory.empty()) options.output_directory = output_directory;
  if (!restart.empty()) options.restart = restart;
  if (pack->parsed()) {
    if (const auto refusal = mcdem::io::memory_refusal(
            static_cast<double>(pack_arguments.count) * mcdem::io::least_pack_bytes_per_grain,
            fmt::format("a packing of {} grains", pack_arguments.count))) {
      fmt::print(stderr, "mcdem: --count {}: {}\n", pack_arguments.count, *refusal);
      return static_cast<int>(ExitStatus::refused);
    }
    return static_cast<int>(mcdem::io::pack_to_file(pack_arguments, std::cout));
  }
  const ExitStatus status = run->parsed()
                                ? mcdem::io::run_scene_file(scene_file, options)
                                : mcdem::io::check_scene_file(scene_file, options, std::cout);
  return static_cast<int>(status);
}
