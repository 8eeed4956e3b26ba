#pragma once
// The classical grain–grain contacts of a block of consecutive grains. A pair with both grains
// in the block is evaluated once, at the lower grain's row entry, and its force goes to both
// (the thread owns the whole block); a pair that leaves the block is evaluated by each side, as
// in a full-row loop. The contacts of a batch (a run of the block's grains) are gathered into
// flat arrays and evaluated in one loop that the compiler turns into vector instructions
// (gathers for the grains, selects for the branches), each in canonical order by the same
// contact_force as everywhere else. The block is fixed by the grain index, not by the thread, and
// the caller adds each batch's items in order, so the sums are the same for any thread count or
// vector width. The multiple-contact model keeps its own loop (contact_forces.hpp).
#include "aligned_vector.hpp"
#include "contact_law.hpp"
#include "contact_lever.hpp"
#include "materials.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"

#include <cstdint>

namespace mcdem {

// One item per evaluated row entry: the row's grain, its partner, the entry (whose spring the
// item carries), and what the contact gives the row's grain (force, torque of the tangential
// force, rolling torque kept apart because a grain adds it separately) and, for a partner in
// the block, the partner's torque of the tangential force.
struct ContactBatch {
  std::size_t size = 0;
  AlignedVector<std::size_t> row_grain, partner;
  AlignedVector<std::uint32_t> entry, touching, coincident;
  AlignedVector<double> sx, sy, sz;
  AlignedVector<double> fx, fy, fz;
  AlignedVector<double> tx, ty, tz;
  AlignedVector<double> px, py, pz;
  AlignedVector<double> rx, ry, rz;

  void reserve(std::size_t items) {
    if (row_grain.size() >= items) return;
    for (auto* v : {&row_grain, &partner})
      v->resize(items);
    for (auto* v : {&entry, &touching, &coincident})
      v->resize(items);
    for (auto* v : {&sx, &sy, &sz, &fx, &fy, &fz, &tx, &ty, &tz, &px, &py, &pz, &rx, &ry, &rz})
      v->resize(items);
  }
};

template <class Effects>
void evaluate_batch(std::size_t first_grain, std::size_t last_grain, std::size_t block_first,
                    const Particles& p, const MaterialTable& materials, const NeighborList& list,
                    AlignedVector<Vec3>& springs, double dt, ContactBatch& batch) {
  batch.reserve(list.offsets[last_grain] - list.offsets[first_grain]);
  std::size_t items = 0;
  for (std::size_t i = first_grain; i < last_grain; ++i)
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      const std::size_t j = list.partners[s];
      if (j >= block_first && j < i) continue; // done at j's entry, for both
      batch.row_grain[items] = i, batch.partner[items] = j, batch.entry[items] = s;
      if constexpr (Effects::friction) {
        const Vec3& spring = springs[s];
        batch.sx[items] = spring.x, batch.sy[items] = spring.y, batch.sz[items] = spring.z;
      }
      ++items;
    }
  batch.size = items;

  const std::size_t* __restrict row_grain = batch.row_grain.data();
  const std::size_t* __restrict partner = batch.partner.data();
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
  double* __restrict sx = batch.sx.data();
  double* __restrict sy = batch.sy.data();
  double* __restrict sz = batch.sz.data();
  std::uint32_t* __restrict touching = batch.touching.data();
  std::uint32_t* __restrict coincident = batch.coincident.data();
  double* __restrict fx = batch.fx.data();
  double* __restrict fy = batch.fy.data();
  double* __restrict fz = batch.fz.data();
  double* __restrict tx = batch.tx.data();
  double* __restrict ty = batch.ty.data();
  double* __restrict tz = batch.tz.data();
  double* __restrict px = batch.px.data();
  double* __restrict py = batch.py.data();
  double* __restrict pz = batch.pz.data();
  double* __restrict rx = batch.rx.data();
  double* __restrict ry = batch.ry.data();
  double* __restrict rz = batch.rz.data();

  // ivdep, not omp simd: under omp simd GCC keeps the law's small structs in per-lane memory
  // and gives up; the entries are independent, which is all ivdep asserts.
#pragma GCC ivdep
  for (std::size_t k = 0; k < items; ++k) {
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
    if constexpr (Effects::friction) spring = {sx[k], sy[k], sz[k]};
    const ContactForce cf =
        contact_force<Effects>(g, motion_a, motion_b, r_star, m_star,
                               materials.pair(material[a], material[b]), spring, dt);
    if constexpr (Effects::friction) {
      sx[k] = touches ? spring.x : 0.0;
      sy[k] = touches ? spring.y : 0.0;
      sz[k] = touches ? spring.z : 0.0;
    }

    touching[k] = touches;
    coincident[k] = touches && centres_coincide;
    const double side = i_is_a ? 1.0 : -1.0; // exact: the b side gets −F to the bit
    const Vec3 force = side * cf.force_on_a;
    const Vec3 tangential_torque =
        cross((i_is_a ? g.lever_a : g.lever_b) * g.normal, cf.tangential_on_a);
    const Vec3 partner_torque =
        cross((i_is_a ? g.lever_b : g.lever_a) * g.normal, cf.tangential_on_a);
    fx[k] = force.x, fy[k] = force.y, fz[k] = force.z;
    tx[k] = tangential_torque.x, ty[k] = tangential_torque.y, tz[k] = tangential_torque.z;
    px[k] = partner_torque.x, py[k] = partner_torque.y, pz[k] = partner_torque.z;
    if constexpr (Effects::rolling) {
      const Vec3 rolling = side * cf.rolling_torque_on_a;
      rx[k] = rolling.x, ry[k] = rolling.y, rz[k] = rolling.z;
    }
  }
  if constexpr (Effects::friction)
    for (std::size_t k = 0; k < items; ++k)
      springs[batch.entry[k]] = {sx[k], sy[k], sz[k]};
}

} // namespace mcdem
