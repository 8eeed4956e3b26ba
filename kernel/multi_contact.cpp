#include "multi_contact.hpp"

#include "aligned_vector.hpp"
#include "contact_lever.hpp"
#include "laws/boussinesq.hpp"
#include "laws/hertz.hpp"
#include "pair_geometry.hpp"
#include "parallel.hpp"
#include "tuning.hpp"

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

// Targets are taken target_lanes at a time, a last chunk of at most half_lanes at half width.
constexpr std::size_t target_lanes = tuning::multi_contact_target_lanes;
constexpr std::size_t half_lanes = tuning::multi_contact_half_lanes;

// One grain's candidate contacts as structure of arrays, seen from the grain, in the order of its
// row (grains by index, then walls): where each is (relative to the centre), its inward normal m,
// how hard it pushes, and whether it is a candidate at all. The arrays run to a whole number of
// lanes; the padding is neither a source nor a target.
struct GrainContacts {
  AlignedVector<double> px, py, pz, mx, my, mz;
  AlignedVector<double> source_scale;  // γ(1+ν)F/(2πE): 0 for a contact that carries no force
  AlignedVector<double> inverse_floor; // 1/a of the source's contact radius
  AlignedVector<double> is_target;     // 1 for a candidate (δ_L > −gap), 0 otherwise
  AlignedVector<double> sum;           // Σ_{k≠c} δ_{k→c}, 0 for a contact that is no target
  // The contacts that push, in row order: the sums loop over them without testing each contact,
  // a branch on the data that no predictor learns (3 in 10 row entries push nothing).
  std::vector<std::uint32_t> sources;

  // Room for `contacts` contacts; vectors only grow, so a warm thread never allocates.
  void start(std::size_t contacts) {
    count = contacts;
    const std::size_t padded = (contacts + target_lanes - 1) / target_lanes * target_lanes;
    if (sources.size() < contacts) sources.resize(contacts);
    if (px.size() < padded)
      for (auto* v :
           {&px, &py, &pz, &mx, &my, &mz, &source_scale, &inverse_floor, &is_target, &sum})
        v->resize(padded, 0.0);
    // Padding lanes keep the points and normals an earlier grain left there: no target, so the
    // sums' select drops their terms, finite or not, and only is_target needs a store.
    for (std::size_t k = contacts; k < padded; ++k)
      is_target[k] = 0.0;
  }
  // `lever` from the centre along `outward`; floor_squared is a², the source's contact radius.
  void set(std::size_t k, const Vec3& outward, double lever, bool target, double scale,
           double floor_squared) {
    px[k] = lever * outward.x, py[k] = lever * outward.y, pz[k] = lever * outward.z;
    mx[k] = -outward.x, my[k] = -outward.y, mz[k] = -outward.z;
    source_scale[k] = scale;
    inverse_floor[k] = floor_squared;
    is_target[k] = target ? 1.0 : 0.0;
  }
  // After set(): a² becomes 1/a for the sources, in one pass that vectorises.
  void finish_floors() {
    double* __restrict floor = inverse_floor.data();
    const double* __restrict scale = source_scale.data();
    for (std::size_t k = 0; k < count; ++k)
      floor[k] = scale[k] != 0.0 ? 1.0 / std::sqrt(floor[k] > 0.0 ? floor[k] : 1.0) : HUGE_VAL;
  }
  std::size_t size() const { return count; }
  std::size_t count = 0;
};

struct FloorCounts {
  std::uint64_t distance[target_lanes] = {};
  std::uint64_t denominator[target_lanes] = {};
};

