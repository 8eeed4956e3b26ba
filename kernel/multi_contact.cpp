#include "multi_contact.hpp"

#include "aligned_vector.hpp"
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

// Targets are taken this many at a time: a fixed trip count that the compiler turns into whole
// vector instructions, with no remainder loop for the short rows of a dense packing.
constexpr std::size_t target_lanes = 8;

// One grain's candidate contacts as structure of arrays, seen from the grain: where each is
// (relative to the centre), its inward normal m, how hard it pushes, and where its sum goes.
// The arrays run to a whole number of lanes; the padding is never a source and its sums are
// dropped.
struct GrainContacts {
  AlignedVector<double> px, py, pz, mx, my, mz;
  AlignedVector<double> source_scale;  // γ(1+ν)F/(2πE): 0 for a contact that carries no force
  AlignedVector<double> inverse_floor; // 1/a of the source's contact radius
  AlignedVector<double> sum;           // Σ_{k≠c} δ_{k→c}
  std::vector<double*> destination;    // the row slot the sum goes to

  // Room for up to `capacity` contacts; vectors only grow, so a warm thread never allocates.
  void start(std::size_t capacity) {
    count = 0;
    const std::size_t padded = lanes_for(capacity);
    if (px.size() >= padded) return;
    for (auto* v : {&px, &py, &pz, &mx, &my, &mz, &source_scale, &inverse_floor, &sum})
      v->resize(padded);
    destination.resize(padded);
  }
  void add(const Vec3& point, const Vec3& inward, double scale, double floor_squared,
           double* slot) {
    const std::size_t k = count++;
    px[k] = point.x, py[k] = point.y, pz[k] = point.z;
    mx[k] = inward.x, my[k] = inward.y, mz[k] = inward.z;
    source_scale[k] = scale;
    inverse_floor[k] = scale != 0.0 ? 1.0 / std::sqrt(floor_squared) : HUGE_VAL;
    destination[k] = slot;
  }
  // Padding targets sit at the centre with no normal: finite terms, masked out of the sums.
  void pad() {
    for (std::size_t k = count; k < lanes_for(count); ++k)
      px[k] = py[k] = pz[k] = mx[k] = my[k] = mz[k] = 0.0;
  }
  static std::size_t lanes_for(std::size_t contacts) {
    return (contacts + target_lanes - 1) / target_lanes * target_lanes;
  }
  std::size_t size() const { return count; }
  std::size_t count = 0;
  std::size_t pushing = 0; // the first `pushing` contacts carry force, the others none
};

struct FloorCounts {
  std::uint64_t distance[target_lanes] = {};
  std::uint64_t denominator[target_lanes] = {};
};

// δ_{k→c} from source k onto the targets c = first .. first + target_lanes, added to their sums.
// Each target's sum takes its sources in index order, so the bits do not depend on the vector
// width. The arrays are restrict parameters because GCC honours restrict only there.
void add_source_terms(std::size_t k, std::size_t first, std::size_t count, double nu,
                      const double* __restrict px, const double* __restrict py,
                      const double* __restrict pz, const double* __restrict mx,
                      const double* __restrict my, const double* __restrict mz,
                      const double* __restrict scale, const double* __restrict inverse_floor,
                      double* __restrict sum, FloorCounts& floors) {
  const double pkx = px[k], pky = py[k], pkz = pz[k];
  const double mkx = mx[k], mky = my[k], mkz = mz[k];
  const double scale_k = scale[k], inverse_floor_k = inverse_floor[k];
  const double floor_test = laws::Boussinesq::denominator_floor;
  for (std::size_t lane = 0; lane < target_lanes; ++lane) {
    const std::size_t c = first + lane;
    const double ox = px[c] - pkx, oy = py[c] - pky, oz = pz[c] - pkz;
    const double squared = ox * ox + oy * oy + oz * oz;
    // Coincident points get u = 0, a direction in the tangent plane of both; the floors then
    // bound the magnitude.
    const double inverse = 1.0 / std::sqrt(squared > 1e-300 ? squared : 1e-300);
    const double u_dot_source = (ox * mkx + oy * mky + oz * mkz) * inverse;
    const double u_dot_target = (ox * mx[c] + oy * my[c] + oz * mz[c]) * inverse;
    const double normals = mkx * mx[c] + mky * my[c] + mkz * mz[c];
    const double from_k = inverse < inverse_floor_k ? inverse : inverse_floor_k;
    const double denominator = laws::Boussinesq::floored_denominator(u_dot_source);
    const double term = laws::Boussinesq::term(u_dot_source, u_dot_target, normals, from_k,
                                               1.0 / denominator, scale_k, nu);
    const bool counted = c != k && c < count;
    sum[lane] += counted ? term : 0.0;
    floors.distance[lane] += counted && inverse > inverse_floor_k;
    floors.denominator[lane] += counted && 1.0 + u_dot_source < floor_test;
  }
}

