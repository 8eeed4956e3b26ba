#pragma once
// A frames.h5 written by hand with the layout `mcdem run` writes (docs/user-guide.md, "Frames"),
// from contacts the test chooses: what `mcdem analyze` reads, without a run.
#include "io/files/hdf5_file.hpp"
#include "kernel/vec3.hpp"

#include <cstdint>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

namespace mcdem::io::testing {

struct HandContact {
  std::uint32_t a = 0, b = 0; // grain rows, a < b
  Vec3 normal_force;          // on a
  double overlap = 0.0, effective_overlap = 0.0;
};

struct HandWall {
  std::string name;
  Vec3 normal;
  std::vector<Vec3> point, force; // per frame
};

struct HandFrames {
  std::vector<double> radius;
  bool multi_contact = false;
  std::vector<std::vector<HandContact>> frames;
  std::vector<std::vector<std::uint32_t>> wall_contacts; // per frame, grain rows; none if empty
  std::vector<HandWall> walls;
};

inline std::vector<double> flat(const std::vector<Vec3>& v) {
  std::vector<double> out;
  for (const Vec3& x : v)
    out.insert(out.end(), {x.x, x.y, x.z});
  return out;
}

inline void write_hand_made_frames(const std::filesystem::path& file, const HandFrames& h) {
  namespace h5 = mcdem::io::hdf5;
  const h5::Handle f = h5::create_file(file);
  const hid_t root = f.get();
  const hsize_t n = h.radius.size(), w = h.walls.size(), frames = h.frames.size();
  h5::write_string_attribute(root, "format", "mcdem frames");
  h5::write_attribute<std::uint32_t>(root, "version", 2);
  h5::write_string_attribute(root, "fields", "contacts,walls");
  h5::write_attribute<std::uint8_t>(root, "multi_contact", h.multi_contact ? 1 : 0);
  h5::write_attribute<double>(root, "dt", 1e-5);
  h5::write_attribute<std::uint64_t>(root, "particle_count", n);
  h5::write_attribute<std::uint64_t>(root, "wall_count", w);
  std::vector<std::uint64_t> steps(frames);
  std::vector<double> times(frames);
  for (hsize_t k = 0; k < frames; ++k)
    steps[k] = 100 * k, times[k] = 1e-3 * static_cast<double>(k);
  h5::write_fixed(root, "step", H5T_NATIVE_UINT64, {frames}, steps.data());
  h5::write_fixed(root, "time", H5T_NATIVE_DOUBLE, {frames}, times.data());
  {
    const h5::Handle particles = h5::create_group(root, "particles");
    std::vector<std::uint32_t> tags(n);
    std::iota(tags.begin(), tags.end(), 1u);
    h5::write_fixed(particles.get(), "tag", H5T_NATIVE_UINT32, {n}, tags.data());
    h5::write_fixed(particles.get(), "radius", H5T_NATIVE_DOUBLE, {n}, h.radius.data());
  }
  {
    const h5::Handle walls = h5::create_group(root, "walls");
    std::vector<std::string> names;
    std::vector<Vec3> normals, points, forces;
    for (const HandWall& wall : h.walls)
      names.push_back(wall.name), normals.push_back(wall.normal);
    for (hsize_t k = 0; k < frames; ++k)
      for (const HandWall& wall : h.walls)
        points.push_back(wall.point[k]), forces.push_back(wall.force[k]);
    h5::write_strings(walls.get(), "name", names);
    h5::write_fixed(walls.get(), "normal", H5T_NATIVE_DOUBLE, {w, 3}, flat(normals).data());
    h5::write_fixed(walls.get(), "point", H5T_NATIVE_DOUBLE, {frames, w, 3}, flat(points).data());
    h5::write_fixed(walls.get(), "force", H5T_NATIVE_DOUBLE, {frames, w, 3}, flat(forces).data());
  }
  const h5::Handle contacts = h5::create_group(root, "contacts");
  std::vector<std::uint64_t> start, count;
  std::vector<std::uint32_t> pair, pair_row;
  std::vector<Vec3> normal, tangential, point;
  std::vector<double> overlap, effective;
  for (const auto& frame : h.frames) {
    start.push_back(overlap.size()), count.push_back(frame.size());
    for (const HandContact& c : frame) {
      pair.insert(pair.end(), {c.a + 1, c.b + 1}), pair_row.insert(pair_row.end(), {c.a, c.b});
      normal.push_back(c.normal_force), tangential.push_back({}), point.push_back({});
      overlap.push_back(c.overlap), effective.push_back(c.effective_overlap);
    }
  }
  const hid_t g = contacts.get();
  const hsize_t rows = overlap.size();
  h5::write_fixed(g, "frame_start", H5T_NATIVE_UINT64, {frames}, start.data());
  h5::write_fixed(g, "frame_count", H5T_NATIVE_UINT64, {frames}, count.data());
  h5::write_fixed(g, "pair", H5T_NATIVE_UINT32, {rows, 2}, pair.data());
  h5::write_fixed(g, "pair_row", H5T_NATIVE_UINT32, {rows, 2}, pair_row.data());
  h5::write_fixed(g, "point", H5T_NATIVE_DOUBLE, {rows, 3}, flat(point).data());
  h5::write_fixed(g, "normal_force", H5T_NATIVE_DOUBLE, {rows, 3}, flat(normal).data());
  h5::write_fixed(g, "tangential_force", H5T_NATIVE_DOUBLE, {rows, 3}, flat(tangential).data());
  h5::write_fixed(g, "overlap", H5T_NATIVE_DOUBLE, {rows}, overlap.data());
  if (h.multi_contact)
    h5::write_fixed(g, "effective_overlap", H5T_NATIVE_DOUBLE, {rows}, effective.data());

  const h5::Handle on_walls = h5::create_group(root, "wall_contacts");
  std::vector<std::uint64_t> wall_start, wall_count;
  std::vector<std::uint32_t> grain_tags;
  for (hsize_t k = 0; k < frames; ++k) {
    wall_start.push_back(grain_tags.size());
    if (k < h.wall_contacts.size())
      for (std::uint32_t row : h.wall_contacts[k])
        grain_tags.push_back(row + 1);
    wall_count.push_back(grain_tags.size() - wall_start.back());
  }
  h5::write_fixed(on_walls.get(), "frame_start", H5T_NATIVE_UINT64, {frames}, wall_start.data());
  h5::write_fixed(on_walls.get(), "frame_count", H5T_NATIVE_UINT64, {frames}, wall_count.data());
  h5::write_fixed(on_walls.get(), "grain", H5T_NATIVE_UINT32, {grain_tags.size()},
                  grain_tags.data());
}

} // namespace mcdem::io::testing
