#include "overlap_relaxation.hpp"

#include "kernel/cell_grid.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/parallel.hpp"
#include "kernel/space_filling_order.hpp"

#include <algorithm>
#include <cmath>

namespace mcdem {

namespace {

// Bitzek et al.'s parameters (α_start 0.1, N_min 5; FIRE 2.0's 0.25 and 20 took twice the
// iterations on these packings). Steps are in units where a grain's mass is its radius: the
// contact frequency is then ω² ≈ 1.5 √(δ/2r) per contact, and a step of 1 keeps the stiffest
// grain of a dense packing inside Verlet's ω dt < 2 (a longest step of 2 went unstable).
constexpr double step_growth = 1.1, step_shrink = 0.5, mixing_start = 0.1, mixing_decay = 0.99;
constexpr double first_step = 0.1, longest_step = 1.0, shortest_step = 0.02;
constexpr std::uint64_t delay_iterations = 5;
// No grain moves more than this fraction of its radius per iteration: random initial states
// overlap by up to a diameter, and their first forces would otherwise throw grains across the
// box before FIRE has learnt its step.
constexpr double largest_move = 0.1;
// Grains per block of the sums: fixed, so the sums have the same bits for any thread count.
constexpr std::size_t block = 1024;
// Row entries evaluated before they are summed.
constexpr std::uint32_t chunk = 16;

// What FIRE needs of one force evaluation, summed over the grains.
struct Sums {
  double power = 0.0;                // Σ F·v
  double force_squared = 0.0;        // Σ |F|²
  double speed_squared = 0.0;        // Σ |v|²
  double power_per_mass = 0.0;       // Σ F·v / m
  double acceleration_squared = 0.0; // Σ |F/m|²
  double contact_force = 0.0;        // Σ |f| over contacts, each pair twice
  double contacts = 0.0;             // contacts, each pair twice
  double largest_overlap = 0.0;      // max δ / (r_i + r_j), walls as δ / 2r
  double pair_contacts = 0.0;        // grain pairs in contact, each twice
  double pair_overlap = 0.0;         // Σ δ / r̄ over them, r̄ = (r_i + r_j) / 2

