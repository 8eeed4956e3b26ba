#include "lammps/fix_mcdem_contacts.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "utils.h"

using namespace LAMMPS_NS;

namespace mcdem::lammps {

// fix MCDEM_CONTACTS all MCDEM_CONTACTS CAPACITY
FixMcdemContacts::FixMcdemContacts(LAMMPS* instance, int narg, char** arg)
    : Fix(instance, narg, arg) {
  if (narg != 4) error->all(FLERR, "fix MCDEM_CONTACTS takes the states an atom can keep");
  capacity_ = utils::inumeric(FLERR, arg[3], false, lmp);
  if (capacity_ < 1) error->all(FLERR, "fix MCDEM_CONTACTS: the capacity must be positive");
  maxexchange = 1 + doubles_per_state * capacity_;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; ++i)
    set_arrays(i);
}

FixMcdemContacts::~FixMcdemContacts() {
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(store_);
}

double FixMcdemContacts::memory_usage() {
  return static_cast<double>(sizeof(double)) * atom->nmax * (1 + doubles_per_state * capacity_);
}

void FixMcdemContacts::grow_arrays(int nmax) {
  memory->grow(store_, nmax, 1 + doubles_per_state * capacity_, "mcdem:contacts");
}

void FixMcdemContacts::copy_arrays(int i, int j, int) {
  const int n = 1 + doubles_per_state * count(i);
  for (int k = 0; k < n; ++k)
    store_[j][k] = store_[i][k];
}

void FixMcdemContacts::set_arrays(int i) {
  store_[i][0] = 0.0;
}

int FixMcdemContacts::pack_exchange(int i, double* buf) {
  const int n = 1 + doubles_per_state * count(i);
  for (int k = 0; k < n; ++k)
    buf[k] = store_[i][k];
  return n;
}

int FixMcdemContacts::unpack_exchange(int nlocal, double* buf) {
  const int n = 1 + doubles_per_state * static_cast<int>(buf[0]);
  for (int k = 0; k < n; ++k)
    store_[nlocal][k] = buf[k];
  return n;
}

PairState FixMcdemContacts::find(int i, tagint partner) const {
  const double* s = store_[i] + 1;
  for (int k = 0; k < count(i); ++k, s += doubles_per_state)
    if (static_cast<tagint>(s[0]) == partner) return {partner, {s[1], s[2], s[3]}, s[4], s[5]};
  return {partner, {}, 0.0, 0.0};
}

bool FixMcdemContacts::replace(int i, const PairState* states, int n) {
  if (n > capacity_) return false;
  store_[i][0] = n;
  double* s = store_[i] + 1;
  for (int k = 0; k < n; ++k, s += doubles_per_state) {
    const PairState& p = states[k];
    s[0] = static_cast<double>(p.partner);
    s[1] = p.spring.x, s[2] = p.spring.y, s[3] = p.spring.z;
    s[4] = p.effective_overlap, s[5] = p.elastic_force;
  }
  return true;
}

} // namespace mcdem::lammps
