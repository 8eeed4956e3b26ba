// Loads mcdem_plugin.so into a LAMMPS instance the way a LAMMPS with the PLUGIN package's
// `plugin load` does (dlopen, lammpsplugin_init, each style entered in its map), then reads the
// input as lmp does: a test of the plugin with Debian's LAMMPS, which has no loader of its own.
// Usage: mcdem_plugin_loader PLUGIN.so [lmp's arguments]
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"

#include <cstdio>
#include <cstring>
#include <dlfcn.h>
#include <mpi.h>

namespace {

// What the PLUGIN package's register function does for the two kinds of style the plugin has.
void enter_style(lammpsplugin_t* plugin, void* instance) {
  auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(instance);
  if (std::strcmp(plugin->style, "pair") == 0)
    (*lmp->force->pair_map)[plugin->name] =
        reinterpret_cast<LAMMPS_NS::Force::PairCreator>(plugin->creator.v1);
  else if (std::strcmp(plugin->style, "fix") == 0)
    (*lmp->modify->fix_map)[plugin->name] =
        reinterpret_cast<LAMMPS_NS::Modify::FixCreator>(plugin->creator.v2);
  else
    std::fprintf(stderr, "mcdem_plugin_loader: a %s style, which this loader does not take\n",
                 plugin->style);
}

} // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: mcdem_plugin_loader PLUGIN.so [lmp's arguments]\n");
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  void* library = dlopen(argv[1], RTLD_NOW | RTLD_GLOBAL);
  void* init = library ? dlsym(library, "lammpsplugin_init") : nullptr;
  if (!init) {
    std::fprintf(stderr, "mcdem_plugin_loader: %s\n", dlerror());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  // LAMMPS takes argv[0] as the program's name: the plugin's path stands in for it.
  auto* lmp = new LAMMPS_NS::LAMMPS(argc - 1, argv + 1, MPI_COMM_WORLD);
  reinterpret_cast<lammpsplugin_initfunc>(init)(lmp, library,
                                                reinterpret_cast<void*>(&enter_style));
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
}
