#include "lammps/fix_mcdem_wall.h"

#include "lammps/pair_mcdem.h"

#include "kernel/contact_lever.hpp"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <mpi.h>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

namespace mcdem::lammps {

namespace {

[[noreturn]] void refuse(Error* error, const std::string& why) {
  error->all(FLERR, "fix mcdem/wall: " + why);
}

} // namespace

// fix ID GROUP mcdem/wall type T point X Y Z normal NX NY NZ
//     [velocity VX VY VZ | program T0 X0 Y0 Z0 T1 X1 Y1 Z1 ...]
// `type` is the wall's material (pair_coeff T T youngs_modulus ... of pair_style mcdem); the
// normal points into the grains; a program's knots are the wall's points at those times, as in
// a scene's [walls.motion], and it holds the last one after the last knot.
FixMcdemWall::FixMcdemWall(LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 0;
  dynamic_group_allow = 1;
  maxexchange = columns;

  bool has_point = false, has_normal = false;
  std::vector<double> times;
  std::vector<Vec3> points;
  const auto number = [&](int k) {
    if (k >= narg) refuse(error, std::string("keyword ") + arg[k - 1] + " needs more values");
    return utils::numeric(FLERR, arg[k], false, lmp);
  };
  const auto vector_at = [&](int k) { return Vec3{number(k), number(k + 1), number(k + 2)}; };
  for (int k = 3; k < narg;) {
    const std::string key = arg[k];
    if (key == "type") {
      if (k + 1 >= narg) refuse(error, "type needs a value");
      material_type_ = utils::inumeric(FLERR, arg[k + 1], false, lmp);
      k += 2;
    } else if (key == "point") {
      wall_.initial_point = vector_at(k + 1);
      has_point = true;
      k += 4;
    } else if (key == "normal") {
      wall_.normal = vector_at(k + 1);
      has_normal = true;
      k += 4;
    } else if (key == "velocity") {
      wall_.motion = WallMotion::constant_velocity(vector_at(k + 1));
      k += 4;
    } else if (key == "program") {
      for (k += 1; k + 3 < narg && utils::is_double(arg[k]); k += 4) {
        times.push_back(number(k));
        points.push_back(vector_at(k + 1));
      }
      if (times.size() < 2) refuse(error, "program needs at least two knots T X Y Z");
    } else {
      refuse(error, "unknown keyword '" + key +
                        "': expected type, point, normal, velocity or "
                        "program");
    }
  }
  if (material_type_ < 1 || material_type_ > atom->ntypes)
    refuse(error, "give the wall's material as an atom type: type T, 1 <= T <= " +
                      std::to_string(atom->ntypes));
  if (!has_normal) refuse(error, "give the wall's normal, into the grains: normal NX NY NZ");
  const double length = norm(wall_.normal);
  if (!(length > 0.0)) refuse(error, "the normal must not be zero");
  wall_.normal = (1.0 / length) * wall_.normal;
  if (!times.empty()) {
    if (!has_point) wall_.initial_point = points.front();
    std::vector<Vec3> displacements;
    for (const Vec3& p : points)
      displacements.push_back(p - wall_.initial_point);
    try {
      wall_.motion = WallMotion::program(std::move(times), std::move(displacements));
    } catch (const std::invalid_argument& e) {
      refuse(error, e.what());
    }
  } else if (!has_point) {
    refuse(error, "give a point of the wall: point X Y Z");
  }
  wall_.name = id;
  wall_.move_to(0.0);

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; ++i)
    set_arrays(i);
}

FixMcdemWall::~FixMcdemWall() {
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(state_);
}

int FixMcdemWall::setmask() {
  return FixConst::POST_FORCE;
}

void FixMcdemWall::init() {
  pair_ = dynamic_cast<PairMcdem*>(force->pair_match("mcdem", 1));
  if (!pair_) refuse(error, "needs pair_style mcdem, whose materials and model it uses");
}

void FixMcdemWall::setup(int) {
  add_wall_forces(pair_->spring_time_step());
}

