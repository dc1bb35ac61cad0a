// fit-fractal: mass-size law P = k_f (Rg/a)^d_f (MODEL.md E28) fitted on the aggregates
// with P >= --min-size from snapshots every --every encounter events, across
// realizations; percentile-bootstrap 95 % intervals over aggregates and over
// realizations. docs/morphology.md, "fit-fractal".
#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "../tool_main.hpp"
#include "core/atomic_file.hpp"
#include "morphology/fractal_fit.hpp"
#include "morphology/input.hpp"
#include "morphology/tables.hpp"

int main(int argc, char** argv) {
  using namespace shearagg;
  using namespace shearagg::morphology;
  CLI::App app{
      "fit-fractal: least-squares fit of ln P = ln k_f + d_f ln(Rg/a) (E28) on the aggregates with\n"
      "P >= --min-size of the inputs whose event count is a multiple of --every, with percentile-bootstrap\n"
      "intervals (resampling aggregates, and resampling whole realizations). Inputs: per-aggregate CSV\n"
      "tables written by analyze-morphology --csv (columns population, realization, event, P, Rg_a,\n"
      "Rg_sphere_a), or HDF5 population snapshots / encounter results (realization = snapshot seed,\n"
      "event = events completed). Rg in units of the primary radius a. Output: JSON (docs/morphology.md)."};
  add_standard_flags(app);
  std::vector<std::string> inputs;
  std::string out, rgdef = "point";
  int min_size = 8, nboot = 2000;
  std::int64_t every = 100;
  std::uint64_t seed = 1;
  double conf = 0.95;
  app.add_option("inputs", inputs, "morphology CSV tables and/or HDF5 snapshots")->required();
  app.add_option("-o,--output", out, "fit result (JSON) to write")->required();
  app.add_option("--min-size", min_size, "use aggregates with P >= this (default 8)");
  app.add_option("--every", every, "use inputs whose event count is a multiple of this (default 100; 0 = all inputs)");
  app.add_option("--rg", rgdef, "radius of gyration: point (E21, point masses, default) | sphere (with 3/5 a^2 self-term)")
      ->check(CLI::IsMember({"point", "sphere"}));
  app.add_option("--bootstrap", nboot, "bootstrap replicates (default 2000)");
  app.add_option("--seed", seed, "bootstrap seed (default 1)");
  app.add_option("--confidence", conf, "confidence level of the intervals (default 0.95)");

  return run_tool(app, "fit-fractal", argc, argv, [&] {
    require_distinct_paths(inputs, {out});
    if (min_size < 2) fail(ErrorKind::Usage, "--min-size must be >= 2 (a monomer has Rg = 0)");
    if (every < 0) fail(ErrorKind::Usage, "--every must be >= 0");
    if (nboot < 1 || nboot > 1000000) fail(ErrorKind::Usage, "--bootstrap must be in [1, 1e6]");
    if (!(conf > 0.0 && conf < 1.0)) fail(ErrorKind::Usage, "--confidence must be in (0, 1)");
    for (const auto& p : inputs)
      if (p == out) fail(ErrorKind::Usage, "output file " + out + " is also an input");

    struct Row {
      std::string realization;
      std::int64_t event, id;
      int size;
      double rg;
      std::size_t input;
    };
    std::vector<Row> rows;
    std::vector<FitInputInfo> info;
    std::set<std::string> populations;
    // (realization, event) -> input that provided it (a snapshot given twice is an error).
    std::map<std::pair<std::string, std::int64_t>, std::string> seen;
    auto add_set = [&](const std::string& path, const std::string& pop, const std::string& real, std::int64_t ev) {
      if (every > 0 && ev < 0)
        fail(ErrorKind::Mismatch, path + ": event count unknown (-1); give --every 0 to use every input, or "
                                         "analyse text input with analyze-morphology --event N");
      if (!pop.empty()) populations.insert(pop);
      auto [it, fresh] = seen.emplace(std::make_pair(real, ev), path);
      if (!fresh && it->second != path)
        fail(ErrorKind::Mismatch, path + ": realization '" + real + "' event " + std::to_string(ev) +
                                      " is also in " + it->second + " (same snapshot twice?)");
    };
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      const std::string& path = inputs[k];
      std::map<std::pair<std::string, std::int64_t>, std::size_t> sets;  // per input: (real, event) -> info index
      auto info_for = [&](const std::string& pop, const std::string& real, std::int64_t ev) {
        auto key = std::make_pair(real, ev);
        auto it = sets.find(key);
        if (it != sets.end()) return it->second;
        add_set(path, pop, real, ev);
        info.push_back(FitInputInfo{path, pop, real, ev, 0});
        sets.emplace(key, info.size() - 1);
        return info.size() - 1;
      };
      if (is_hdf5_file(path)) {
        LoadOptions lo;
        const LoadedInput in = load_aggregates(path, lo);
        const auto m = analyze_aggregates(in.aggregates, lo.text.geometry, path);
        const std::size_t ii = info_for(in.source.population, in.source.realization, in.source.event);
        for (const auto& a : m)
          rows.push_back({in.source.realization, in.source.event, a.id, a.size, rgdef == "point" ? a.rg : a.rg_sphere, ii});
      } else {
        for (const TableRow& r : read_aggregates_csv(path)) {
          const std::size_t ii = info_for(r.population, r.realization, r.event);
          rows.push_back({r.realization, r.event, r.aggregate_id, r.size, rgdef == "point" ? r.rg : r.rg_sphere, ii});
        }
      }
    }
    if (populations.size() > 1)
      fail(ErrorKind::Mismatch, "inputs mix populations (" + *populations.begin() + ", " + *populations.rbegin() +
                                    "): fit each population separately");
    // Selection, then a canonical order so the bootstrap does not depend on input order.
    std::vector<Row> used;
    for (const Row& r : rows)
      if (r.size >= min_size && (every == 0 || r.event % every == 0)) used.push_back(r);
    std::sort(used.begin(), used.end(), [](const Row& a, const Row& b) {
      return std::tie(a.realization, a.event, a.id, a.size, a.rg) < std::tie(b.realization, b.event, b.id, b.size, b.rg);
    });
    if (used.size() < 3)
      fail(ErrorKind::Input, "only " + std::to_string(used.size()) + " aggregates with P >= " + std::to_string(min_size) +
                                 " in inputs every " + std::to_string(every) + " events; at least 3 are needed");
    std::vector<FitPoint> pts;
    for (const Row& r : used) {
      if (!(r.rg > 0.0))
        fail(ErrorKind::Input, info[r.input].path + ": aggregate " + std::to_string(r.id) + " has P = " +
                                   std::to_string(r.size) + " but Rg = 0");
      pts.push_back(FitPoint{static_cast<double>(r.size), r.rg, r.realization});
      ++info[r.input].n_used;
    }
    FractalFitOptions fo;
    fo.n_bootstrap = nboot;
    fo.seed = seed;
    fo.confidence = conf;
    const FractalFit fit = fit_fractal(pts, fo);
    // Inputs listed in a canonical order too (output independent of the command line order).
    std::sort(info.begin(), info.end(), [](const FitInputInfo& a, const FitInputInfo& b) {
      return std::tie(a.realization, a.event, a.path) < std::tie(b.realization, b.event, b.path);
    });
    FitSettings fs;
    fs.min_size = min_size;
    fs.every = every;
    fs.rg_definition = rgdef;
    write_text_atomically(out, dump_json(fit_json(fit, fs, info, pts)));
  });
}
