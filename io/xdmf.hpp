#pragma once
// The XDMF 2 description that lets ParaView (and VisIt) open frames.h5 without a plugin: a
// temporal collection of polyvertex grids, one per frame, whose geometry and attributes are
// hyperslabs of the growing datasets, and, when contacts are written, two more collections of
// contact points (grain pairs, grain–wall) carrying the contact forces. Layout:
// docs/user-guide.md, "Frames".
#include "frame_output_settings.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mcdem::io {

struct XdmfFrame {
  double time = 0.0;
  std::uint64_t contact_start = 0, contact_count = 0;
  std::uint64_t wall_contact_start = 0, wall_contact_count = 0;
};

// Rewritten after every frame, so each frame's text is made once and kept: only the lengths of
// the growing datasets, which every hyperslab names, change from one rewrite to the next.
class XdmfWriter {
public:
  XdmfWriter(std::string hdf5_file, std::uint64_t particle_count, const FrameFields& fields,
             bool effective_overlap);

  void add_frame(const XdmfFrame& frame);
  std::size_t frame_count() const { return frames_.size(); }
  std::string text() const;
  // Writes to a temporary name and renames, so a reader never sees half a file.
  void write(const std::filesystem::path& file) const;

private:
  std::string hdf5_file_;
  std::uint64_t particle_count_;
  FrameFields fields_;
  bool effective_overlap_;
  std::vector<XdmfFrame> frames_;
  std::vector<std::string> grains_, contacts_, wall_contacts_; // per frame, with length markers
};

} // namespace mcdem::io
