#pragma once
// The contact loop as the rest of the engine sees it: one function per compiled contact model
// (kernel/contact_forces.hpp), picked once per run by the registry (kernel/model/registry.hpp).
#include "contact_force_record.hpp"
#include "contact_state.hpp"
#include "materials.hpp"
#include "multi_contact.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"
#include "vec3.hpp"
#include "walls.hpp"

#include <cstdint>
#include <vector>

namespace mcdem {

struct ForceSettings {
  Vec3 gravity;
  double dt = 0.0;
  MultiContactSettings multi_contact;
};

struct ContactReport {
  std::uint64_t coincident_centres = 0;
  MultiContactReport multi; // zero without the multiple-contact model
};

// Sets every grain's force and torque, the walls' totals and the contact state for this step,
// and, given a record, every touching contact's forces.
using ContactLoop = ContactReport (*)(Particles&, std::vector<Wall>&, const MaterialTable&,
                                      const NeighborList&, ContactState&, const ForceSettings&,
                                      ContactForceRecord* record);

} // namespace mcdem
