#include "lammps/pair_mcdem.h"

#include "lammps/contact_models.hpp"
#include "lammps/fix_mcdem_contacts.h"

#include "kernel/contact_lever.hpp"
#include "kernel/model/registry.hpp"
#include "kernel/pair_geometry.hpp"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cstring>
#include <mpi.h>
#include <stdexcept>
#include <string>

using namespace LAMMPS_NS;

namespace mcdem::lammps {

namespace {

constexpr const char* history_fix_id = "NEIGH_HISTORY_MCDEM";
constexpr const char* placeholder_fix_id = "NEIGH_HISTORY_MCDEM_DUMMY";

std::string quoted(const char* word) {
  return std::string("'") + word + "'";
}

} // namespace

PairMcdem::PairMcdem(LAMMPS* instance) : Pair(instance) {
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  // The history fix goes where the pair style was defined among the fixes, as pair granular's
  // does: a placeholder now, replaced by the real one at the first init.
  modify->add_fix(std::string(placeholder_fix_id) + " all DUMMY");
}

PairMcdem::~PairMcdem() {
  if (fix_history_)
    modify->delete_fix(history_fix_id);
  else
    modify->delete_fix(placeholder_fix_id);
  if (contacts_) modify->delete_fix("MCDEM_CONTACTS");
  memory->destroy(sums_);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairMcdem::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j)
      setflag[i][j] = 0;
  materials_.assign(n + 1, TypeMaterial{});
  interactions_.assign((n + 1) * (n + 1), Interaction{});
}

// pair_style mcdem [normal NAME] [damping NAME] [tangential NAME] [rolling NAME] [PARAMETER VALUE]
//                  [step0_springs advance|hold] [overlap geometric|induced]
//                  [geometric_factor G] [coupling lagged|iterated] [gap G] [tolerance T]
//                  [max_sweeps N] [relaxation W] [contacts_per_grain N]
// with the slots and names of a scene's [model] table, the normal law's own parameters and the
// keys of [model.multi_contact].
void PairMcdem::settings(int narg, char** arg) {
  choice_ = ModelChoice{};
  multi_ = MultiContactSettings{};
  gap_given_ = false;
  std::vector<std::pair<std::string, const char*>> parameters;
  for (int k = 0; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg)
      error->all(FLERR, "pair_style mcdem: keyword " + quoted(arg[k]) + " needs a value");
    if (key == "normal")
      choice_.normal = arg[k + 1];
    else if (key == "damping")
      choice_.damping = arg[k + 1];
    else if (key == "tangential")
      choice_.tangential = arg[k + 1];
    else if (key == "rolling")
      choice_.rolling = arg[k + 1];
    else if (key == "overlap")
      choice_.overlap = arg[k + 1];
    else if (key == "coupling") {
      const std::string value = arg[k + 1];
      if (value != "lagged" && value != "iterated")
        error->all(FLERR,
                   "pair_style mcdem: coupling is lagged or iterated, not " + quoted(arg[k + 1]));
      multi_.coupling = value == "lagged" ? Coupling::lagged : Coupling::iterated;
    } else if (key == "geometric_factor" || key == "gap" || key == "tolerance" ||
               key == "relaxation") {
      const double value = utils::numeric(FLERR, arg[k + 1], false, lmp);
      if (!(value > 0.0 || (key == "gap" && value == 0.0)))
        error->all(FLERR, "pair_style mcdem: " + key + " must be positive");
      if (key == "relaxation" && value > 1.0)
        error->all(FLERR, "pair_style mcdem: relaxation must be at most 1");
      if (key == "geometric_factor") multi_.geometric_factor = value;
      if (key == "gap") multi_.gap = value, gap_given_ = true;
      if (key == "tolerance") multi_.tolerance = value;
      if (key == "relaxation") multi_.relaxation = value;
    } else if (key == "max_sweeps" || key == "contacts_per_grain") {
      const int value = utils::inumeric(FLERR, arg[k + 1], false, lmp);
      if (value < 1) error->all(FLERR, "pair_style mcdem: " + key + " must be at least 1");
      (key == "max_sweeps" ? multi_.max_sweeps : contacts_per_grain_) = value;
    } else if (key == "step0_springs") {
      const std::string value = arg[k + 1];
      if (value != "advance" && value != "hold")
        error->all(FLERR,
                   "pair_style mcdem: step0_springs is advance or hold, not " + quoted(arg[k + 1]));
      springs_advance_at_step0_ = value == "advance";
    } else
      parameters.emplace_back(key, arg[k + 1]);
  }
  try {
    model::require_known_names(choice_);
  } catch (const std::invalid_argument& e) {
    error->all(FLERR, std::string("pair_style mcdem: ") + e.what());
  }
  const model::NormalLaw law = normal_law(choice_.normal);
  for (const auto& [key, text] : parameters) {
    const auto p = std::find_if(law.parameters.begin(), law.parameters.end(),
                                [&](const model::LawParameter& q) { return q.key == key; });
    if (p == law.parameters.end())
      error->all(FLERR, "pair_style mcdem: unknown keyword '" + key +
                            "': expected normal, damping, tangential, rolling, step0_springs, "
                            "overlap, geometric_factor, coupling, gap, tolerance, max_sweeps, "
                            "relaxation, contacts_per_grain or a parameter of the " +
                            choice_.normal + " normal law");
    const double value = utils::numeric(FLERR, text, false, lmp);
    if (!(value > 0.0)) error->all(FLERR, "pair_style mcdem: " + key + " must be positive");
    choice_.normal_parameters[p - law.parameters.begin()] = value;
  }
  for (std::size_t k = 0; k < law.parameters.size(); ++k)
    if (choice_.normal_parameters[k] == 0.0)
      error->all(FLERR, "pair_style mcdem: the " + choice_.normal + " normal law needs " +
                            std::string(law.parameters[k].key) + " [" +
                            std::string(law.parameters[k].unit) + "], " +
                            std::string(law.parameters[k].meaning));
  if (law.refuse) {
    const std::string why = law.refuse(choice_.normal_parameters);
    if (!why.empty())
      error->all(FLERR, "pair_style mcdem: " + std::string(law.parameters.back().key) + " " + why);
  }
  choose_model();
  settings_given_ = true;
}

