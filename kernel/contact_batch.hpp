#pragma once
// The grain–grain contacts of a block of consecutive grains. A pair with both grains in the
// block is evaluated once, at the lower grain's row entry, and its force goes to both (the thread
// owns the whole block); a pair that leaves the block is evaluated by each side, as in a full-row
// loop. The contacts of a batch (a run of the block's grains) are a run of the items made with
// the neighbour list (kernel/contact_blocks.hpp), evaluated in one loop that the compiler turns
// into vector instructions (selects for the branches; the grains' values read in order from the
// kept pairs, or gathered for the multiple-contact model), each in canonical order by the same
// Model::evaluate as everywhere else. The block is fixed by the grain index, not
// by the thread, and the caller adds each batch's items in order, so the sums are the same for
// any thread count or vector width. The multiple-contact model runs the same items on the
// normal, δ_L and δ_eff of its stage (kernel/multi_contact) instead of the positions.
#include "kernel/aligned_vector.hpp"
#include "kernel/contact_blocks.hpp"
#include "kernel/contact_evaluation.hpp"
#include "kernel/contact_lever.hpp"
#include "kernel/contact_state.hpp"
#include "kernel/domain.hpp"
#include "kernel/materials.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/pair_geometry.hpp"
#include "kernel/particles.hpp"

#include <cstdint>

namespace mcdem {

// What the multiple-contact model's items read and write: the rows of its stage. Under lagged
// coupling an item sets δ_eff = δ_L + S_a + S_b (canonical order) from this step's sums and the
// elastic force on it, which the next step's sums use; under iterated coupling the sweeps have
// set both already.
struct MultiContactPass {
  MultiContactRows* rows = nullptr;
  double gap = 0.0; // candidates have δ_L > −gap
  // In a deforming cell: the affine flow, whose share of a pair's relative velocity the law
  // adds to the grains' own (kernel/domain.hpp).
  const VelocityGradient* flow = nullptr;
  bool lagged = false; // MultiContactSettings::coupling, read once per batch
};

// A run of items (kernel/contact_blocks.hpp): their row's grain, partner and, for the
// multiple-contact model, row entry.
struct ItemRun {
  std::size_t size = 0;
  const std::uint32_t *grain = nullptr, *partner = nullptr, *entry = nullptr;
};

// What the classical law needs of each kept item's two grains, in canonical order (a the lower
// index of the row grain and its partner) and in item order, so that the vector loop reads it in
// order instead of gathering it. Scalar passes fill it (kernel/contact_batch.cpp): a vector gather
// costs more than the same scalar loads, and the within-reach pass loads the centres and radii
// anyway. The multiple-contact items gather instead (docs/performance.md, "Choices in the
// contact batch").
struct KeptPairs {
  AlignedVector<double> sx, sy, sz; // separation b − a
  AlignedVector<double> ra, rb;
  AlignedVector<double> dvx, dvy, dvz; // v_a − v_b, the only velocity the law reads
  AlignedVector<double> wax, way, waz, wbx, wby, wbz;
  AlignedVector<double> inverse_mass_a, inverse_mass_b;