// Σ_{k≠c} δ_{k→c} for every contact c of a grain, from the contacts that push.
void accumulate_induced_sums(GrainContacts& g, double nu, Tally& t) {
  const std::size_t n = g.size();
  g.pad();
  FloorCounts floors;
  for (std::size_t first = 0; first < n; first += target_lanes) {
    double* sum = g.sum.data() + first;
    for (std::size_t lane = 0; lane < target_lanes; ++lane)
      sum[lane] = 0.0;
    for (std::size_t k = 0; k < g.pushing; ++k)
      add_source_terms(k, first, n, nu, g.px.data(), g.py.data(), g.pz.data(), g.mx.data(),
                       g.my.data(), g.mz.data(), g.source_scale.data(), g.inverse_floor.data(), sum,
                       floors);
  }
  for (std::size_t lane = 0; lane < target_lanes; ++lane) {
    t.counts[distance_floor] += floors.distance[lane];
    t.counts[denominator_floor] += floors.denominator[lane];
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
    const std::uint32_t row_begin = list.offsets[i], row_end = list.offsets[i + 1];
    const std::uint32_t walls_begin = list.wall_offsets[i], walls_end = list.wall_offsets[i + 1];
    contacts.start(row_end - row_begin + walls_end - walls_begin);
    const Vec3 xi = p.position(i);
    const double ri = p.radius[i];
    if (with_geometry) {
      for (std::uint32_t s = row_begin; s < row_end; ++s) {
        const std::uint32_t j = list.partners[s];
        const bool i_is_a = i < j;
        const std::size_t a = i_is_a ? i : j, b = i_is_a ? j : i;
        const PairGeometry g =
            pair_geometry(p.position(b) - p.position(a), p.radius[a] + p.radius[b]);
        rows.normal[s] = i_is_a ? g.normal : -g.normal;
        rows.overlap[s] = g.overlap;
        t.counts[coincident] += g.coincident_centres;
      }
      for (std::uint32_t w = walls_begin; w < walls_end; ++w)
        rows.wall_overlap[w] = ri - in.walls[list.walls[w]].signed_distance(xi);
    }
    const Material& material = in.materials.material(p.material[i]);
    const double compliance = laws::Boussinesq::compliance(
        settings.geometric_factor, material.youngs_modulus, material.poisson_ratio);
    // Contacts that push come first, then the candidates that do not: only the first kind are
    // sources.
    for (const bool pushing : {true, false}) {
      for (std::uint32_t s = row_begin; s < row_end; ++s) {
        const double force = rows.elastic_force[s];
        if (!(rows.overlap[s] > -gap) || (force > 0.0) != pushing) continue;
        const double r_star = effective_radius(ri, p.radius[list.partners[s]]);
        contacts.add(contact_lever(ri, rows.overlap[s]) * rows.normal[s], -rows.normal[s],
                     pushing ? compliance * force : 0.0, r_star * rows.effective_overlap[s],
                     &rows.induced_sum[s]);
      }
      for (std::uint32_t w = walls_begin; w < walls_end; ++w) {
        const double force = rows.wall_elastic_force[w];
        if (!(rows.wall_overlap[w] > -gap) || (force > 0.0) != pushing) continue;
        const Vec3 towards_wall = -in.walls[list.walls[w]].normal;
        contacts.add(contact_lever(ri, rows.wall_overlap[w]) * towards_wall, -towards_wall,
                     pushing ? compliance * force : 0.0, ri * rows.wall_effective_overlap[w],
                     &rows.wall_induced_sum[w]);
      }
      if (pushing) contacts.pushing = contacts.size();
    }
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
