#include "integrator/simulation.hpp"

#include "integrator/blow_up.hpp"
#include "integrator/velocity_verlet.hpp"
#include "kernel/first_touch.hpp"
#include "kernel/parallel.hpp"
#include "kernel/space_filling_order.hpp"
#include "kernel/stage_timer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace mcdem {

namespace {
SelectedModel select_model_for(const ModelChoice& model, const MultiContactSettings& multi_contact,
                               const MaterialTable& materials);
bool deforms(const Domain& domain, const CellMotion& motion, const CellStressControl& control,
             const std::vector<ControlStage>& stages);
} // namespace

Simulation::Simulation(SimulationSetup setup)
    : particles_(std::move(setup.particles)), walls_(std::move(setup.walls)),
      materials_(std::move(setup.materials)),
      model_(setup.model), force_settings_{setup.gravity, setup.dt, setup.multi_contact, {}, false},
      selected_(select_model_for(model_, setup.multi_contact, materials_)), skin_(setup.skin),
      initial_domain_(setup.domain), cell_motion_(std::move(setup.cell_motion)),
      cell_control_(setup.cell_control), stages_(std::move(setup.stages)),
      servo_since_(walls_.size(), 0.0) {
  const bool record_first = setup.record_first_evaluation;
  if (!model_.induced_overlap()) force_settings_.multi_contact.gap = 0.0;
  largest_radius_ =
      parallel_max(particles_.size(), [&](std::size_t i) { return particles_.radius[i]; });
  cell_deforms_ = deforms(initial_domain_, cell_motion_, cell_control_, stages_);
  if (!stages_.empty()) enter_stage(0);
  adopt_cell(deformed_cell(initial_domain_, cell_motion_, 0.0));
  strain_ = strain_at_rebuild_ = cell_motion_.strain(0.0);
  rate_ = cell_motion_.rate(0.0);
  if (initial_domain_.any_periodic())
    for (auto* images : {&particles_.image_a, &particles_.image_b, &particles_.image_c})
      images->resize(particles_.size(), 0);
  for (Wall& w : walls_)
    w.move_to(0.0);
  rebuild();
  if (model_.induced_overlap() && force_settings_.multi_contact.coupling == Coupling::lagged)
    start_lagging_from_the_fixed_point();
  recording_ = record_first;
  virial_wanted_ = initial_domain_.any_periodic(); // the first probe row's cell stress
  evaluate_forces();
  recording_ = false;
  virial_wanted_ = false;
  measure_cell_load();
}

void Simulation::apply_stage(std::uint32_t stage) {
  const ControlStage& s = stages_[stage];
  cell_motion_ = s.cell_motion;
  cell_control_ = s.cell_control;
  for (std::size_t w = 0; w < walls_.size() && w < s.wall_servos.size(); ++w)
    if (s.wall_servos[w]) walls_[w].servo = s.wall_servos[w];
  stage_ = stage;
}

void Simulation::enter_stage(std::uint32_t stage) {
  apply_stage(stage);
  for (std::size_t w = 0; w < walls_.size() && w < stages_[stage].wall_servos.size(); ++w)
    if (stages_[stage].wall_servos[w]) servo_since_[w] = time_;
  stage_start_ = time_;
  stage_strain_ = strain_;
}

// Lagged coupling takes the induced overlaps from the previous step's forces; at the start there
// are none, and a packing that starts compressed would feel the model switch on in one step.
// Solving the coupling of the initial state first makes step 0 what it would be mid-run. Where
// that fixed point does not exist (γ far too large), the run starts from no induced overlaps
// instead, and lagging shows the divergence step by step, where the guards can name it.
void Simulation::start_lagging_from_the_fixed_point() {
  MultiContactSettings settings = force_settings_.multi_contact;
  settings.coupling = Coupling::iterated;
  const MultiContactInputs in{particles_, walls_, materials_, list_, force_settings_.domain};
  const MultiContactRows unsolved = state_.multi;
  MultiContactReport solved;
  selected_.induced_overlaps(in, settings, state_.multi, solved);
  if (!(solved.residual <= settings.tolerance)) state_.multi = unsolved;
}

