#pragma once
// Checkpoints: the complete SimulationState in one HDF5 file (layout in docs/user-guide.md,
// "Checkpoints and restart"), so a run restored from one continues bit for bit as if it had not
// stopped. A checkpoint is written under a temporary name, synced and renamed over the old one, so
// a crash at any moment leaves either the previous checkpoint or the new one, never a torn file.
#include "integrator/simulation.hpp"
#include "io/checkpoint/run_identity.hpp"
#include "io/checkpoint/scene_fingerprint.hpp"

#include <filesystem>

namespace mcdem::io {

inline constexpr const char* checkpoint_file_name = "checkpoint.h5";
inline constexpr std::uint32_t checkpoint_format_version = 5;

// `scene` is the fingerprint of the setup the run started from, `run` the run's identity.
// Throws hdf5::Hdf5Error when the file cannot be written.
void write_checkpoint(const std::filesystem::path& file, const Simulation& simulation,
                      const SceneFingerprint& scene, const RunIdentity& run);

// Throws InputError, naming the dataset or the scene field, when the file is not a checkpoint,
// holds a state the engine could not run (an index out of range, lengths that do not match, a
// value that is not finite or out of its range: checkpoint_checks.hpp) or was written for
// another scene (scene_fingerprint.hpp says what may differ).
SimulationState read_checkpoint(const std::filesystem::path& file, const SimulationSetup& setup);

} // namespace mcdem::io