  void resize(std::size_t size) {
    for (auto* v : {&sx, &sy, &sz, &ra, &rb, &dvx, &dvy, &dvz, &wax, &way, &waz, &wbx, &wby, &wbz,
                    &inverse_mass_a, &inverse_mass_b})
      v->resize(size, 0.0);
  }
};

// The stages of a batch, each a type of its own. The batch's run of items as the neighbour list
// gives them is `taken` (an ItemRun). Compaction keeps the items that can touch (KeptItems), the
// law's vector loop gives each kept item its forces (ItemForces), and under lagged
// multiple-contact coupling every taken item also gets its new δ_eff, elastic force and the
// probes' values (TakenOverlaps), which the caller writes to the rows.

// Per taken item, multiple-contact model only: δ_eff as the law will see it, whether it touches
// (δ_eff > 0), its elastic force (0 for one that does not touch), the change of δ_eff relative to
// the smaller radius and the induced overlap.
struct TakenOverlaps {
  AlignedVector<std::uint32_t> touches;
  AlignedVector<double> effective, elastic, overlap_change, induced;
};

// The items kept for the law this step (classical: centres closer than the radius sum;
// multiple-contact: δ_eff > 0), in item order: grain, partner, slot from the batch's first,
// spring, normal state (a normal law that keeps one) and, for the multiple-contact model, row
// entry, δ_eff and elastic force; for the classical model the pairs' values in canonical order.
struct KeptItems {
  std::size_t size = 0;
  AlignedVector<std::uint32_t> grain, partner, slot, entry;
  AlignedVector<Vec3> spring;
  AlignedVector<double> normal_state;
  AlignedVector<double> effective, elastic;
  KeptPairs pairs;
};

// What each kept item's contact gives the row's grain (force, torque of the tangential force,
// rolling torque kept apart because a grain adds it separately) and, for a partner in the block,
// the partner's torque of the tangential force; whether it touches, and the normal force's N for
// the force record.
struct ItemForces {
  AlignedVector<std::uint32_t> touching, coincident;
  AlignedVector<double> fx, fy, fz;
  AlignedVector<double> tx, ty, tz;
  AlignedVector<double> px, py, pz;
  AlignedVector<double> rx, ry, rz;
  AlignedVector<double> normal_force; // N of the normal force −N n on a, when recording
};

// The grains whose items a batch took, for the nearest image: which of them reach through a face
// (NeighborList::across from the batch's first grain on, or null outside a periodic cell), and
// where each one's items start (ContactItems::offsets from the same grain, count + 1 of them).
struct BatchGrains {
  const std::uint8_t* across = nullptr;
  const std::uint32_t* item_offsets = nullptr;
  std::size_t count = 0;
};

struct ContactBatch {
  ItemRun taken;
  TakenOverlaps overlaps;
  KeptItems kept;
  ItemForces forces;
  bool recording = false; // the law stores forces.normal_force only for a force record

  // Points at items [first, last) and makes room for the later stages.
  void take(const ContactItems& items, std::size_t first, std::size_t last) {
    const std::size_t size = last - first;
    taken = {size, items.grain.data() + first, items.partner.data() + first,
             items.entry.empty() ? nullptr : items.entry.data() + first};
    if (forces.touching.size() >= size) return;
    for (auto* v : {&forces.touching, &forces.coincident, &overlaps.touches, &kept.grain,
                    &kept.partner, &kept.slot, &kept.entry})
      v->resize(size, {});
    kept.spring.resize(size, {});
    for (auto* v : {&forces.fx,           &forces.fy,
                    &forces.fz,           &forces.tx,
                    &forces.ty,           &forces.tz,
                    &forces.px,           &forces.py,
                    &forces.pz,           &forces.rx,
                    &forces.ry,           &forces.rz,
                    &forces.normal_force, &overlaps.overlap_change,
                    &overlaps.induced,    &overlaps.effective,
                    &overlaps.elastic,    &kept.effective,
                    &kept.elastic,        &kept.normal_state})
      v->resize(size, {});
    kept.pairs.resize(size);
  }