namespace {

// Whether any stage deforms the cell is known from the start, so the remap runs in every step of
// a run that has one, and a stage that holds the cell still leaves its velocity gradient at zero.
bool deforms(const Domain& domain, const CellMotion& motion, const CellStressControl& control,
             const std::vector<ControlStage>& stages) {
  bool any = motion.moves() || control.any();
  for (const ControlStage& s : stages)
    any = any || s.cell_motion.moves() || s.cell_control.any();
  return any && domain.any_periodic();
}

// Takes the table the simulation owns: the setup's has been moved from by then.
SelectedModel select_model_for(const ModelChoice& model, const MultiContactSettings& multi_contact,
                               const MaterialTable& materials) {
  if (materials.normal_law() != model.normal)
    throw std::invalid_argument("the material table was made for the " +
                                std::string(materials.normal_law()) +
                                " normal law, the model asks for " + model.normal);
  return select_model(model, multi_contact);
}

// Catches a checkpoint of another scene before it indexes out of bounds; a state of the same
// scene always passes.
void check_state_fits(const SimulationSetup& setup, const SimulationState& state) {
  const std::size_t n = state.particles.size();
  const NeighborList& list = state.neighbor_list;
  const ContactState& c = state.contacts;
  const auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("the saved state does not fit the scene: ") + what);
  };
  std::vector<std::uint32_t> scene_tags(setup.particles.tag.begin(), setup.particles.tag.end()),
      saved_tags(state.particles.tag.begin(), state.particles.tag.end());
  std::sort(scene_tags.begin(), scene_tags.end());
  std::sort(saved_tags.begin(), saved_tags.end());
  if (scene_tags != saved_tags) fail("other grains (tags)");
  if (state.walls.size() != setup.walls.size() ||
      state.wall_points_at_rebuild.size() != setup.walls.size())
    fail("another number of walls");
  if (list.size() != n || list.wall_offsets.size() != n + 1 || state.x_at_rebuild.size() != n ||
      state.y_at_rebuild.size() != n || state.z_at_rebuild.size() != n ||
      c.grain_contacts.size() != n || c.wall_contacts.size() != n)
    fail("per-grain arrays of different lengths");
  if (list.offsets.back() != list.partners.size() || list.wall_offsets.back() != list.walls.size())
    fail("a neighbour list whose offsets do not match its entries");
  if (c.wall_forces.size() != list.walls.size()) fail("wall forces not aligned with the list");
  const std::size_t images = setup.domain.any_periodic() ? n : 0;
  if (state.particles.image_a.size() != images || state.particles.image_b.size() != images ||
      state.particles.image_c.size() != images)
    fail(images ? "no image counts for a periodic cell" : "image counts without a periodic cell");
  ContactState layout;
  const ContactHistory kept =
      select_model_for(setup.model, setup.multi_contact, setup.materials).history;
  layout.index_springs(list, kept);
  if (kept.springs && (c.grain_springs.size() != layout.items.offsets.back() ||
                       c.wall_springs.size() != list.walls.size()))
    fail("springs not aligned with the list (was the tangential law on?)");
  if (kept.normal_states && (c.grain_normal_states.size() != layout.items.offsets.back() ||
                             c.wall_normal_states.size() != list.walls.size()))
    fail("normal law's values not aligned with the list");
  if (kept.induced_overlap && (c.multi.effective_overlap.size() != list.partners.size() ||
                               c.multi.wall_effective_overlap.size() != list.walls.size()))
    fail("multiple-contact rows not aligned with the list (was the model on?)");
  for (std::uint32_t material : state.particles.material)
    if (material >= setup.materials.size()) fail("a grain of a material the scene lacks");
}

} // namespace

