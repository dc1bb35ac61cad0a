// analyze-morphology: per-aggregate morphology (docs/model.md E1, E21-E26) and snapshot
// statistics (E27, section 7 distributions) of a population snapshot, an encounter
// result or a plain-text aggregate list. docs/morphology.md.

#include "../tool_main.hpp"
#include "core/atomic_file.hpp"
#include "morphology/input.hpp"
#include "morphology/statistics.hpp"
#include "morphology/tables.hpp"

int main(int argc, char** argv) {
  using namespace shearagg;
  using namespace shearagg::morphology;
  CLI::App app{
      "analyze-morphology: morphology of every aggregate of one input (docs/morphology.md).\n"
      "Per aggregate: P, outer radius R (E1), Rg (E21, point masses) and Rg_sphere = sqrt(Rg^2 + 3/5 a^2),\n"
      "bonds, <n_c> = 2 n_b/P, <theta> (E22), inertia-ellipsoid semi-axes a1 >= a2 >= a3 and\n"
      "AR = 2 a1/(a2 + a3) (E23-E26). Per snapshot: <P>, monomer/dimer fractions, d32 (E27), the AR\n"
      "distribution for P >= --ar-min-size, <n_c> and <theta> against P.\n"
      "Lengths are written in metres (*_m) and in units of the primary radius a (*_a).\n"
      "Input: population snapshot or encounter result (HDF5, docs/formats.md) or a text aggregate list\n"
      "('<aggregate_id> <x> <y> <z>' per particle; optional 'units a|m', 'radius <m>', 'bond <id> <p> <q>')."};
  add_standard_flags(app);
  std::string input, fmt = "auto", csv, json_out, stats_out, units, realization;
  double radius = 0.0, bond_tol = 0.01, max_overlap = 0.05, ar_bin = 0.1;
  int ar_min = 5;
  std::int64_t event = -1;
  app.add_option("input", input, "input file (snapshot .h5, encounter .h5 or text aggregate list)")->required();
  app.add_option(
         "--format", fmt,
         "input format: auto | snapshot | encounter | text (default auto: by HDF5 signature and 'format' attribute)")
      ->check(CLI::IsMember({"auto", "snapshot", "encounter", "text"}));
  app.add_option("--csv", csv, "per-aggregate table (CSV) to write");
  app.add_option("--json", json_out, "per-aggregate table (JSON) to write");
  app.add_option("--stats", stats_out, "snapshot statistics (JSON) to write");
  auto* o_units =
      app.add_option("--units", units,
                     "text input: coordinate unit if the file has no 'units' line: a (primary radius, default) | m")
          ->check(CLI::IsMember({"a", "m"}));
  auto* o_radius = app.add_option("--radius", radius,
                                  "text input: primary radius a in metres if the file has no 'radius' line (needed for "
                                  "m; without it SI columns are empty)");
  app.add_option("--bond-tol", bond_tol,
                 "bond criterion for text input without bond lines: |x_p - x_q| <= 2a(1 + bond-tol); stored bonds may "
                 "not be longer (default 0.01)");
  app.add_option("--max-overlap", max_overlap,
                 "input error if two centres are closer than 2a(1 - max-overlap) (default 0.05)");
  app.add_option("--ar-min-size", ar_min, "AR distribution over aggregates with P >= this (default 5)");
  app.add_option("--ar-bin-width", ar_bin, "AR histogram bin width, bins start at AR = 1 (default 0.1)");
  auto* o_real = app.add_option("--realization", realization,
                                "realization label written to the outputs (default: snapshot seed, else 'default')");
  auto* o_event = app.add_option(
      "--event-index", event, "number of encounter events completed (default: from the snapshot, text -1 = unknown)");
  add_renamed_option(app, "--event",
                     "--event-index N (an event count here; --event is an event file in dem-encounter)");

  return run_tool(app, "analyze-morphology", argc, argv, [&] {
    if (csv.empty() && json_out.empty() && stats_out.empty())
      fail(ErrorKind::Usage, "nothing to do: give at least one of --csv, --json, --stats");
    require_distinct_paths({input}, {csv, json_out, stats_out});
    if (!(bond_tol >= 0.0 && bond_tol < 1.0)) fail(ErrorKind::Usage, "--bond-tol must be in [0, 1)");
    if (!(max_overlap >= 0.0 && max_overlap < 1.0)) fail(ErrorKind::Usage, "--max-overlap must be in [0, 1)");
    if (ar_min < 1) fail(ErrorKind::Usage, "--ar-min-size must be >= 1");
    if (!(ar_bin > 0.0 && ar_bin < 1e6)) fail(ErrorKind::Usage, "--ar-bin-width must be > 0");
    LoadOptions lo;
    lo.format = fmt == "snapshot"    ? InputFormat::Snapshot
                : fmt == "encounter" ? InputFormat::Encounter
                : fmt == "text"      ? InputFormat::Text
                                     : InputFormat::Auto;
    if (o_units->count()) lo.text.units = units == "m" ? LengthUnit::Metre : LengthUnit::A;
    if (o_radius->count()) {
      if (!(radius > 0.0 && radius < 1.0)) fail(ErrorKind::Usage, "--radius must be in metres, > 0");
      lo.text.radius_m = radius;
    }
    lo.text.geometry.bond_tol = bond_tol;
    lo.text.geometry.max_overlap = max_overlap;
    if (o_real->count()) lo.realization = realization;
    if (o_event->count()) lo.event = event;

    const LoadedInput in = load_aggregates(input, lo);
    if (in.aggregates.empty()) fail(ErrorKind::Input, input + ": no aggregates");
    const auto m = analyze_aggregates(in.aggregates, lo.text.geometry, input);
    // Everything is computed first, and the outputs are written as one: a failure at any
    // point, also while writing, leaves none of them behind.
    std::vector<std::pair<std::string, std::string>> outputs;
    if (!csv.empty()) outputs.emplace_back(csv, aggregates_csv(in.source, m));
    if (!json_out.empty()) outputs.emplace_back(json_out, dump_json(aggregates_json(in.source, m)));
    if (!stats_out.empty()) {
      StatisticsOptions so;
      so.ar_min_size = ar_min;
      so.ar_bin_width = ar_bin;
      outputs.emplace_back(stats_out, dump_json(statistics_json(in.source, compute_statistics(m, so))));
    }
    write_text_files_atomically(outputs);
  });
}
