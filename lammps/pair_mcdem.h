#pragma once
// LAMMPS pair style `mcdem`: grain–grain forces from the engine's own contact models
// (kernel/model/contact_model.hpp), with the pair constants the engine derives from per-type
// materials and per-pair interactions (kernel/materials.hpp). The tangential spring of a pair is
// its neighbour history (fix NEIGH_HISTORY), so it migrates with the atoms across ranks.
#include "kernel/contact_evaluation.hpp"
#include "kernel/materials.hpp"
#include "kernel/model/model_choice.hpp"

#include "pair.h"

#include <optional>
#include <vector>

namespace LAMMPS_NS {
class FixDummy;
class FixNeighHistory;
} // namespace LAMMPS_NS

namespace mcdem::lammps {

// One contact through the chosen model, for the styles that evaluate contacts of their own (the
// walls of fix mcdem/wall): the arguments of ContactModel::evaluate.
using ContactLaw = ContactForce (*)(const ContactGeometry&, const BodyMotion&, const BodyMotion&,
                                    double effective_radius, double effective_mass,
                                    const PairConstants&, Vec3& spring, double dt);

class PairMcdem : public LAMMPS_NS::Pair {
public:
  explicit PairMcdem(LAMMPS_NS::LAMMPS* instance);
  ~PairMcdem() override;

  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int i, int j) override;

  // For fix mcdem/wall, valid after init_style(): LAMMPS types count from 1.
  const PairConstants& constants(int itype, int jtype) const {
    return table_.pair(itype - 1, jtype - 1);
  }
  ContactLaw law() const { return law_; }
  // The dt by which this evaluation advances the springs. At the set-up of a run LAMMPS'
  // granular styles compute forces without advancing them, so that a simulation continued over
  // several `run` commands advances them once a step: 0 then. mcdem's own step-0 evaluation
  // advances them, which `step0_springs advance` follows at step 0 (and only there).
  double spring_time_step() const;
  bool has_tangential() const { return choice_.has_tangential(); }

private:
  struct TypeMaterial {
    std::optional<double> youngs_modulus, poisson_ratio;
  };
  struct Interaction {
    std::optional<double> restitution, friction, rolling_friction;
  };

  void allocate();
  void choose_model();
  void build_table();
  void find_largest_radii();
  template <class Model> void compute_pairs(double dt);

  ModelChoice choice_;
  bool settings_given_ = false;
  std::vector<TypeMaterial> materials_;   // by type, 1..ntypes
  std::vector<Interaction> interactions_; // by (i, j), i ≤ j, row-major over 1..ntypes
  MaterialTable table_;
  ContactLaw law_ = nullptr;
  void (PairMcdem::*compute_pairs_)(double) = nullptr;
  bool springs_advance_at_step0_ = false;
  std::vector<double> largest_radius_; // by type, over all ranks
  LAMMPS_NS::FixDummy* fix_dummy_ = nullptr;
  LAMMPS_NS::FixNeighHistory* fix_history_ = nullptr;
};

} // namespace mcdem::lammps