Simulation::Simulation(SimulationSetup setup, SimulationState state)
    : particles_((check_state_fits(setup, state), std::move(state.particles))),
      walls_(std::move(setup.walls)), materials_(std::move(setup.materials)),
      model_(setup.model), force_settings_{setup.gravity, setup.dt, setup.multi_contact, {}, false},
      selected_(select_model_for(model_, setup.multi_contact, materials_)), skin_(setup.skin),
      time_(state.time), step_(state.step), rebuilds_(state.rebuilds),
      list_(std::move(state.neighbor_list)), state_(std::move(state.contacts)),
      report_(state.report), x_at_rebuild_(std::move(state.x_at_rebuild)),
      y_at_rebuild_(std::move(state.y_at_rebuild)), z_at_rebuild_(std::move(state.z_at_rebuild)),
      wall_points_at_rebuild_(std::move(state.wall_points_at_rebuild)),
      rebuild_pending_(state.rebuild_pending), initial_domain_(setup.domain),
      cell_motion_(std::move(setup.cell_motion)), cell_control_(setup.cell_control),
      strain_(state.cell_strain), strain_at_rebuild_(state.cell_strain_at_rebuild),
      rate_(state.cell_rate), stages_(std::move(setup.stages)), stage_start_(state.stage_start),
      stage_strain_(state.stage_strain), servo_since_(std::move(state.servo_since)) {
  if (servo_since_.size() != walls_.size() || (stages_.empty() && state.stage != 0) ||
      (!stages_.empty() && state.stage >= stages_.size()))
    throw std::invalid_argument("the saved state does not fit the scene: another stage or walls");
  // The walls' servos are those of the last stage that named each, up to the one the run is in.
  for (std::uint32_t k = 0; k < stages_.size() && k <= state.stage; ++k)
    apply_stage(k);
  largest_radius_ =
      parallel_max(particles_.size(), [&](std::size_t i) { return particles_.radius[i]; });
  cell_deforms_ = deforms(initial_domain_, cell_motion_, cell_control_, stages_);
  adopt_cell(cell_deforms_ ? deformed_cell(initial_domain_, strain_, rate_)
                           : deformed_cell(initial_domain_, cell_motion_, time_));
  if (force_settings_.domain.any_periodic()) mark_rows_across(list_, particles_, domain());
  state_.index_springs(list_, selected_.history); // a checkpoint keeps the springs only
  force_settings_.multi_contact.gap = model_.induced_overlap() ? state.multi_contact_gap : 0.0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const WallState& saved = state.walls[w];
    walls_[w].point = saved.point, walls_[w].velocity = saved.velocity;
    walls_[w].force = saved.force, walls_[w].torque = saved.torque;
  }
  measure_cell_load();
}

SimulationState Simulation::state() const {
  SimulationState s;
  s.particles = particles_;
  for (const Wall& w : walls_)
    s.walls.push_back({w.point, w.velocity, w.force, w.torque});
  s.time = time_;
  s.step = step_;
  s.rebuilds = rebuilds_;
  s.neighbor_list = list_;
  s.contacts = state_;
  s.report = report_;
  s.x_at_rebuild = x_at_rebuild_, s.y_at_rebuild = y_at_rebuild_, s.z_at_rebuild = z_at_rebuild_;
  s.wall_points_at_rebuild = wall_points_at_rebuild_;
  s.multi_contact_gap = force_settings_.multi_contact.gap;
  s.rebuild_pending = rebuild_pending_;
  s.cell_strain = strain_, s.cell_strain_at_rebuild = strain_at_rebuild_, s.cell_rate = rate_;
  s.stage = stage_, s.stage_start = stage_start_, s.stage_strain = stage_strain_;
  s.servo_since = servo_since_;
  return s;
}

void Simulation::evaluate_forces() {
  const StageScope stage(Stage::contact_forces);
  force_settings_.virial = virial_wanted_ || cell_deforms_;
  const bool record = recording_ || stage_criterion_wanted();
  report_ = selected_.evaluate(particles_, walls_, materials_, list_, state_, force_settings_,
                               record ? &record_ : nullptr);
  if (record) record_.step = step_;
  if (model_.induced_overlap()) check_gap();
}

