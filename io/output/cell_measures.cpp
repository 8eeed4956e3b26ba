#include "io/output/cell_measures.hpp"

#include "io/output/coordination.hpp"

#include <algorithm>
#include <numbers>
#include <vector>

namespace mcdem::io {

namespace {

// Whether row entry s of grain i touches, by the contact loop's own test: δ_eff > 0 with the
// multiple-contact model, else centres closer than the radius sum (the nearest image's).
bool touches(const Simulation& simulation, std::size_t i, std::uint32_t s) {
  const Particles& p = simulation.particles();
  if (simulation.model().induced_overlap())
    return simulation.contact_state().multi.effective_overlap[s] > 0.0;
  const std::uint32_t j = simulation.neighbor_list().partners[s];
  const auto self = static_cast<std::uint32_t>(i);
  const std::uint32_t a = std::min(self, j), b = std::max(self, j);
  const Vec3 separation = simulation.domain().minimum_image(p.position(b) - p.position(a));
  const double reach = p.radius[a] + p.radius[b];
  return squared_norm(separation) < reach * reach;
}

// The touching pairs from the neighbour rows and the contact state, so that a restarted run's
// first row needs nothing a checkpoint does not keep.
Coordination cell_coordination(const Simulation& simulation) {
  const NeighborList& list = simulation.neighbor_list();
  const std::size_t grains = list.size();
  if (grains == 0) return {};
  std::vector<std::uint32_t> first(grains + 1, 0), partners;
  partners.reserve(list.partners.size());
  for (std::size_t i = 0; i < grains; ++i) {
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s)
      if (touches(simulation, i, s)) partners.push_back(list.partners[s]);
    first[i + 1] = static_cast<std::uint32_t>(partners.size());
  }
  return coordination(first, partners);
}

} // namespace

CellMeasures measure_cell(const Simulation& simulation) {
  const Domain& cell = simulation.domain();
  const Particles& p = simulation.particles();
  CellMeasures m;
  m.length = cell.length, m.xy = cell.xy, m.xz = cell.xz, m.yz = cell.yz;
  m.volume = cell.volume();
  double solid = 0.0;
  std::array<double, 9> sum = simulation.last_report().virial.sum;
  for (std::size_t i = 0; i < p.size(); ++i) {
    solid += 4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i];
    // The grains' motion carries momentum flux −m v ⊗ v (velocities beyond the affine flow).
    const double mass = p.mass(i), v[3] = {p.vx[i], p.vy[i], p.vz[i]};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        sum[3 * r + c] -= mass * v[r] * v[c];
  }
  m.solid_fraction = solid / m.volume;
  const auto symmetric = [&](int r, int c) {
    return 0.5 * (sum[3 * r + c] + sum[3 * c + r]) / m.volume;
  };
  m.stress = {symmetric(0, 0), symmetric(1, 1), symmetric(2, 2),
              symmetric(0, 1), symmetric(0, 2), symmetric(1, 2)};
  m.pressure = 0.0 - (m.stress[0] + m.stress[1] + m.stress[2]) / 3.0; // +0 for an empty cell
  const Coordination z = cell_coordination(simulation);
  m.coordination = z.all, m.rattler_free_coordination = z.rattler_free, m.rattlers = z.rattlers;
  return m;
}

} // namespace mcdem::io
