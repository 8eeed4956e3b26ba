// The multiple-contact model of pair_style mcdem (docs/model.md §4) across ranks: every rank
// computes its owned grains' induced sums over all their candidate contacts (a full neighbour
// list, the walls' contacts included), the ghosts' sums arrive from their owners in one forward
// communication per sum (per step lagged, per sweep iterated), and both grains of a pair then
// evaluate it, each keeping its own copy of the pair's state, in the order of the lower tag.
#include "lammps/contact_models.hpp"
#include "lammps/fix_mcdem_contacts.h"
#include "lammps/fix_mcdem_wall.h"
#include "lammps/pair_mcdem.h"

#include "kernel/contact_lever.hpp"
#include "kernel/laws/boussinesq.hpp"
#include "kernel/pair_geometry.hpp"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mpi.h>
#include <span>
#include <string>

using namespace LAMMPS_NS;

namespace mcdem::lammps {

void PairMcdem::set_up_induced() {
  // LAMMPS has no full list cut by each pair's radii: this one reaches the largest radii of the
  // two types plus the gap (init_one), and the candidates are picked from it.
  const int request = neighbor->request(this, instance_me);
  neighbor->requests[request]->half = 0;
  neighbor->requests[request]->full = 1;
  if (!gap_given_) {
    // mcdem's starting gap, 0.05 of the mean radius; here it stays fixed.
    double local[2] = {0.0, static_cast<double>(atom->nlocal)}, total[2];
    for (int i = 0; i < atom->nlocal; ++i)
      local[0] += atom->radius[i];
    MPI_Allreduce(local, total, 2, MPI_DOUBLE, MPI_SUM, world);
    multi_.gap = total[1] > 0.0 ? 0.05 * total[0] / total[1] : 0.0;
  }
  if (!contacts_)
    contacts_ = dynamic_cast<FixMcdemContacts*>(modify->add_fix(
        "MCDEM_CONTACTS all MCDEM_CONTACTS " + std::to_string(contacts_per_grain_)));
  walls_.clear();
  for (int k = 0; k < modify->nfix; ++k)
    if (std::strcmp(modify->fix[k]->style, "mcdem/wall") == 0)
      walls_.push_back(dynamic_cast<FixMcdemWall*>(modify->fix[k]));
  comm_forward = 1 + 2 * contacts_per_grain_;
}

// The candidates of owned grain i: its list partners with δ_L > −gap, then its walls'.
void PairMcdem::gather_candidates(int i, std::vector<Candidate>& out) const {
  double** x = atom->x;
  const double* radius = atom->radius;
  const tagint* tag = atom->tag;
  const int* neighbours = list->firstneigh[i];
  const Vec3 xi{x[i][0], x[i][1], x[i][2]};
  for (int jj = 0; jj < list->numneigh[i]; ++jj) {
    const int j = neighbours[jj] & NEIGHMASK;
    const bool i_is_a = tag[i] < tag[j];
    const Vec3 xj{x[j][0], x[j][1], x[j][2]};
    const PairGeometry pg = pair_geometry(i_is_a ? xj - xi : xi - xj, radius[i] + radius[j]);
    if (!(pg.overlap > -multi_.gap)) continue;
    const PairState last = contacts_->find(i, tag[j]);
    out.push_back({j, pg.normal, i_is_a ? pg.normal : -1.0 * pg.normal, pg.overlap, 0.0,
                   last.effective_overlap, last.elastic_force, last.spring});
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const FixMcdemWall& wall = *walls_[w];
    if (!(atom->mask[i] & wall.groupbit)) continue;
    const double overlap = radius[i] - wall.wall().signed_distance(xi);
    if (!(overlap > -multi_.gap)) continue;
    const Vec3 outward = -1.0 * wall.wall().normal;
    out.push_back({-1 - static_cast<int>(w), outward, outward, overlap, 0.0,
                   wall.effective_overlap(i), wall.elastic_force(i), Vec3{}});
  }
}

// Σ_{k≠c} δ_{k→c} at each candidate c of grain i from its candidates that pushed in the state
// the sums read (laws::Boussinesq, inward normals, the distance floored at the source's contact
// radius), the sources taken once, in candidate order.
void PairMcdem::add_induced_sums(int i, Candidate* first, Candidate* last) {
  const double ri = atom->radius[i];
  const Material& material = table_.material(atom->type[i] - 1);
  const double compliance = laws::Boussinesq::compliance(
      multi_.geometric_factor, material.youngs_modulus, material.poisson_ratio);
  sources_.clear();
  for (const Candidate* c = first; c != last; ++c) {
    if (!(c->previous_force > 0.0)) continue;
    const double partner_radius =
        c->partner >= 0 ? effective_radius(ri, atom->radius[c->partner]) : ri;
    const double floor_squared = partner_radius * c->previous_effective;
    sources_.push_back({contact_lever(ri, c->overlap) * c->outward, -1.0 * c->outward,
                        c->previous_force, std::sqrt(floor_squared > 0.0 ? floor_squared : 1.0),
                        c});
  }
  for (Candidate* target = first; target != last; ++target) {
    const Vec3 target_point = contact_lever(ri, target->overlap) * target->outward;
    const Vec3 target_normal = -1.0 * target->outward;
    double sum = 0.0;
    for (const Source& source : sources_) {
      if (source.candidate == target) continue;
      laws::Boussinesq::Regularised regularised;
      sum += laws::Boussinesq::induced_overlap(
          compliance, material.poisson_ratio, source.force, source.inward, target_normal,
          target_point - source.point, source.floor, regularised);
    }
    target->sum = sum;
  }
}

// Each owned grain's sums from its candidates' source state (previous_*), into the candidates,
// its rows of sums_ and its walls; then the ghosts' rows from their owners.
void PairMcdem::sum_and_share() {
  const tagint* tag = atom->tag;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    Candidate* first = candidates_.data() + candidate_offsets_[ii];
    Candidate* last = candidates_.data() + candidate_offsets_[ii + 1];
    add_induced_sums(i, first, last);
    int written = 0;
    for (const Candidate& c : std::span(first, last)) {
      if (c.partner < 0) continue;
      if (written == contacts_per_grain_)
        error->one(FLERR, "pair mcdem: atom " + std::to_string(tag[i]) + " has more than " +
                              std::to_string(contacts_per_grain_) +
                              " candidate contacts; raise pair_style mcdem contacts_per_grain");
      sums_[i][1 + 2 * written] = static_cast<double>(tag[c.partner]);
      sums_[i][2 + 2 * written] = c.sum;
      ++written;
    }
    sums_[i][0] = written;
  }
  comm->forward_comm_pair(this);
}

