#include "lammps/mcdem_styles.h"

#include "lammps/fix_mcdem_contacts.h"
#include "lammps/fix_mcdem_wall.h"
#include "lammps/pair_mcdem.h"

#include "force.h"
#include "modify.h"

namespace mcdem::lammps {

void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  (*lmp->force->pair_map)["mcdem"] = [](LAMMPS_NS::LAMMPS* l) -> LAMMPS_NS::Pair* {
    return new PairMcdem(l);
  };
  (*lmp->modify->fix_map)["mcdem/wall"] = [](LAMMPS_NS::LAMMPS* l, int narg,
                                             char** arg) -> LAMMPS_NS::Fix* {
    return new FixMcdemWall(l, narg, arg);
  };
  // The multiple-contact model's per-pair state, which the pair style adds itself.
  (*lmp->modify->fix_map)["MCDEM_CONTACTS"] = [](LAMMPS_NS::LAMMPS* l, int narg,
                                                 char** arg) -> LAMMPS_NS::Fix* {
    return new FixMcdemContacts(l, narg, arg);
  };
}

} // namespace mcdem::lammps
