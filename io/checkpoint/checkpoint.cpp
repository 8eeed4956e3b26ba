#include "io/checkpoint/checkpoint.hpp"

#include "io/checkpoint/checkpoint_checks.hpp"
#include "io/files/hdf5_file.hpp"
#include "io/files/input_error.hpp"
#include "io/files/input_file.hpp"
#include "kernel/contact_blocks.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <system_error>
#include <type_traits>

namespace mcdem::io {

namespace {

using hdf5::Handle;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as n × 3 doubles");

template <class T> void put(hid_t group, const std::string& name, const AlignedVector<T>& values) {
  hdf5::write_fixed(group, name, hdf5::native_type<T>(), {values.size()}, values.data());
}

void put(hid_t group, const std::string& name, const AlignedVector<Vec3>& values) {
  hdf5::write_fixed(group, name, H5T_NATIVE_DOUBLE, {values.size(), 3}, values.data());
}

void put(hid_t group, const std::string& name, const std::vector<Vec3>& values) {
  hdf5::write_fixed(group, name, H5T_NATIVE_DOUBLE, {values.size(), 3}, values.data());
}

// Every array of the state with its name in the file, visited the same way for writing and
// reading so the two cannot drift apart.
template <class State, class Visit> void for_each_array(State& s, Visit&& visit) {
  auto& p = s.particles;
  visit("particles", "x", p.x), visit("particles", "y", p.y), visit("particles", "z", p.z);
  visit("particles", "vx", p.vx), visit("particles", "vy", p.vy), visit("particles", "vz", p.vz);
  visit("particles", "wx", p.wx), visit("particles", "wy", p.wy), visit("particles", "wz", p.wz);
  visit("particles", "fx", p.fx), visit("particles", "fy", p.fy), visit("particles", "fz", p.fz);
  visit("particles", "tx", p.tx), visit("particles", "ty", p.ty), visit("particles", "tz", p.tz);
  visit("particles", "radius", p.radius), visit("particles", "inv_mass", p.inv_mass);
  visit("particles", "inv_inertia", p.inv_inertia), visit("particles", "material", p.material);
  visit("particles", "tag", p.tag);
  visit("particles", "image_a", p.image_a), visit("particles", "image_b", p.image_b);
  visit("particles", "image_c", p.image_c);
  visit("rebuild", "x", s.x_at_rebuild), visit("rebuild", "y", s.y_at_rebuild);
  visit("rebuild", "z", s.z_at_rebuild);
  visit("rebuild", "wall_points", s.wall_points_at_rebuild);
  auto& l = s.neighbor_list;
  visit("neighbor_list", "offsets", l.offsets), visit("neighbor_list", "partners", l.partners);
  visit("neighbor_list", "wall_offsets", l.wall_offsets), visit("neighbor_list", "walls", l.walls);
  auto& c = s.contacts;
  visit("contacts", "grain_springs", c.grain_springs);
  visit("contacts", "wall_springs", c.wall_springs);
  visit("contacts", "wall_forces", c.wall_forces);
  visit("contacts", "grain_contacts", c.grain_contacts);
  visit("contacts", "wall_contacts", c.wall_contacts);
  auto& m = c.multi;
  visit("multi_contact", "mirror", m.mirror), visit("multi_contact", "normal", m.normal);
  visit("multi_contact", "overlap", m.overlap);
  visit("multi_contact", "induced_sum", m.induced_sum);
  visit("multi_contact", "effective_overlap", m.effective_overlap);
  visit("multi_contact", "elastic_force", m.elastic_force);
  visit("multi_contact", "wall_overlap", m.wall_overlap);
  visit("multi_contact", "wall_induced_sum", m.wall_induced_sum);
  visit("multi_contact", "wall_effective_overlap", m.wall_effective_overlap);
  visit("multi_contact", "wall_elastic_force", m.wall_elastic_force);
}

// A normal law's values per contact, written only by a law that keeps them, so that the
// checkpoints of every other law read as they did before such laws existed.
template <class State, class Visit> void for_each_normal_state(State& s, Visit&& visit) {
  visit("contacts", "grain_normal_states", s.contacts.grain_normal_states);
  visit("contacts", "wall_normal_states", s.contacts.wall_normal_states);
}

constexpr const char* groups[] = {"particles", "rebuild",       "neighbor_list",
                                  "contacts",  "multi_contact", "walls"};

std::string wall_names(const std::vector<Wall>& walls) {
  std::string names;
  for (const Wall& w : walls)
    names += w.name + "\n";
  return names;
}

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& why) {
  throw InputError(fmt::format("{}: {}", file.string(), why));
}

// "64-bit floats", "32-bit unsigned integers", "strings", …
std::string type_name(hid_t type) {
  const std::size_t bits = 8 * H5Tget_size(type);
  switch (H5Tget_class(type)) {
  case H5T_FLOAT:
    return fmt::format("{}-bit floats", bits);
  case H5T_INTEGER:
    return fmt::format("{}-bit {} integers", bits,
                       H5Tget_sign(type) == H5T_SGN_2 ? "signed" : "unsigned");
  case H5T_STRING:
    return "strings";
  default:
    return "values of a compound or other type";
  }
}

// Reads the arrays of a checkpoint as untrusted input: each must be a dataset (not a link or a
// group) of the type and shape its array is written with, claim no more values than the file
// can hold (so a forged extent cannot exhaust memory), and hold finite numbers only. Lengths and
// indices are checked against each other and the scene afterwards (checkpoint_checks.hpp).
class ArrayReader {
public:
  ArrayReader(const std::filesystem::path& file, hid_t root)
      : file_(file), root_(root), file_bytes_(std::filesystem::file_size(file)) {}

