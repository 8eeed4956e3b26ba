#include "simulation.hpp"

#include "blow_up.hpp"
#include "kernel/parallel.hpp"
#include "kernel/space_filling_order.hpp"
#include "velocity_verlet.hpp"

#include <cmath>
#include <numeric>
#include <variant>

namespace mcdem {

Simulation::Simulation(SimulationSetup setup)
    : particles_(std::move(setup.particles)), walls_(std::move(setup.walls)),
      materials_(std::move(setup.materials)),
      effects_(setup.effects), force_settings_{setup.gravity, setup.dt, setup.multi_contact},
      contact_forces_(select_contact_forces(setup.effects)), skin_(setup.skin) {
  if (!effects_.multi_contact) force_settings_.multi_contact.gap = 0.0;
  for (Wall& w : walls_)
    w.move_to(0.0);
  rebuild();
  evaluate_forces();
}

void Simulation::evaluate_forces() {
  std::visit(
      [&](auto& loop) {
        report_ = loop.evaluate(particles_, walls_, materials_, list_, state_, force_settings_);
      },
      contact_forces_);
}

void Simulation::step() {
  const double dt = force_settings_.dt;
  half_kick(particles_, dt);
  drift(particles_, dt);
  ++step_;
  time_ = static_cast<double>(step_) * dt;
  for (Wall& w : walls_)
    w.move_to(time_);
  check_stability();
  if (needs_rebuild()) rebuild();
  evaluate_forces();
  half_kick(particles_, dt);
}

void Simulation::run(std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k)
    step();
}

bool Simulation::needs_rebuild() const {
  const double limit = 0.5 * skin_;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (norm(walls_[w].point - wall_points_at_rebuild_[w]) > limit) return true;
  const Particles& p = particles_;
  const double largest = parallel_max(p.size(), [&](std::size_t i) {
    const double dx = p.x[i] - x_at_rebuild_[i], dy = p.y[i] - y_at_rebuild_[i],
                 dz = p.z[i] - z_at_rebuild_[i];
    return dx * dx + dy * dy + dz * dz;
  });
  return largest > limit * limit;
}

void Simulation::check_stability() const {
  const Particles& p = particles_;
  const double dt = force_settings_.dt;
  // A grain that crosses half its radius in one step has outrun every contact that should have
  // stopped it; non-finite values score infinity.
  const double worst = parallel_max(p.size(), [&](std::size_t i) {
    const double travel = dt * norm(p.velocity(i)) / p.radius[i];
    const bool finite =
        std::isfinite(p.x[i] + p.y[i] + p.z[i] + travel + p.wx[i] + p.wy[i] + p.wz[i]);
    return finite ? travel : HUGE_VAL;
  });
  if (worst <= 0.5) return;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double travel = dt * norm(p.velocity(i)) / p.radius[i];
    const bool finite =
        std::isfinite(p.x[i] + p.y[i] + p.z[i] + travel + p.wx[i] + p.wy[i] + p.wz[i]);
    if (finite && travel <= 0.5) continue;
    std::vector<std::uint32_t> neighbours;
    for (std::uint32_t s = list_.offsets[i]; s < list_.offsets[i + 1]; ++s)
      neighbours.push_back(p.tag[list_.partners[s]]);
    throw BlowUp(step_, time_, p.tag[i], std::move(neighbours),
                 finite ? "moved " + std::to_string(travel) + " radii in one step"
                        : "has a non-finite position, velocity or spin");
  }
}

void Simulation::rebuild() {
  const std::vector<std::uint32_t> order = space_filling_order(particles_);
  particles_.permute(order);
  NeighborList fresh =
      build_neighbor_list(particles_, walls_, skin_ + force_settings_.multi_contact.gap, grid_);
  state_.rebuild(list_, fresh, order, effects_);
  list_ = std::move(fresh);
  x_at_rebuild_ = particles_.x, y_at_rebuild_ = particles_.y, z_at_rebuild_ = particles_.z;
  wall_points_at_rebuild_.clear();
  for (const Wall& w : walls_)
    wall_points_at_rebuild_.push_back(w.point);
  ++rebuilds_;
}

std::uint64_t Simulation::contact_count() const {
  std::uint64_t grains = 0, walls = 0;
  for (auto c : state_.grain_contacts)
    grains += c;
  for (auto c : state_.wall_contacts)
    walls += c;
  return grains / 2 + walls;
}

MemoryUse Simulation::memory() const {
  MemoryUse m;
  m.particles = particles_.bytes() + 3 * capacity_bytes(x_at_rebuild_);
  m.neighbor_list = list_.bytes();
  m.contact_state = state_.bytes();
  m.cell_grid = grid_.bytes();
  return m;
}

} // namespace mcdem
