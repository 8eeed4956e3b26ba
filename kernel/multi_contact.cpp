#include "multi_contact.hpp"

#include "contact_lever.hpp"
#include "laws/boussinesq.hpp"
#include "laws/hertz.hpp"
#include "pair_geometry.hpp"
#include "parallel.hpp"

#include <cmath>

namespace mcdem {

std::string to_string(Coupling coupling) {
  return coupling == Coupling::lagged ? "lagged" : "iterated";
}

namespace {

enum TallySlot { coincident = 0, distance_floor = 1, denominator_floor = 2 };
enum MaxSlot { residual = 0, induced = 1 };

// A contact of the grain seen from the grain: where it is and how hard it pushes.
struct SourceContact {
  Vec3 point;         // relative to the grain's centre
  Vec3 inward_normal; // m_k
  double force;       // F_k, elastic normal force of the last sweep
  double patch_radius;
  std::uint32_t entry; // grain entry, or walls offset by the grain-entry count
};

double effective_radius(double a, double b) {
  return a * b / (a + b);
}

} // namespace

void multi_contact_geometry(const MultiContactInputs& in, MultiContactRows& rows,
                            MultiContactReport& report) {
  const Particles& p = in.particles;
  const NeighborList& list = in.list;
  const Tally tally = parallel_tally(p.size(), [&](std::size_t i, Tally& t) {
    const Vec3 xi = p.position(i);
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      const std::uint32_t j = list.partners[s];
      const bool i_is_a = i < j;
      const std::size_t a = i_is_a ? i : j, b = i_is_a ? j : i;
      const PairGeometry g =
          pair_geometry(p.position(b) - p.position(a), p.radius[a] + p.radius[b]);
      rows.normal[s] = i_is_a ? g.normal : -g.normal;
      rows.overlap[s] = g.overlap;
      t.counts[coincident] += g.coincident_centres;
    }
    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w)
      rows.wall_overlap[w] = p.radius[i] - in.walls[list.walls[w]].signed_distance(xi);
  });
  report.coincident_centres = tally.counts[coincident];
}

namespace {

void induced_sums(const MultiContactInputs& in, const MultiContactSettings& settings,
                  MultiContactRows& rows, Tally& totals) {
  const Particles& p = in.particles;
  const NeighborList& list = in.list;
  const double gap = settings.gap;
  const std::uint32_t wall_entry_base = static_cast<std::uint32_t>(list.partners.size());
  const Tally tally = parallel_tally(p.size(), [&](std::size_t i, Tally& t) {
    thread_local std::vector<SourceContact> sources;
    sources.clear();
    const double ri = p.radius[i];
    const Material& material = in.materials.material(p.material[i]);
    const double compliance = laws::Boussinesq::compliance(
        settings.geometric_factor, material.youngs_modulus, material.poisson_ratio);
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      if (!(rows.overlap[s] > -gap) || !(rows.elastic_force[s] > 0.0)) continue;
      const double r_star = effective_radius(ri, p.radius[list.partners[s]]);
      sources.push_back({contact_lever(ri, rows.overlap[s]) * rows.normal[s], -rows.normal[s],
                         rows.elastic_force[s],
                         laws::Hertz::contact_radius(r_star, rows.effective_overlap[s]), s});
    }
    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
      if (!(rows.wall_overlap[w] > -gap) || !(rows.wall_elastic_force[w] > 0.0)) continue;
      const Vec3 towards_wall = -in.walls[list.walls[w]].normal;
      sources.push_back({contact_lever(ri, rows.wall_overlap[w]) * towards_wall, -towards_wall,
                         rows.wall_elastic_force[w],
                         laws::Hertz::contact_radius(ri, rows.wall_effective_overlap[w]),
                         wall_entry_base + w});
    }
    const auto sum_at = [&](std::uint32_t entry, const Vec3& point, const Vec3& inward) {
      double sum = 0.0;
      for (const SourceContact& k : sources) {
        if (k.entry == entry) continue;
        laws::Boussinesq::Regularised flags;
        sum += laws::Boussinesq::induced_overlap(compliance, material.poisson_ratio, k.force,
                                                 k.inward_normal, inward, point - k.point,
                                                 k.patch_radius, flags);
        t.counts[distance_floor] += flags.distance;
        t.counts[denominator_floor] += flags.denominator;
      }
      return sum;
    };
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      if (!(rows.overlap[s] > -gap)) continue;
      rows.induced_sum[s] =
          sum_at(s, contact_lever(ri, rows.overlap[s]) * rows.normal[s], -rows.normal[s]);
    }
    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
      if (!(rows.wall_overlap[w] > -gap)) continue;
      const Vec3 towards_wall = -in.walls[list.walls[w]].normal;
      rows.wall_induced_sum[w] =
          sum_at(wall_entry_base + w, contact_lever(ri, rows.wall_overlap[w]) * towards_wall,
                 -towards_wall);
    }
  });
  totals.counts[distance_floor] += tally.counts[distance_floor];
  totals.counts[denominator_floor] += tally.counts[denominator_floor];
}