  template <class T>
  void operator()(const char* group, const char* name, AlignedVector<T>& values) const {
    const std::vector<T> stored = read<T>(group, name, 1);
    values.assign(stored.begin(), stored.end());
  }
  void operator()(const char* group, const char* name, AlignedVector<Vec3>& values) const {
    vectors(group, name, values);
  }
  void operator()(const char* group, const char* name, std::vector<Vec3>& values) const {
    vectors(group, name, values);
  }

private:
  template <class Vector> void vectors(const char* group, const char* name, Vector& values) const {
    const std::vector<double> stored = read<double>(group, name, 3);
    values.resize(stored.size() / 3);
    for (std::size_t k = 0; k < values.size(); ++k)
      values[k] = {stored[3 * k], stored[3 * k + 1], stored[3 * k + 2]};
  }

  template <class T>
  std::vector<T> read(const char* group, const char* name, std::size_t columns) const {
    const std::string dataset = fmt::format("{}/{}", group, name);
    const auto refuse_dataset = [&](const std::string& why) {
      refuse(file_, fmt::format("{}: {}", dataset, why));
    };
    // Each array is written as a dataset of T's type. A link (which HDF5 follows, to another
    // dataset or another file), a group or another type (which HDF5 converts, rounding or
    // clipping) is an edit the state cannot be trusted through.
    if (!hdf5::exists(root_, dataset)) refuse_dataset("is missing");
    H5L_info_t link;
    hdf5::check(H5Lget_info(root_, dataset.c_str(), &link, H5P_DEFAULT), "reading " + dataset);
    if (link.type != H5L_TYPE_HARD) refuse_dataset("is a link; it must be a dataset");
    const hdf5::Handle object(H5Oopen(root_, dataset.c_str(), H5P_DEFAULT), "opening " + dataset);
    if (H5Iget_type(object.get()) != H5I_DATASET)
      refuse_dataset("is a group; it must be a dataset");
    const hdf5::Handle stored_type(H5Dget_type(object.get()), "the type of " + dataset);
    if (const std::string stored = type_name(stored_type.get()),
        wanted = type_name(hdf5::native_type<T>());
        stored != wanted)
      refuse_dataset(fmt::format("holds {} where a checkpoint holds {}", stored, wanted));
    const std::vector<hsize_t> extent = hdf5::dims(object.get());
    const bool shaped =
        columns == 1 ? extent.size() == 1 : extent.size() == 2 && extent[1] == columns;
    if (!shaped)
      refuse_dataset(columns == 1 ? "must be a one-dimensional array"
                                  : fmt::format("must be an array of n × {} values", columns));
    double count = 1.0;
    for (hsize_t d : extent)
      count *= static_cast<double>(d);
    if (count * static_cast<double>(sizeof(T)) > static_cast<double>(file_bytes_))
      refuse_dataset(fmt::format("claims {:.0f} values, more than the file's {} bytes can hold",
                                 count, file_bytes_));
    std::vector<T> values = hdf5::read_all<T>(root_, dataset);
    if constexpr (std::is_floating_point_v<T>)
      for (std::size_t k = 0; k < values.size(); ++k)
        if (!std::isfinite(values[k]))
          refuse_dataset(fmt::format("entry {} is {}; every value must be a finite number",
                                     k / columns, values[k]));
    return values;
  }