// δ_eff target of a candidate: δ_L + S_a + S_b for a pair, summed in the order of the lower
// tag so that both copies agree; δ_L + S for a wall.
double PairMcdem::target_overlap(int i, const Candidate& c) const {
  if (c.partner < 0) return c.overlap + c.sum;
  const tagint* tag = atom->tag;
  const int j = c.partner;
  for (int e = 0; e < static_cast<int>(sums_[j][0]); ++e)
    if (static_cast<tagint>(sums_[j][1 + 2 * e]) == tag[i]) {
      const double partner_sum = sums_[j][2 + 2 * e];
      return c.overlap + (tag[i] < tag[j] ? c.sum + partner_sum : partner_sum + c.sum);
    }
  error->one(FLERR, "pair mcdem: the induced sum of atom " + std::to_string(tag[j]) +
                        " at its contact with atom " + std::to_string(tag[i]) +
                        " did not arrive; is the ghost cutoff below the pair's reach?");
}

// Sweeps of the sums and δ_eff, each candidate's source force from the normal law, until the
// largest change of δ_eff over the grain's radius (over all ranks) is below the tolerance;
// kernel/multi_contact_coupling.hpp's closure. Returns that last change.
template <class Model> double PairMcdem::sweep_to_tolerance() {
  const double* radius = atom->radius;
  const int* type = atom->type;
  const bool relax = multi_.relaxation != 1.0;
  double residual = 0.0;
  int sweeps = 0;
  do {
    sum_and_share();
    double largest = 0.0;
    for (int ii = 0; ii < list->inum; ++ii) {
      const int i = list->ilist[ii];
      for (int k = candidate_offsets_[ii]; k < candidate_offsets_[ii + 1]; ++k) {
        Candidate& c = candidates_[k];
        const double target = target_overlap(i, c);
        const double previous = c.previous_effective;
        c.previous_effective = relax ? previous + multi_.relaxation * (target - previous) : target;
        const double change = std::abs(c.previous_effective - previous) / radius[i];
        // A diverging sweep must not read as converged: NaN counts as infinite.
        largest = change <= largest ? largest : change;
        const bool wall = c.partner < 0;
        const PairConstants& pair =
            wall ? constants(type[i], walls_[-1 - c.partner]->material_type())
                 : constants(type[i], type[c.partner]);
        const double r_star = wall ? radius[i] : effective_radius(radius[i], radius[c.partner]);
        c.previous_force =
            c.previous_effective > 0.0
                ? Model::Normal::respond(pair, r_star, c.previous_effective).elastic_force
                : 0.0;
      }
    }
    MPI_Allreduce(&largest, &residual, 1, MPI_DOUBLE, MPI_MAX, world);
    ++sweeps;
  } while (sweeps < multi_.max_sweeps && !(residual <= multi_.tolerance));
  return residual;
}