// δ_{k→c} from source k onto the targets c = first .. first + lanes, added to their sums. Each
// target's sum takes its sources in index order, so the bits do not depend on the vector width.
// The arrays are restrict parameters because GCC honours restrict only there.
template <std::size_t lanes>
void add_source_terms(std::size_t k, std::size_t first, double nu, const double* __restrict px,
                      const double* __restrict py, const double* __restrict pz,
                      const double* __restrict mx, const double* __restrict my,
                      const double* __restrict mz, const double* __restrict scale,
                      const double* __restrict inverse_floor, const double* __restrict is_target,
                      double* __restrict sum, FloorCounts& floors) {
  const double pkx = px[k], pky = py[k], pkz = pz[k];
  const double mkx = mx[k], mky = my[k], mkz = mz[k];
  const double scale_k = scale[k], inverse_floor_k = inverse_floor[k];
  const double floor_test = laws::Boussinesq::denominator_floor;
  for (std::size_t lane = 0; lane < lanes; ++lane) {
    const std::size_t c = first + lane;
    const double ox = px[c] - pkx, oy = py[c] - pky, oz = pz[c] - pkz;
    const double squared = ox * ox + oy * oy + oz * oz;
    // Coincident points get u = 0, a direction in the tangent plane of both; the floors then
    // bound the magnitude.
    const double distance = std::sqrt(squared > 1e-300 ? squared : 1e-300);
    const double along_source = ox * mkx + oy * mky + oz * mkz; // d u·m_k
    // d (1 + u·m_k) raised to d × its floor: one reciprocal then gives both 1/d and the
    // reciprocal of the floored denominator, which the division unit would otherwise do twice.
    const double shifted = distance + along_source;
    const double floored = shifted > floor_test * distance ? shifted : floor_test * distance;
    const double reciprocal = 1.0 / (distance * floored);
    const double inverse = floored * reciprocal;
    const double inverse_denominator = distance * reciprocal * distance;
    const double u_dot_source = along_source * inverse;
    const double u_dot_target = (ox * mx[c] + oy * my[c] + oz * mz[c]) * inverse;
    const double normals = mkx * mx[c] + mky * my[c] + mkz * mz[c];
    const double from_k = inverse < inverse_floor_k ? inverse : inverse_floor_k;
    const double term = laws::Boussinesq::term(u_dot_source, u_dot_target, normals, from_k,
                                               inverse_denominator, scale_k, nu);
    // & rather than &&: no short cut around the load, which would be a branch in the loop.
    const bool counted = (c != k) & (is_target[c] != 0.0);
    sum[lane] += counted ? term : 0.0;
    floors.distance[lane] += counted && inverse > inverse_floor_k;
    floors.denominator[lane] += counted && shifted < floor_test * distance;
  }
}

// Σ_{k≠c} δ_{k→c} for every contact c of a grain, from the contacts that push, in row order.
void accumulate_induced_sums(GrainContacts& g, double nu, Tally& t) {
  const std::size_t n = g.size();
  g.finish_floors();
  FloorCounts floors;
  std::size_t source_count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    g.sources[source_count] = static_cast<std::uint32_t>(k);
    source_count += g.source_scale[k] != 0.0;
  }
  const auto add_sources = [&]<std::size_t lanes>(std::size_t first) {
    double* sum = g.sum.data() + first;
    for (std::size_t lane = 0; lane < lanes; ++lane)
      sum[lane] = 0.0;
    for (std::size_t source = 0; source < source_count; ++source)
      add_source_terms<lanes>(g.sources[source], first, nu, g.px.data(), g.py.data(), g.pz.data(),
                              g.mx.data(), g.my.data(), g.mz.data(), g.source_scale.data(),
                              g.inverse_floor.data(), g.is_target.data(), sum, floors);
  };
  for (std::size_t first = 0; first < n;) {
    if (n - first > half_lanes) {
      add_sources.template operator()<target_lanes>(first);
      first += target_lanes;
    } else {
      add_sources.template operator()<half_lanes>(first);
      first += half_lanes;
    }
  }
  for (std::size_t lane = 0; lane < target_lanes; ++lane) {
    t.counts[distance_floor] += floors.distance[lane];
    t.counts[denominator_floor] += floors.denominator[lane];
  }
}

// The geometry of row entries [first, last) of grain i, in canonical order, with restrict
// parameters so that the loop vectorises. Returns how many pairs have coincident centres.
std::uint64_t row_geometry(std::size_t i, std::uint32_t first, std::uint32_t last,
                           const std::uint32_t* __restrict partners, const double* __restrict x,
                           const double* __restrict y, const double* __restrict z,
                           const double* __restrict radius, Vec3* __restrict normal,
                           double* __restrict overlap) {
  const double xi = x[i], yi = y[i], zi = z[i], ri = radius[i];
  std::uint64_t coincident_pairs = 0;
  for (std::uint32_t s = first; s < last; ++s) {
    const std::uint32_t j = partners[s];
    const bool i_is_a = i < j;
    const double sx = i_is_a ? x[j] - xi : xi - x[j];
    const double sy = i_is_a ? y[j] - yi : yi - y[j];
    const double sz = i_is_a ? z[j] - zi : zi - z[j];
    const PairGeometry g = pair_geometry({sx, sy, sz}, ri + radius[j]);
    normal[s].x = i_is_a ? g.normal.x : -g.normal.x;
    normal[s].y = i_is_a ? g.normal.y : -g.normal.y;
    normal[s].z = i_is_a ? g.normal.z : -g.normal.z;
    overlap[s] = g.overlap;
    coincident_pairs += g.coincident_centres;
  }
  return coincident_pairs;
}