void FixMcdemWall::post_force(int) {
  add_wall_forces(pair_->spring_time_step());
}

void FixMcdemWall::place() {
  wall_.move_to(update->atime +
                static_cast<double>(update->ntimestep - update->atimestep) * update->dt);
}

void FixMcdemWall::add_wall_forces(double dt) {
  place();
  const bool induced = pair_->induced();
  const double gap = pair_->gap();
  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  double** f = atom->f;
  double** torque = atom->torque;
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  const int* type = atom->type;
  const int* mask = atom->mask;
  const ContactLaw law = pair_->law();
  const BodyMotion wall_motion{wall_.velocity, Vec3{}};
  const Vec3 normal = -1.0 * wall_.normal; // from the grain towards the wall
  Vec3 load;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    double* state = state_[i];
    const double overlap = radius[i] - wall_.signed_distance({x[i][0], x[i][1], x[i][2]});
    // The multiple-contact model's δ_eff, which the pair set for a candidate within the gap; the
    // geometric overlap otherwise.
    const double effective = induced && overlap > -gap ? state[step_column] : overlap;
    state[effective_column] = effective;
    state[elastic_column] = 0.0;
    if (!(effective > 0.0)) {
      state[spring_x] = state[spring_y] = state[spring_z] = 0.0;
      continue;
    }
    const ContactGeometry g{normal, effective, contact_lever(radius[i], overlap), 0.0};
    const BodyMotion motion{{v[i][0], v[i][1], v[i][2]}, {omega[i][0], omega[i][1], omega[i][2]}};
    Vec3 spring{state[spring_x], state[spring_y], state[spring_z]};
    const ContactForce cf = law(g, motion, wall_motion, radius[i], rmass[i],
                                pair_->constants(type[i], material_type_), spring, dt);
    state[spring_x] = spring.x, state[spring_y] = spring.y, state[spring_z] = spring.z;
    state[elastic_column] = cf.elastic_normal_force;
    const Vec3 t = cross(g.lever_a * g.normal, cf.tangential_on_a) + cf.rolling_torque_on_a;
    f[i][0] += cf.force_on_a.x, f[i][1] += cf.force_on_a.y, f[i][2] += cf.force_on_a.z;
    torque[i][0] += t.x, torque[i][1] += t.y, torque[i][2] += t.z;
    load -= cf.force_on_a;
  }
  local_load_ = load;
  load_summed_ = false;
}

double FixMcdemWall::compute_vector(int n) {
  if (n >= 3) {
    const Vec3& p = wall_.point;
    return n == 3 ? p.x : n == 4 ? p.y : p.z;
  }
  if (!load_summed_) {
    double local[3] = {local_load_.x, local_load_.y, local_load_.z}, total[3];
    MPI_Allreduce(local, total, 3, MPI_DOUBLE, MPI_SUM, world);
    load_ = {total[0], total[1], total[2]};
    load_summed_ = true;
  }
  return n == 0 ? load_.x : n == 1 ? load_.y : load_.z;
}

double FixMcdemWall::memory_usage() {
  return static_cast<double>(columns * sizeof(double)) * atom->nmax;
}

void FixMcdemWall::grow_arrays(int nmax) {
  memory->grow(state_, nmax, columns, "mcdem/wall:state");
}

void FixMcdemWall::copy_arrays(int i, int j, int) {
  for (int k = 0; k < columns; ++k)
    state_[j][k] = state_[i][k];
}

void FixMcdemWall::set_arrays(int i) {
  for (int k = 0; k < columns; ++k)
    state_[i][k] = 0.0;
}

int FixMcdemWall::pack_exchange(int i, double* buf) {
  for (int k = 0; k < columns; ++k)
    buf[k] = state_[i][k];
  return columns;
}

int FixMcdemWall::unpack_exchange(int nlocal, double* buf) {
  for (int k = 0; k < columns; ++k)
    state_[nlocal][k] = buf[k];
  return columns;
}

} // namespace mcdem::lammps