  const std::filesystem::path& file_;
  hid_t root_;
  std::uintmax_t file_bytes_;
};

void sync_file(const std::filesystem::path& file) {
  const int descriptor = ::open(file.c_str(), O_RDONLY);
  if (descriptor < 0) throw hdf5::Hdf5Error("cannot open " + file.string() + " to sync it");
  const int status = ::fsync(descriptor);
  const int reason = errno;
  ::close(descriptor);
  if (status != 0) throw hdf5::Hdf5Error("cannot sync " + file.string(), reason);
}

} // namespace

void write_checkpoint(const std::filesystem::path& file, const Simulation& simulation,
                      const SceneFingerprint& scene, const RunIdentity& run) {
  const std::filesystem::path temporary = file.string() + ".tmp";
  try {
    const SimulationState state = simulation.state();
    Handle out = hdf5::create_file(temporary);
    const hid_t root = out.get();
    hdf5::write_string_attribute(root, "format", "mcdem checkpoint");
    hdf5::write_attribute<std::uint32_t>(root, "version", checkpoint_format_version);
    hdf5::write_attribute<double>(root, "time", state.time);
    hdf5::write_attribute<std::uint64_t>(root, "step", state.step);
    hdf5::write_attribute<std::uint64_t>(root, "rebuilds", state.rebuilds);
    hdf5::write_attribute<double>(root, "multi_contact_gap", state.multi_contact_gap);
    hdf5::write_attribute<std::uint32_t>(root, "rebuild_pending", state.rebuild_pending);
    for (std::size_t k = 0; k < state.cell_strain.size(); ++k) {
      hdf5::write_attribute<double>(root, fmt::format("cell.strain.{}", k), state.cell_strain[k]);
      hdf5::write_attribute<double>(root, fmt::format("cell.rate.{}", k), state.cell_rate[k]);
      hdf5::write_attribute<double>(root, fmt::format("cell.strain_at_rebuild.{}", k),
                                    state.cell_strain_at_rebuild[k]);
      hdf5::write_attribute<double>(root, fmt::format("stage.strain.{}", k), state.stage_strain[k]);
    }
    hdf5::write_attribute<std::uint32_t>(root, "stage", state.stage);
    hdf5::write_attribute<double>(root, "stage.start", state.stage_start);
    for (std::size_t w = 0; w < state.servo_since.size(); ++w)
      hdf5::write_attribute<double>(root, fmt::format("walls.servo_since.{}", w),
                                    state.servo_since[w]);
    hdf5::write_attribute<double>(root, "dt", simulation.dt());
    hdf5::write_attribute<std::uint64_t>(root, "contact_block_grains",
                                         ContactBlocks(simulation.particles().size()).grains());
    hdf5::write_string_attribute(root, "effects", simulation.model().describe());
    hdf5::write_string_attribute(root, "wall_names", wall_names(simulation.walls()));
    for (const FingerprintEntry& entry : scene)
      hdf5::write_attribute<std::uint64_t>(root, "scene." + entry.field, entry.hash);
    write_checkpoint_run(root, run);
    const ContactReport& r = state.report;
    hdf5::write_attribute<std::uint64_t>(root, "report.coincident_centres", r.coincident_centres);
    hdf5::write_attribute<std::int32_t>(root, "report.multi.sweeps", r.multi.sweeps);
    hdf5::write_attribute<double>(root, "report.multi.residual", r.multi.residual);
    hdf5::write_attribute<double>(root, "report.multi.largest_induced", r.multi.largest_induced);
    hdf5::write_attribute<std::uint64_t>(root, "report.multi.distance_floors",
                                         r.multi.distance_floors);
    hdf5::write_attribute<std::uint64_t>(root, "report.multi.denominator_floors",
                                         r.multi.denominator_floors);
    hdf5::write_attribute<std::uint64_t>(root, "report.multi.coincident_centres",
                                         r.multi.coincident_centres);
    for (std::size_t k = 0; k < r.virial.sum.size(); ++k)
      hdf5::write_attribute<double>(root, fmt::format("report.virial.{}", k), r.virial.sum[k]);
    for (const char* group : groups)
      hdf5::create_group(root, group);
    const auto write = [&](const char* group, const char* name, const auto& values) {
      put(hdf5::open_group(root, group).get(), name, values);
    };
    for_each_array(state, write);
    if (simulation.selected_model().history.normal_states) for_each_normal_state(state, write);
    std::vector<Vec3> points, velocities, forces, torques;
    for (const WallState& w : state.walls)
      points.push_back(w.point), velocities.push_back(w.velocity), forces.push_back(w.force),
          torques.push_back(w.torque);
    {
      const Handle walls = hdf5::open_group(root, "walls");
      put(walls.get(), "point", points), put(walls.get(), "velocity", velocities);
      put(walls.get(), "force", forces), put(walls.get(), "torque", torques);
    }
    // HDF5 caches what it writes: a full disk shows only when the cache goes out.
    hdf5::check(H5Fflush(root, H5F_SCOPE_GLOBAL), "flushing " + temporary.string());
    out.close_file("closing " + temporary.string());
    // A full disk on a network file system may show only here.
    sync_file(temporary);
    std::error_code error;
    std::filesystem::rename(temporary, file, error);
    if (error)
      throw hdf5::Hdf5Error("cannot rename " + temporary.string() + ": " + error.message(),
                            error.value());
  } catch (...) {
    // A write that fails halfway (memory, disk) leaves no torn file beside the last checkpoint.
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

SimulationState read_checkpoint(const std::filesystem::path& file, const SimulationSetup& setup) {
  require_regular_file(file, "checkpoint");
  try {
    const Handle in = hdf5::open_file(file, false);
    const hid_t root = in.get();
    if (hdf5::read_string_attribute(root, "format") != "mcdem checkpoint")
      refuse(file, "not an mcdem checkpoint");
    if (const auto version = hdf5::read_attribute<std::uint32_t>(root, "version");
        version != checkpoint_format_version)
      refuse(file, fmt::format("a checkpoint of format version {}; this mcdem reads version {}",
                               version, checkpoint_format_version));
    if (const auto dt = hdf5::read_attribute<double>(root, "dt"); dt != setup.dt)
      refuse(file, fmt::format("time.dt: written with a time step of {} s, the scene's is {} s", dt,
                               setup.dt));
    if (hdf5::read_string_attribute(root, "effects") != setup.model.describe())
      refuse(file,
             fmt::format("model: written with effects '{}', the scene has '{}'",
                         hdf5::read_string_attribute(root, "effects"), setup.model.describe()));
    if (hdf5::read_string_attribute(root, "wall_names") != wall_names(setup.walls))
      refuse(file, "walls: written for other walls than the scene's (names or order differ)");
    SimulationState state;
    state.time = hdf5::read_attribute<double>(root, "time");
    state.step = hdf5::read_attribute<std::uint64_t>(root, "step");
    state.rebuilds = hdf5::read_attribute<std::uint64_t>(root, "rebuilds");
    state.multi_contact_gap = hdf5::read_attribute<double>(root, "multi_contact_gap");
    state.rebuild_pending = hdf5::read_attribute<std::uint32_t>(root, "rebuild_pending") != 0;
    for (std::size_t k = 0; k < state.cell_strain.size(); ++k) {
      state.cell_strain[k] = hdf5::read_attribute<double>(root, fmt::format("cell.strain.{}", k));
      state.cell_rate[k] = hdf5::read_attribute<double>(root, fmt::format("cell.rate.{}", k));
      state.cell_strain_at_rebuild[k] =
          hdf5::read_attribute<double>(root, fmt::format("cell.strain_at_rebuild.{}", k));
      state.stage_strain[k] = hdf5::read_attribute<double>(root, fmt::format("stage.strain.{}", k));
    }
    for (const CellStrain* values :
         {&state.cell_strain, &state.cell_rate, &state.cell_strain_at_rebuild, &state.stage_strain})
      for (double v : *values)
        if (!std::isfinite(v)) refuse(file, "cell: a strain or strain rate is not a finite number");
    state.stage = hdf5::read_attribute<std::uint32_t>(root, "stage");
    state.stage_start = hdf5::read_attribute<double>(root, "stage.start");
    if (!(state.stage_start >= 0.0 && state.stage_start <= state.time))
      refuse(file, fmt::format("stage.start: {} is not within the checkpoint's time {}",
                               state.stage_start, state.time));
    for (std::size_t w = 0; w < setup.walls.size(); ++w)
      state.servo_since.push_back(
          hdf5::read_attribute<double>(root, fmt::format("walls.servo_since.{}", w)));
    ContactReport& r = state.report;
    r.coincident_centres = hdf5::read_attribute<std::uint64_t>(root, "report.coincident_centres");
    r.multi.sweeps = hdf5::read_attribute<std::int32_t>(root, "report.multi.sweeps");
    r.multi.residual = hdf5::read_attribute<double>(root, "report.multi.residual");
    r.multi.largest_induced = hdf5::read_attribute<double>(root, "report.multi.largest_induced");
    r.multi.distance_floors =
        hdf5::read_attribute<std::uint64_t>(root, "report.multi.distance_floors");
    r.multi.denominator_floors =
        hdf5::read_attribute<std::uint64_t>(root, "report.multi.denominator_floors");
    r.multi.coincident_centres =
        hdf5::read_attribute<std::uint64_t>(root, "report.multi.coincident_centres");
    for (std::size_t k = 0; k < r.virial.sum.size(); ++k)
      r.virial.sum[k] = hdf5::read_attribute<double>(root, fmt::format("report.virial.{}", k));
    const ArrayReader read(file, root);
    for_each_array(state, read);
    if (normal_law(setup.model.normal).keeps_state) for_each_normal_state(state, read);
    // The springs are laid out by contact blocks, whose size follows from the grain count by a
    // rule of this build's: a checkpoint cut otherwise would be read into the wrong slots.
    if (const auto written = hdf5::read_attribute<std::uint64_t>(root, "contact_block_grains"),
        here = static_cast<std::uint64_t>(ContactBlocks(state.particles.size()).grains());
        written != here)
      refuse(file, fmt::format("contact_block_grains: the springs were laid out for blocks of {} "
                               "grains, this mcdem cuts {} grains into blocks of {}",
                               written, state.particles.size(), here));
    std::vector<Vec3> points, velocities, forces, torques;
    read("walls", "point", points), read("walls", "velocity", velocities);
    read("walls", "force", forces), read("walls", "torque", torques);
    for (const auto* wall_array : {&velocities, &forces, &torques})
      if (wall_array->size() != points.size())
        refuse(file, fmt::format("walls: the arrays of the walls' state have {} and {} rows",
                                 points.size(), wall_array->size()));
    for (std::size_t w = 0; w < points.size(); ++w)
      state.walls.push_back({points[w], velocities[w], forces[w], torques[w]});
    check_checkpoint_state(file, state, setup);
    // After the state's own checks, which name a grain or a wall where they differ from the
    // scene, so that a setting derived from them (the default skin from the radii) is not
    // blamed first.
    for (const FingerprintEntry& entry : scene_fingerprint(setup))
      if (hdf5::read_attribute<std::uint64_t>(root, "scene." + entry.field) != entry.hash)
        refuse(file, fmt::format("{}: differs from the scene the checkpoint was written for; a "
                                 "restart may change only the duration, the output settings, "
                                 "gravity and the [[interactions]] coefficients",
                                 entry.field));
    return state;
  } catch (const hdf5::Hdf5Error& error) {
    refuse(file, fmt::format("cannot be read as a checkpoint ({})", error.what()));
  } catch (const std::filesystem::filesystem_error& error) {
    refuse(file, fmt::format("cannot be read ({})", error.code().message()));
  }
}

} // namespace mcdem::io