// A grain's row entries as contacts for the sums (the arrays from the grain's first contact):
// no branches, so a candidate that carries no force gets a zero scale.
void set_row_contacts(std::size_t count, double ri, double gap, double compliance,
                      const std::uint32_t* __restrict partners, const double* __restrict radius,
                      const Vec3* __restrict normal, const double* __restrict overlap,
                      const double* __restrict force, const double* __restrict effective,
                      double* __restrict px, double* __restrict py, double* __restrict pz,
                      double* __restrict mx, double* __restrict my, double* __restrict mz,
                      double* __restrict scale, double* __restrict floor_squared,
                      double* __restrict is_target) {
  for (std::size_t k = 0; k < count; ++k) {
    const bool candidate = overlap[k] > -gap;
    const double lever = contact_lever(ri, overlap[k]);
    px[k] = lever * normal[k].x, py[k] = lever * normal[k].y, pz[k] = lever * normal[k].z;
    mx[k] = -normal[k].x, my[k] = -normal[k].y, mz[k] = -normal[k].z;
    scale[k] = compliance * ((candidate & (force[k] > 0.0)) ? force[k] : 0.0);
    floor_squared[k] = effective_radius(ri, radius[partners[k]]) * effective[k];
    is_target[k] = candidate ? 1.0 : 0.0;
  }
}

// Stage one of this model, when with_geometry: the geometry of every row entry, touching or not,
// in canonical order; then the sums. Each grain reads and writes only its own rows.
template <bool with_geometry>
void induced_sums(const MultiContactInputs& in, const MultiContactSettings& settings,
                  MultiContactRows& rows, Tally& totals) {
  const Particles& p = in.particles;
  const NeighborList& list = in.list;
  const double gap = settings.gap;
  const Tally tally = parallel_tally(p.size(), [&](std::size_t i, Tally& t) {
    thread_local GrainContacts contacts;
    const std::uint32_t row_begin = list.offsets[i], row_end = list.offsets[i + 1];
    const std::uint32_t walls_begin = list.wall_offsets[i], walls_end = list.wall_offsets[i + 1];
    const std::size_t grain_entries = row_end - row_begin;
    contacts.start(grain_entries + walls_end - walls_begin);
    const Vec3 xi = p.position(i);
    const double ri = p.radius[i];
    const Material& material = in.materials.material(p.material[i]);
    const double compliance = laws::Boussinesq::compliance(
        settings.geometric_factor, material.youngs_modulus, material.poisson_ratio);
    if constexpr (with_geometry)
      t.counts[coincident] +=
          row_geometry(i, row_begin, row_end, list.partners.data(), p.x.data(), p.y.data(),
                       p.z.data(), p.radius.data(), rows.normal.data(), rows.overlap.data());
    set_row_contacts(grain_entries, ri, gap, compliance, list.partners.data() + row_begin,
                     p.radius.data(), rows.normal.data() + row_begin,
                     rows.overlap.data() + row_begin, rows.elastic_force.data() + row_begin,
                     rows.effective_overlap.data() + row_begin, contacts.px.data(),
                     contacts.py.data(), contacts.pz.data(), contacts.mx.data(), contacts.my.data(),
                     contacts.mz.data(), contacts.source_scale.data(),
                     contacts.inverse_floor.data(), contacts.is_target.data());
    for (std::uint32_t w = walls_begin; w < walls_end; ++w) {
      if constexpr (with_geometry)
        rows.wall_overlap[w] = ri - in.walls[list.walls[w]].signed_distance(xi);
      const double overlap = rows.wall_overlap[w];
      const bool candidate = overlap > -gap;
      const double force =
          candidate && rows.wall_elastic_force[w] > 0.0 ? rows.wall_elastic_force[w] : 0.0;
      contacts.set(grain_entries + w - walls_begin, -in.walls[list.walls[w]].normal,
                   contact_lever(ri, overlap), candidate, compliance * force,
                   ri * rows.wall_effective_overlap[w]);
    }
    accumulate_induced_sums(contacts, material.poisson_ratio, t);
    std::copy_n(contacts.sum.data(), grain_entries, rows.induced_sum.data() + row_begin);
    std::copy_n(contacts.sum.data() + grain_entries, walls_end - walls_begin,
                rows.wall_induced_sum.data() + walls_begin);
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
    induced_sums<true>(in, settings, rows, totals);
    sweeps = 1;
  } else {
    const bool relax = settings.relaxation != 1.0;
    Tally last;
    do {
      if (sweeps == 0)
        induced_sums<true>(in, settings, rows, totals);
      else
        induced_sums<false>(in, settings, rows, totals);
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