// The compressive normal stress on each stress-controlled edge, σ = (W − Σ m v ⊗ v) / V with the
// last evaluation's virial W and the velocities beyond the affine flow, as the cell probes give it.
void Simulation::measure_cell_load() {
  const Particles& p = particles_;
  const std::array<double, 3> kinetic = deterministic_sums<3>(p.size(), [&](std::size_t i) {
    const double m = p.mass(i);
    return std::array{m * p.vx[i] * p.vx[i], m * p.vy[i] * p.vy[i], m * p.vz[i] * p.vz[i]};
  });
  const double volume = domain().volume();
  for (int k = 0; k < 3; ++k)
    cell_load_[k] = -(report_.virial.sum[4 * k] - kinetic[k]) / volume;
}

double Simulation::cell_load(int axis) const {
  return cell_control_.axis[axis] ? cell_load_[axis] : std::nan("");
}

double Simulation::cell_target(int axis) const {
  return cell_control_.axis[axis] ? cell_control_.axis[axis]->target.at(time_ - stage_start_)
                                  : std::nan("");
}

// A stress servo without an area of its own holds the stress over the cell's cross-section normal
// to it: the volume over the edge along the wall's normal, which the scene checks is an axis.
double Simulation::cross_section(const Wall& wall) const {
  const Vec3 n = wall.normal;
  const Domain& d = domain();
  const int axis = std::abs(n.x) >= std::abs(n.y) && std::abs(n.x) >= std::abs(n.z) ? 0
                   : std::abs(n.y) >= std::abs(n.z)                                 ? 1
                                                                                    : 2;
  const double along[3] = {d.length.x, d.length.y, d.length.z};
  return d.volume() / along[axis];
}

double Simulation::wall_load(std::size_t wall) const {
  const Wall& w = walls_[wall];
  return w.servo ? w.servo_load(cross_section(w)) : std::nan("");
}

double Simulation::wall_target(std::size_t wall) const {
  const Wall& w = walls_[wall];
  return w.servo ? w.servo->servo.target.at(time_ - servo_since_[wall]) : std::nan("");
}

bool Simulation::stage_criterion_wanted() const {
  return stage_ + 1 < stages_.size() && stages_[stage_].until.unbalanced_force > 0.0 &&
         step_ % stage_check_interval == 0;
}

// A stage ends when its time is up or, on a step of the check grid, when every servo holds its
// target within the tolerance and the packing is balanced; the next begins with the next step.
// The last stage lasts to the end of the run.
void Simulation::end_stage_when_done(bool criterion_checked) {
  if (stage_ + 1 >= stages_.size()) return;
  const ControlStage& s = stages_[stage_];
  bool done = time_ - stage_start_ >= s.duration;
  if (!done && s.until.any() && step_ % stage_check_interval == 0) {
    done = true;
    const auto within = [&](double load, double target) {
      return !(s.until.load_tolerance > 0.0) ||
             std::abs(load - target) <= s.until.load_tolerance * std::abs(target);
    };
    for (int k = 0; k < 3; ++k)
      if (cell_control_.axis[k]) done = done && within(cell_load(k), cell_target(k));
    for (std::size_t w = 0; w < walls_.size(); ++w)
      if (walls_[w].servo) done = done && within(wall_load(w), wall_target(w));
    if (done && criterion_checked)
      done = unbalanced_force_ratio(particles_, record_) < s.until.unbalanced_force;
  }
  if (done) enter_stage(stage_ + 1);
}

void Simulation::check_gap() {
  MultiContactSettings& mc = force_settings_.multi_contact;
  report_.multi.gap = mc.gap;
  report_.multi.gap_exceeded = report_.multi.largest_induced > mc.gap;
  if (!report_.multi.gap_exceeded || !mc.grow_gap) return;
  // This step may have missed a pair just outside the old gap; the next one will not.
  mc.gap = MultiContactSettings::gap_headroom * report_.multi.largest_induced;
  rebuild_pending_ = true;
}

