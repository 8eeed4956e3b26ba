#pragma once
// Stage two of the contact loop: every grain, in parallel, sums the forces and torques of its
// own contacts in the fixed order of its row (grains by index, then walls) and writes only its
// own force, torque, springs and counts. With the multiple-contact model the overlaps come from
// the induced-displacement stage (kernel/multi_contact); otherwise they are computed here from
// the positions, so the classical model reads nothing it does not use.
#include "kernel/contact_batch.hpp"
#include "kernel/contact_force_record.hpp"
#include "kernel/contact_lever.hpp"
#include "kernel/contact_loop.hpp"
#include "kernel/contact_state.hpp"
#include "kernel/materials.hpp"
#include "kernel/multi_contact.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/pair_geometry.hpp"
#include "kernel/parallel.hpp"
#include "kernel/particles.hpp"
#include "kernel/stage_timer.hpp"
#include "kernel/tuning.hpp"
#include "kernel/wall_loads.hpp"
#include "kernel/walls.hpp"

#include <algorithm>
#include <vector>

namespace mcdem {

// One compiled contact loop: Model is a ContactModel (kernel/model/contact_model.hpp). Whether
// every pair has the same constants, and the multiple-contact coupling, are read at run time.
template <class Model> class ContactForces {
public:
  static ContactReport evaluate(Particles& p, std::vector<Wall>& walls,
                                const MaterialTable& materials, const NeighborList& list,
                                ContactState& state, const ForceSettings& settings,
                                ContactForceRecord* record) {
    ContactReport report;
    if constexpr (Model::induced_overlap) {
      const StageScope stage(Stage::multi_contact);
      const MultiContactInputs in{p, walls, materials, list, settings.domain};
      Model::Overlap::template overlaps<typename Model::Normal>(in, settings.multi_contact,
                                                                state.multi, report.multi);
    }
    MultiContactPass mc;
    if constexpr (Model::induced_overlap)
      mc = {&state.multi, settings.multi_contact.gap,
            settings.domain.deforming() ? &settings.domain.gradient : nullptr,
            settings.multi_contact.coupling == Coupling::lagged};
    // Each block records its own contacts; joined in block order they are in grain order.
    const ContactBlocks blocks(p.size());
    std::vector<ContactForceRecord> block_records;
    if (record) block_records.resize(blocks.count());
    // Each block sums its contacts' virial, and the blocks are added in block order.
    std::vector<Virial> block_virials;
    if (settings.virial) block_virials.resize(blocks.count());
    WallLoads wall_loads(blocks.count(), walls.size());
    const Tally tally = parallel_tally_ranges(
        p.size(), blocks.grains(), [&](std::size_t first, std::size_t last, Tally& t) {
          static thread_local ContactBatch batch;
          static thread_local std::vector<GrainSums> block;
          ContactForceRecord* block_record = record ? &block_records[blocks.index(first)] : nullptr;
          block.assign(last - first, GrainSums{});
          batch.recording = block_record != nullptr;
          for (std::size_t run = first; run < last; run += batch_grains) {
            const std::size_t run_end = std::min(run + batch_grains, last);
            evaluate_batch<Model>(run, run_end, p, materials, state, list, settings.domain,
                                  settings.dt, mc, batch);
            if (block_record) record_batch(batch, p, mc, *block_record);
            if (settings.virial) add_pair_virial(batch, p, mc, block_virials[blocks.index(first)]);
            add_batch(batch, first, last, mc, block.data(), t);
          }
          for (std::size_t i = first; i < last; ++i)
            finish_grain(i, block[i - first], p, walls, materials, list, state, settings,
                         block_record, wall_loads, blocks.index(first), t);
          if (settings.virial)
            add_wall_virial(first, last, p, walls, list, state, block_virials[blocks.index(first)]);
        });
    for (const Virial& v : block_virials)
      report.virial += v;
    if (record) record->join(block_records);
    report.coincident_centres = tally.counts[coincident];
    if (Model::induced_overlap && mc.lagged) {
      report.multi.residual = tally.maxima[residual];
      report.multi.largest_induced = tally.maxima[induced];
    }
    wall_loads.total(walls);
    return report;
  }

private:
  enum TallySlot { coincident = 0 };
  enum MaxSlot { residual = 0, induced = 1 }; // lagged multiple-contact only
  static constexpr std::size_t batch_grains = tuning::contact_batch_grains;

  struct GrainSums {
    Vec3 force, torque;
    std::uint32_t touching_grains = 0;
  };

  // Adds the batch's contacts to the block's grains in item order (so in a fixed order for each
  // grain): the row's grain gets what the item holds, a partner in the block the opposite force,
  // its own tangential torque and the opposite rolling torque. The block is a restrict parameter
  // so that its stores do not make GCC reload the batch's arrays.
  static void add_batch(const ContactBatch& batch, std::size_t block_first, std::size_t block_last,
                        const MultiContactPass& mc, GrainSums* __restrict block, Tally& t) {
    if (Model::induced_overlap && mc.lagged)
      note_lagged_entries(batch, block_first, block_last, *mc.rows, t);
    std::uint64_t coincident_centres = 0;
    for (std::size_t k = 0; k < batch.kept.size; ++k) {
      if (!batch.forces.touching[k]) continue;
      const Vec3 force{batch.forces.fx[k], batch.forces.fy[k], batch.forces.fz[k]};
      GrainSums& row = block[batch.kept.grain[k] - block_first];
      row.force += force;
      row.torque += Vec3{batch.forces.tx[k], batch.forces.ty[k], batch.forces.tz[k]};
      if constexpr (Model::has_rolling)
        row.torque += Vec3{batch.forces.rx[k], batch.forces.ry[k], batch.forces.rz[k]};
      ++row.touching_grains;
      coincident_centres += batch.forces.coincident[k];
      const std::size_t j = batch.kept.partner[k];
      if (j < block_first || j >= block_last) continue;
      GrainSums& partner = block[j - block_first];
      partner.force -= force;
      partner.torque += Vec3{batch.forces.px[k], batch.forces.py[k], batch.forces.pz[k]};
      if constexpr (Model::has_rolling)
        partner.torque -= Vec3{batch.forces.rx[k], batch.forces.ry[k], batch.forces.rz[k]};
      ++partner.touching_grains;
      coincident_centres += batch.forces.coincident[k];
    }
    t.counts[coincident] += coincident_centres;
  }

  // Each touching pair of the batch at its lower grain, with the geometry the law saw: the
  // normal force is the loop's −N n to the bit, the tangential force the rest of the loop's
  // total, so that the two add up to it to rounding.
  static void record_batch(const ContactBatch& batch, const Particles& p,
                           const MultiContactPass& mc, ContactForceRecord& out) {
    for (std::size_t k = 0; k < batch.kept.size; ++k) {
      const std::uint32_t i = batch.kept.grain[k], j = batch.kept.partner[k];
      if (!batch.forces.touching[k] || j < i) continue; // the partner's row records it
      Vec3 normal;
      double geometric, law_overlap;
      if constexpr (Model::induced_overlap) {
        const std::uint32_t s = batch.kept.entry[k];
        normal = mc.rows->normal[s];
        geometric = mc.rows->overlap[s];
        law_overlap = batch.kept.effective[k];
      } else {
        const KeptPairs& pairs = batch.kept.pairs;
        const PairGeometry pg =
            pair_geometry({pairs.sx[k], pairs.sy[k], pairs.sz[k]}, pairs.ra[k] + pairs.rb[k]);
        normal = pg.normal;
        geometric = law_overlap = pg.overlap;
      }
      const Vec3 force{batch.forces.fx[k], batch.forces.fy[k], batch.forces.fz[k]};
      const Vec3 normal_force = -batch.forces.normal_force[k] * normal;
      out.grain_contacts.push_back({i, j,
                                    p.position(i) + contact_lever(p.radius[i], geometric) * normal,
                                    normal_force, force - normal_force, geometric, law_overlap});
    }
  }

  // Σ (x_b − x_a) ⊗ F_a over the batch's touching pairs, each once (at its lower grain), with the
  // separation the law saw. Summed in a local copy, which stays in registers: added to `out` in
  // memory, each pair waited on the last one's stores. The order of the additions is the same.
  static void add_pair_virial(const ContactBatch& batch, const Particles& p,
                              const MultiContactPass& mc, Virial& out) {
    Virial sum = out;
    for (std::size_t k = 0; k < batch.kept.size; ++k) {
      const std::uint32_t i = batch.kept.grain[k], j = batch.kept.partner[k];
      if (!batch.forces.touching[k] || j < i) continue;
      Vec3 separation;
      if constexpr (Model::induced_overlap) {
        const std::uint32_t s = batch.kept.entry[k];
        separation = (p.radius[i] + p.radius[j] - mc.rows->overlap[s]) * mc.rows->normal[s];
      } else {
        const KeptPairs& pairs = batch.kept.pairs;
        separation = {pairs.sx[k], pairs.sy[k], pairs.sz[k]};
      }
      sum.add(separation, {batch.forces.fx[k], batch.forces.fy[k], batch.forces.fz[k]});
    }
    out = sum;
  }

  // Σ (x_c − x_i) ⊗ F_i over the block's grain–wall contacts.
  static void add_wall_virial(std::size_t first, std::size_t last, const Particles& p,
                              const std::vector<Wall>& walls, const NeighborList& list,
                              const ContactState& state, Virial& out) {
    for (std::size_t i = first; i < last; ++i)
      for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
        const Vec3& force = state.wall_forces[w];
        if (force == Vec3{}) continue;
        const Wall& wall = walls[list.walls[w]];
        double geometric;
        if constexpr (Model::induced_overlap)
          geometric = state.multi.wall_overlap[w];
        else
          geometric = p.radius[i] - wall.signed_distance(p.position(i));
        out.add(-contact_lever(p.radius[i], geometric) * wall.normal, force);
      }
  }

