#include "contact_stress.hpp"

#include <cmath>
#include <numbers>

namespace mcdem {

namespace {

void add_outer(StressTensor& sum, const Vec3& lever, const Vec3& force) {
  const double s[3] = {lever.x, lever.y, lever.z}, f[3] = {force.x, force.y, force.z};
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l)
      sum[3 * k + l] += s[k] * f[l];
}

} // namespace

std::vector<StressTensor> grain_stress(const ContactForceRecord& record, const Particles& p) {
  std::vector<StressTensor> stress(p.size(), StressTensor{});
  for (const GrainContactRecord& c : record.grain_contacts) {
    const Vec3 force = c.normal_force + c.tangential_force;
    add_outer(stress[c.a], c.point - p.position(c.a), force);
    add_outer(stress[c.b], c.point - p.position(c.b), -force);
  }
  for (const WallContactRecord& c : record.wall_contacts)
    add_outer(stress[c.grain], c.point - p.position(c.grain), c.normal_force + c.tangential_force);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
    for (double& component : stress[i])
      component /= volume;
  }
  return stress;
}

} // namespace mcdem
