#include "io/analysis/frames_reader.hpp"

#include "io/files/hdf5_file.hpp"
#include "io/files/input_error.hpp"
#include "io/files/input_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <type_traits>

namespace mcdem::io {

namespace {

constexpr std::string_view frames_format = "mcdem frames";
constexpr std::uint32_t readable_version = 2;

class Reader {
public:
  explicit Reader(const std::filesystem::path& file) : file_(file) {
    require_regular_file(file, "frames file");
    try {
      handle_ = hdf5::open_file(file, false);
    } catch (const hdf5::Hdf5Error&) {
      throw InputError(
          fmt::format("{}: cannot be read as HDF5; it is not an mcdem frames file", file.string()));
    }
  }

  [[noreturn]] void refuse(std::string_view dataset, std::string_view why) const {
    throw InputError(fmt::format("{}: {}: {}", file_.string(), dataset, why));
  }

  hid_t root() const { return handle_.get(); }

  template <class T> T attribute(const std::string& name) const {
    try {
      return hdf5::read_attribute<T>(root(), name);
    } catch (const hdf5::Hdf5Error&) {
      refuse("attribute " + name, "is missing or not a number; it is not an mcdem frames file");
    }
  }

  std::string string_attribute(const std::string& name) const {
    try {
      return hdf5::read_string_attribute(root(), name);
    } catch (const hdf5::Hdf5Error&) {
      refuse("attribute " + name, "is missing or not a string; it is not an mcdem frames file");
    }
  }

  // The dataset's shape; `inner` fixes every dimension after the first, whose length is at
  // least `least_rows`.
  std::vector<hsize_t> shape(const std::string& name, hsize_t least_rows,
                             const std::vector<hsize_t>& inner) const {
    if (!hdf5::exists(root(), name)) refuse(name, "is missing");
    std::vector<hsize_t> dims;
    try {
      dims = hdf5::dims(hdf5::open_dataset(root(), name).get());
    } catch (const hdf5::Hdf5Error&) {
      refuse(name, "is not a dataset");
    }
    std::vector<hsize_t> wanted{least_rows};
    wanted.insert(wanted.end(), inner.begin(), inner.end());
    bool fits = dims.size() == wanted.size() && dims[0] >= least_rows;
    for (std::size_t d = 1; fits && d < dims.size(); ++d)
      fits = dims[d] == wanted[d];
    if (!fits) refuse(name, fmt::format("has shape {}, not {}", text(dims), text(wanted, true)));
    return dims;
  }

  template <class T>
  std::vector<T> read(const std::string& name, hsize_t least_rows,
                      const std::vector<hsize_t>& inner = {}) const {
    shape(name, least_rows, inner);
    try {
      std::vector<T> values = hdf5::read_all<T>(root(), name);
      if constexpr (std::is_floating_point_v<T>)
        for (std::size_t k = 0; k < values.size(); ++k)
          if (!std::isfinite(values[k]))
            refuse(name, fmt::format("value {} is {}; it must be a finite number", k, values[k]));
      return values;
    } catch (const hdf5::Hdf5Error&) {
      refuse(name, "cannot be read as numbers");
    }
  }

private:
  static std::string text(const std::vector<hsize_t>& dims, bool at_least_first = false) {
    std::string out = "[";
    for (std::size_t d = 0; d < dims.size(); ++d)
      out += fmt::format("{}{}{}", d ? ", " : "", d == 0 && at_least_first ? "at least " : "",
                         dims[d]);
    return out + "]";
  }

