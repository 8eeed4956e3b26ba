#pragma once
// What a run may do to the files already in its output folder. Nothing written by a run is lost
// or overwritten by a later one: a new run into a folder that holds another run's files is
// refused unless the user asks to overwrite them (--overwrite); a restart continues the files of
// its own run (an empty folder too) and sets the ones it cannot continue aside under names no
// other file has, and is refused, as a new run is, in the folder of another run. Every check
// that can refuse a run comes before any of these, so a refused run leaves the folder as it was.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mcdem::io {

// The files `mcdem analyze` writes, which a later analysis replaces only with --overwrite.
inline constexpr const char* analysis_table_file = "analysis.csv";
inline constexpr const char* analysis_forces_file = "analysis-forces.csv";
inline constexpr const char* analysis_plate_file = "analysis-plate.csv";
inline constexpr const char* analysis_summary_file = "analysis.toml";
bool is_analysis_file(const std::string& name); // those and its figures, analysis-*.png

// The files of an earlier run found in `directory` (probes, summary, frames, checkpoint, the
// run's identity, the files a restart sets aside, and an analysis of them: a new run replaces
// that only with --overwrite, and then with the rest, so that no analysis outlives its run).
std::vector<std::filesystem::path> run_files_in(const std::filesystem::path& directory);

// Throws InputError naming the files when `directory` holds another run's files.
void refuse_a_used_folder(const std::filesystem::path& directory);

// Before a restart from `checkpoint`: what stands against continuing in `directory`, when it
// holds the files of another run than the checkpoint's (run_identity.hpp): which run the folder
// holds and which the checkpoint belongs to. A folder or a checkpoint that records no identity
// (written before runs had one) is taken for the run of the folder the checkpoint lies in.
std::optional<std::string> another_run_in(const std::filesystem::path& directory,
                                          const std::filesystem::path& checkpoint);

// Throws InputError, saying what to do, when another_run_in finds another run.
void refuse_another_runs_folder(const std::filesystem::path& directory,
                                const std::filesystem::path& checkpoint);

// Deletes those files, for a run the user asked to write over them; `keep`, the checkpoint a
// restart continues from, stays even when it lies among them.
void remove_run_files(const std::filesystem::path& directory,
                      const std::filesystem::path& keep = {});

// `directory`/`stem``extension`, or with -2, -3, … after the stem when that name is taken.
std::filesystem::path unused_name(const std::filesystem::path& directory, const std::string& stem,
                                  const std::string& extension);

// Before a restart from `step`: copies frames.h5 aside when it holds frames after `step`, which
// the restart replaces, and returns the copy (empty when none was needed).
std::filesystem::path copy_later_frames_aside(const std::filesystem::path& directory,
                                              std::uint64_t step);

// Renames probes.csv, which a restart starts again, after the last step it has a row of, and
// returns the new name (empty when there was no probes file).
std::filesystem::path rename_probes_aside(const std::filesystem::path& directory);

// Renames summary.toml, which describes the run a restart continues, after the last step it
// names, and returns the new name (empty when there was no summary).
std::filesystem::path rename_summary_aside(const std::filesystem::path& directory);

// Before a restart from `restart_file`: renames the folder's checkpoint.h5 when it is another
// file (a later checkpoint, say), which the restart's own checkpoints would replace, and returns
// the new name (empty when nothing was renamed).
std::filesystem::path rename_other_checkpoint_aside(const std::filesystem::path& directory,
                                                    const std::filesystem::path& restart_file);

} // namespace mcdem::io
