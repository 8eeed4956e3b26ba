#pragma once
// What every stress case checks after each step: the state is finite, the mechanical energy has
// not grown beyond what the moving walls supplied, no grain centre has crossed a wall plane and
// no pair overlaps by more than half its radius sum.
#include "integrator/simulation.hpp"
#include "kernel/laws/hertz.hpp"
#include "kernel/laws/mindlin.hpp"
#include "kernel/pair_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace mcdem::stress {

struct Energies {
  double kinetic = 0.0;       // translation and rotation
  double elastic = 0.0;       // Hertz (8/15) E* √R* δ^{5/2}, δ the overlap the force law saw
  double spring = 0.0;        // tangential springs ½ S_t |ξ|²
  double gravitational = 0.0; // −Σ m g·x, filled by StabilityAudit, which knows g
  // Σ_c F_el |δ_eff − δ_L| over touching contacts: how far the multiple-contact model's δ_eff
  // picture can be from a potential (zero for the classical model).
  double induced_work = 0.0;
  double largest_omega_dt = 0.0; // max over contacts of dt √(S_n / m*)
  double mechanical() const { return kinetic + elastic + spring + gravitational; }
};

inline double effective_radius(double a, double b) {
  return a * b / (a + b);
}

inline Energies energies(const Simulation& sim) {
  const Particles& p = sim.particles();
  const NeighborList& list = sim.neighbor_list();
  const ContactState& state = sim.contact_state();
  const auto& rows = state.multi;
  const bool multi = sim.model().induced_overlap(), friction = sim.model().has_tangential();
  const double dt = sim.dt();
  Energies e;
  const auto add_contact = [&](double law_overlap, double geometric_overlap, double r_star,
                               double m_star, const PairConstants& pair, const Vec3* spring) {
    if (!(law_overlap > 0.0)) return;
    e.elastic += laws::Hertz::elastic_energy(pair.effective_modulus, r_star, law_overlap);
    const double root = std::sqrt(r_star * law_overlap);
    const double force = laws::Hertz::elastic_force(pair.effective_modulus, root, law_overlap);
    e.induced_work += force * std::abs(law_overlap - geometric_overlap);
    const double normal_stiffness = laws::Hertz::normal_stiffness(pair.effective_modulus, root);
    e.largest_omega_dt = std::max(e.largest_omega_dt, dt * std::sqrt(normal_stiffness / m_star));
    if (spring)
      e.spring += 0.5 * laws::Mindlin::tangential_stiffness(pair.effective_shear_modulus, root) *
                  squared_norm(*spring);
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.mass(i);
    e.kinetic +=
        0.5 * m * squared_norm(p.velocity(i)) + 0.5 * p.inertia(i) * squared_norm(p.spin(i));
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      const std::uint32_t j = list.partners[s];
      if (j < i) continue; // each pair once; both sides hold the same spring and δ_eff
      const double geometric =
          pair_geometry(p.position(j) - p.position(i), p.radius[i] + p.radius[j]).overlap;
      add_contact(multi ? rows.effective_overlap[s] : geometric, geometric,
                  effective_radius(p.radius[i], p.radius[j]), 1.0 / (p.inv_mass[i] + p.inv_mass[j]),
                  sim.materials().pair(p.material[i], p.material[j]),
                  friction ? &state.grain_springs[state.grain_spring_slot(list, i, s)] : nullptr);
    }
    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
      const Wall& wall = sim.walls()[list.walls[w]];
      const double geometric = p.radius[i] - wall.signed_distance(p.position(i));
      add_contact(multi ? rows.wall_effective_overlap[w] : geometric, geometric, p.radius[i], m,
                  sim.materials().pair(p.material[i], wall.material),
                  friction ? &state.wall_springs[w] : nullptr);
    }
  }
  return e;
}

// Pairs closer than this fraction of their radius sum have passed through the range any
// contact law here is meant for: δ/(r_i + r_j) = 0.5 is δ = r for equal grains, over three times
// the largest overlap (0.3 r) the safe time step is built to resolve (integrator/time_step.hpp),
// and for a 10:1 pair it puts the small grain's centre deep inside the large one.
inline constexpr double tunnelling_overlap_fraction = 0.5;

struct AuditOptions {
  Vec3 gravity;
  // Relative energy slack on top of the integrator's: velocity Verlet's energy oscillates about
  // its conserved shadow energy by about (ω dt)²/4 of the energy in a mode of frequency ω, so the
  // audit allows (ω_max dt)²/4 of the largest energy seen. extra_slack covers what a case adds
  // on top (stated where it is set).
  double extra_slack = 0.0;
  // Pairs that start beyond the tunnelling bound (a degenerate case) may not get deeper.
  bool allow_initial_deep_pairs = false;
};

