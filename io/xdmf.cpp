#include "xdmf.hpp"

#include "whole_file.hpp"

#include <fmt/format.h>

namespace mcdem::io {

namespace {

// Stand-ins for the lengths of the growing datasets, replaced when the file is written.
constexpr char marker = '\x1f';
const std::string frames_marker = std::string(1, marker) + "F";
const std::string contact_rows_marker = std::string(1, marker) + "C";
const std::string wall_contact_rows_marker = std::string(1, marker) + "W";

const std::string float64 = "NumberType=\"Float\" Precision=\"8\"";
const std::string uint32 = "NumberType=\"UInt\" Precision=\"4\"";

// Rows [first, first + rows) of a dataset [total] (width 0) or [total, width].
std::string slab(const std::string& dataset, std::uint64_t first, std::uint64_t rows,
                 const std::string& total, int width) {
  const bool vector = width > 0;
  const std::string own = vector ? fmt::format("{} {}", rows, width) : fmt::format("{}", rows);
  const std::string whole = vector ? fmt::format("{} {}", total, width) : total;
  const std::string selection = vector ? fmt::format("{} 0 1 1 {} {}", first, rows, width)
                                       : fmt::format("{} 1 {}", first, rows);
  return fmt::format("<DataItem ItemType=\"HyperSlab\" Dimensions=\"{}\" Type=\"HyperSlab\">"
                     "<DataItem Dimensions=\"3 {}\" Format=\"XML\">{}</DataItem><DataItem "
                     "Dimensions=\"{}\" {} Format=\"HDF\">{}</DataItem></DataItem>",
                     own, vector ? 2 : 1, selection, whole, float64, dataset);
}

// Frame k of a [frames, n, width] dataset: its first axis is the frame, the next the grain.
std::string frame_slab(const std::string& dataset, std::uint64_t k, std::uint64_t n, int width) {
  return fmt::format("<DataItem ItemType=\"HyperSlab\" Dimensions=\"{n} {w}\" Type=\"HyperSlab\">"
                     "<DataItem Dimensions=\"3 3\" Format=\"XML\">{k} 0 0 1 1 1 1 {n} {w}"
                     "</DataItem><DataItem Dimensions=\"{f} {n} {w}\" {type} Format=\"HDF\">"
                     "{dataset}</DataItem></DataItem>",
                     fmt::arg("n", n), fmt::arg("w", width), fmt::arg("k", k),
                     fmt::arg("f", frames_marker), fmt::arg("type", float64),
                     fmt::arg("dataset", dataset));
}

std::string attribute(const std::string& name, const std::string& kind, const std::string& item) {
  return fmt::format("<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">{}</Attribute>",
                     name, kind, item);
}

std::string points_grid(const std::string& name, double time, std::uint64_t count,
                        const std::string& geometry, const std::string& attributes) {
  return fmt::format("   <Grid Name=\"{}\" GridType=\"Uniform\"><Time Value=\"{:.17g}\"/>"
                     "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
                     "NodesPerElement=\"1\"/><Geometry GeometryType=\"XYZ\">{}</Geometry>{}"
                     "</Grid>\n",
                     name, time, count, geometry, attributes);
}

std::string collection(const std::string& name, const std::vector<std::string>& grids) {
  std::string out = fmt::format(
      "  <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", name);
  for (const std::string& grid : grids)
    out += grid;
  return out + "  </Grid>\n";
}

} // namespace

XdmfWriter::XdmfWriter(std::string hdf5_file, std::uint64_t particle_count,
                       const FrameFields& fields, bool effective_overlap)
    : hdf5_file_(std::move(hdf5_file)), particle_count_(particle_count), fields_(fields),
      effective_overlap_(effective_overlap) {}

void XdmfWriter::add_frame(const XdmfFrame& frame) {
  const std::uint64_t k = frames_.size(), n = particle_count_;
  const std::string h5 = hdf5_file_ + ":";
  const auto fixed = [&](const std::string& dataset, const std::string& type) {
    return fmt::format("<DataItem Dimensions=\"{}\" {} Format=\"HDF\">{}{}</DataItem>", n, type, h5,
                       dataset);
  };
  std::string attributes = attribute("radius", "Scalar", fixed("/particles/radius", float64)) +
                           attribute("tag", "Scalar", fixed("/particles/tag", uint32));
  for (const GrainField& field : grain_fields())
    if (field.name != "position" && fields_.has(field.name)) {
      const std::string name(field.name);
      attributes +=
          attribute(name, std::string(field.xdmf_type),
                    frame_slab(h5 + "/particles/" + name, k, n, static_cast<int>(field.width)));
    }
  grains_.push_back(points_grid(fmt::format("frame {}", k), frame.time, n,
                                frame_slab(h5 + "/particles/position", k, n, 3), attributes));

  if (fields_.has(contacts_field)) {
    const auto contact_grid = [&](const std::string& name, const std::string& group,
                                  std::uint64_t first, std::uint64_t rows,
                                  const std::string& total) -> std::string {
      // XDMF readers refuse empty grids; a frame without contacts is left out of this series.
      if (rows == 0) return {};
      const auto rows_of = [&](const std::string& dataset, int width) {
        return slab(h5 + group + dataset, first, rows, total, width);
      };
      std::string attributes_c =
          attribute("normal_force", "Vector", rows_of("/normal_force", 3)) +
          attribute("tangential_force", "Vector", rows_of("/tangential_force", 3)) +
          attribute("overlap", "Scalar", rows_of("/overlap", 0));
      if (effective_overlap_)
        attributes_c += attribute("effective_overlap", "Scalar", rows_of("/effective_overlap", 0));
      return points_grid(fmt::format("{} {}", name, k), frame.time, rows, rows_of("/point", 3),
                         attributes_c);
    };
    contacts_.push_back(contact_grid("contacts", "/contacts", frame.contact_start,
                                     frame.contact_count, contact_rows_marker));
    wall_contacts_.push_back(contact_grid("wall_contacts", "/wall_contacts",
                                          frame.wall_contact_start, frame.wall_contact_count,
                                          wall_contact_rows_marker));
  }
  frames_.push_back(frame);
}

std::string XdmfWriter::text() const {
  std::string marked = "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
                       "<Xdmf Version=\"2.0\">\n <Domain>\n";
  marked += collection("grains", grains_);
  if (fields_.has(contacts_field) && !frames_.empty()) {
    marked += collection("contacts", contacts_);
    marked += collection("wall_contacts", wall_contacts_);
  }
  marked += " </Domain>\n</Xdmf>\n";

  const XdmfFrame last = frames_.empty() ? XdmfFrame{} : frames_.back();
  const std::string lengths[] = {std::to_string(frames_.size()),
                                 std::to_string(last.contact_start + last.contact_count),
                                 std::to_string(last.wall_contact_start + last.wall_contact_count)};
  std::string out;
  out.reserve(marked.size());
  std::size_t from = 0;
  for (std::size_t at = marked.find(marker); at != std::string::npos;
       at = marked.find(marker, from)) {
    out.append(marked, from, at - from);
    const char which = marked[at + 1];
    out += lengths[which == 'F' ? 0 : which == 'C' ? 1 : 2];
    from = at + 2;
  }
  out.append(marked, from, std::string::npos);
  return out;
}

void XdmfWriter::write(const std::filesystem::path& file) const {
  write_whole_file(file, text());
}

} // namespace mcdem::io
