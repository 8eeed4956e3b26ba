#pragma once
// LAMMPS pair style `mcdem`: grain–grain forces from the engine's own contact models
// (kernel/model/contact_model.hpp), with the pair constants the engine derives from per-type
// materials and per-pair interactions (kernel/materials.hpp). The tangential spring of a pair is
// its neighbour history (fix NEIGH_HISTORY), so it migrates with the atoms across ranks; with the
// multiple-contact model (pair_mcdem_induced.cpp) each grain keeps its pairs' states in fix
// MCDEM_CONTACTS instead.
#include "kernel/contact_evaluation.hpp"
#include "kernel/materials.hpp"
#include "kernel/model/model_choice.hpp"
#include "kernel/multi_contact.hpp"

#include "pair.h"

#include <optional>
#include <vector>

namespace LAMMPS_NS {
class FixNeighHistory;
} // namespace LAMMPS_NS

namespace mcdem::lammps {

class FixMcdemContacts;
class FixMcdemWall;
struct PairState;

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
  // The multiple-contact model (`overlap induced`): the walls' contacts take part in the sums,
  // which this style computes for them, and their candidates are those within the gap.
  bool induced() const { return choice_.induced_overlap(); }
  double gap() const { return multi_.gap; }

  int pack_forward_comm(int n, int* list, double* buf, int pbc_flag, int* pbc) override;
  void unpack_forward_comm(int n, int first, double* buf) override;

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
  template <class Model> void compute_induced(double dt);
  using ComputeStep = void (PairMcdem::*)(double);
  ComputeStep induced_step() const;
  void set_up_induced();

  // A candidate contact of an owned grain in this step's multiple-contact evaluation.
  struct Candidate {
    int partner;      // the atom, or −1 − k for the k-th wall
    Vec3 normal;      // from the lower tag towards the higher (a wall: from the grain)
    Vec3 outward;     // from the grain towards the contact
    double overlap;   // δ_L
    double sum = 0.0; // this grain's induced overlap at the contact
    double previous_effective, previous_force;
    Vec3 spring;
  };
  void gather_candidates(int i, std::vector<Candidate>& out) const;
  // A candidate that pushed, as the sums read it.
  struct Source {
    Vec3 point, inward;
    double force, floor;
    const Candidate* candidate;
  };
  void add_induced_sums(int i, Candidate* first, Candidate* last);
  void sum_and_share();
  double target_overlap(int i, const Candidate& c) const;
  template <class Model> double sweep_to_tolerance();

  ModelChoice choice_;
  bool settings_given_ = false;
  std::vector<TypeMaterial> materials_;   // by type, 1..ntypes
  std::vector<Interaction> interactions_; // by (i, j), i ≤ j, row-major over 1..ntypes
  MaterialTable table_;
  ContactLaw law_ = nullptr;
  void (PairMcdem::*compute_pairs_)(double) = nullptr;
  MultiContactSettings multi_;
  bool gap_given_ = false;
  int contacts_per_grain_ = 16;
  FixMcdemContacts* contacts_ = nullptr;
  std::vector<FixMcdemWall*> walls_;
  // Per atom, owned and ghost: the count, then (partner tag, induced sum) for each candidate of
  // the atom; the ghosts' rows come from their owners in a forward communication.
  double** sums_ = nullptr;
  int sums_rows_ = 0;
  std::vector<Candidate> candidates_;
  std::vector<Source> sources_;
  bool started_lagging_ = false;
  std::vector<int> candidate_offsets_;
  std::vector<PairState> states_;
  bool springs_advance_at_step0_ = false;
  std::vector<double> largest_radius_; // by type, over all ranks
  LAMMPS_NS::FixNeighHistory* fix_history_ = nullptr;
};

} // namespace mcdem::lammps
