#include "kernel/materials.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace mcdem {

double effective_modulus(const Material& a, const Material& b) {
  const auto compliance = [](const Material& m) {
    return (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
  };
  return 1.0 / (compliance(a) + compliance(b));
}

double effective_shear_modulus(const Material& a, const Material& b) {
  const auto compliance = [](const Material& m) {
    return 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus;
  };
  return 1.0 / (compliance(a) + compliance(b));
}

MaterialTable::MaterialTable(std::vector<Material> materials,
                             const std::vector<PairInteraction>& pairs,
                             NormalLawConstants normal_law)
    : normal_law_(normal_law.law), materials_(std::move(materials)),
      constants_(materials_.size() * materials_.size()) {
  // An elastic pair needs no damping, whatever the law: its factor is 0.
  const auto damping_factor = [&](double restitution) {
    if (normal_law.damping_factor) return normal_law.damping_factor(restitution);
    if (restitution != 1.0)
      throw std::invalid_argument(fmt::format("the {} normal law takes no viscous damping, so no "
                                              "restitution {} of a pair",
                                              normal_law.law, restitution));
    return 0.0;
  };
  const std::size_t n = materials_.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      auto& c = constants_[a * n + b];
      c.effective_modulus = effective_modulus(materials_[a], materials_[b]);
      c.effective_shear_modulus = effective_shear_modulus(materials_[a], materials_[b]);
      c.damping_factor = damping_factor(1.0);
      c.normal_parameters = normal_law.parameters;
    }
  for (const auto& p : pairs)
    for (auto [a, b] : {std::pair{p.first, p.second}, std::pair{p.second, p.first}}) {
      auto& c = constants_[a * n + b];
      c.damping_factor = damping_factor(p.restitution);
      c.friction = p.friction;
      c.rolling_friction = p.rolling_friction;
    }
  for (const PairConstants& c : constants_) {
    columns_.effective_modulus.push_back(c.effective_modulus);
    columns_.effective_shear_modulus.push_back(c.effective_shear_modulus);
    columns_.damping_factor.push_back(c.damping_factor);
    columns_.friction.push_back(c.friction);
    columns_.rolling_friction.push_back(c.rolling_friction);
    for (std::size_t k = 0; k < max_normal_parameters; ++k)
      columns_.normal_parameters[k].push_back(c.normal_parameters[k]);
  }
}

MaterialTable MaterialTable::with_youngs_modulus(std::uint32_t material,
                                                 double youngs_modulus) const {
  MaterialTable changed = *this;
  changed.materials_[material].youngs_modulus = youngs_modulus;
  const std::size_t n = materials_.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      if (a != material && b != material) continue;
      const std::size_t k = a * n + b;
      PairConstants& c = changed.constants_[k];
      c.effective_modulus = effective_modulus(changed.materials_[a], changed.materials_[b]);
      c.effective_shear_modulus =
          effective_shear_modulus(changed.materials_[a], changed.materials_[b]);
      changed.columns_.effective_modulus[k] = c.effective_modulus;
      changed.columns_.effective_shear_modulus[k] = c.effective_shear_modulus;
    }
  return changed;
}

} // namespace mcdem