  void add(const Sums& o) {
    power += o.power, force_squared += o.force_squared, speed_squared += o.speed_squared;
    power_per_mass += o.power_per_mass, acceleration_squared += o.acceleration_squared;
    contact_force += o.contact_force, contacts += o.contacts;
    pair_contacts += o.pair_contacts, pair_overlap += o.pair_overlap;
    largest_overlap = std::max(largest_overlap, o.largest_overlap);
  }
};

// Net Hertz force on each grain without the material factor (4/3) E*, f = δ √(R* δ), and the
// sums over them, in one pass: each block of grains adds its own, the blocks in order. The
// loop runs over grains and does a block at its first grain: there are fewer blocks than
// parallel_for's threshold, grains are not, and its static schedule spreads the block starts
// evenly over the threads.
Sums evaluate_forces(Particles& p, const std::vector<Wall>& walls, const NeighborList& list) {
  const std::size_t n = p.size(), blocks = (n + block - 1) / block;
  std::vector<Sums> partial(blocks);
  parallel_for(n, [&](std::size_t first) {
    if (first % block != 0) return;
    const std::size_t b = first / block;
    Sums sums;
    for (std::size_t i = b * block; i < std::min(n, b * block + block); ++i) {
      const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
      double fx = 0.0, fy = 0.0, fz = 0.0;
      // The row goes in chunks: first every entry's force, independent of the others, then the
      // sums in row order, with no branch on whether a partner touches (about half do, at
      // random, and the mispredictions cost more than evaluating all). A partner out of reach
      // gives zeros, which add nothing, so the sums are those of the touching pairs alone.
      for (std::uint32_t start = list.offsets[i]; start < list.offsets[i + 1]; start += chunk) {
        const std::uint32_t count = std::min<std::uint32_t>(chunk, list.offsets[i + 1] - start);
        double along_x[chunk], along_y[chunk], along_z[chunk], magnitude[chunk], depth[chunk];
        for (std::uint32_t k = 0; k < count; ++k) {
          const std::uint32_t j = list.partners[start + k];
          const double dx = p.x[j] - xi, dy = p.y[j] - yi, dz = p.z[j] - zi;
          const double reach = ri + p.radius[j];
          const double squared = dx * dx + dy * dy + dz * dz;
          const double distance = std::sqrt(squared);
          const double overlap = squared < reach * reach ? reach - distance : 0.0;
          const double force = overlap * std::sqrt(ri * p.radius[j] / reach * overlap);
          // Coincident centres have no normal; the other contacts move them apart.
          const double scale = distance > 0.0 ? force / distance : 0.0;
          along_x[k] = scale * dx, along_y[k] = scale * dy, along_z[k] = scale * dz;
          magnitude[k] = force, depth[k] = overlap / reach;
        }
        for (std::uint32_t k = 0; k < count; ++k) {
          const double touching = depth[k] > 0.0 ? 1.0 : 0.0;
          fx -= along_x[k], fy -= along_y[k], fz -= along_z[k];
          sums.contact_force += magnitude[k];
          sums.contacts += touching;
          sums.largest_overlap = std::max(sums.largest_overlap, depth[k]);
          sums.pair_contacts += touching;
          sums.pair_overlap += 2.0 * depth[k];
        }
      }
      for (std::uint32_t s = list.wall_offsets[i]; s < list.wall_offsets[i + 1]; ++s) {
        const Wall& wall = walls[list.walls[s]];
        const double overlap = ri - wall.signed_distance({xi, yi, zi});
        if (overlap <= 0.0) continue;
        const double force = overlap * std::sqrt(ri * overlap);
        fx += force * wall.normal.x, fy += force * wall.normal.y, fz += force * wall.normal.z;
        sums.contact_force += force;
        sums.contacts += 1.0;
        sums.largest_overlap = std::max(sums.largest_overlap, overlap / (2.0 * ri));
      }
      p.fx[i] = fx, p.fy[i] = fy, p.fz[i] = fz;
      const double vx = p.vx[i], vy = p.vy[i], vz = p.vz[i], inverse_mass = 1.0 / ri;
      const double force_squared = fx * fx + fy * fy + fz * fz;
      const double power = fx * vx + fy * vy + fz * vz;
      sums.power += power;
      sums.force_squared += force_squared;
      sums.speed_squared += vx * vx + vy * vy + vz * vz;
      sums.power_per_mass += power * inverse_mass;
      sums.acceleration_squared += force_squared * inverse_mass * inverse_mass;
    }
    partial[b] = sums;
  });
  Sums total;
  for (const Sums& s : partial)
    total.add(s);
  return total;
}

} // namespace

RelaxationReport relax_overlaps(Particles& p, const std::vector<Wall>& walls,
                                const RelaxationSettings& settings) {
  const std::size_t n = p.size();
  RelaxationReport report;
  for (auto* v : {&p.vx, &p.vy, &p.vz})
    std::fill(v->begin(), v->end(), 0.0);
  if (n == 0) {
    report.converged = report.loose = true;
    return report;
  }
  // Ordered once: within one relaxation a grain moves a few radii at most, so its partners
  // stay near it in memory, and reordering at every rebuild would cost more than the force
  // evaluations between rebuilds while the first overlaps are pushed apart.
  p.permute(space_filling_order(p));
  CellGrid grid;
  AlignedVector<double> x_at_rebuild, y_at_rebuild, z_at_rebuild;
  const auto rebuild = [&] {
    x_at_rebuild = p.x, y_at_rebuild = p.y, z_at_rebuild = p.z;
    ++report.rebuilds;
    return build_neighbor_list(p, walls, settings.skin, grid);
  };
  NeighborList list = rebuild();
  Sums sums = evaluate_forces(p, walls, list);

  double step = first_step, mixing = mixing_start;
  std::uint64_t descending = 0; // iterations since the power last turned negative
  const double half_skin_squared = 0.25 * settings.skin * settings.skin;
  for (;; ++report.iterations) {
    if (sums.largest_overlap <= settings.loose_overlap) {
      report.converged = report.loose = true;
      report.residual = 0.0;
      break;
    }
    const double mean_contact_force = sums.contact_force / sums.contacts;
    report.residual = std::sqrt(sums.force_squared / static_cast<double>(n)) / mean_contact_force;
    if (report.residual <= settings.force_tolerance) {
      report.converged = true;
      break;
    }
    if (report.iterations >= settings.max_iterations) break;

    const bool downhill = sums.power > 0.0;
    if (downhill) {
      if (++descending > delay_iterations) {
        step = std::min(step * step_growth, longest_step);
        mixing *= mixing_decay;
      }
    } else {
      descending = 0;
      if (report.iterations > delay_iterations) step = std::max(step * step_shrink, shortest_step);
      mixing = mixing_start;
    }
    // |v + dt F/m|, the speed after the Euler kick, from the sums.
    const double speed_squared = downhill ? sums.speed_squared + 2.0 * step * sums.power_per_mass +
                                                step * step * sums.acceleration_squared
                                          : step * step * sums.acceleration_squared;
    const double force_norm = std::sqrt(sums.force_squared);
    const double steer =
        force_norm > 0.0 ? mixing * std::sqrt(std::max(speed_squared, 0.0)) / force_norm : 0.0;
    const double keep = 1.0 - mixing;
    const double moved = parallel_max(n, [&](std::size_t i) {
      double vx = p.vx[i], vy = p.vy[i], vz = p.vz[i];
      const double r = p.radius[i];
      if (!downhill) {
        // FIRE 2.0: step back half a step on overshoot, then restart from rest.
        p.x[i] -= 0.5 * step * vx, p.y[i] -= 0.5 * step * vy, p.z[i] -= 0.5 * step * vz;
        vx = vy = vz = 0.0;
      }
      const double kick = step / r;
      vx += kick * p.fx[i], vy += kick * p.fy[i], vz += kick * p.fz[i];
      vx = keep * vx + steer * p.fx[i], vy = keep * vy + steer * p.fy[i],
      vz = keep * vz + steer * p.fz[i];
      const double travel = step * std::sqrt(vx * vx + vy * vy + vz * vz);
      if (travel > largest_move * r) {
        const double scale = largest_move * r / travel;
        vx *= scale, vy *= scale, vz *= scale;
      }
      p.vx[i] = vx, p.vy[i] = vy, p.vz[i] = vz;
      p.x[i] += step * vx, p.y[i] += step * vy, p.z[i] += step * vz;
      const double dx = p.x[i] - x_at_rebuild[i], dy = p.y[i] - y_at_rebuild[i],
                   dz = p.z[i] - z_at_rebuild[i];
      return dx * dx + dy * dy + dz * dz;
    });
    if (moved > half_skin_squared) list = rebuild();
    sums = evaluate_forces(p, walls, list);
  }
  report.coordination = sums.pair_contacts / static_cast<double>(n);
  report.mean_overlap = sums.pair_contacts > 0.0 ? sums.pair_overlap / sums.pair_contacts : 0.0;
  for (auto* v : {&p.vx, &p.vy, &p.vz})
    std::fill(v->begin(), v->end(), 0.0);
  return report;
}

} // namespace mcdem
