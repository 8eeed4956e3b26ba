#include "contact_snapshot.hpp"

#include "contact_law.hpp"
#include "contact_lever.hpp"
#include "effect_registry.hpp"
#include "pair_geometry.hpp"

#include <cmath>
#include <numbers>
#include <variant>

namespace mcdem {

namespace {

void add_outer(StressTensor& sum, const Vec3& lever, const Vec3& force) {
  const double s[3] = {lever.x, lever.y, lever.z}, f[3] = {force.x, force.y, force.z};
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l)
      sum[3 * k + l] += s[k] * f[l];
}

// Mirrors ContactForces<Effects>::grain_forces for the a-side of each pair, so the law sees the
// very inputs it saw in the step. The spring is a copy advanced by dt = 0: the stored one already
// holds this step's increment.
template <class Effects>
ContactSnapshot snapshot(const SnapshotInputs& in, bool want_contacts, bool want_stress) {
  const Particles& p = in.particles;
  const ContactState& state = in.state;
  const NeighborList& list = in.list;
  ContactSnapshot out;
  if (want_stress) out.stress.assign(p.size(), StressTensor{});

  const auto motion_of = [&](std::size_t i) {
    BodyMotion m;
    const double a = in.kick_to_undo * p.inv_mass[i], b = in.kick_to_undo * p.inv_inertia[i];
    if constexpr (Effects::reads_velocity)
      m.velocity = {p.vx[i] - a * p.fx[i], p.vy[i] - a * p.fy[i], p.vz[i] - a * p.fz[i]};
    if constexpr (Effects::reads_spin)
      m.spin = {p.wx[i] - b * p.tx[i], p.wy[i] - b * p.ty[i], p.wz[i] - b * p.tz[i]};
    return m;
  };
  const auto grain_spring = [&](std::size_t a, std::uint32_t s) {
    if constexpr (Effects::friction)
      return state.grain_springs[state.grain_spring_slot(list, a, s)];
    return Vec3{};
  };
  const auto wall_spring = [&](std::uint32_t w) {
    if constexpr (Effects::friction) return state.wall_springs[w];
    return Vec3{};
  };

  for (std::size_t a = 0; a < p.size(); ++a) {
    const Vec3 xa = p.position(a);
    const double ra = p.radius[a];
    const BodyMotion motion_a = motion_of(a);
    for (std::uint32_t s = list.offsets[a]; s < list.offsets[a + 1]; ++s) {
      const std::uint32_t b = list.partners[s];
      if (b < a) continue;
      const double rb = p.radius[b];
      ContactGeometry g;
      double geometric;
      if constexpr (Effects::multi_contact) {
        const double overlap = state.multi.effective_overlap[s];
        if (!(overlap > 0.0)) continue;
        geometric = state.multi.overlap[s];
        g = {state.multi.normal[s], overlap, contact_lever(ra, geometric),
             contact_lever(rb, geometric)};
      } else {
        const Vec3 separation = p.position(b) - xa;
        const double radius_sum = ra + rb;
        if (!pair_within(separation, radius_sum)) continue;
        const PairGeometry pg = pair_geometry(separation, radius_sum);
        if (!(pg.overlap > 0.0)) continue;
        geometric = pg.overlap;
        g = {pg.normal, pg.overlap, contact_lever(ra, pg.overlap), contact_lever(rb, pg.overlap)};
      }
      Vec3 spring = grain_spring(a, s);
      const double r_star = ra * rb / (ra + rb);
      const double m_star = 1.0 / (p.inv_mass[a] + p.inv_mass[b]);
      const ContactForce cf =
          contact_force<Effects>(g, motion_a, motion_of(b), r_star, m_star,
                                 in.materials.pair(p.material[a], p.material[b]), spring, 0.0);
      if (want_contacts)
        out.grain_contacts.push_back({static_cast<std::uint32_t>(a), b, xa + g.lever_a * g.normal,
                                      cf.force_on_a - cf.tangential_on_a, cf.tangential_on_a,
                                      geometric, g.overlap});
      if (want_stress) {
        add_outer(out.stress[a], g.lever_a * g.normal, cf.force_on_a);
        add_outer(out.stress[b], -g.lever_b * g.normal, -cf.force_on_a);
      }
    }

    for (std::uint32_t w = list.wall_offsets[a]; w < list.wall_offsets[a + 1]; ++w) {
      const Wall& wall = in.walls[list.walls[w]];
      double geometric, overlap;
      if constexpr (Effects::multi_contact) {
        geometric = state.multi.wall_overlap[w];
        overlap = state.multi.wall_effective_overlap[w];
      } else {
        geometric = overlap = ra - wall.signed_distance(xa);
      }
      if (!(overlap > 0.0)) continue;
      const ContactGeometry g{-wall.normal, overlap, contact_lever(ra, geometric), 0.0};
      Vec3 spring = wall_spring(w);
      const ContactForce cf = contact_force<Effects>(
          g, motion_a, BodyMotion{wall.velocity, Vec3{}}, ra, 1.0 / p.inv_mass[a],
          in.materials.pair(p.material[a], wall.material), spring, 0.0);
      if (want_contacts)
        out.wall_contacts.push_back({static_cast<std::uint32_t>(a), list.walls[w],
                                     xa + g.lever_a * g.normal, cf.force_on_a - cf.tangential_on_a,
                                     cf.tangential_on_a, geometric, overlap});
      if (want_stress) add_outer(out.stress[a], g.lever_a * g.normal, cf.force_on_a);
    }
  }

  if (want_stress)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
      for (double& component : out.stress[i])
        component /= volume;
    }
  return out;
}

template <class Effects>
ContactSnapshot snapshot_for(const ContactForces<Effects>&, const SnapshotInputs& in, bool contacts,
                             bool stress) {
  return snapshot<Effects>(in, contacts, stress);
}

} // namespace

ContactSnapshot take_contact_snapshot(const SnapshotInputs& in, bool contacts, bool stress) {
  return std::visit([&](const auto& loop) { return snapshot_for(loop, in, contacts, stress); },
                    select_contact_forces(in.effects));
}

} // namespace mcdem