void Simulation::step() {
  const double dt = force_settings_.dt;
  half_kick(particles_, dt);
  drift(particles_, dt);
  ++step_;
  time_ = static_cast<double>(step_) * dt;
  if (cell_deforms_) deform_cell();
  if (!walls_.empty()) {
    const StageScope stage(Stage::walls);
    for (std::size_t w = 0; w < walls_.size(); ++w)
      if (walls_[w].servo)
        walls_[w].follow_servo(time_ - servo_since_[w], dt, cross_section(walls_[w]));
      else
        walls_[w].move_to(time_);
  }
  check_stability();
  if (rebuild_pending_ || needs_rebuild()) rebuild();
  const bool criterion_checked = stage_criterion_wanted();
  evaluate_forces();
  half_kick(particles_, dt);
  if (cell_control_.any()) measure_cell_load();
  if (!stages_.empty()) {
    end_stage_when_done(criterion_checked);
    if (criterion_checked && !recording_) record_ = ContactForceRecord{};
  }
}

void Simulation::run(std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k)
    step();
}

void Simulation::adopt_cell(const DeformedCell& cell) {
  force_settings_.domain = cell.domain;
  unreduced_cell_ = cell.ideal;
  flips_ = cell.flips;
}

// The grains ride the cell's affine deformation (positions remapped, as LAMMPS' fix deform with
// remap x); their velocities are what they move by beyond it. A flip of a tilt changes the
// edges the images count, and the grid's bins.
void Simulation::deform_cell() {
  const StageScope stage(Stage::integration);
  // Prescribed strains are the stage's closed form in time added to those it began with (zero
  // without stages, where this is the motion's strain at `time_` to the bit); a controlled edge's
  // servo sets its rate from the stress of the last evaluation.
  const double since = time_ - stage_start_;
  CellStrain strain = cell_motion_.strain(since), rate = cell_motion_.rate(since);
  for (std::size_t k = 0; k < strain.size(); ++k)
    strain[k] += stage_strain_[k];
  for (std::size_t k = 0; k < 3; ++k)
    if (const auto& servo = cell_control_.axis[k]) {
      rate[k] = -servo->rate(cell_load_[k], since);
      strain[k] = strain_[k] + rate[k] * force_settings_.dt;
    }
  const DeformedCell next = deformed_cell(initial_domain_, strain, rate);
  // The scene checks a prescribed motion's narrowest cell before the run; a servo's is known only
  // now. Below twice the list's reach a grain could meet two images of one partner. The run stops
  // on the cell it had, its state untouched.
  if (cell_control_.any()) {
    const double reach = 2.0 * largest_radius_ + skin_ + force_settings_.multi_contact.gap;
    const Vec3 widths = next.domain.widths();
    const double across[3] = {widths.x, widths.y, widths.z};
    for (int k = 0; k < 3; ++k)
      if (next.domain.periodic[k] && !(across[k] >= 2.0 * reach))
        throw BlowUp(step_, time_,
                     "the stress-controlled cell is " + short_number(across[k]) +
                         " m across axis " + "xyz"[k] +
                         ", less than twice the neighbour list's "
                         "reach (" +
                         short_number(2.0 * reach) +
                         " m): its servo compressed it past what a periodic cell of these grains "
                         "can hold");
  }
  strain_ = strain, rate_ = rate;
  const AffineMap map = affine_map(unreduced_cell_, next.ideal);
  Particles& p = particles_;
  parallel_for(p.size(), [&](std::size_t i) {
    const Vec3 x = map.apply(p.position(i));
    p.x[i] = x.x, p.y[i] = x.y, p.z[i] = x.z;
  });
  if (!(next.flips == flips_)) {
    parallel_for(p.size(), [&](std::size_t i) {
      reflip_images(flips_, next.flips, p.image_a[i], p.image_b[i], p.image_c[i]);
    });
    rebuild_pending_ = true;
  }
  adopt_cell(next);
}

