#pragma once
// The classical grain–grain contacts of a run of consecutive grains, evaluated as one flat loop
// over their row entries, so that the compiler turns the contact law into vector instructions
// (gathers for the partners, selects for the branches). Every entry is computed in canonical
// order by the same contact_force as everywhere else and kept in the batch; the caller then sums
// each grain's entries in row order, so the result does not depend on the vector width, the
// batch size or the thread count. The multiple-contact model keeps its own loop
// (contact_forces.hpp): its overlaps come from the induced-displacement stage.
#include "aligned_vector.hpp"
#include "contact_law.hpp"
#include "contact_lever.hpp"
#include "materials.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"

#include <cstdint>

namespace mcdem {

// What each row entry of the batch contributes to its own grain: force, the torque of the
// tangential force (and the rolling torque, kept apart because the grain adds it separately).
struct ContactBatch {
  AlignedVector<std::uint32_t> row_grain;
  AlignedVector<std::uint32_t> touching, coincident;
  AlignedVector<double> fx, fy, fz;
  AlignedVector<double> tx, ty, tz;
  AlignedVector<double> rx, ry, rz;

  void resize(std::size_t entries) {
    if (row_grain.size() >= entries) return;
    row_grain.resize(entries);
    for (auto* v : {&touching, &coincident})
      v->resize(entries);
    for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz, &rx, &ry, &rz})
      v->resize(entries);
  }
};

template <class Effects>
void evaluate_batch(std::size_t first_grain, std::size_t last_grain, const Particles& p,
                    const MaterialTable& materials, const NeighborList& list,
                    AlignedVector<Vec3>& springs, double dt, ContactBatch& batch) {
  const std::uint32_t first_entry = list.offsets[first_grain];
  const std::uint32_t entries = list.offsets[last_grain] - first_entry;
  batch.resize(entries);
  for (std::size_t i = first_grain; i < last_grain; ++i)
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s)
      batch.row_grain[s - first_entry] = static_cast<std::uint32_t>(i);

  const std::uint32_t* __restrict row_grain = batch.row_grain.data();
  const std::uint32_t* __restrict partner = list.partners.data() + first_entry;
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict z = p.z.data();
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict vz = p.vz.data();
  const double* __restrict wx = p.wx.data();
  const double* __restrict wy = p.wy.data();
  const double* __restrict wz = p.wz.data();
  const double* __restrict radius = p.radius.data();
  const double* __restrict inv_mass = p.inv_mass.data();
  const std::uint32_t* __restrict material = p.material.data();
  Vec3* __restrict spring_of = Effects::friction ? springs.data() + first_entry : nullptr;
  std::uint32_t* __restrict touching = batch.touching.data();
  std::uint32_t* __restrict coincident = batch.coincident.data();
  double* __restrict fx = batch.fx.data();
  double* __restrict fy = batch.fy.data();
  double* __restrict fz = batch.fz.data();
  double* __restrict tx = batch.tx.data();
  double* __restrict ty = batch.ty.data();
  double* __restrict tz = batch.tz.data();
  double* __restrict rx = batch.rx.data();
  double* __restrict ry = batch.ry.data();
  double* __restrict rz = batch.rz.data();

  // ivdep, not omp simd: under omp simd GCC keeps the law's small structs in per-lane memory
  // and gives up; the entries are independent, which is all ivdep asserts.
#pragma GCC ivdep
  for (std::uint32_t k = 0; k < entries; ++k) {
    const std::uint32_t i = row_grain[k], j = partner[k];
    const bool i_is_a = i < j;
    const std::size_t a = i_is_a ? i : j, b = i_is_a ? j : i;
    const double ra = radius[a], rb = radius[b];
    const Vec3 separation{x[b] - x[a], y[b] - y[a], z[b] - z[a]};
    const double radius_sum = ra + rb;
    // pair_geometry() of pair_geometry.hpp, written out so that both branches become selects.
    const double squared_distance = squared_norm(separation);
    const double distance = std::sqrt(squared_distance);
    const bool centres_coincide = distance <= 1e-12 * radius_sum;
    const double overlap = radius_sum - distance;
    const bool touches = squared_distance < radius_sum * radius_sum && overlap > 0.0;
    const double inverse_distance = 1.0 / distance;
    const Vec3 normal{centres_coincide ? 1.0 : inverse_distance * separation.x,
                      centres_coincide ? 0.0 : inverse_distance * separation.y,
                      centres_coincide ? 0.0 : inverse_distance * separation.z};
    // Entries that do not touch run the law on a zero overlap, whose result is discarded.
    const double law_overlap = touches ? overlap : 0.0;
    const ContactGeometry g{normal, law_overlap, contact_lever(ra, law_overlap),
                            contact_lever(rb, law_overlap)};
    BodyMotion motion_a, motion_b;
    if constexpr (Effects::reads_velocity) {
      motion_a.velocity = {vx[a], vy[a], vz[a]};
      motion_b.velocity = {vx[b], vy[b], vz[b]};
    }
    if constexpr (Effects::reads_spin) {
      motion_a.spin = {wx[a], wy[a], wz[a]};
      motion_b.spin = {wx[b], wy[b], wz[b]};
    }
    const double r_star = ra * rb / radius_sum;
    const double m_star = 1.0 / (inv_mass[a] + inv_mass[b]);
    Vec3 spring{};
    if constexpr (Effects::friction) spring = spring_of[k];
    const ContactForce cf =
        contact_force<Effects>(g, motion_a, motion_b, r_star, m_star,
                               materials.pair(material[a], material[b]), spring, dt);
    if constexpr (Effects::friction)
      spring_of[k] = {touches ? spring.x : 0.0, touches ? spring.y : 0.0, touches ? spring.z : 0.0};

    touching[k] = touches;
    coincident[k] = touches && centres_coincide;
    const double side = i_is_a ? 1.0 : -1.0; // exact: the b side gets −F to the bit
    const Vec3 force = side * cf.force_on_a;
    const Vec3 tangential_torque =
        cross((i_is_a ? g.lever_a : g.lever_b) * g.normal, cf.tangential_on_a);
    fx[k] = force.x, fy[k] = force.y, fz[k] = force.z;
    tx[k] = tangential_torque.x, ty[k] = tangential_torque.y, tz[k] = tangential_torque.z;
    if constexpr (Effects::rolling) {
      const Vec3 rolling = side * cf.rolling_torque_on_a;
      rx[k] = rolling.x, ry[k] = rolling.y, rz[k] = rolling.z;
    }
  }
}

} // namespace mcdem