// Tracks a run step by step. The only energy source is the work of the moving walls, integrated
// with the trapezoidal rule from the wall forces before and after each step.
class StabilityAudit {
public:
  StabilityAudit(const Simulation& sim, AuditOptions options)
      : options_(options), initial_(measure(sim)), largest_energy_(scale_of(initial_)),
        largest_omega_dt_(initial_.largest_omega_dt), largest_induced_work_(initial_.induced_work),
        largest_potential_(std::abs(initial_.gravitational)) {
    remember_walls(sim);
    const Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j)
        initial_deepest_ = std::max(initial_deepest_, overlap_fraction(p, i, j));
  }

  // Call after every step; returns false (with a test failure) on the first violation.
  bool check(const Simulation& sim) {
    wall_work_ += wall_work_of_last_step(sim);
    remember_walls(sim);
    if (!finite(sim)) return false;
    const Energies now = measure(sim);
    largest_energy_ = std::max(largest_energy_, scale_of(now) + std::abs(wall_work_));
    largest_omega_dt_ = std::max(largest_omega_dt_, now.largest_omega_dt);
    largest_induced_work_ = std::max(largest_induced_work_, now.induced_work);
    largest_potential_ = std::max(largest_potential_, std::abs(now.gravitational));
    const double growth = now.mechanical() - initial_.mechanical() - wall_work_;
    const double allowed = slack();
    largest_growth_ = std::max(largest_growth_, growth);
    if (growth > allowed) {
      ADD_FAILURE() << "step " << sim.step_count() << ": the energy grew by " << growth
                    << " J without a source, more than the " << allowed
                    << " J slack (initial mechanical " << initial_.mechanical() << " J, wall work "
                    << wall_work_ << " J)";
      return false;
    }
    return no_tunnelling(sim);
  }

  double wall_work() const { return wall_work_; }
  double largest_growth() const { return largest_growth_; }
  double slack() const {
    // 1e-12 of every term covers the rounding of sums that cancel, such as a potential energy
    // far larger than the motion it feeds.
    return (0.25 * largest_omega_dt_ * largest_omega_dt_ + options_.extra_slack) * largest_energy_ +
           1e-12 * (largest_energy_ + largest_potential_) + largest_induced_work_;
  }
  const Energies& initial() const { return initial_; }
  Energies measure(const Simulation& sim) const {
    Energies e = energies(sim);
    const Particles& p = sim.particles();
    e.gravitational = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      e.gravitational -= p.mass(i) * dot(options_.gravity, p.position(i));
    return e;
  }

private:
  static double scale_of(const Energies& e) { return e.kinetic + e.elastic + e.spring; }

  static double overlap_fraction(const Particles& p, std::size_t i, std::size_t j) {
    const double sum = p.radius[i] + p.radius[j];
    return (sum - norm(p.position(j) - p.position(i))) / sum;
  }

  void remember_walls(const Simulation& sim) {
    wall_points_.clear(), wall_forces_.clear();
    for (const Wall& w : sim.walls())
      wall_points_.push_back(w.point), wall_forces_.push_back(w.force);
  }

  // Work done on the grains: the wall pushes them with −wall.force.
  double wall_work_of_last_step(const Simulation& sim) const {
    double work = 0.0;
    for (std::size_t w = 0; w < sim.walls().size(); ++w) {
      const Wall& wall = sim.walls()[w];
      work -= dot(0.5 * (wall.force + wall_forces_[w]), wall.point - wall_points_[w]);
    }
    return work;
  }

  static bool finite(const Simulation& sim) {
    const Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double sum = p.x[i] + p.y[i] + p.z[i] + p.vx[i] + p.vy[i] + p.vz[i] + p.wx[i] +
                         p.wy[i] + p.wz[i] + p.fx[i] + p.fy[i] + p.fz[i] + p.tx[i] + p.ty[i] +
                         p.tz[i];
      if (!std::isfinite(sum)) {
        ADD_FAILURE() << "step " << sim.step_count() << ": grain " << p.tag[i]
                      << " has a non-finite value";
        return false;
      }
    }
    for (const Wall& w : sim.walls())
      if (!std::isfinite(w.force.x + w.force.y + w.force.z)) {
        ADD_FAILURE() << "step " << sim.step_count() << ": wall " << w.name
                      << " has a non-finite force";
        return false;
      }
    return true;
  }

  bool no_tunnelling(const Simulation& sim) const {
    const Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (const Wall& w : sim.walls())
        if (!(w.signed_distance(p.position(i)) > 0.0)) {
          ADD_FAILURE() << "step " << sim.step_count() << ": the centre of grain " << p.tag[i]
                        << " is on the wrong side of wall " << w.name;
          return false;
        }
      // All pairs, not the neighbour list: a grain that tunnelled may have left its list.
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double fraction = overlap_fraction(p, i, j);
        const double bound = options_.allow_initial_deep_pairs
                                 ? std::max(tunnelling_overlap_fraction, initial_deepest_)
                                 : tunnelling_overlap_fraction;
        if (fraction > bound) {
          ADD_FAILURE() << "step " << sim.step_count() << ": grains " << p.tag[i] << " and "
                        << p.tag[j] << " overlap by " << fraction << " of their radius sum";
          return false;
        }
      }
    }
    return true;
  }

  AuditOptions options_;
  Energies initial_;
  double largest_energy_;
  double largest_omega_dt_;
  double largest_induced_work_;
  double largest_potential_;
  double largest_growth_ = -HUGE_VAL;
  double initial_deepest_ = 0.0;
  double wall_work_ = 0.0;
  std::vector<Vec3> wall_points_, wall_forces_;
};

// Runs `steps` steps under the audit; stops at the first violation.
inline void run_audited(Simulation& sim, StabilityAudit& audit, std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) {
    sim.step();
    if (!audit.check(sim)) return;
  }
}

} // namespace mcdem::stress
