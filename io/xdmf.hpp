#pragma once
// The XDMF 2 description that lets ParaView (and VisIt) open frames.h5 without a plugin: a
// temporal collection of polyvertex grids, one per frame, whose geometry and attributes are
// hyperslabs of the growing datasets, and, when contacts are written, a second collection of
// contact points carrying the contact forces. Its layout is in io/HDF5_LAYOUT.md.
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

struct XdmfDescription {
  std::string hdf5_file; // as named from the XDMF file's folder
  std::uint64_t particle_count = 0;
  FrameFields fields;
  bool effective_overlap = false; // contacts carry δ_eff (the multiple-contact model)
  std::vector<XdmfFrame> frames;
};

std::string xdmf_text(const XdmfDescription& description);
// Writes to a temporary name and renames, so a reader never sees half a file.
void write_xdmf(const std::filesystem::path& file, const XdmfDescription& description);

} // namespace mcdem::io
