#include "registry.hpp"

#include "kernel/contact_forces.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace mcdem::model {

namespace {

template <class... Policies> std::vector<std::string_view> names_of(TypeList<Policies...>) {
  std::vector<std::string_view> names;
  for (std::string_view name : {Policies::name...})
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  return names;
}

std::string listed(const std::vector<std::string_view>& names) {
  std::string s;
  for (std::string_view name : names)
    s += fmt::format("{}\"{}\"", s.empty() ? "" : ", ", name);
  return s;
}

void require_known(std::string_view slot, const std::string& name,
                   const std::vector<std::string_view>& names) {
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::invalid_argument(
        fmt::format("the {} law \"{}\" is not one of {}", slot, name, listed(names)));
}

template <class Model> bool matches(const ModelChoice& c, const MultiContactSettings& mc) {
  if constexpr (Model::induced_overlap)
    if (Model::Overlap::coupling != mc.coupling || Model::Overlap::precision != mc.precision)
      return false;
  return c.normal == Model::Normal::name && c.damping == Model::Damping::name &&
         c.tangential == Model::Tangential::name && c.rolling == Model::Rolling::name &&
         c.overlap == Model::Overlap::name;
}

template <class Normal> NormalLaw law_of() {
  return {Normal::name, &Normal::damping_factor, &Normal::elastic_energy, Normal::time_step_basis};
}

// Why a combination of known names is not compiled, in the words of ContactModel's rules.
void refuse_combination(const ModelChoice& c) {
  if (c.has_rolling() && !c.has_tangential())
    throw std::invalid_argument(fmt::format(
        "rolling = \"{}\" needs a tangential law (tangential = \"none\"): rolling resistance acts "
        "through the tangential contact",
        c.rolling));
  // Every other product of known names is compiled (ContactModel::valid).
  throw std::invalid_argument(fmt::format("the combination {} is not compiled", c.describe()));
}

} // namespace

std::vector<SlotNames> slot_names() {
  return {{"normal", names_of(Normals{})},
          {"damping", names_of(Dampings{})},
          {"tangential", names_of(Tangentials{})},
          {"rolling", names_of(Rollings{})},
          {"overlap", names_of(Overlaps{})}};
}

} // namespace mcdem::model

namespace mcdem {

model::NormalLaw normal_law(std::string_view name) {
  model::NormalLaw found{};
  [&]<class... Normal>(model::TypeList<Normal...>) {
    ((Normal::name == name ? (found = model::law_of<Normal>(), 0) : 0), ...);
  }(model::Normals{});
  if (found.name.empty())
    model::require_known("normal", std::string(name), model::names_of(model::Normals{}));
  return found;
}

SelectedModel select_model(const ModelChoice& choice, const MultiContactSettings& multi_contact,
                           bool one_material) {
  for (const model::SlotNames& slot : model::slot_names()) {
    const std::string& name = slot.slot == "normal"       ? choice.normal
                              : slot.slot == "damping"    ? choice.damping
                              : slot.slot == "tangential" ? choice.tangential
                              : slot.slot == "rolling"    ? choice.rolling
                                                          : choice.overlap;
    model::require_known(slot.slot, name, slot.names);
  }
  SelectedModel selected;
  [&]<class... Model>(model::TypeList<Model...>) {
    const auto take = [&]<class M>() {
      selected.evaluate =
          one_material ? &ContactForces<M, true>::evaluate : &ContactForces<M, false>::evaluate;
      if constexpr (M::induced_overlap)
        selected.induced_overlaps = &M::Overlap::template overlaps<typename M::Normal>;
      selected.normal = model::law_of<typename M::Normal>();
      selected.history = {M::history_doubles > 0, M::induced_overlap};
      selected.one_material = one_material;
    };
    ((!selected.evaluate && model::matches<Model>(choice, multi_contact)
          ? (take.template operator()<Model>(), 0)
          : 0),
     ...);
  }(model::Models{});
  if (!selected.evaluate) model::refuse_combination(choice);
  return selected;
}

} // namespace mcdem
