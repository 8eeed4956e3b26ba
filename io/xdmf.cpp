#include "xdmf.hpp"

#include "hdf5_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <system_error>

namespace mcdem::io {

namespace {

// Rows [first, first + rows) of a dataset [total] (width 0) or [total, width].
std::string slab(const std::string& dataset, std::uint64_t first, std::uint64_t rows,
                 std::uint64_t total, int width, const std::string& number_type) {
  const bool vector = width > 0;
  const std::string own = vector ? fmt::format("{} {}", rows, width) : fmt::format("{}", rows);
  const std::string whole = vector ? fmt::format("{} {}", total, width) : fmt::format("{}", total);
  const std::string selection = vector ? fmt::format("{} 0 1 1 {} {}", first, rows, width)
                                       : fmt::format("{} 1 {}", first, rows);
  return fmt::format("<DataItem ItemType=\"HyperSlab\" Dimensions=\"{}\" Type=\"HyperSlab\">"
                     "<DataItem Dimensions=\"3 {}\" Format=\"XML\">{}</DataItem><DataItem "
                     "Dimensions=\"{}\" {} Format=\"HDF\">{}</DataItem></DataItem>",
                     own, vector ? 2 : 1, selection, whole, number_type, dataset);
}

const std::string float64 = "NumberType=\"Float\" Precision=\"8\"";
const std::string uint32 = "NumberType=\"UInt\" Precision=\"4\"";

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

} // namespace

std::string xdmf_text(const XdmfDescription& d) {
  const std::string h5 = d.hdf5_file + ":";
  const std::uint64_t frames = d.frames.size(), n = d.particle_count;
  std::string text = "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
                     "<Xdmf Version=\"2.0\">\n <Domain>\n";
  text += "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::uint64_t k = 0; k < frames; ++k) {
    const auto per_grain = [&](const std::string& dataset, const std::string& inner) {
      // Frame k of a [frames, n, inner] dataset: its first axis is the frame, the next the grain.
      return fmt::format("<DataItem ItemType=\"HyperSlab\" Dimensions=\"{n} {inner}\" "
                         "Type=\"HyperSlab\"><DataItem Dimensions=\"3 3\" Format=\"XML\">{k} 0 0 "
                         "1 1 1 1 {n} {inner}</DataItem><DataItem Dimensions=\"{frames} {n} "
                         "{inner}\" {type} Format=\"HDF\">{h5}{dataset}</DataItem></DataItem>",
                         fmt::arg("n", n), fmt::arg("inner", inner), fmt::arg("k", k),
                         fmt::arg("frames", frames), fmt::arg("type", float64), fmt::arg("h5", h5),
                         fmt::arg("dataset", dataset));
    };
    std::string attributes =
        attribute("radius", "Scalar",
                  fmt::format("<DataItem Dimensions=\"{}\" {} Format=\"HDF\">{}/particles/radius"
                              "</DataItem>",
                              n, float64, h5)) +
        attribute("tag", "Scalar",
                  fmt::format("<DataItem Dimensions=\"{}\" {} Format=\"HDF\">{}/particles/tag"
                              "</DataItem>",
                              n, uint32, h5));
    if (d.fields.velocity)
      attributes += attribute("velocity", "Vector", per_grain("/particles/velocity", "3"));
    if (d.fields.angular_velocity)
      attributes +=
          attribute("angular_velocity", "Vector", per_grain("/particles/angular_velocity", "3"));
    if (d.fields.force)
      attributes += attribute("force", "Vector", per_grain("/particles/force", "3"));
    if (d.fields.stress)
      attributes += attribute("stress", "Tensor", per_grain("/particles/stress", "9"));
    text += points_grid(fmt::format("frame {}", k), d.frames[k].time, n,
                        per_grain("/particles/position", "3"), attributes);
  }
  text += "  </Grid>\n";

  if (d.fields.contacts) {
    const auto contact_collection = [&](const std::string& name, const std::string& group,
                                        auto start_of, auto count_of) {
      const XdmfFrame& last = d.frames.back();
      const std::uint64_t total = start_of(last) + count_of(last);
      std::string out = fmt::format(
          "  <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", name);
      for (std::uint64_t k = 0; k < frames; ++k) {
        const std::uint64_t first = start_of(d.frames[k]), rows = count_of(d.frames[k]);
        // XDMF readers refuse empty grids; a frame without contacts is left out of this series.
        if (rows == 0) continue;
        const auto rows_of = [&](const std::string& dataset, int width) {
          return slab(h5 + group + dataset, first, rows, total, width, float64);
        };
        std::string attributes =
            attribute("normal_force", "Vector", rows_of("/normal_force", 3)) +
            attribute("tangential_force", "Vector", rows_of("/tangential_force", 3)) +
            attribute("overlap", "Scalar", rows_of("/overlap", 0));
        if (d.effective_overlap)
          attributes += attribute("effective_overlap", "Scalar", rows_of("/effective_overlap", 0));
        out += points_grid(fmt::format("{} {}", name, k), d.frames[k].time, rows,
                           rows_of("/point", 3), attributes);
      }
      return out + "  </Grid>\n";
    };
    if (frames > 0) {
      text += contact_collection(
          "contacts", "/contacts", [](const XdmfFrame& f) { return f.contact_start; },
          [](const XdmfFrame& f) { return f.contact_count; });
      text += contact_collection(
          "wall_contacts", "/wall_contacts",
          [](const XdmfFrame& f) { return f.wall_contact_start; },
          [](const XdmfFrame& f) { return f.wall_contact_count; });
    }
  }
  text += " </Domain>\n</Xdmf>\n";
  return text;
}

void write_xdmf(const std::filesystem::path& file, const XdmfDescription& description) {
  const std::filesystem::path temporary = file.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << xdmf_text(description);
    out.close();
    if (!out) throw hdf5::Hdf5Error("cannot write " + temporary.string());
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) throw hdf5::Hdf5Error("cannot rename " + temporary.string() + ": " + error.message());
}

} // namespace mcdem::io
