#pragma once
// The per-pair state of the multiple-contact model, kept by each atom for its own contacts and
// migrating with it (fix MCDEM_CONTACTS, made by pair_style mcdem with `overlap induced`). Both
// grains of a pair keep a copy, evaluated in the same canonical order, so that no state crosses
// ranks but with the atom: what the lagged sums read of the last step (δ_eff and the elastic
// force) and the tangential spring, in the frame of the pair's lower tag.
#include "kernel/vec3.hpp"

#include "fix.h"
#include "lmptype.h"

namespace mcdem::lammps {

struct PairState {
  LAMMPS_NS::tagint partner = 0;
  Vec3 spring;
  double effective_overlap = 0.0;
  double elastic_force = 0.0;
};

class FixMcdemContacts : public LAMMPS_NS::Fix {
public:
  static constexpr int doubles_per_state = 6;

  FixMcdemContacts(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);
  ~FixMcdemContacts() override;

  int setmask() override { return 0; }
  double memory_usage() override;
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;

  int capacity() const { return capacity_; }
  int count(int i) const { return static_cast<int>(store_[i][0]); }
  // The state with `partner`, or one of zeros (a pair that was no candidate last step).
  PairState find(int i, LAMMPS_NS::tagint partner) const;
  // Replaces atom i's states; false when they are more than the capacity.
  bool replace(int i, const PairState* states, int n);

private:
  int capacity_ = 0;         // states an atom can keep
  double** store_ = nullptr; // per atom: the count, then the states
};

} // namespace mcdem::lammps