  std::filesystem::path file_;
  hdf5::Handle handle_;
};

Vec3 vec3_at(const std::vector<double>& values, std::size_t row) {
  return {values[3 * row], values[3 * row + 1], values[3 * row + 2]};
}

void read_walls(const Reader& r, FramesData& out, hsize_t walls) {
  if (!hdf5::exists(r.root(), "walls")) return;
  const hsize_t frames = out.frame_count();
  std::vector<std::string> names;
  if (walls > 0) {
    // Read whole into a buffer of one pointer per wall: no more rows than walls.
    if (r.shape("walls/name", walls, {})[0] != walls)
      r.refuse("walls/name", fmt::format("does not hold one name per wall ({})", walls));
    try {
      const hdf5::Handle group = hdf5::open_group(r.root(), "walls");
      const hdf5::Handle dataset = hdf5::open_dataset(group.get(), "name");
      const hdf5::Handle type(H5Dget_type(dataset.get()), "reading walls/name's type");
      if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0)
        r.refuse("walls/name", "is not a dataset of strings");
      std::vector<char*> raw(walls, nullptr);
      hdf5::check(H5Dread(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()),
                  "reading walls/name");
      for (char* name : raw) {
        names.emplace_back(name ? name : "");
        H5free_memory(name);
      }
    } catch (const hdf5::Hdf5Error&) {
      r.refuse("walls/name", "cannot be read as strings");
    }
  }
  const auto normals = r.read<double>("walls/normal", walls, {3});
  const auto points = r.read<double>("walls/point", frames, {walls, 3});
  const auto forces = r.read<double>("walls/force", frames, {walls, 3});
  for (hsize_t w = 0; w < walls; ++w) {
    WallSeries series{names[w], vec3_at(normals, w), {}, {}};
    if (std::abs(norm(series.normal) - 1.0) > 1e-9)
      r.refuse("walls/normal", fmt::format("row {} is not a unit vector", w));
    for (hsize_t k = 0; k < frames; ++k) {
      series.point.push_back(vec3_at(points, k * walls + w));
      series.force.push_back(vec3_at(forces, k * walls + w));
    }
    out.walls.push_back(std::move(series));
  }
}

void read_contacts(const Reader& r, FramesData& out) {
  if (!hdf5::exists(r.root(), "contacts"))
    r.refuse("contacts", "is missing: the frames hold no contact network (add \"contacts\" to "
                         "the scene's [output.frames] fields)");
  const hsize_t frames = out.frame_count();
  const auto start = r.read<std::uint64_t>("contacts/frame_start", frames);
  const auto count = r.read<std::uint64_t>("contacts/frame_count", frames);
  const hsize_t rows = r.shape("contacts/pair_row", 0, {2})[0];
  std::uint64_t end = 0;
  for (hsize_t k = 0; k < frames; ++k) {
    if (start[k] != end)
      r.refuse("contacts/frame_start",
               fmt::format("frame {} starts at row {}, not {} where frame {} ended", k, start[k],
                           end, k == 0 ? 0 : k - 1));
    if (count[k] > rows - start[k])
      r.refuse("contacts/frame_count",
               fmt::format("frame {} ends at row {}, past the {} rows of contacts/pair_row", k,
                           start[k] + count[k], rows));
    end = start[k] + count[k];
  }
  const auto pair_row = r.read<std::uint32_t>("contacts/pair_row", end, {2});
  const auto normal = r.read<double>("contacts/normal_force", end, {3});
  const auto overlap = r.read<double>("contacts/overlap", end);
  const auto effective =
      out.multi_contact ? r.read<double>("contacts/effective_overlap", end) : std::vector<double>{};
  const std::size_t grains = out.radius.size();
  for (hsize_t k = 0; k < frames; ++k) {
    FrameContacts c;
    for (std::uint64_t row = start[k]; row < start[k] + count[k]; ++row) {
      const std::uint32_t a = pair_row[2 * row], b = pair_row[2 * row + 1];
      if (a >= grains || b >= grains || a == b)
        r.refuse("contacts/pair_row",
                 fmt::format("row {} joins rows {} and {}; they must be two of the {} grains", row,
                             a, b, grains));
      c.rows.push_back({a, b});
      c.normal_force.push_back(vec3_at(normal, row));
      c.overlap.push_back(overlap[row]);
      c.law_overlap.push_back(out.multi_contact ? effective[row] : overlap[row]);
    }
    out.contacts.push_back(std::move(c));
  }
}

// The grains' rows of /wall_contacts/grain, which names them by tag.
void read_wall_contacts(const Reader& r, FramesData& out) {
  const hsize_t frames = out.frame_count();
  const auto tags = r.read<std::uint32_t>("particles/tag", out.radius.size());
  if (tags.size() != out.radius.size() || !std::is_sorted(tags.begin(), tags.end()) ||
      std::adjacent_find(tags.begin(), tags.end()) != tags.end())
    r.refuse("particles/tag", "is not one ascending tag per grain");
  const auto start = r.read<std::uint64_t>("wall_contacts/frame_start", frames);
  const auto count = r.read<std::uint64_t>("wall_contacts/frame_count", frames);
  const hsize_t rows = r.shape("wall_contacts/grain", 0, {})[0];
  std::uint64_t end = 0;
  for (hsize_t k = 0; k < frames; ++k) {
    if (start[k] != end || count[k] > rows - start[k])
      r.refuse("wall_contacts/frame_count",
               fmt::format("frame {} is rows {} to {}, which do not follow the frame before "
                           "within the {} rows of wall_contacts/grain",
                           k, start[k], start[k] + count[k], rows));
    end = start[k] + count[k];
  }
  const auto grain = r.read<std::uint32_t>("wall_contacts/grain", end);
  for (hsize_t k = 0; k < frames; ++k)
    for (std::uint64_t row = start[k]; row < start[k] + count[k]; ++row) {
      const auto at = std::lower_bound(tags.begin(), tags.end(), grain[row]);
      if (at == tags.end() || *at != grain[row])
        r.refuse("wall_contacts/grain",
                 fmt::format("row {} names grain {}, which particles/tag does not hold", row,
                             grain[row]));
      out.contacts[k].wall_grains.push_back(static_cast<std::uint32_t>(at - tags.begin()));
    }
}

} // namespace

FramesData read_frames(const std::filesystem::path& file) {
  const Reader r(file);
  if (r.string_attribute("format") != frames_format)
    r.refuse("attribute format", "is not \"mcdem frames\"; it is not an mcdem frames file");
  if (const auto version = r.attribute<std::uint32_t>("version"); version != readable_version)
    r.refuse("attribute version", fmt::format("is {}; this mcdem reads frames of version {}",
                                              version, readable_version));
  FramesData out;
  out.file = file;
  out.multi_contact = r.attribute<std::uint8_t>("multi_contact") != 0;
  const auto grains = r.attribute<std::uint64_t>("particle_count");
  const auto walls = r.attribute<std::uint64_t>("wall_count");
  const hsize_t frames = r.shape("step", 0, {})[0];
  out.step = r.read<std::uint64_t>("step", frames);
  out.time = r.read<double>("time", frames);
  out.time.resize(frames);
  out.radius = r.read<double>("particles/radius", grains);
  if (out.radius.size() != grains)
    r.refuse("particles/radius", fmt::format("has {} rows, not the file's particle_count {}",
                                             out.radius.size(), grains));
  for (std::size_t i = 0; i < grains; ++i)
    if (!(out.radius[i] > 0.0))
      r.refuse("particles/radius",
               fmt::format("row {} is {}; it must be positive", i, out.radius[i]));
  read_walls(r, out, walls);
  read_contacts(r, out);
  read_wall_contacts(r, out);
  return out;
}

} // namespace mcdem::io
