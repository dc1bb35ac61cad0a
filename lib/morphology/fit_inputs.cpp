#include "morphology/fit_inputs.hpp"

#include <algorithm>
#include <tuple>

#include "core/error.hpp"
#include "morphology/input.hpp"

namespace shearagg::morphology {

void FitInputs::add(const std::string& path, const std::string& population, const std::string& realization,
                    std::int64_t event, const std::vector<FitAggregate>& aggregates) {
  if (opt_.every > 0 && event < 0)
    fail(ErrorKind::Mismatch, path +
                                  ": event count unknown (-1); give --every 0 to use every input, or "
                                  "analyse text input with analyze-morphology --event-index N");
  if (!population.empty()) populations_.insert(population);
  const auto [it, fresh] = seen_.emplace(std::make_pair(realization, event), path);
  if (!fresh)
    fail(ErrorKind::Mismatch, path + ": realization '" + realization + "' event " + std::to_string(event) +
                                  " is also in " + it->second + " (same snapshot twice?)");
  info_.push_back(FitInputInfo{path, population, realization, event, 0});
  for (const FitAggregate& a : aggregates)
    rows_.push_back({realization, event, a.id, a.size, a.rg, a.rg_sphere, info_.size() - 1});
}

void FitInputs::add_file(const std::string& path) {
  if (is_hdf5_file(path)) {
    LoadOptions lo;
    const LoadedInput in = load_aggregates(path, lo);
    std::vector<FitAggregate> aggs;
    for (const auto& a : analyze_aggregates(in.aggregates, lo.text.geometry, path))
      aggs.push_back(FitAggregate{a.id, a.size, a.rg, a.rg_sphere});
    add(path, in.source.population, in.source.realization, in.source.event, aggs);
    return;
  }
  // A table may hold several sets, their rows in any order: group them, in order of first
  // appearance, and add each set once.
  struct Set {
    std::string population, realization;
    std::int64_t event;
    std::vector<FitAggregate> aggregates;
  };
  std::vector<Set> sets;
  std::map<std::pair<std::string, std::int64_t>, std::size_t> index;
  for (const TableRow& r : read_aggregates_csv(path)) {
    const auto key = std::make_pair(r.realization, r.event);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, sets.size()).first;
      sets.push_back(Set{r.population, r.realization, r.event, {}});
    }
    sets[it->second].aggregates.push_back(FitAggregate{r.aggregate_id, r.size, r.rg, r.rg_sphere});
  }
  for (const Set& s : sets) add(path, s.population, s.realization, s.event, s.aggregates);
}

FitSelection FitInputs::points() const {
  if (populations_.size() > 1)
    fail(ErrorKind::Mismatch, "inputs mix populations (" + *populations_.begin() + ", " + *populations_.rbegin() +
                                  "): fit each population separately");
  const bool point = opt_.rg_definition == "point";
  // Selection (E28 on P >= min_size, every `every` events), then a canonical order so that
  // the bootstrap does not depend on the order of the inputs.
  std::vector<Row> used;
  for (const Row& r : rows_)
    if (r.size >= opt_.min_size && (opt_.every == 0 || r.event % opt_.every == 0)) used.push_back(r);
  auto rg = [&](const Row& r) { return point ? r.rg : r.rg_sphere; };
  std::sort(used.begin(), used.end(), [&](const Row& a, const Row& b) {
    const double ra = rg(a), rb = rg(b);
    return std::tie(a.realization, a.event, a.id, a.size, ra) < std::tie(b.realization, b.event, b.id, b.size, rb);
  });
  if (used.size() < 3)
    fail(ErrorKind::Input, "only " + std::to_string(used.size()) +
                               " aggregates with P >= " + std::to_string(opt_.min_size) + " in inputs every " +
                               std::to_string(opt_.every) + " events; at least 3 are needed");
  FitSelection sel;
  sel.inputs = info_;
  for (const Row& r : used) {
    if (!(rg(r) > 0.0))
      fail(ErrorKind::Input, info_[r.input].path + ": aggregate " + std::to_string(r.id) +
                                 " has P = " + std::to_string(r.size) + " but Rg = 0");
    sel.points.push_back(FitPoint{static_cast<double>(r.size), rg(r), r.realization});
    ++sel.inputs[r.input].n_used;
  }
  // Inputs listed in a canonical order too (output independent of the command line order).
  std::sort(sel.inputs.begin(), sel.inputs.end(), [](const FitInputInfo& a, const FitInputInfo& b) {
    return std::tie(a.realization, a.event, a.path) < std::tie(b.realization, b.event, b.path);
  });
  return sel;
}

}  // namespace shearagg::morphology
