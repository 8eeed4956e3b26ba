#pragma once
// `mcdem fit SCENE --curve FILE`: the multiple-contact model's γ (and, optionally, a material's
// Young's modulus) for which the scene's wall-force curve comes closest to a measured one, by
// least squares (io/fit/levenberg_marquardt.hpp) over runs of the scene made in this process, each
// from the scene's parsed start with only those parameters changed (docs/user-guide.md,
// "mcdem fit").
#include "io/app/exit_status.hpp"
#include "io/fit/curve_match.hpp"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace mcdem::io {

struct FitArguments {
  std::filesystem::path scene, curve;
  std::filesystem::path output = "fit";
  std::string wall; // empty: the scene's one moving wall
  Abscissa abscissa = Abscissa::displacement;
  Branch branch = Branch::all;
  std::optional<double> start; // of γ; absent: the scene's
  bool fit_modulus = false;
  std::string material;                // whose modulus; empty: the grains' one material
  std::optional<double> start_modulus; // absent: the scene's
  double tolerance = 1e-5;             // on γ, and relative on the modulus
  double difference_step = 1e-2;       // likewise, of the Jacobian's forward differences
  std::size_t most_iterations = 30;
  bool figure = true; // draw fit_curve.png with tools/plot_fit.py
  int threads = 0;
};

// Says what it does on `out` and what goes wrong on stderr; returns the exit status.
ExitStatus run_fit(const FitArguments& arguments, std::ostream& out);

} // namespace mcdem::io
