#include "effect_registry.hpp"

#include <stdexcept>

namespace mcdem {

AnyContactForces select_contact_forces(const EffectFlags& e) {
  if (e.rolling && !e.friction)
    throw std::invalid_argument(
        "rolling resistance needs friction: it acts through the tangential contact");
  // Alternatives are ordered as (multi_contact, rolling/friction, damping) digits.
  const int friction_kind = e.rolling ? 2 : e.friction ? 1 : 0;
  const std::size_t index =
      static_cast<std::size_t>((e.multi_contact ? 6 : 0) + 2 * friction_kind + (e.damping ? 1 : 0));
  AnyContactForces chosen;
  // Each alternative is an empty type; build the one at `index` by walking the list once.
  [&]<std::size_t... k>(std::index_sequence<k...>) {
    ((k == index ? (chosen.emplace<k>(), 0) : 0), ...);
  }
  (std::make_index_sequence<std::variant_size_v<AnyContactForces>>{});
  return chosen;
}

} // namespace mcdem