  // Under lagged multiple-contact coupling each taken item's δ_eff and elastic force (0 for one
  // that does not touch) go to its entry and, for a partner in the block, to the twin entry: the
  // next step's sums read them.
  static void note_lagged_entries(const ContactBatch& batch, std::size_t block_first,
                                  std::size_t block_last, MultiContactRows& rows, Tally& t) {
    const ItemRun& items = batch.taken;
    for (std::size_t k = 0; k < items.size; ++k) {
      const std::uint32_t s = items.entry[k];
      t.note_maximum(residual, batch.overlaps.overlap_change[k]);
      t.note_maximum(induced, batch.overlaps.induced[k]);
      rows.effective_overlap[s] = batch.overlaps.effective[k];
      rows.elastic_force[s] = batch.overlaps.elastic[k];
      const std::size_t j = items.partner[k];
      if (j >= block_first && j < block_last) {
        rows.effective_overlap[rows.mirror[s]] = batch.overlaps.effective[k];
        rows.elastic_force[rows.mirror[s]] = batch.overlaps.elastic[k];
      }
    }
  }

  // Lagged coupling: δ_eff from the sums of this step's geometry and last step's forces.
  static void track_lagged_change(double& effective, const TargetOverlap& target, double radius,
                                  Tally& t) {
    t.note_maximum(residual, std::abs(target.overlap - effective) / radius);
    t.note_maximum(induced, target.induced);
    effective = target.overlap;
  }

