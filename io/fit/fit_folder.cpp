#include "io/fit/fit_folder.hpp"

#include "io/app/output_folder.hpp"
#include "io/files/input_error.hpp"
#include "io/files/output_error.hpp"
#include "io/files/whole_file.hpp"
#include "io/particles/number_text.hpp"
#include "io/particles/text_lines.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace mcdem::io {

namespace {

std::string file_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What a setup says, less its comments (which name the files as given, a path that may differ
// between two invocations of the same fit).
std::vector<std::string> settings_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.starts_with("#")) lines.push_back(line);
  return lines;
}

// The settings of `wanted` that `found` does not have, each with what stands there instead.
std::string differences(const std::vector<std::string>& found,
                        const std::vector<std::string>& wanted) {
  std::string said;
  for (std::size_t k = 0; k < std::max(found.size(), wanted.size()); ++k) {
    const std::string there = k < found.size() ? found[k] : "",
                      here = k < wanted.size() ? wanted[k] : "";
    if (there != here) said += fmt::format("\n  the folder's: {}\n  this fit's:   {}", there, here);
  }
  return said;
}

std::string header(const std::vector<std::string>& names, std::size_t points) {
  std::string line = "run";
  for (const std::string& name : names)
    line += "," + name;
  line += ",status,seconds,misfit";
  for (std::size_t i = 1; i <= points; ++i)
    line += fmt::format(",force_{}", i);
  return line;
}

} // namespace

FitFolder::FitFolder(std::filesystem::path directory, const std::string& setup,
                     const std::vector<std::string>& parameter_names, std::size_t points)
    : directory_(std::move(directory)), runs_file_(directory_ / fit_runs_file_name),
      points_(points) {
  const std::filesystem::path setup_file = directory_ / fit_setup_file_name;
  std::error_code error;
  if (std::filesystem::exists(directory_, error) && !std::filesystem::is_directory(directory_))
    throw InputError(fmt::format("--out {}: is not a folder", directory_.string()));
  if (!run_files_in(directory_).empty())
    throw InputError(fmt::format("--out {}: holds the files of a `mcdem run`; give the fit "
                                 "another folder",
                                 directory_.string()));
  const bool continued = std::filesystem::exists(setup_file, error);
  if (continued) {
    const auto found = settings_of(file_text(setup_file)), wanted = settings_of(setup);
    if (found != wanted)
      throw InputError(fmt::format("--out {}: holds another fit ({} differs):{}\ngive another "
                                   "--out, or run that fit again with its own scene, curve and "
                                   "options to continue it",
                                   directory_.string(), setup_file.string(),
                                   differences(found, wanted)));
  } else if (std::filesystem::exists(runs_file_, error)) {
    throw InputError(fmt::format("--out {}: holds {} but no {}: the runs of a fit whose setup "
                                 "is lost; give another --out",
                                 directory_.string(), runs_file_.string(), setup_file.string()));
  }
  std::filesystem::create_directories(directory_, error);
  if (error)
    throw InputError(fmt::format("--out {}: cannot create the folder: {}", directory_.string(),
                                 error.message()));
  const std::string columns = header(parameter_names, points);
  std::size_t whole_bytes = 0;
  if (continued && std::filesystem::exists(runs_file_, error)) {
    const std::string text = file_text(runs_file_);
    std::size_t line_number = 0, start = 0;
    const std::size_t p = parameter_names.size();
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      if (end == std::string::npos) break; // cut short: dropped, and written again
      const std::string line = text.substr(start, end - start);
      ++line_number;
      if (line_number == 1) {
        if (line != columns)
          fail_at_line(runs_file_, 1, "the columns are not those of this fit's runs");
      } else {
        const auto fields = split_fields(line, ',');
        const auto number = [&](std::size_t k) {
          const auto value = parse_number<double>(fields[k]);
          if (!value)
            fail_at_line(runs_file_, line_number,
                         fmt::format("column {} '{}' is not a number", k + 1, fields[k]));
          return *value;
        };
        if (fields.size() != 4 + p + points)
          fail_at_line(
              runs_file_, line_number,
              fmt::format("a row has {} columns, this one {}", 4 + p + points, fields.size()));
        FitRun run;
        for (std::size_t k = 0; k < p; ++k)
          run.theta.push_back(number(1 + k));
        run.seconds = number(2 + p);
        run.misfit = number(3 + p);
        if (fields[1 + p] == "done") {
          run.forces.emplace();
          for (std::size_t i = 0; i < points; ++i)
            run.forces->push_back(number(4 + p + i));
        } else if (fields[1 + p] != "unstable") {
          fail_at_line(runs_file_, line_number,
                       fmt::format("status '{}' is neither done nor unstable", fields[1 + p]));
        }
        earlier_.push_back(std::move(run));
      }
      whole_bytes = end + 1;
      start = end + 1;
    }
  }
  if (!continued) write_whole_file(setup_file, setup);
  file_ = std::fopen(runs_file_.c_str(), whole_bytes == 0 ? "w" : "r+");
  if (!file_ ||
      (whole_bytes != 0 && (::ftruncate(fileno(file_), static_cast<off_t>(whole_bytes)) != 0 ||
                            std::fseek(file_, 0, SEEK_END) != 0)))
    throw OutputError(runs_file_, errno);
  std::setvbuf(file_, nullptr, _IONBF, 0);
  next_run_ = earlier_.size() + 1;
  if (whole_bytes == 0) {
    const std::string line = columns + "\n";
    if (std::fwrite(line.data(), 1, line.size(), file_) != line.size())
      throw OutputError(runs_file_, errno);
  }
}

FitFolder::~FitFolder() {
  if (file_) std::fclose(file_);
}

void FitFolder::append(const FitRun& run) {
  std::string line = fmt::format("{}", next_run_);
  for (double theta : run.theta)
    line += fmt::format(",{}", theta);
  line += fmt::format(",{},{},{}", run.forces ? "done" : "unstable", run.seconds, run.misfit);
  // An unstable run has no forces; its columns stay empty.
  for (std::size_t i = 0; i < points_; ++i)
    line += run.forces ? fmt::format(",{}", (*run.forces)[i]) : std::string(",");
  line += "\n";
  errno = 0;
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size())
    throw OutputError(runs_file_, errno);
  ++next_run_;
}

} // namespace mcdem::io
