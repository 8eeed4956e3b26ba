#include "multi_contact.hpp"

#include "contact_lever.hpp"
#include "laws/boussinesq.hpp"
#include "laws/hertz.hpp"
#include "pair_geometry.hpp"
#include "parallel.hpp"

#include <algorithm>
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

namespace {

// One grain's candidate contacts as structure of arrays, seen from the grain: where each is
// (relative to the centre), its inward normal m, how hard it pushes, and where its sum goes.
struct GrainContacts {
  std::vector<double> px, py, pz, mx, my, mz;
  std::vector<double> source_scale;  // γ(1+ν)F/(2πE): 0 for a contact that carries no force
  std::vector<double> inverse_floor; // 1/a of the source's contact radius, ∞ without force
  std::vector<double> sum;           // Σ_{k≠c} δ_{k→c}
  std::vector<double*> destination;  // the row slot the sum goes to
  // Per target: the term from each later contact and the pair's geometry, for the serial pass.
  std::vector<double> term_on_target, inverse_distance, u_dot_target, u_dot_source;

  // Room for up to `capacity` contacts; vectors only grow, so a warm thread never allocates.
  void start(std::size_t capacity) {
    count = 0;
    if (px.size() >= capacity) return;
    for (auto* v : {&px, &py, &pz, &mx, &my, &mz, &source_scale, &inverse_floor, &sum,
                    &term_on_target, &inverse_distance, &u_dot_target, &u_dot_source})
      v->resize(capacity);
    destination.resize(capacity);
  }
  void add(const Vec3& point, const Vec3& inward, double scale, double floor_squared,
           double* slot) {
    const std::size_t k = count++;
    px[k] = point.x, py[k] = point.y, pz[k] = point.z;
    mx[k] = inward.x, my[k] = inward.y, mz[k] = inward.z;
    source_scale[k] = scale;
    inverse_floor[k] = scale != 0.0 ? 1.0 / std::sqrt(floor_squared) : HUGE_VAL;
    sum[k] = 0.0;
    destination[k] = slot;
  }
  std::size_t size() const { return count; }
  std::size_t count = 0;
  std::size_t pushing = 0; // the first `pushing` contacts carry force, the others none
};

// The terms between contact c and every later contact k of a grain, both directions at once:
// the pair shares its distance and direction, so one square root and one reciprocal serve two
// terms, and one reciprocal both denominators. No branches, and writes only to arrays indexed by
// k, so the loop vectorises; the arrays are restrict parameters because GCC honours restrict
// only there.
void sweep_later_contacts(std::size_t c, std::size_t n, double nu, const double* __restrict px,
                          const double* __restrict py, const double* __restrict pz,
                          const double* __restrict mx, const double* __restrict my,
                          const double* __restrict mz, const double* __restrict scale,
                          const double* __restrict inverse_floor, double* __restrict sum,
                          double* __restrict term_on_target, double* __restrict inverse_distance,
                          double* __restrict u_dot_target, double* __restrict u_dot_source) {
  const double pcx = px[c], pcy = py[c], pcz = pz[c];
  const double mcx = mx[c], mcy = my[c], mcz = mz[c];
  const double scale_c = scale[c], inverse_floor_c = inverse_floor[c];
  for (std::size_t k = c + 1; k < n; ++k) {
    const double ox = pcx - px[k], oy = pcy - py[k], oz = pcz - pz[k];
    const double squared = ox * ox + oy * oy + oz * oz;
    // Coincident points get u = 0, a direction in the tangent plane of both; the floors then
    // bound the magnitude.
    const double inverse = 1.0 / std::sqrt(squared > 1e-300 ? squared : 1e-300);
    const double u_p = (ox * mcx + oy * mcy + oz * mcz) * inverse;
    const double u_q = (ox * mx[k] + oy * my[k] + oz * mz[k]) * inverse;
    const double normals = mcx * mx[k] + mcy * my[k] + mcz * mz[k];
    const double floor_k = inverse_floor[k];
    const double from_k = inverse < floor_k ? inverse : floor_k;
    const double from_c = inverse < inverse_floor_c ? inverse : inverse_floor_c;
    // One reciprocal for both denominators: each lies in [10⁻³, 2], so their product is safe.
    const double denominator_k = laws::Boussinesq::floored_denominator(u_q);
    const double denominator_c = laws::Boussinesq::floored_denominator(-u_p);
    const double reciprocal = 1.0 / (denominator_k * denominator_c);
    term_on_target[k] =
        laws::Boussinesq::term(u_q, u_p, normals, from_k, denominator_c * reciprocal, scale[k], nu);
    sum[k] += laws::Boussinesq::term(-u_p, -u_q, normals, from_c, denominator_k * reciprocal,
                                     scale_c, nu);
    inverse_distance[k] = inverse;
    u_dot_target[k] = u_p;
    u_dot_source[k] = u_q;
  }
}

// Σ_{k≠c} δ_{k→c} for every contact c of a grain: the vectorised sweep for each c, then a short
// serial pass that adds the terms on c in order and counts the floors used.
void accumulate_induced_sums(GrainContacts& g, double nu, Tally& t) {
  const std::size_t n = g.size();
  const double floor_test = laws::Boussinesq::denominator_floor;
  // Contacts after the pushing ones meet only non-pushing partners later in the list.
  const std::size_t last_source = std::min(g.pushing, n > 0 ? n - 1 : 0);
  for (std::size_t c = 0; c < last_source; ++c) {
    sweep_later_contacts(c, n, nu, g.px.data(), g.py.data(), g.pz.data(), g.mx.data(), g.my.data(),
                         g.mz.data(), g.source_scale.data(), g.inverse_floor.data(), g.sum.data(),
                         g.term_on_target.data(), g.inverse_distance.data(), g.u_dot_target.data(),
                         g.u_dot_source.data());
    const bool c_pushes = g.source_scale[c] != 0.0;
    for (std::size_t k = c + 1; k < n; ++k) {
      g.sum[c] += g.term_on_target[k];
      const bool k_pushes = g.source_scale[k] != 0.0;
      t.counts[distance_floor] += (k_pushes && g.inverse_distance[k] > g.inverse_floor[k]) +
                                  (c_pushes && g.inverse_distance[k] > g.inverse_floor[c]);
      t.counts[denominator_floor] += (k_pushes && 1.0 + g.u_dot_source[k] < floor_test) +
                                     (c_pushes && 1.0 - g.u_dot_target[k] < floor_test);
    }
  }
}

// Stage one of this model, when with_geometry: the geometry of every row entry, touching or not,
// in canonical order; then the sums. Each grain reads and writes only its own rows.
void induced_sums(const MultiContactInputs& in, const MultiContactSettings& settings,
                  MultiContactRows& rows, Tally& totals, bool with_geometry) {
  const Particles& p = in.particles;
  const NeighborList& list = in.list;
  const double gap = settings.gap;
  const Tally tally = parallel_tally(p.size(), [&](std::size_t i, Tally& t) {
    thread_local GrainContacts contacts;
    thread_local std::vector<std::uint32_t> idle_pairs, idle_walls;
    contacts.start(list.offsets[i + 1] - list.offsets[i] + list.wall_offsets[i + 1] -
                   list.wall_offsets[i]);
    idle_pairs.clear(), idle_walls.clear();
    const Vec3 xi = p.position(i);
    const double ri = p.radius[i];
    const Material& material = in.materials.material(p.material[i]);
    const double compliance = laws::Boussinesq::compliance(
        settings.geometric_factor, material.youngs_modulus, material.poisson_ratio);
    const auto add_pair = [&](std::uint32_t s, double force) {
      const double r_star = effective_radius(ri, p.radius[list.partners[s]]);
      contacts.add(contact_lever(ri, rows.overlap[s]) * rows.normal[s], -rows.normal[s],
                   compliance * force, r_star * rows.effective_overlap[s], &rows.induced_sum[s]);
    };
    const auto add_wall = [&](std::uint32_t w, double force) {
      const Vec3 towards_wall = -in.walls[list.walls[w]].normal;
      contacts.add(contact_lever(ri, rows.wall_overlap[w]) * towards_wall, -towards_wall,
                   compliance * force, ri * rows.wall_effective_overlap[w],
                   &rows.wall_induced_sum[w]);
    };
    // Contacts that push come first: a pair of two that do not contributes nothing, and with
    // this order the sweep never visits one.
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      if (with_geometry) {
        const std::uint32_t j = list.partners[s];
        const bool i_is_a = i < j;
        const std::size_t a = i_is_a ? i : j, b = i_is_a ? j : i;
        const PairGeometry g =
            pair_geometry(p.position(b) - p.position(a), p.radius[a] + p.radius[b]);
        rows.normal[s] = i_is_a ? g.normal : -g.normal;
        rows.overlap[s] = g.overlap;
        t.counts[coincident] += g.coincident_centres;
      }
      if (!(rows.overlap[s] > -gap)) continue;
      if (rows.elastic_force[s] > 0.0)
        add_pair(s, rows.elastic_force[s]);
      else
        idle_pairs.push_back(s);
    }
    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
      if (with_geometry) rows.wall_overlap[w] = ri - in.walls[list.walls[w]].signed_distance(xi);
      if (!(rows.wall_overlap[w] > -gap)) continue;
      if (rows.wall_elastic_force[w] > 0.0)
        add_wall(w, rows.wall_elastic_force[w]);
      else
        idle_walls.push_back(w);
    }
    contacts.pushing = contacts.size();
    for (std::uint32_t s : idle_pairs)
      add_pair(s, 0.0);
    for (std::uint32_t w : idle_walls)
      add_wall(w, 0.0);
    accumulate_induced_sums(contacts, material.poisson_ratio, t);
    for (std::size_t c = 0; c < contacts.size(); ++c)
      *contacts.destination[c] = contacts.sum[c];
  });
  totals.merge(tally);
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
      // A diverging sweep must not read as converged: a NaN change counts as infinite.
      t.note_maximum(residual, change);
      t.note_maximum(MaxSlot::induced, induced);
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
    induced_sums(in, settings, rows, totals, true);
    sweeps = 1;
  } else {
    const bool relax = settings.relaxation != 1.0;
    Tally last;
    do {
      induced_sums(in, settings, rows, totals, sweeps == 0);
      last = effective_overlaps(in, settings, rows, relax);
      ++sweeps;
    } while (sweeps < settings.max_sweeps && !(last.maxima[residual] <= settings.tolerance));
    report.residual = last.maxima[residual];
    report.largest_induced = last.maxima[induced];
  }
  report.sweeps = sweeps;
  report.coincident_centres = totals.counts[coincident];
  report.distance_floors = totals.counts[distance_floor];
  report.denominator_floors = totals.counts[denominator_floor];
}

} // namespace mcdem
