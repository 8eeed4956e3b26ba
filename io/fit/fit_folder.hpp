#pragma once
// What `mcdem fit` keeps in its output folder, so that a fit stopped (Ctrl-C, a closed terminal)
// continues where it was: fit_setup.toml, what the fit is (the scene's and the curve's digests
// and the options that change its result), and fit_runs.csv, a row per run, appended as each
// run ends. Running the same fit again reads the runs back and the search takes their results
// instead of running them again; a folder that holds another fit, or the files of `mcdem run`,
// is refused before anything in it changes.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mcdem::io {

inline constexpr const char* fit_setup_file_name = "fit_setup.toml";
inline constexpr const char* fit_runs_file_name = "fit_runs.csv";
inline constexpr const char* fit_curve_file_name = "fit_curve.csv";
inline constexpr const char* fit_result_file_name = "fit_result.toml";
inline constexpr const char* fit_figure_file_name = "fit_curve.png";

// One run of the fit: its parameters and the scene's force at each matched point, none when
// the run blew up.
struct FitRun {
  std::vector<double> theta;
  std::optional<std::vector<double>> forces;
  double misfit = 0.0; // Σ (model − measured)², for the reader of the file
  double seconds = 0.0;
};

class FitFolder {
public:
  // Refuses (InputError) a folder that holds `mcdem run`'s files, or a fit_setup.toml other
  // than `setup`, saying which lines differ; else makes the folder and its setup file, and reads
  // the runs an earlier invocation of this fit left. A last row cut short (the process killed
  // while writing it) is dropped.
  FitFolder(std::filesystem::path directory, const std::string& setup,
            const std::vector<std::string>& parameter_names, std::size_t points);
  ~FitFolder();
  FitFolder(const FitFolder&) = delete;
  FitFolder& operator=(const FitFolder&) = delete;

  const std::filesystem::path& directory() const { return directory_; }
  const std::vector<FitRun>& earlier_runs() const { return earlier_; }

  // One row, one write, through to the file; throws OutputError when it cannot be written.
  void append(const FitRun& run);

private:
  std::filesystem::path directory_, runs_file_;
  std::size_t points_;
  std::vector<FitRun> earlier_;
  std::size_t next_run_ = 1;
  std::FILE* file_ = nullptr;
};

} // namespace mcdem::io
