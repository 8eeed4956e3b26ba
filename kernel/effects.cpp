#include "effects.hpp"

namespace mcdem {

std::string EffectFlags::describe() const {
  std::string s = "Hertz normal";
  if (damping) s += ", viscous damping";
  if (friction) s += ", Mindlin friction";
  if (rolling) s += ", rolling resistance";
  if (multi_contact) s += ", multiple-contact model";
  return s;
}

} // namespace mcdem
