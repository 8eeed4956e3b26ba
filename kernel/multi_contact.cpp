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

// One grain's candidate contact, seen from the grain: where it is and how hard it pushes.
struct GrainContact {
  Vec3 point;                  // relative to the grain's centre
  Vec3 inward_normal;          // m
  double source_scale;         // γ(1+ν)F/(2πE): 0 for a contact that carries no force
  double patch_radius_squared; // R*δ_eff: the squared floor of the distance from this source
  double* destination;         // the row slot of Σ_{k≠c} δ_{k→c}
  double sum = 0.0;
};

// Each unordered pair of contacts shares its distance and direction, so both directions of the
// pair are evaluated together: one square root and one reciprocal for two terms.
void induced_sums(const MultiContactInputs& in, const MultiContactSettings& settings,
                  MultiContactRows& rows, Tally& totals) {
  const Particles& p = in.particles;
  const NeighborList& list = in.list;
  const double gap = settings.gap;
  const Tally tally = parallel_tally(p.size(), [&](std::size_t i, Tally& t) {
    thread_local std::vector<GrainContact> contacts;
    contacts.clear();
    const double ri = p.radius[i];
    const Material& material = in.materials.material(p.material[i]);
    const double nu = material.poisson_ratio;
    const double compliance =
        laws::Boussinesq::compliance(settings.geometric_factor, material.youngs_modulus, nu);
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      if (!(rows.overlap[s] > -gap)) continue;
      const double force = rows.elastic_force[s] > 0.0 ? rows.elastic_force[s] : 0.0;
      const double r_star = effective_radius(ri, p.radius[list.partners[s]]);
      contacts.push_back({contact_lever(ri, rows.overlap[s]) * rows.normal[s], -rows.normal[s],
                          compliance * force, r_star * rows.effective_overlap[s],
                          &rows.induced_sum[s]});
    }
    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
      if (!(rows.wall_overlap[w] > -gap)) continue;
      const double force = rows.wall_elastic_force[w] > 0.0 ? rows.wall_elastic_force[w] : 0.0;
      const Vec3 towards_wall = -in.walls[list.walls[w]].normal;
      contacts.push_back({contact_lever(ri, rows.wall_overlap[w]) * towards_wall, -towards_wall,
                          compliance * force, ri * rows.wall_effective_overlap[w],
                          &rows.wall_induced_sum[w]});
    }
    const std::size_t n = contacts.size();
    for (std::size_t c = 0; c < n; ++c) {
      GrainContact& target = contacts[c];
      for (std::size_t k = c + 1; k < n; ++k) {
        GrainContact& other = contacts[k];
        if (target.source_scale == 0.0 && other.source_scale == 0.0) continue;
        const auto pair = laws::Boussinesq::ContactPair::of(
            target.point - other.point, other.inward_normal, target.inward_normal);
        laws::Boussinesq::Regularised flags;
        if (other.source_scale != 0.0)
          target.sum +=
              pair.induced_on_first(nu, other.source_scale, other.patch_radius_squared, flags);
        if (target.source_scale != 0.0)
          other.sum +=
              pair.induced_on_second(nu, target.source_scale, target.patch_radius_squared, flags);
        t.counts[distance_floor] += flags.distance;
        t.counts[denominator_floor] += flags.denominator;
      }
    }
    for (const GrainContact& c : contacts)
      *c.destination = c.sum;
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
      const TargetOverlap target = wall_target_overlap(rows, w);
      const double modulus =
          in.materials.pair(p.material[i], in.walls[list.walls[w]].material).effective_modulus;
      update(rows.wall_effective_overlap[w], rows.wall_elastic_force[w], target.overlap,
             target.induced, modulus, ri);
    }
  });
}

} // namespace

void multi_contact_overlaps(const MultiContactInputs& in, const MultiContactSettings& settings,
                            MultiContactRows& rows, MultiContactReport& report) {
  Tally totals;
  int sweeps = 0;
  if (settings.coupling == Coupling::lagged) {
    induced_sums(in, settings, rows, totals);
    sweeps = 1;
  } else {
    const bool relax = settings.relaxation != 1.0;
    Tally last;
    do {
      induced_sums(in, settings, rows, totals);
      last = effective_overlaps(in, settings, rows, relax);
      ++sweeps;
    } while (sweeps < settings.max_sweeps && !(last.maxima[residual] <= settings.tolerance));
    report.residual = last.maxima[residual];
    report.largest_induced = last.maxima[induced];
  }
  report.sweeps = sweeps;
  report.distance_floors = totals.counts[distance_floor];
  report.denominator_floors = totals.counts[denominator_floor];
}

} // namespace mcdem