void PairMcdem::choose_model() {
  const bool found = visit_chosen_model(choice_, [&]<class Model>() {
    compute_pairs_ = &PairMcdem::compute_pairs<Model>;
    law_ = static_cast<ContactLaw>(&Model::evaluate);
  });
  if (found && induced()) compute_pairs_ = induced_step();
  if (found) return;
  const model::NormalLaw law = normal_law(choice_.normal);
  if (law.keeps_state)
    error->all(FLERR, "pair_style mcdem: the " + choice_.normal +
                          " normal law keeps a value per contact, which these styles do not "
                          "carry; use hertz or hooke");
  try {
    model::refuse_combination(choice_);
  } catch (const std::invalid_argument& e) {
    error->all(FLERR, std::string("pair_style mcdem: ") + e.what());
  }
}

// pair_coeff I J [youngs_modulus E poisson_ratio NU] [restitution E] [friction MU]
//                [rolling_friction MU_R]
// A type's material (I = J) and a pair's interaction, the keys of a scene's [[materials]] and
// [[interactions]]; a pair not given keeps restitution 1 and no friction, as in a scene.
void PairMcdem::coeff(int narg, char** arg) {
  if (!settings_given_) error->all(FLERR, "pair_coeff before pair_style mcdem");
  if (narg < 4)
    error->all(FLERR, "pair_coeff for mcdem: give I J and at least one of youngs_modulus, "
                      "poisson_ratio, restitution, friction, rolling_friction with its value");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  TypeMaterial material;
  Interaction interaction;
  for (int k = 2; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg)
      error->all(FLERR, "pair_coeff for mcdem: " + quoted(arg[k]) + " needs a value");
    const double value = utils::numeric(FLERR, arg[k + 1], false, lmp);
    if (key == "youngs_modulus") {
      if (!(value > 0.0))
        error->all(FLERR, "pair_coeff for mcdem: youngs_modulus must be positive");
      material.youngs_modulus = value;
    } else if (key == "poisson_ratio") {
      if (!(value > -1.0 && value <= 0.5))
        error->all(FLERR, "pair_coeff for mcdem: poisson_ratio must lie in (-1, 0.5]");
      material.poisson_ratio = value;
    } else if (key == "restitution") {
      if (!(value > 0.0 && value <= 1.0))
        error->all(FLERR, "pair_coeff for mcdem: restitution must lie in (0, 1]");
      interaction.restitution = value;
    } else if (key == "friction") {
      if (!(value >= 0.0)) error->all(FLERR, "pair_coeff for mcdem: friction must be at least 0");
      interaction.friction = value;
    } else if (key == "rolling_friction") {
      if (!(value >= 0.0))
        error->all(FLERR, "pair_coeff for mcdem: rolling_friction must be at least 0");
      interaction.rolling_friction = value;
    } else {
      error->all(FLERR, "pair_coeff for mcdem: unknown keyword " + quoted(arg[k]) +
                            ": expected youngs_modulus, poisson_ratio, restitution, friction or "
                            "rolling_friction");
    }
  }
  const bool gives_material = material.youngs_modulus || material.poisson_ratio;
  if (gives_material && !(material.youngs_modulus && material.poisson_ratio))
    error->all(FLERR, std::string("pair_coeff for mcdem: a material needs both youngs_modulus "
                                  "and poisson_ratio; ") +
                          arg[0] + " " + arg[1] + " gives only " +
                          (material.youngs_modulus ? "youngs_modulus" : "poisson_ratio"));
  if (gives_material && (ilo != jlo || ihi != jhi))
    error->all(FLERR, "pair_coeff for mcdem: a material belongs to one type: give "
                      "youngs_modulus and poisson_ratio with pair_coeff I I");

  for (int i = ilo; i <= ihi; ++i)
    for (int j = std::max(jlo, i); j <= jhi; ++j) {
      if (gives_material && i == j) materials_[i] = material;
      Interaction& pair = interactions_[i * (atom->ntypes + 1) + j];
      if (interaction.restitution) pair.restitution = interaction.restitution;
      if (interaction.friction) pair.friction = interaction.friction;
      if (interaction.rolling_friction) pair.rolling_friction = interaction.rolling_friction;
      setflag[i][j] = 1;
    }
}

