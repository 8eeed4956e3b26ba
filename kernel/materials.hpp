#pragma once
// Materials and the per-pair constants of MODEL.md §1–2, computed once at set-up so the contact
// loop reads one small record per material pair.
#include <cstdint>
#include <string>
#include <vector>

namespace mcdem {

struct Material {
  std::string name;
  double youngs_modulus = 0.0;
  double poisson_ratio = 0.0;
  double density = 0.0;
};

struct PairInteraction {
  std::uint32_t first = 0, second = 0; // material indices, either order
  double restitution = 1.0;
  double friction = 0.0;
  double rolling_friction = 0.0;
};

struct PairConstants {
  double effective_modulus = 0.0;       // E*
  double effective_shear_modulus = 0.0; // G*
  double damping_factor = 0.0;          // −2√(5/6)β, so γ = damping_factor·√(S m*)
  double friction = 0.0;                // μ
  double rolling_friction = 0.0;        // μ_r
};

double effective_modulus(const Material& a, const Material& b);
double effective_shear_modulus(const Material& a, const Material& b);
// β = ln e / √(ln² e + π²) of MODEL.md §2, turned into the positive factor of γ_n and γ_t.
double damping_factor(double restitution);

// The same constants by column, for the vectorised contact loop: GCC gathers a column of doubles,
// but a field of the 40-byte PairConstants only when the loop reads every field, so the
// damping-only loop did not vectorise from the rows.
struct PairColumns {
  std::vector<double> effective_modulus, effective_shear_modulus, damping_factor, friction,
      rolling_friction;
};

class MaterialTable {
public:
  MaterialTable() = default;
  // Pairs not listed get restitution 1 and no friction; a listed pair sets both orders.
  MaterialTable(std::vector<Material> materials, const std::vector<PairInteraction>& pairs);

  const PairConstants& pair(std::uint32_t a, std::uint32_t b) const {
    return constants_[pair_index(a, b)];
  }
  std::size_t pair_index(std::uint32_t a, std::uint32_t b) const {
    return a * materials_.size() + b;
  }
  const PairColumns& columns() const { return columns_; } // indexed by pair_index()
  const Material& material(std::uint32_t index) const { return materials_[index]; }
  std::size_t size() const { return materials_.size(); }

private:
  std::vector<Material> materials_;
  std::vector<PairConstants> constants_;
  PairColumns columns_;
};

} // namespace mcdem