  // After take(): keeps only the items within reach (kernel/contact_batch.cpp), so that the vector
  // loop and the sums skip the skin's entries, a quarter of a settled packing's, and fills
  // kept.pairs, with the velocities or the spins only where the law reads them. The inverse masses
  // go with the velocities, though only damping reads them (docs/performance.md).
  // In a periodic cell the separations are the nearest images' (kernel/domain.hpp).
  void keep_within_reach(const Particles& p, const Domain& domain, const BatchGrains& grains,
                         Vec3* springs, double* normal_states, bool with_velocity, bool with_spin);
  // After take(), for the multiple-contact model: sets every taken item's δ_eff (under lagged
  // coupling from this step's sums, with the probes' change and induced overlap; under iterated
  // as the sweeps left it) and keeps only those that touch. An item that does not touch needs
  // no law: 30 % of a settled packing's (15 % candidates inside the gap, 14 % not candidates).
  // Then asks for the kept items' partner values that the law will gather.
  void keep_touching(const Particles& p, const MultiContactRows& rows, bool lagged, double gap,
                     Vec3* springs, double* normal_states, bool with_velocity, bool with_spin);
  // After the law: the kept items' springs and normal states, and their elastic forces (0 for
  // the others), back in item order.
  void restore_kept(Vec3* springs, double* normal_states, bool with_elastic);
};

// With one_material (a run whose grains and walls share one material: every pair has the same
// constants) the loop reads them once instead of gathering two material indices and four
// constants per item, a fifth of its gathers. A template parameter, not a test in the loop: with
// the test GCC no longer vectorises it.
template <class Model, bool one_material>
[[gnu::noinline]] void evaluate_items(const Particles& p, const MaterialTable& materials, double dt,
                                      Vec3* first_spring, double* first_normal_state,
                                      const MultiContactPass& mc, ContactBatch& batch) {
  const std::size_t items = batch.kept.size;
  const std::uint32_t* __restrict row_grain = batch.kept.grain.data();
  const std::uint32_t* __restrict partner = batch.kept.partner.data();
  const KeptPairs& kept = batch.kept.pairs;
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict vz = p.vz.data();
  const double* __restrict wx = p.wx.data();
  const double* __restrict wy = p.wy.data();
  const double* __restrict wz = p.wz.data();
  const double* __restrict radius = p.radius.data();
  const double* __restrict inv_mass = p.inv_mass.data();
  const std::uint32_t* __restrict material = p.material.data();
  // The springs are in slot order, which is item order: read and written in place.
  Vec3* __restrict springs = first_spring;
  [[maybe_unused]] double* __restrict normal_states = first_normal_state;
  ItemForces& out = batch.forces;
  std::uint32_t* __restrict touching = out.touching.data();
  std::uint32_t* __restrict coincident = out.coincident.data();
  double* __restrict fx = out.fx.data();
  double* __restrict fy = out.fy.data();
  double* __restrict fz = out.fz.data();
  double* __restrict tx = out.tx.data();
  double* __restrict ty = out.ty.data();
  double* __restrict tz = out.tz.data();
  double* __restrict px = out.px.data();
  double* __restrict py = out.py.data();
  double* __restrict pz = out.pz.data();
  double* __restrict rx = out.rx.data();
  double* __restrict ry = out.ry.data();
  double* __restrict rz = out.rz.data();
  double* __restrict normal_force = out.normal_force.data();
  // Loop-invariant: GCC unswitches the loop, so a step without a record stores nothing more.
  const bool recording = batch.recording;
  const bool affine = mc.flow != nullptr;
  const VelocityGradient flow = affine ? *mc.flow : VelocityGradient{};
  [[maybe_unused]] const std::uint32_t* __restrict entry = batch.kept.entry.data();
  [[maybe_unused]] const double* __restrict kept_effective = batch.kept.effective.data();
  [[maybe_unused]] double* __restrict kept_elastic = batch.kept.elastic.data();
  [[maybe_unused]] const Vec3* __restrict stage_normal = nullptr;
  [[maybe_unused]] const double* __restrict stage_overlap = nullptr;
  if constexpr (Model::induced_overlap)
    stage_normal = mc.rows->normal.data(), stage_overlap = mc.rows->overlap.data();

  // The pair constants by column (kernel/materials.hpp): the loop reads only those it uses.
  const PairColumns& columns = materials.columns();
  const std::size_t material_count = materials.size();
  const double* __restrict pair_modulus = columns.effective_modulus.data();
  const double* __restrict pair_shear_modulus = columns.effective_shear_modulus.data();
  const double* __restrict pair_damping = columns.damping_factor.data();
  const double* __restrict pair_friction = columns.friction.data();
  const double* __restrict pair_rolling = columns.rolling_friction.data();
  const double* __restrict pair_normal_0 = columns.normal_parameters[0].data();
  const double* __restrict pair_normal_1 = columns.normal_parameters[1].data();
  static_assert(max_normal_parameters == 2, "the loop reads each normal parameter's column");
  const PairConstants shared_pair{pair_modulus[0], pair_shear_modulus[0],
                                  pair_damping[0], pair_friction[0],
                                  pair_rolling[0], {pair_normal_0[0], pair_normal_1[0]}};

  // ivdep, not omp simd: under omp simd GCC keeps the law's small structs in per-lane memory
  // and gives up; the entries are independent, which is all ivdep asserts.
#pragma GCC ivdep
  for (std::size_t k = 0; k < items; ++k) {
    const std::size_t i = row_grain[k], j = partner[k];
    const bool i_is_a = i < j;
    // Canonical order by lane: a is the lower index of the row grain and its partner.
    const auto pick_a = [&](double own, double partners) { return i_is_a ? own : partners; };
    const auto pick_b = [&](double own, double partners) { return i_is_a ? partners : own; };
    double ra, rb;
    if constexpr (Model::induced_overlap)
      ra = pick_a(radius[i], radius[j]), rb = pick_b(radius[i], radius[j]);
    else
      ra = kept.ra[k], rb = kept.rb[k];
    const double radius_sum = ra + rb;
    Vec3 normal;
    double law_overlap, lever_overlap;
    bool touches, centres_coincide;
    if constexpr (Model::induced_overlap) {
      const std::uint32_t s = entry[k];
      const double side = i_is_a ? 1.0 : -1.0; // the stage's normal points from the row's grain
      normal = {side * stage_normal[s].x, side * stage_normal[s].y, side * stage_normal[s].z};
      const double geometric = stage_overlap[s];
      const double effective = kept_effective[k];
      touches = effective > 0.0;
      law_overlap = touches ? effective : 0.0;
      lever_overlap = geometric;
      centres_coincide = false; // counted by the stage
    } else {
      const Vec3 separation{kept.sx[k], kept.sy[k], kept.sz[k]};
      const PairGeometry pg = pair_geometry(separation, radius_sum);
      centres_coincide = pg.coincident_centres;
      touches = squared_norm(separation) < radius_sum * radius_sum && pg.overlap > 0.0;
      normal = pg.normal;
      // Entries that do not touch run the law on a zero overlap, whose result is discarded.
      law_overlap = lever_overlap = touches ? pg.overlap : 0.0;
    }
    const ContactGeometry g{normal, law_overlap, contact_lever(ra, lever_overlap),
                            contact_lever(rb, lever_overlap)};
    BodyMotion motion_a, motion_b;
    double inverse_mass_a = 0.0, inverse_mass_b = 0.0; // read by the damping only
    if constexpr (Model::induced_overlap) {
      if constexpr (Model::needs.velocity) {
        const double vxj = vx[j], vyj = vy[j], vzj = vz[j];
        const double vxi = vx[i], vyi = vy[i], vzi = vz[i];
        motion_a.velocity = {pick_a(vxi, vxj), pick_a(vyi, vyj), pick_a(vzi, vzj)};
        motion_b.velocity = {pick_b(vxi, vxj), pick_b(vyi, vyj), pick_b(vzi, vzj)};
        if (affine) motion_b.velocity += flow * ((radius_sum - lever_overlap) * normal);
        const double inv_mass_j = inv_mass[j];
        inverse_mass_a = pick_a(inv_mass[i], inv_mass_j);
        inverse_mass_b = pick_b(inv_mass[i], inv_mass_j);
      }
      if constexpr (Model::needs.spin) {
        const double wxj = wx[j], wyj = wy[j], wzj = wz[j];
        const double wxi = wx[i], wyi = wy[i], wzi = wz[i];
        motion_a.spin = {pick_a(wxi, wxj), pick_a(wyi, wyj), pick_a(wzi, wzj)};
        motion_b.spin = {pick_b(wxi, wxj), pick_b(wyi, wyj), pick_b(wzi, wzj)};
      }
    } else {
      if constexpr (Model::needs.velocity) {
        // b's velocity stays zero: the law reads only a.velocity − b.velocity, and x − 0 = x.
        motion_a.velocity = {kept.dvx[k], kept.dvy[k], kept.dvz[k]};
        inverse_mass_a = kept.inverse_mass_a[k], inverse_mass_b = kept.inverse_mass_b[k];
      }
      if constexpr (Model::needs.spin) {
        motion_a.spin = {kept.wax[k], kept.way[k], kept.waz[k]};
        motion_b.spin = {kept.wbx[k], kept.wby[k], kept.wbz[k]};
      }
    }
    const double r_star = ra * rb / radius_sum;
    double m_star = 0.0;
    if constexpr (Model::needs.mass) m_star = 1.0 / (inverse_mass_a + inverse_mass_b);
    Vec3 spring{};
    if constexpr (Model::has_tangential) spring = {springs[k].x, springs[k].y, springs[k].z};
    double normal_state = 0.0;
    if constexpr (Model::keeps_normal_state) normal_state = normal_states[k];
    PairConstants pair = shared_pair;
    if constexpr (!one_material) {
      const std::uint32_t material_a = i_is_a ? material[i] : material[j];
      const std::uint32_t material_b = i_is_a ? material[j] : material[i];
      const std::size_t pair_index = material_a * material_count + material_b;
      pair = {pair_modulus[pair_index], pair_shear_modulus[pair_index],
              pair_damping[pair_index], pair_friction[pair_index],
              pair_rolling[pair_index], {pair_normal_0[pair_index], pair_normal_1[pair_index]}};
    }
    const ContactForce cf =
        Model::evaluate(g, motion_a, motion_b, r_star, m_star, pair, spring, normal_state, dt);
    if constexpr (Model::induced_overlap) kept_elastic[k] = touches ? cf.elastic_normal_force : 0.0;
    if constexpr (Model::has_tangential) {
      springs[k].x = touches ? spring.x : 0.0;
      springs[k].y = touches ? spring.y : 0.0;
      springs[k].z = touches ? spring.z : 0.0;
    }
    if constexpr (Model::keeps_normal_state) normal_states[k] = touches ? normal_state : 0.0;

    touching[k] = touches;
    coincident[k] = touches && centres_coincide;
    const double side = i_is_a ? 1.0 : -1.0; // exact: the b side gets −F to the bit
    const Vec3 force = side * cf.force_on_a;
    const Vec3 tangential_torque =
        cross((i_is_a ? g.lever_a : g.lever_b) * g.normal, cf.tangential_on_a);
    const Vec3 partner_torque =
        cross((i_is_a ? g.lever_b : g.lever_a) * g.normal, cf.tangential_on_a);
    fx[k] = force.x, fy[k] = force.y, fz[k] = force.z;
    if (recording) normal_force[k] = cf.normal_force;
    tx[k] = tangential_torque.x, ty[k] = tangential_torque.y, tz[k] = tangential_torque.z;
    px[k] = partner_torque.x, py[k] = partner_torque.y, pz[k] = partner_torque.z;
    if constexpr (Model::has_rolling) {
      const Vec3 rolling = side * cf.rolling_torque_on_a;
      rx[k] = rolling.x, ry[k] = rolling.y, rz[k] = rolling.z;
    }
  }
}

// The grains [first_grain, last_grain) of one contact block (ContactBlocks::start()): their
// items, and their springs when the model has them, are the spring slots from
// state.items.offsets[first_grain] on.
template <class Model>
void evaluate_batch(std::size_t first_grain, std::size_t last_grain, const Particles& p,
                    const MaterialTable& materials, ContactState& state, const NeighborList& list,
                    const Domain& domain, double dt, const MultiContactPass& mc,
                    ContactBatch& batch) {
  const std::size_t first_item = state.items.offsets[first_grain];
  batch.take(state.items, first_item, state.items.offsets[last_grain]);
  Vec3* first_spring = nullptr;
  if constexpr (Model::has_tangential) first_spring = state.grain_springs.data() + first_item;
  double* first_normal_state = nullptr;
  if constexpr (Model::keeps_normal_state)
    first_normal_state = state.grain_normal_states.data() + first_item;
  if constexpr (Model::induced_overlap)
    batch.keep_touching(p, *mc.rows, mc.lagged, mc.gap, first_spring, first_normal_state,
                        Model::needs.velocity, Model::needs.spin);
  else
    batch.keep_within_reach(p, domain,
                            {list.across.empty() ? nullptr : list.across.data() + first_grain,
                             state.items.offsets.data() + first_grain, last_grain - first_grain},
                            first_spring, first_normal_state, Model::needs.velocity,
                            Model::needs.spin);
  // Picked per batch: the rest of the loop is the same for one material or several.
  if (materials.size() == 1)
    evaluate_items<Model, true>(p, materials, dt, batch.kept.spring.data(),
                                batch.kept.normal_state.data(), mc, batch);
  else
    evaluate_items<Model, false>(p, materials, dt, batch.kept.spring.data(),
                                 batch.kept.normal_state.data(), mc, batch);
  batch.restore_kept(first_spring, first_normal_state, mc.lagged);
}

} // namespace mcdem