void PairMcdem::build_table() {
  const int n = atom->ntypes;
  std::vector<Material> materials;
  for (int i = 1; i <= n; ++i) {
    const TypeMaterial& m = materials_[i];
    if (!m.youngs_modulus)
      error->all(FLERR, "pair mcdem: atom type " + std::to_string(i) +
                            " has no material: give it youngs_modulus and poisson_ratio with "
                            "pair_coeff " +
                            std::to_string(i) + " " + std::to_string(i));
    materials.push_back({"type " + std::to_string(i), *m.youngs_modulus, *m.poisson_ratio, 0.0});
  }
  std::vector<PairInteraction> pairs;
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j) {
      const Interaction& p = interactions_[i * (n + 1) + j];
      if (!p.restitution && !p.friction && !p.rolling_friction) continue;
      pairs.push_back({static_cast<std::uint32_t>(i - 1), static_cast<std::uint32_t>(j - 1),
                       p.restitution.value_or(1.0), p.friction.value_or(0.0),
                       p.rolling_friction.value_or(0.0)});
    }
  const model::NormalLaw law = normal_law(choice_.normal);
  // Without the damping slot no pair is damped: the law's factor is not asked for.
  const NormalLawConstants constants =
      choice_.has_damping() ? law.constants(choice_.normal_parameters)
                            : NormalLawConstants{law.name, nullptr, choice_.normal_parameters};
  try {
    table_ = MaterialTable(std::move(materials), pairs, constants);
  } catch (const std::invalid_argument& e) {
    error->all(FLERR, std::string("pair mcdem: ") + e.what() +
                          " (pair_style mcdem damping none takes restitution 1 only)");
  }
}

void PairMcdem::find_largest_radii() {
  const int n = atom->ntypes;
  std::vector<double> local(n + 1, 0.0);
  for (int i = 0; i < atom->nlocal; ++i)
    local[atom->type[i]] = std::max(local[atom->type[i]], atom->radius[i]);
  largest_radius_.assign(n + 1, 0.0);
  MPI_Allreduce(local.data(), largest_radius_.data(), n + 1, MPI_DOUBLE, MPI_MAX, world);
}

void PairMcdem::init_style() {
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair mcdem needs radius, mass, angular velocity and torque per atom: "
                      "atom_style sphere");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair mcdem needs the ghost atoms' velocities: comm_modify vel yes");
  build_table();

  find_largest_radii();
  if (induced()) {
    set_up_induced();
    return;
  }
  const bool history = choice_.has_tangential();
  const int request = neighbor->request(this, instance_me);
  neighbor->requests[request]->size = 1;
  if (history) neighbor->requests[request]->history = 1;
  if (history && !fix_history_) {
    fix_history_ = dynamic_cast<FixNeighHistory*>(modify->replace_fix(
        placeholder_fix_id, std::string(history_fix_id) + " all NEIGH_HISTORY 3", 1));
    fix_history_->pair = this;
  }
}

