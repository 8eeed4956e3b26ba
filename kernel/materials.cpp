#include "materials.hpp"

#include "laws/hertz.hpp"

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
  const auto damping_factor =
      normal_law.damping_factor ? normal_law.damping_factor : laws::Hertz::damping_factor;
  const std::size_t n = materials_.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      auto& c = constants_[a * n + b];
      c.effective_modulus = effective_modulus(materials_[a], materials_[b]);
      c.effective_shear_modulus = effective_shear_modulus(materials_[a], materials_[b]);
      c.damping_factor = damping_factor(1.0);
      c.normal_stiffness = normal_law.stiffness;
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
    columns_.normal_stiffness.push_back(c.normal_stiffness);
  }
}

} // namespace mcdem
