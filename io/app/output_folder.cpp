#include "io/app/output_folder.hpp"

#include "io/checkpoint/checkpoint.hpp"
#include "io/checkpoint/run_identity.hpp"
#include "io/files/hdf5_file.hpp"
#include "io/files/input_error.hpp"
#include "io/files/output_error.hpp"
#include "io/output/hdf5_frames.hpp"
#include "io/output/run_summary.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace mcdem::io {

bool is_analysis_file(const std::string& name) {
  return name == analysis_table_file || name == analysis_forces_file ||
         name == analysis_plate_file || name == analysis_summary_file ||
         (name.starts_with("analysis-") && name.ends_with(".png"));
}

namespace {

constexpr const char* probes_name = "probes.csv";

bool is_run_file(const std::string& name) {
  const auto starts = [&](std::string_view prefix) { return name.starts_with(prefix); };
  return is_analysis_file(name) || name == probes_name || name == summary_file_name ||
         name == frames_file_name || name == xdmf_file_name || name == checkpoint_file_name ||
         name == run_identity_file_name || name == std::string(checkpoint_file_name) + ".tmp" ||
         starts("probes-until-step-") || starts("summary-until-step-") ||
         starts("frames-until-step-") || starts("checkpoint-until-step-");
}

// The last step frames.h5 holds a frame of; 0 when it holds none or cannot be read (the frame
// writer then refuses to continue it, before anything is set aside).
std::uint64_t last_frame_step(const std::filesystem::path& frames) {
  try {
    const hdf5::Handle file = hdf5::open_file(frames, false);
    const auto steps = hdf5::read_all<std::uint64_t>(file.get(), "step");
    return steps.empty() ? 0 : *std::max_element(steps.begin(), steps.end());
  } catch (const hdf5::Hdf5Error&) {
    return 0;
  }
}

// The step a checkpoint was written at, as text for a file name; "unknown" when it cannot be read.
std::string checkpoint_step(const std::filesystem::path& checkpoint) {
  try {
    const hdf5::Handle file = hdf5::open_file(checkpoint, false);
    return std::to_string(hdf5::read_attribute<std::uint64_t>(file.get(), "step"));
  } catch (const hdf5::Hdf5Error&) {
    return "unknown";
  }
}

// The step of the last whole row of a probes file, as text for a file name; "unknown" when it
// has none. A row cut short by a signal has no line end. Only the file's end is read: a long
// run's probes can be large, and a row is a few hundred bytes.
std::string last_probe_step(const std::filesystem::path& probes) {
  constexpr std::streamoff tail_bytes = 1 << 20;
  std::ifstream in(probes, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  if (!in || size <= 0) return "unknown";
  const std::streamoff tail = std::min(size, tail_bytes);
  std::string text(static_cast<std::size_t>(tail), '\0');
  in.seekg(size - tail);
  in.read(text.data(), tail);
  std::string step = "unknown";
  std::size_t start = 0;
  // A tail that starts inside a row starts after that row's end.
  if (tail < size) {
    start = text.find('\n');
    if (start == std::string::npos) return step;
    ++start;
  }
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    const std::string_view line(text.data() + start, end - start);
    const std::string_view first = line.substr(0, line.find(','));
    if (!first.empty() && first.find_first_not_of("0123456789") == std::string_view::npos)
      step = first;
  }
  return step;
}

// The last step a run summary names, as text for a file name; "unknown" when it cannot be read.
std::string summary_step(const std::filesystem::path& summary) {
  try {
    const toml::table table = toml::parse_file(summary.string());
    if (const auto step = table["run"]["last_step"].value<std::int64_t>())
      return std::to_string(*step);
  } catch (const toml::parse_error&) {
  }
  return "unknown";
}

} // namespace

std::vector<std::filesystem::path> run_files_in(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> found;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error))
    if (is_run_file(entry.path().filename().string())) found.push_back(entry.path());
  std::sort(found.begin(), found.end());
  return found;
}

void refuse_a_used_folder(const std::filesystem::path& directory) {
  const auto found = run_files_in(directory);
  if (found.empty()) return;
  std::string names;
  for (std::size_t k = 0; k < found.size() && k < 4; ++k)
    names += (k == 0 ? "" : ", ") + found[k].filename().string();
  if (found.size() > 4) names += fmt::format(" and {} more", found.size() - 4);
  throw InputError(fmt::format("{}: holds the files of another run ({}); give another --out, "
                               "continue that run with --restart {}, or add --overwrite to "
                               "replace them",
                               directory.string(), names,
                               (directory / checkpoint_file_name).string()));
}