double PairMcdem::init_one(int i, int j) {
  double reach = largest_radius_[i] + largest_radius_[j];
  // A type without atoms yet: the largest reach there is, so the bins stay finite.
  if (largest_radius_[i] == 0.0 || largest_radius_[j] == 0.0)
    reach = 2.0 * *std::max_element(largest_radius_.begin(), largest_radius_.end());
  // A candidate of the multiple-contact model need not touch: it is within the gap.
  return induced() ? reach + multi_.gap : reach;
}

double PairMcdem::spring_time_step() const {
  if (update->setupflag && !(springs_advance_at_step0_ && update->ntimestep == 0)) return 0.0;
  return update->dt;
}

void PairMcdem::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  (this->*compute_pairs_)(spring_time_step());
}

// Each pair once (newton on) or once a side (off), always with the list's grain i as the model's
// a: the law is the same code on the same inputs as the engine's, in LAMMPS' order.
template <class Model> void PairMcdem::compute_pairs(double dt) {
  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  double** f = atom->f;
  double** torque = atom->torque;
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  const int* type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton = force->newton_pair;
  int** first_touch = nullptr;
  double** first_spring = nullptr;
  if constexpr (Model::has_tangential) {
    first_touch = fix_history_->firstflag;
    first_spring = fix_history_->firstvalue;
  }

  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const int* neighbours = list->firstneigh[i];
    const int count = list->numneigh[i];
    const Vec3 xi{x[i][0], x[i][1], x[i][2]};
    const BodyMotion motion_i{{v[i][0], v[i][1], v[i][2]}, {omega[i][0], omega[i][1], omega[i][2]}};
    for (int jj = 0; jj < count; ++jj) {
      const int j = neighbours[jj] & NEIGHMASK;
      const Vec3 separation = Vec3{x[j][0], x[j][1], x[j][2]} - xi;
      const double radius_sum = radius[i] + radius[j];
      double* history = Model::has_tangential ? &first_spring[i][3 * jj] : nullptr;
      const PairGeometry pg = pair_geometry(separation, radius_sum);
      if (!pair_within(separation, radius_sum) || !(pg.overlap > 0.0)) {
        if constexpr (Model::has_tangential) {
          first_touch[i][jj] = 0;
          history[0] = history[1] = history[2] = 0.0;
        }
        continue;
      }
      Vec3 spring{};
      if constexpr (Model::has_tangential) {
        first_touch[i][jj] = 1;
        spring = {history[0], history[1], history[2]};
      }
      const ContactGeometry g{pg.normal, pg.overlap, contact_lever(radius[i], pg.overlap),
                              contact_lever(radius[j], pg.overlap)};
      const BodyMotion motion_j{{v[j][0], v[j][1], v[j][2]},
                                {omega[j][0], omega[j][1], omega[j][2]}};
      const double effective_mass = 1.0 / (1.0 / rmass[i] + 1.0 / rmass[j]);
      const ContactForce cf =
          Model::evaluate(g, motion_i, motion_j, effective_radius(radius[i], radius[j]),
                          effective_mass, table_.pair(type[i] - 1, type[j] - 1), spring, dt);
      if constexpr (Model::has_tangential)
        history[0] = spring.x, history[1] = spring.y, history[2] = spring.z;
      Vec3 torque_i = cross(g.lever_a * g.normal, cf.tangential_on_a);
      Vec3 torque_j = cross(g.lever_b * g.normal, cf.tangential_on_a);
      if constexpr (Model::has_rolling) {
        torque_i += cf.rolling_torque_on_a;
        torque_j -= cf.rolling_torque_on_a;
      }
      f[i][0] += cf.force_on_a.x, f[i][1] += cf.force_on_a.y, f[i][2] += cf.force_on_a.z;
      torque[i][0] += torque_i.x, torque[i][1] += torque_i.y, torque[i][2] += torque_i.z;
      if (newton || j < nlocal) {
        f[j][0] -= cf.force_on_a.x, f[j][1] -= cf.force_on_a.y, f[j][2] -= cf.force_on_a.z;
        torque[j][0] += torque_j.x, torque[j][1] += torque_j.y, torque[j][2] += torque_j.z;
      }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton, 0.0, 0.0, cf.force_on_a.x, cf.force_on_a.y,
                     cf.force_on_a.z, -separation.x, -separation.y, -separation.z);
    }
  }
}

} // namespace mcdem::lammps
