// The same styles as a LAMMPS plugin (`plugin load mcdem_plugin.so`), for a LAMMPS built with
// the PLUGIN package; Debian's is not, and runs them through lmp_mcdem instead.
#include "lammps/fix_mcdem_contacts.h"
#include "lammps/fix_mcdem_wall.h"
#include "lammps/pair_mcdem.h"

#include "lammpsplugin.h"
#include "version.h"

namespace {

void* create_pair(void* lmp) {
  return new mcdem::lammps::PairMcdem(static_cast<LAMMPS_NS::LAMMPS*>(lmp));
}

void* create_wall(void* lmp, int narg, char** arg) {
  return new mcdem::lammps::FixMcdemWall(static_cast<LAMMPS_NS::LAMMPS*>(lmp), narg, arg);
}

void* create_contacts(void* lmp, int narg, char** arg) {
  return new mcdem::lammps::FixMcdemContacts(static_cast<LAMMPS_NS::LAMMPS*>(lmp), narg, arg);
}

} // namespace

extern "C" void lammpsplugin_init(void* lmp, void* handle, void* register_function) {
  const auto enter = reinterpret_cast<lammpsplugin_regfunc>(register_function);
  lammpsplugin_t plugin{};
  plugin.version = LAMMPS_VERSION;
  plugin.author = "mcdem";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "mcdem";
  plugin.info = "mcdem's contact models as a granular pair style";
  plugin.creator.v1 = &create_pair;
  enter(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "mcdem/wall";
  plugin.info = "a plane wall whose contacts run pair mcdem's model";
  plugin.creator.v2 = &create_wall;
  enter(&plugin, lmp);

  plugin.name = "MCDEM_CONTACTS";
  plugin.info = "pair mcdem's per-pair state of the multiple-contact model";
  plugin.creator.v2 = &create_contacts;
  enter(&plugin, lmp);
}
