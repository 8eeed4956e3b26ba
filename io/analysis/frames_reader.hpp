#pragma once
// A frames.h5 of `mcdem run` read back for `mcdem analyze` (layout: docs/user-guide.md,
// "Frames"), as untrusted input: the format attribute, every dataset the analysis reads, its
// shape, its rows' offsets and indices and its values are checked, and a file that fails is
// refused with InputError "FILE: DATASET: reason" before anything is computed.
#include "kernel/vec3.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mcdem::io {

// One frame's touching grain pairs, rows of the per-grain datasets.
struct FrameContacts {
  std::vector<std::array<std::uint32_t, 2>> rows;
  std::vector<Vec3> normal_force;  // on the first grain of each pair [N]
  std::vector<double> overlap;     // geometric δ_L [m]
  std::vector<double> law_overlap; // the overlap the normal law saw: δ_eff, or δ_L without the
                                   // multiple-contact model [m]
  std::vector<std::uint32_t> wall_grains; // the grain row of each grain–wall contact
};

// A wall in every frame.
struct WallSeries {
  std::string name;
  Vec3 normal;                    // into the grains' side
  std::vector<Vec3> point, force; // one per frame; force: the grains' on the wall
};

struct FramesData {
  std::filesystem::path file;
  bool multi_contact = false;
  std::vector<double> radius; // per grain row
  std::vector<std::uint64_t> step;
  std::vector<double> time;
  std::vector<WallSeries> walls;       // empty when the frames hold no `walls`
  std::vector<FrameContacts> contacts; // one per frame

  std::size_t frame_count() const { return step.size(); }
};

// Reads every complete frame (as many as /step holds). The frames must hold the contact
// network (`contacts` in the scene's `fields`).
FramesData read_frames(const std::filesystem::path& file);

} // namespace mcdem::io