// δ_eff = δ_L + S_a + S_b (canonical order), relaxed towards that target, and its Hertz force.
// Returns the largest change relative to the grain radius and the largest induced term.
Tally effective_overlaps(const MultiContactInputs& in, const MultiContactSettings& settings,
                         MultiContactRows& rows, bool relax) {
  const Particles& p = in.particles;
  const NeighborList& list = in.list;
  const double gap = settings.gap;
  const double omega = settings.relaxation;
  return parallel_tally(p.size(), [&](std::size_t i, Tally& t) {
    const double ri = p.radius[i];
    const auto update = [&](double& effective, double& force, double target, double induced,
                            double effective_modulus, double r_star) {
      const double previous = effective;
      effective = relax ? previous + omega * (target - previous) : target;
      const double change = std::abs(effective - previous) / ri;
      if (!(change <= t.maxima[residual])) t.maxima[residual] = change; // NaN propagates
      if (induced > t.maxima[MaxSlot::induced]) t.maxima[MaxSlot::induced] = induced;
      force = effective > 0.0 ? laws::Hertz::elastic_force(effective_modulus,
                                                           std::sqrt(r_star * effective), effective)
                              : 0.0;
    };
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      if (!(rows.overlap[s] > -gap)) {
        rows.effective_overlap[s] = rows.overlap[s];
        rows.elastic_force[s] = 0.0;
        continue;
      }
      const std::uint32_t j = list.partners[s];
      const double own = rows.induced_sum[s], partner = rows.induced_sum[rows.mirror[s]];
      const double induced = i < j ? own + partner : partner + own;
      const double modulus = in.materials.pair(p.material[i], p.material[j]).effective_modulus;
      update(rows.effective_overlap[s], rows.elastic_force[s], rows.overlap[s] + induced, induced,
             modulus, effective_radius(ri, p.radius[j]));
    }
    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
      if (!(rows.wall_overlap[w] > -gap)) {
        rows.wall_effective_overlap[w] = rows.wall_overlap[w];
        rows.wall_elastic_force[w] = 0.0;
        continue;
      }
      const double induced = rows.wall_induced_sum[w];
      const double modulus =
          in.materials.pair(p.material[i], in.walls[list.walls[w]].material).effective_modulus;
      update(rows.wall_effective_overlap[w], rows.wall_elastic_force[w],
             rows.wall_overlap[w] + induced, induced, modulus, ri);
    }
  });
}

} // namespace

void multi_contact_overlaps(const MultiContactInputs& in, const MultiContactSettings& settings,
                            MultiContactRows& rows, MultiContactReport& report) {
  Tally totals;
  const bool iterate = settings.coupling == Coupling::iterated;
  const int max_sweeps = iterate ? settings.max_sweeps : 1;
  const bool relax = iterate && settings.relaxation != 1.0;
  int sweeps = 0;
  Tally last;
  do {
    induced_sums(in, settings, rows, totals);
    last = effective_overlaps(in, settings, rows, relax);
    ++sweeps;
  } while (sweeps < max_sweeps && !(last.maxima[residual] <= settings.tolerance));
  report.sweeps = sweeps;
  report.residual = last.maxima[residual];
  report.largest_induced = last.maxima[induced];
  report.distance_floors = totals.counts[distance_floor];
  report.denominator_floors = totals.counts[denominator_floor];
}

} // namespace mcdem
