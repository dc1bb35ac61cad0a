// The enumerated settings of the run configuration (docs/config.md), parsed once, when
// the configuration is loaded (parse_config), so that no code compares their names.
// Each has one table of names: the schema (workflow/schemas/config.schema.json) lists
// the same names in its "enum" (tests/core/test_config.cpp checks that they agree).
// dem.integrator stays a string: the set of integrators is open (lib/dem).
#pragma once
#include <array>
#include <optional>
#include <string>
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

// The name of a value ("B", "merge", ...), as in the configuration and in the files.
template <class E>
const char* setting_name(E value) {
  for (const auto& [v, name] : SettingNames<E>::names)
    if (v == value) return name;
  return "?";  // unreachable for a value of the enum
}

// The value of a name; nullopt for a name the setting does not have.
template <class E>
std::optional<E> setting_from_name(const std::string& name) {
  for (const auto& [v, n] : SettingNames<E>::names)
    if (name == n) return v;
  return std::nullopt;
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

// The value of `name`; Error(Config) "<source>: key '<key>': must be "a" or "b", got "x""
// otherwise (`key` defaults to the setting's configuration key).
template <class E>
E parse_setting(const std::string& name, const std::string& source, const std::string& key = SettingNames<E>::key) {
  if (const auto v = setting_from_name<E>(name)) return *v;
  fail(ErrorKind::Config,
       source + ": key '" + key + "': must be " + setting_names_list<E>() + ", got \"" + name + "\"");
}

}  // namespace shearagg
