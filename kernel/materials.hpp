#pragma once
// Materials and the per-pair constants of docs/model.md §1–2, computed once at set-up so the
// contact loop reads one small record per material pair.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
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

// The values of the normal law's own parameters (kernel/model/normal.hpp), in the order the law
// declares them: the same for every pair.
inline constexpr std::size_t max_normal_parameters = 2;
using NormalParameters = std::array<double, max_normal_parameters>;

struct PairConstants {
  double effective_modulus = 0.0;       // E*
  double effective_shear_modulus = 0.0; // G*
  double damping_factor = 0.0;          // −2√(5/6)β, so γ = damping_factor·√(S m*)
  double friction = 0.0;                // μ
  double rolling_friction = 0.0;        // μ_r
  NormalParameters normal_parameters{}; // the normal law's, e.g. the spring k of a linear law
};

double effective_modulus(const Material& a, const Material& b);
double effective_shear_modulus(const Material& a, const Material& b);

// What the run's normal law adds to the pair constants (kernel/model/normal.hpp, NormalLaw::
// constants): the damping factor that gives each pair's restitution depends on the law's
// stiffness, and a law may have parameters of its own.
struct NormalLawConstants {
  std::string_view law; // the name of the normal slot's policy
  // Null for a law without viscous damping: then every pair must have restitution 1.
  double (*damping_factor)(double restitution) = nullptr;
  NormalParameters parameters{};
};

// The same constants by column, for the vectorised contact loop: GCC gathers a column of doubles,
// but a field of the 40-byte PairConstants only when the loop reads every field, so the
// damping-only loop did not vectorise from the rows.
struct PairColumns {
  std::vector<double> effective_modulus, effective_shear_modulus, damping_factor, friction,
      rolling_friction;
  std::array<std::vector<double>, max_normal_parameters> normal_parameters;
};

class MaterialTable {
public:
  MaterialTable() = default;
  // Pairs not listed get restitution 1 and no friction; a listed pair sets both orders. Throws
  // std::invalid_argument for a restitution below 1 under a law without a damping factor.
  MaterialTable(std::vector<Material> materials, const std::vector<PairInteraction>& pairs,
                NormalLawConstants normal_law);

  const PairConstants& pair(std::uint32_t a, std::uint32_t b) const {
    return constants_[pair_index(a, b)];
  }
  std::size_t pair_index(std::uint32_t a, std::uint32_t b) const {
    return a * materials_.size() + b;
  }
  const PairColumns& columns() const { return columns_; } // indexed by pair_index()
  const Material& material(std::uint32_t index) const { return materials_[index]; }
  std::size_t size() const { return materials_.size(); }
  // The normal law the damping factors and stiffnesses were made for.
  std::string_view normal_law() const { return normal_law_; }

  // The same table with `material`'s Young's modulus changed: E* and G* of its pairs follow,
  // the damping factors and friction stay (they depend on the restitution and the pair alone).
  MaterialTable with_youngs_modulus(std::uint32_t material, double youngs_modulus) const;

private:
  std::string_view normal_law_;
  std::vector<Material> materials_;
  std::vector<PairConstants> constants_;
  PairColumns columns_;
};

} // namespace mcdem
