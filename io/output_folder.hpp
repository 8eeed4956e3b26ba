#pragma once
// What a run may do to the files already in its output folder. Nothing written by a run is lost
// or overwritten by a later one: a new run into a folder that holds another run's files is
// refused unless the user asks to overwrite them (--overwrite); a restart continues the folder's
// files and sets the ones it cannot continue aside under names no other file has. Every check
// that can refuse a run comes before any of these, so a refused run leaves the folder as it was.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace mcdem::io {

// The files of an earlier run found in `directory` (probes, summary, frames, checkpoint and the
// files a restart sets aside).
std::vector<std::filesystem::path> run_files_in(const std::filesystem::path& directory);

// Throws InputError naming the files when `directory` holds another run's files.
void refuse_a_used_folder(const std::filesystem::path& directory);

// Deletes those files, for a new run the user asked to write over them.
void remove_run_files(const std::filesystem::path& directory);

// `directory`/`stem``extension`, or with -2, -3, … after the stem when that name is taken.
std::filesystem::path unused_name(const std::filesystem::path& directory, const std::string& stem,
                                  const std::string& extension);

// Before a restart from `step`: copies frames.h5 aside when it holds frames after `step`, which
// the restart replaces, and returns the copy (empty when none was needed).
std::filesystem::path copy_later_frames_aside(const std::filesystem::path& directory,
                                              std::uint64_t step);

// Renames probes.csv, whose rows a restart from `step` does not repeat, and returns the new name
// (empty when there was no probes file).
std::filesystem::path rename_probes_aside(const std::filesystem::path& directory,
                                          std::uint64_t step);

// Renames summary.toml, which describes the run a restart continues, after the last step it
// names, and returns the new name (empty when there was no summary).
std::filesystem::path rename_summary_aside(const std::filesystem::path& directory);

// Before a restart from `restart_file`: renames the folder's checkpoint.h5 when it is another
// file (a later checkpoint, say), which the restart's own checkpoints would replace, and returns
// the new name (empty when nothing was renamed).
std::filesystem::path rename_other_checkpoint_aside(const std::filesystem::path& directory,
                                                    const std::filesystem::path& restart_file);

} // namespace mcdem::io
