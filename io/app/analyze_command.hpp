#pragma once
// What `mcdem analyze` does once its arguments are parsed: read a run's frames (and its
// probes.csv, for the plate), measure each frame's contact network (io/analysis), fit the
// plate's response, write the tables beside the frames and, where python3 with matplotlib is
// present, the figures (tools/plot_analysis.py). Returns the process exit status and never
// throws for bad input. Definitions of every measure: docs/user-guide.md, "mcdem analyze".
#include "io/app/exit_status.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace mcdem::io {

struct AnalyzeArguments {
  std::filesystem::path target;       // a run's output folder, or a frames file
  std::optional<std::uint64_t> frame; // one frame by index; all of them without it
  std::string wall = "top";           // the plate
  bool wall_given = false;            // --wall on the command line: a wall that is absent is
                                      // refused rather than left out
  double bin_width = 0.1;             // of P(f/⟨f⟩), in f/⟨f⟩
  std::filesystem::path out;          // default: the frames file's folder
  bool overwrite = false;
  bool figures = true;
};

ExitStatus analyze_frames(const AnalyzeArguments& arguments, std::ostream& out);

} // namespace mcdem::io
