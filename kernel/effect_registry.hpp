#pragma once
// The supported effect combinations, each a compile-time specialisation of the contact loop,
// held in one variant. A run picks its alternative once at set-up; the step enters it with a
// single std::visit, outside every loop.
#include "contact_forces.hpp"
#include "effects.hpp"

#include <variant>

namespace mcdem {

namespace registry {
using namespace effects;
template <class D, class F, class R, class M> using Loop = ContactForces<EffectSet<D, F, R, M>>;

// Ordered as (multi-contact, friction kind, damping) digits; select_contact_forces relies on it.
// Rolling resistance acts through the tangential contact, so it comes only with friction.
using AnyLoop =
    std::variant<Loop<NoDamping, NoFriction, NoRolling, NoMultiContact>,
                 Loop<ViscousDamping, NoFriction, NoRolling, NoMultiContact>,
                 Loop<NoDamping, MindlinFriction, NoRolling, NoMultiContact>,
                 Loop<ViscousDamping, MindlinFriction, NoRolling, NoMultiContact>,
                 Loop<NoDamping, MindlinFriction, ConstantTorqueRolling, NoMultiContact>,
                 Loop<ViscousDamping, MindlinFriction, ConstantTorqueRolling, NoMultiContact>,
                 Loop<NoDamping, NoFriction, NoRolling, MultiContact>,
                 Loop<ViscousDamping, NoFriction, NoRolling, MultiContact>,
                 Loop<NoDamping, MindlinFriction, NoRolling, MultiContact>,
                 Loop<ViscousDamping, MindlinFriction, NoRolling, MultiContact>,
                 Loop<NoDamping, MindlinFriction, ConstantTorqueRolling, MultiContact>,
                 Loop<ViscousDamping, MindlinFriction, ConstantTorqueRolling, MultiContact>>;
} // namespace registry

using AnyContactForces = registry::AnyLoop;

// Throws std::invalid_argument for a combination that is not in the list.
AnyContactForces select_contact_forces(const EffectFlags& effects);

} // namespace mcdem
