#pragma once
// LAMMPS fix `mcdem/wall`: a rigid plane of the engine's (kernel/walls.hpp), fixed, at constant
// velocity or on a piecewise-linear program, whose contacts run the pair style's own model with
// the wall's material an atom type of pair_style mcdem. Each atom keeps its tangential spring
// with this wall as a per-atom array that migrates with it. The global vector is the force the
// grains exert on the wall and the wall's point.
#include "kernel/walls.hpp"

#include "fix.h"

namespace mcdem::lammps {

class PairMcdem;

class FixMcdemWall : public LAMMPS_NS::Fix {
public:
  FixMcdemWall(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);
  ~FixMcdemWall() override;

  int setmask() override;
  void init() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;
  double compute_vector(int n) override;

  // For pair_style mcdem's multiple-contact sums: the wall at the current time, its material, and
  // per atom the last evaluation's δ_eff and elastic force of its contact with the wall (0
  // without one) and this step's δ_eff there, which the pair computes before the wall's forces.
  void place();
  const Wall& wall() const { return wall_; }
  double effective_overlap(int i) const { return state_[i][effective_column]; }
  double elastic_force(int i) const { return state_[i][elastic_column]; }
  int material_type() const { return material_type_; }
  void set_effective_overlap(int i, double overlap) { state_[i][step_column] = overlap; }

  double memory_usage() override;
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;

private:
  void add_wall_forces(double dt);

  Wall wall_;
  int material_type_ = 0;
  PairMcdem* pair_ = nullptr;
  enum Column {
    spring_x,
    spring_y,
    spring_z,
    effective_column,
    elastic_column,
    step_column,
    columns
  };
  double** state_ = nullptr; // per atom, with this wall
  Vec3 local_load_;          // on the wall from this rank's atoms, last evaluation
  Vec3 load_;
  bool load_summed_ = false;
};

} // namespace mcdem::lammps