template <class Model> void PairMcdem::compute_induced(double dt) {
  if (atom->nmax > sums_rows_) {
    sums_rows_ = atom->nmax;
    memory->grow(sums_, sums_rows_, 1 + 2 * contacts_per_grain_, "pair:mcdem_sums");
  }
  for (FixMcdemWall* wall : walls_)
    wall->place();
  candidates_.clear();
  candidate_offsets_.assign(1, 0);
  for (int ii = 0; ii < list->inum; ++ii) {
    gather_candidates(list->ilist[ii], candidates_);
    candidate_offsets_.push_back(static_cast<int>(candidates_.size()));
  }

  const bool lagged = multi_.coupling == Coupling::lagged;
  if (!lagged) {
    sweep_to_tolerance<Model>();
  } else {
    // As mcdem's run starts (integrator/simulation.cpp): lagging from the solved coupling of the
    // initial state makes step 0 what it would be mid-run, where that fixed point exists.
    if (update->ntimestep == 0 && !started_lagging_) {
      const std::vector<Candidate> unsolved = candidates_;
      if (!(sweep_to_tolerance<Model>() <= multi_.tolerance)) candidates_ = unsolved;
    }
    sum_and_share();
  }
  started_lagging_ = true;

  const tagint* tag = atom->tag;
  double** v = atom->v;
  double** omega = atom->omega;
  double** f = atom->f;
  double** torque = atom->torque;
  double** x = atom->x;
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  const int* type = atom->type;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    states_.clear();
    for (int k = candidate_offsets_[ii]; k < candidate_offsets_[ii + 1]; ++k) {
      const Candidate& c = candidates_[k];
      // Lagged: δ_eff from this step's geometry and last step's forces; iterated: the sweeps'.
      const double effective = lagged ? target_overlap(i, c) : c.previous_effective;
      if (c.partner < 0) {
        walls_[-1 - c.partner]->set_effective_overlap(i, effective);
        continue;
      }
      const int j = c.partner;
      const bool i_is_a = tag[i] < tag[j];
      const int a = i_is_a ? i : j, b = i_is_a ? j : i;
      PairState next{tag[j], Vec3{}, effective, 0.0};
      if (effective > 0.0) {
        const ContactGeometry g{c.normal, effective, contact_lever(radius[a], c.overlap),
                                contact_lever(radius[b], c.overlap)};
        const BodyMotion motion_a{{v[a][0], v[a][1], v[a][2]},
                                  {omega[a][0], omega[a][1], omega[a][2]}};
        const BodyMotion motion_b{{v[b][0], v[b][1], v[b][2]},
                                  {omega[b][0], omega[b][1], omega[b][2]}};
        Vec3 spring = c.spring;
        const ContactForce cf =
            Model::evaluate(g, motion_a, motion_b, effective_radius(radius[a], radius[b]),
                            1.0 / (1.0 / rmass[a] + 1.0 / rmass[b]),
                            table_.pair(type[a] - 1, type[b] - 1), spring, dt);
        const double side = i_is_a ? 1.0 : -1.0;
        const Vec3 on_i = side * cf.force_on_a;
        Vec3 moment = cross((i_is_a ? g.lever_a : g.lever_b) * g.normal, cf.tangential_on_a);
        if constexpr (Model::has_rolling) moment += side * cf.rolling_torque_on_a;
        f[i][0] += on_i.x, f[i][1] += on_i.y, f[i][2] += on_i.z;
        torque[i][0] += moment.x, torque[i][1] += moment.y, torque[i][2] += moment.z;
        if (evflag)
          ev_tally_xyz_full(i, 0.0, 0.0, on_i.x, on_i.y, on_i.z, x[i][0] - x[j][0],
                            x[i][1] - x[j][1], x[i][2] - x[j][2]);
        next.spring = spring;
        next.elastic_force = cf.elastic_normal_force;
      }
      states_.push_back(next);
    }
    if (!contacts_->replace(i, states_.data(), static_cast<int>(states_.size())))
      error->one(FLERR, "pair mcdem: atom " + std::to_string(tag[i]) + " has more than " +
                            std::to_string(contacts_per_grain_) +
                            " candidate contacts; raise pair_style mcdem contacts_per_grain");
  }
}

int PairMcdem::pack_forward_comm(int n, int* list_of, double* buf, int, int*) {
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const double* row = sums_[list_of[k]];
    const int count = 1 + 2 * static_cast<int>(row[0]);
    for (int e = 0; e < count; ++e)
      buf[m++] = row[e];
  }
  return m;
}

void PairMcdem::unpack_forward_comm(int n, int first, double* buf) {
  if (first + n > sums_rows_) {
    sums_rows_ = std::max(atom->nmax, first + n);
    memory->grow(sums_, sums_rows_, 1 + 2 * contacts_per_grain_, "pair:mcdem_sums");
  }
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    const int count = 1 + 2 * static_cast<int>(buf[m]);
    for (int e = 0; e < count; ++e)
      sums_[i][e] = buf[m++];
  }
}

PairMcdem::ComputeStep PairMcdem::induced_step() const {
  ComputeStep step = nullptr;
  visit_chosen_model(choice_, [&]<class Model>() { step = &PairMcdem::compute_induced<Model>; });
  return step;
}

} // namespace mcdem::lammps
