// The `mcdem` executable: `mcdem run SCENE`, `mcdem check SCENE`, --help, --version.
#include "io/run_driver.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  using mcdem::io::ExitStatus;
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
      ->check(CLI::PositiveNumber);
  run->add_option("--restart", restart, "continue the run from a checkpoint (DIR/checkpoint.h5)")
      ->check(CLI::ExistingFile);

  CLI::App* check = app.add_subcommand(
      "check", "validate a scene and print the resolved set-up without running it");
  check->add_option("scene", scene_file, "scene file (TOML)")->required();
  check->add_option("--threads", options.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version are "errors" that exit 0; a bad command line is refused input.
    const int status = app.exit(error);
    return status == 0 ? 0 : static_cast<int>(ExitStatus::refused);
  }
  if (!output_directory.empty()) options.output_directory = output_directory;
  if (!restart.empty()) options.restart = restart;
  const ExitStatus status = run->parsed()
                                ? mcdem::io::run_scene_file(scene_file, options)
                                : mcdem::io::check_scene_file(scene_file, options, std::cout);
  return static_cast<int>(status);
}