  static BodyMotion motion_of(const Particles& p, std::size_t i) {
    BodyMotion m;
    if constexpr (Model::needs.velocity) m.velocity = p.velocity(i);
    if constexpr (Model::needs.spin) m.spin = p.spin(i);
    return m;
  }

  // Without friction there are no springs, and the law gets a scratch one it ignores.
  static Vec3& spring_at(AlignedVector<Vec3>& springs, std::uint32_t entry, Vec3& unused) {
    if constexpr (Model::has_tangential) return springs[entry];
    return unused;
  }

  static void forget(Vec3& spring) {
    if constexpr (Model::has_tangential) spring = Vec3{};
  }

  // Likewise the normal law's value per contact, for a law that keeps one.
  static double& normal_state_at(AlignedVector<double>& states, std::uint32_t entry,
                                 double& unused) {
    if constexpr (Model::keeps_normal_state) return states[entry];
    return unused;
  }

  // The grain's wall contacts, then its totals: written only by this grain, and its loads on the
  // walls, to its block's row.
  static void finish_grain(std::size_t i, const GrainSums& sums, Particles& p,
                           const std::vector<Wall>& walls, const MaterialTable& materials,
                           const NeighborList& list, ContactState& state,
                           const ForceSettings& settings, ContactForceRecord* record,
                           WallLoads& wall_loads, std::size_t block_index, Tally& t) {
    Vec3 unused_spring;
    double unused_normal_state = 0.0;
    const Vec3 xi = p.position(i);
    const double ri = p.radius[i];
    const BodyMotion motion_i = motion_of(p, i);
    Vec3 force = sums.force, torque = sums.torque;
    std::uint32_t touching_walls = 0;
    [[maybe_unused]] MultiContactRows& rows = state.multi;
    [[maybe_unused]] const double gap = settings.multi_contact.gap;
    const bool lagged =
        Model::induced_overlap && settings.multi_contact.coupling == Coupling::lagged;

    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
      const Wall& wall = walls[list.walls[w]];
      Vec3& spring = spring_at(state.wall_springs, w, unused_spring);
      double& normal_state = normal_state_at(state.wall_normal_states, w, unused_normal_state);
      double geometric, overlap;
      if constexpr (Model::induced_overlap) {
        geometric = rows.wall_overlap[w];
        if (lagged) {
          if (geometric > -gap)
            track_lagged_change(rows.wall_effective_overlap[w], wall_target_overlap(rows, w), ri,
                                t);
          else
            rows.wall_effective_overlap[w] = geometric;
          rows.wall_elastic_force[w] = 0.0; // set below when the grain touches
        }
        overlap = rows.wall_effective_overlap[w];
      } else {
        geometric = overlap = ri - wall.signed_distance(xi);
      }
      if (!(overlap > 0.0)) {
        forget(spring);
        if constexpr (Model::keeps_normal_state) normal_state = 0.0;
        state.wall_forces[w] = Vec3{};
        continue;
      }
      const ContactGeometry g{-wall.normal, overlap, contact_lever(ri, geometric), 0.0};
      const BodyMotion wall_motion{wall.velocity, Vec3{}};
      const ContactForce cf = Model::evaluate(g, motion_i, wall_motion, ri, 1.0 / p.inv_mass[i],
                                              materials.pair(p.material[i], wall.material), spring,
                                              normal_state, settings.dt);
      if (lagged) rows.wall_elastic_force[w] = cf.elastic_normal_force;
      force += cf.force_on_a;
      torque += cross(g.lever_a * g.normal, cf.tangential_on_a);
      if constexpr (Model::has_rolling) torque += cf.rolling_torque_on_a;
      state.wall_forces[w] = cf.force_on_a;
      wall_loads.add(block_index, list.walls[w], wall, xi, ri, cf.force_on_a);
      if (record) {
        const Vec3 normal_force = -cf.normal_force * g.normal;
        record->wall_contacts.push_back({static_cast<std::uint32_t>(i), list.walls[w],
                                         xi + g.lever_a * g.normal, normal_force,
                                         cf.force_on_a - normal_force, geometric, overlap});
      }
      ++touching_walls;
    }

    const double mass = 1.0 / p.inv_mass[i];
    p.fx[i] = force.x + mass * settings.gravity.x;
    p.fy[i] = force.y + mass * settings.gravity.y;
    p.fz[i] = force.z + mass * settings.gravity.z;
    p.tx[i] = torque.x, p.ty[i] = torque.y, p.tz[i] = torque.z;
    state.grain_contacts[i] = sums.touching_grains;
    state.wall_contacts[i] = touching_walls;
  }
};

} // namespace mcdem
