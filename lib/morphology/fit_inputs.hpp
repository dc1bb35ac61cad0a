// The inputs of the mass-size fit (E28, docs/model.md section 6): which aggregates of which
// snapshots or tables enter fit-fractal, checked and put in a canonical order so that the
// fit does not depend on the order of the inputs. docs/morphology.md, "fit-fractal".
#pragma once
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "morphology/fractal_fit.hpp"
#include "morphology/tables.hpp"

namespace shearagg::morphology {

struct FitSelectionOptions {
  int min_size = 8;                     // aggregates with P >= min_size
  std::int64_t every = 100;             // inputs whose event count is a multiple of this; 0 = all
  std::string rg_definition = "point";  // "point" (E21) or "sphere" (Rg_sphere)
};

// One aggregate as the fit sees it (Rg in units of a).
struct FitAggregate {
  std::int64_t id = -1;
  int size = 0;
  double rg = 0.0, rg_sphere = 0.0;
};

// The points of the fit in canonical order (realization, event, id, P, Rg), and the input
// sets they came from in canonical order (realization, event, path), with n_used filled.
struct FitSelection {
  std::vector<FitPoint> points;
  std::vector<FitInputInfo> inputs;
};

class FitInputs {
 public:
  explicit FitInputs(FitSelectionOptions opt) : opt_(std::move(opt)) {}

  // One set: the aggregates of one (realization, event) of one input file. Error(Mismatch)
  // if the event count is unknown (-1) while every > 0, or if the same (realization, event)
  // was added before (the same snapshot in two files).
  void add(const std::string& path, const std::string& population, const std::string& realization, std::int64_t event,
           const std::vector<FitAggregate>& aggregates);

  // Reads one input file and adds its sets: an HDF5 population snapshot or encounter result
  // (measured with the default geometry options), or a per-aggregate CSV table written by
  // analyze-morphology (its rows grouped by (realization, event)).
  void add_file(const std::string& path);

  // Selects the aggregates with P >= min_size from the sets whose event is a multiple of
  // every. Error(Mismatch) if the sets mix populations; Error(Input) if fewer than 3
  // aggregates are selected or a selected aggregate with P >= 2 has Rg = 0.
  FitSelection points() const;

 private:
  struct Row {
    std::string realization;
    std::int64_t event, id;
    int size;
    double rg, rg_sphere;
    std::size_t input;
  };
  FitSelectionOptions opt_;
  std::vector<Row> rows_;
  std::vector<FitInputInfo> info_;
  std::set<std::string> populations_;
  std::map<std::pair<std::string, std::int64_t>, std::string> seen_;  // (realization, event) -> path
};

}  // namespace shearagg::morphology