std::optional<std::string> another_run_in(const std::filesystem::path& directory,
                                          const std::filesystem::path& checkpoint) {
  const auto found = run_files_in(directory);
  if (found.empty()) return std::nullopt;
  const std::optional<RunIdentity> folder = folder_run(directory);
  const std::optional<RunIdentity> continued = checkpoint_run(checkpoint);
  if (folder && continued) {
    if (folder->id == continued->id) return std::nullopt;
  } else {
    std::error_code error;
    const std::filesystem::path parent =
        checkpoint.has_parent_path() ? checkpoint.parent_path() : std::filesystem::path(".");
    if (std::filesystem::equivalent(parent, directory, error)) return std::nullopt;
  }
  return fmt::format("{} holds {}, and {} belongs to {}", directory.string(),
                     folder ? folder->describe()
                            : fmt::format("the files of a run that records no identity ({})",
                                          found.front().filename().string()),
                     checkpoint.string(),
                     continued ? continued->describe()
                               : std::string("a run that records no identity"));
}

void refuse_another_runs_folder(const std::filesystem::path& directory,
                                const std::filesystem::path& checkpoint) {
  if (const auto other = another_run_in(directory, checkpoint))
    throw InputError(fmt::format("{}: a restart continues its checkpoint's run only in the folder "
                                 "of that run or an empty one; give another --out, or add "
                                 "--overwrite to replace the folder's files",
                                 *other));
}

void remove_run_files(const std::filesystem::path& directory, const std::filesystem::path& keep) {
  for (const auto& file : run_files_in(directory)) {
    std::error_code error;
    if (!keep.empty() && std::filesystem::equivalent(file, keep, error)) continue;
    std::filesystem::remove(file);
  }
}

std::filesystem::path unused_name(const std::filesystem::path& directory, const std::string& stem,
                                  const std::string& extension) {
  std::filesystem::path name = directory / (stem + extension);
  for (int k = 2; std::filesystem::exists(name); ++k)
    name = directory / fmt::format("{}-{}{}", stem, k, extension);
  return name;
}

std::filesystem::path copy_later_frames_aside(const std::filesystem::path& directory,
                                              std::uint64_t step) {
  const auto frames = directory / frames_file_name;
  if (!std::filesystem::exists(frames)) return {};
  const std::uint64_t last = last_frame_step(frames);
  if (last <= step) return {};
  const auto copy = unused_name(directory, fmt::format("frames-until-step-{}", last), ".h5");
  std::error_code error;
  std::filesystem::copy_file(frames, copy, error);
  if (error) {
    // A copy cut short by a full disk is no copy.
    std::error_code ignored;
    std::filesystem::remove(copy, ignored);
    throw OutputError(copy, error.value(), " (copying the frames after the restart's step aside)");
  }
  return copy;
}

std::filesystem::path rename_probes_aside(const std::filesystem::path& directory) {
  const auto probes = directory / probes_name;
  if (!std::filesystem::exists(probes)) return {};
  const auto kept =
      unused_name(directory, fmt::format("probes-until-step-{}", last_probe_step(probes)), ".csv");
  std::filesystem::rename(probes, kept);
  return kept;
}

std::filesystem::path rename_summary_aside(const std::filesystem::path& directory) {
  const auto summary = directory / summary_file_name;
  if (!std::filesystem::exists(summary)) return {};
  const auto kept =
      unused_name(directory, fmt::format("summary-until-step-{}", summary_step(summary)), ".toml");
  std::filesystem::rename(summary, kept);
  return kept;
}

std::filesystem::path rename_other_checkpoint_aside(const std::filesystem::path& directory,
                                                    const std::filesystem::path& restart_file) {
  const auto checkpoint = directory / checkpoint_file_name;
  if (!std::filesystem::exists(checkpoint) || std::filesystem::equivalent(checkpoint, restart_file))
    return {};
  const auto kept = unused_name(
      directory, fmt::format("checkpoint-until-step-{}", checkpoint_step(checkpoint)), ".h5");
  std::filesystem::rename(checkpoint, kept);
  return kept;
}

} // namespace mcdem::io