bool Simulation::needs_rebuild() const {
  const StageScope stage(Stage::neighbour);
  double limit = 0.5 * skin_;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (norm(walls_[w].point - wall_points_at_rebuild_[w]) > limit) return true;
  const Particles& p = particles_;
  if (!cell_deforms_) {
    return parallel_count(p.size(), [&](std::size_t i) {
             const double dx = p.x[i] - x_at_rebuild_[i], dy = p.y[i] - y_at_rebuild_[i],
                          dz = p.z[i] - z_at_rebuild_[i];
             return dx * dx + dy * dy + dz * dz > limit * limit;
           }) > 0;
  }
  // A pair's separation has changed by at most both grains' moves beyond the affine flow plus
  // the flow's stretch of a separation within reach: that sum may use up the skin.
  const Domain then = deformed_cell(initial_domain_, strain_at_rebuild_, CellStrain{}).ideal;
  const AffineMap since = affine_map(then, unreduced_cell_);
  const double reach = 2.0 * largest_radius_ + skin_ + force_settings_.multi_contact.gap;
  limit -= 0.5 * since.distortion() * reach;
  if (!(limit > 0.0)) return true;
  return parallel_count(p.size(), [&](std::size_t i) {
           const Vec3 carried = since.apply({x_at_rebuild_[i], y_at_rebuild_[i], z_at_rebuild_[i]});
           return squared_norm(p.position(i) - carried) > limit * limit;
         }) > 0;
}

void Simulation::check_stability() const {
  const StageScope stage(Stage::integration);
  const Particles& p = particles_;
  const double dt = force_settings_.dt;
  // A grain that crosses half its radius in one step has outrun every contact that should have
  // stopped it; a non-finite value fails the test too. The test has no branch, so that its loop
  // over every grain vectorises.
  const auto travel = [&](std::size_t i) { return dt * norm(p.velocity(i)) / p.radius[i]; };
  const auto finite = [&](std::size_t i, double travelled) {
    return std::isfinite(p.x[i] + p.y[i] + p.z[i] + travelled + p.wx[i] + p.wy[i] + p.wz[i]);
  };
  const auto unstable = [&](std::size_t i) {
    const double travelled = travel(i);
    return !finite(i, travelled) | !(travelled <= 0.5);
  };
  if (parallel_count(p.size(), unstable) == 0) return;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!unstable(i)) continue;
    throw BlowUp(step_, time_, p.tag[i], neighbours_by_overlap(p, list_, i),
                 finite(i, travel(i)) ? "moved " + short_number(travel(i)) +
                                            " radii in one step, more than the 0.5 "
                                            "that is stable"
                                      : "has a non-finite position, velocity or spin");
  }
}

void Simulation::rebuild() {
  const StageScope stage(Stage::neighbour);
  // The old list and contact state give way to what they carry before the new list is built, and
  // the positions at the last rebuild until the new ones are taken.
  for (auto* v : {&x_at_rebuild_, &y_at_rebuild_, &z_at_rebuild_})
    free_storage(*v);
  CarriedHistory history = state_.release(std::move(list_), selected_.history);
  list_ = NeighborList{};
  if (force_settings_.domain.any_periodic()) wrap_into_cell(particles_, force_settings_.domain);
  const AlignedVector<std::uint32_t> order = space_filling_order(particles_);
  particles_.permute(order);
  list_ = build_neighbor_list(particles_, walls_, skin_ + force_settings_.multi_contact.gap, grid_,
                              force_settings_.domain);
  state_.rebuild(std::move(history), list_, order, selected_.history);
  copy_in_parallel(x_at_rebuild_, particles_.x);
  copy_in_parallel(y_at_rebuild_, particles_.y);
  copy_in_parallel(z_at_rebuild_, particles_.z);
  wall_points_at_rebuild_.clear();
  for (const Wall& w : walls_)
    wall_points_at_rebuild_.push_back(w.point);
  ++rebuilds_;
  strain_at_rebuild_ = strain_;
  rebuild_pending_ = false;
}

std::uint64_t Simulation::contact_count() const {
  const Tally touching = parallel_tally(state_.grain_contacts.size(), [&](std::size_t i, Tally& t) {
    t.counts[0] += state_.grain_contacts[i];
    t.counts[1] += state_.wall_contacts[i];
  });
  return touching.counts[0] / 2 + touching.counts[1];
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
