// The enumerated settings of the run configuration (docs/config.md), parsed once, when
// the configuration is loaded (parse_config), so that no code compares their names.
// Each has one table of names: the schema (workflow/schemas/config.schema.json) lists
// the same names in its "enum" (tests/core/test_config.cpp checks that they agree).
// A setting may also have development values (dem.integrator): members of the enum that
// code and the benches may set (DemSettings), with names for files and messages, but
// that the configuration and the command line refuse.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "core/error.hpp"

namespace shearagg {

// "population": A = central forces only, B = plus bond springs (docs/model.md 1, 4.3).
enum class PopulationModel { A, B };
// "dem.model": the encounter resolver (docs/model.md section 5).
enum class DemModel { Stokesian, Ballistic, Merge };
// "mc.kernel": E2, or a verification kernel f_ij = K/DeltaV (docs/tools.md, mc-schedule).
enum class KernelKind { Encounter, Constant, Sum, Product };
// "mc.orientation": the orientation of the aggregates at the start of an encounter.
enum class Orientation { Keep, Random };
// "springs.yield": what a spring does when its strain exceeds the maximum (docs/model.md 4.3 [choice]).
enum class YieldRule {
  Reanchor,  // re-anchored unstrained in the current configuration (the default)
  Cap,       // the strain is held at the maximum (perfectly plastic slider)
};
// "dem.integrator": the time integrator of the Stokesian DEM (docs/dem.md).
enum class DemIntegrator {
  Implicit,          // the Rosenbrock W-method ROS2 (the default; lib/dem/rosenbrock_w.hpp)
  ExplicitPaper,     // explicit Euler with the E19 step, the published method (lib/dem/explicit_paper.hpp)
  ImplicitRos34pw2,  // development only: the third-order W-method ROS34PW2 (lib/dem/rosenbrock_w.hpp)
  Rigid,             // development only: rigid clusters (lib/dem/rigid_clusters.hpp)
};
// "hydrodynamics.far_field_coupling": the far field of two aggregates (docs/hydro.md "Two aggregates").
enum class FarFieldCoupling { Reused, Exact };

// The names of each setting, in the order of the schema's "enum".
template <class E>
struct SettingNames;
template <>
struct SettingNames<PopulationModel> {
  static constexpr const char* key = "population";
  static constexpr std::array<std::pair<PopulationModel, const char*>, 2> names{
      {{PopulationModel::A, "A"}, {PopulationModel::B, "B"}}};
};
template <>
struct SettingNames<DemModel> {
  static constexpr const char* key = "dem.model";
  static constexpr std::array<std::pair<DemModel, const char*>, 3> names{
      {{DemModel::Stokesian, "stokesian"}, {DemModel::Ballistic, "ballistic"}, {DemModel::Merge, "merge"}}};
};
template <>
struct SettingNames<KernelKind> {
  static constexpr const char* key = "mc.kernel";
  static constexpr std::array<std::pair<KernelKind, const char*>, 4> names{{{KernelKind::Encounter, "encounter"},
                                                                            {KernelKind::Constant, "constant"},
                                                                            {KernelKind::Sum, "sum"},
                                                                            {KernelKind::Product, "product"}}};
};
template <>
struct SettingNames<Orientation> {
  static constexpr const char* key = "mc.orientation";
  static constexpr std::array<std::pair<Orientation, const char*>, 2> names{
      {{Orientation::Keep, "keep"}, {Orientation::Random, "random"}}};
};
template <>
struct SettingNames<YieldRule> {
  static constexpr const char* key = "springs.yield";
  static constexpr std::array<std::pair<YieldRule, const char*>, 2> names{
      {{YieldRule::Reanchor, "reanchor"}, {YieldRule::Cap, "cap"}}};
};
template <>
struct SettingNames<DemIntegrator> {
  static constexpr const char* key = "dem.integrator";
  static constexpr std::array<std::pair<DemIntegrator, const char*>, 2> names{
      {{DemIntegrator::Implicit, "implicit"}, {DemIntegrator::ExplicitPaper, "explicit-paper"}}};
  // In development (docs/dem.md "Third-order W-method", "Rigid clusters (in development)").
  static constexpr std::array<std::pair<DemIntegrator, const char*>, 2> development{
      {{DemIntegrator::ImplicitRos34pw2, "implicit-ros34pw2"}, {DemIntegrator::Rigid, "rigid"}}};
};
template <>
struct SettingNames<FarFieldCoupling> {
  static constexpr const char* key = "hydrodynamics.far_field_coupling";
  static constexpr std::array<std::pair<FarFieldCoupling, const char*>, 2> names{
      {{FarFieldCoupling::Reused, "reused"}, {FarFieldCoupling::Exact, "exact"}}};
};

// The development values of a setting (SettingNames<E>::development), none for most.
template <class E, class = void>
struct DevelopmentNames {
  static constexpr std::array<std::pair<E, const char*>, 0> names{};
};
template <class E>
struct DevelopmentNames<E, std::void_t<decltype(SettingNames<E>::development)>> {
  static constexpr auto names = SettingNames<E>::development;
};

// The name of a value ("B", "merge", ...), as in the configuration and in the files
// (a development value has one too).
template <class E>
const char* setting_name(E value) {
  for (const auto& [v, name] : SettingNames<E>::names)
    if (v == value) return name;
  for (const auto& [v, name] : DevelopmentNames<E>::names)
    if (v == value) return name;
  return "?";  // unreachable for a value of the enum
}

// The value of a name the configuration accepts; nullopt for any other name
// (a development value included).
template <class E>
std::optional<E> setting_from_name(const std::string& name) {
  for (const auto& [v, n] : SettingNames<E>::names)
    if (name == n) return v;
  return std::nullopt;
}

// The value of a name, development values included (for code and the benches).
template <class E>
std::optional<E> setting_from_name_or_development(const std::string& name) {
  if (const auto v = setting_from_name<E>(name)) return v;
  for (const auto& [v, n] : DevelopmentNames<E>::names)
    if (name == n) return v;
  return std::nullopt;
}

// True for a development value (not a configuration value).
template <class E>
bool is_development_setting(E value) {
  for (const auto& [v, n] : DevelopmentNames<E>::names)
    if (v == value) return true;
  return false;
}

// "\"a\", \"b\" or \"c\"": the allowed names, for messages.
template <class E>
std::string setting_names_list() {
  std::string s;
  const auto& names = SettingNames<E>::names;
  for (std::size_t k = 0; k < names.size(); ++k)
    s += (k == 0 ? "" : (k + 1 == names.size() ? " or " : ", ")) + std::string("\"") + names[k].second + "\"";
  return s;
}

// Why `name` is not a value of the setting: "must be "a" or "b", got "x"", or for a
// development value "x" is in development, not a configuration value ...".
template <class E>
std::string setting_name_problem(const std::string& name) {
  const std::string allowed = "must be " + setting_names_list<E>();
  if (setting_from_name_or_development<E>(name))
    return "\"" + name + "\" is in development (settable in code and the benches, DemSettings), not a " +
           "configuration value: " + allowed;
  return allowed + ", got \"" + name + "\"";
}

// The value of `name`; Error(Config) "<source>: key '<key>': must be "a" or "b", got "x""
// otherwise, a development value included (`key` defaults to the setting's configuration key).
template <class E>
E parse_setting(const std::string& name, const std::string& source, const std::string& key = SettingNames<E>::key) {
  if (const auto v = setting_from_name<E>(name)) return *v;
  fail(ErrorKind::Config, source + ": key '" + key + "': " + setting_name_problem<E>(name));
}

}  // namespace shearagg
