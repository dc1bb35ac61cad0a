// fit-fractal: mass-size law P = k_f (Rg/a)^d_f (docs/model.md E28) fitted on the aggregates
// with P >= --min-size from snapshots every --every encounter events, across
// realizations; percentile-bootstrap 95 % intervals over aggregates and over
// realizations. The selection lives in morphology/fit_inputs.hpp, the fit in
// morphology/fractal_fit.hpp. docs/morphology.md, "fit-fractal".
#include "../tool_main.hpp"
#include "core/atomic_file.hpp"
#include "morphology/fit_inputs.hpp"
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
  app.add_option("-o,--out", out, "fit result (JSON) to write")->required();
  add_renamed_option(app, "--output", "-o/--out");
  app.add_option("--min-size", min_size, "use aggregates with P >= this (default 8)");
  app.add_option("--every", every, "use inputs whose event count is a multiple of this (default 100; 0 = all inputs)");
  app.add_option("--rg", rgdef,
                 "radius of gyration: point (E21, point masses, default) | sphere (with 3/5 a^2 self-term)")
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
    require_distinct_inputs(inputs);
    FitSelectionOptions so;
    so.min_size = min_size;
    so.every = every;
    so.rg_definition = rgdef;
    FitInputs fit_inputs(so);
    for (const auto& path : inputs) fit_inputs.add_file(path);
    const FitSelection sel = fit_inputs.points();
    FractalFitOptions fo;
    fo.n_bootstrap = nboot;
    fo.seed = seed;
    fo.confidence = conf;
    const FractalFit fit = fit_fractal(sel.points, fo);
    FitSettings fs;
    fs.min_size = min_size;
    fs.every = every;
    fs.rg_definition = rgdef;
    write_text_atomically(out, dump_json(fit_json(fit, fs, sel.inputs, sel.points)));
  });
}
