#pragma once
// The styles of this folder entered into a LAMMPS instance's style maps, as its own styles are,
// so that an input names them like any other: for a LAMMPS without the PLUGIN package.
#include "lammps.h"

namespace mcdem::lammps {

void register_styles(LAMMPS_NS::LAMMPS* lmp);

} // namespace mcdem::lammps
