#pragma once
// The engine's contact models that the LAMMPS styles run: those of the registry
// (kernel/model/registry.hpp) with the geometric overlap and a normal law that keeps nothing per
// contact, so that a pair's history is its tangential spring alone, which LAMMPS' neighbour
// history carries with the atoms.
#include "kernel/model/registry.hpp"

#include <string>

namespace mcdem::lammps {

template <class Model>
inline constexpr bool runs_in_lammps = !Model::induced_overlap && !Model::keeps_normal_state;

template <class Model> bool chosen(const ModelChoice& choice) {
  return Model::Normal::name == choice.normal && Model::Damping::name == choice.damping &&
         Model::Tangential::name == choice.tangential && Model::Rolling::name == choice.rolling;
}

// Calls visit.template operator()<Model>() for the model the choice names; false when none of
// those the styles run matches it.
template <class Visit> bool visit_chosen_model(const ModelChoice& choice, Visit&& visit) {
  return []<class... Models>(const ModelChoice& c, Visit& v, model::TypeList<Models...>) {
    bool found = false;
    const auto try_one = [&]<class Model>() {
      if constexpr (runs_in_lammps<Model>)
        if (!found && chosen<Model>(c)) {
          found = true;
          v.template operator()<Model>();
        }
    };
    (try_one.template operator()<Models>(), ...);
    return found;
  }(choice, visit, model::Models{});
}

} // namespace mcdem::lammps
