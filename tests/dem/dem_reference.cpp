// Writes and checks the stored DEM results of tests/data/dem (reference_cases.hpp).
//   dem_reference golden    OUTDIR [filter]   default integrator and settings (regression)
//   dem_reference yardstick OUTDIR [filter]   tol 1e-6, far field rebuilt at every evaluation
//   dem_reference compare   DIR [integrator|-] [tol|-] [far_field_refresh|-] [filter] [coupling|-] [yield_tol_factor] [run_in_tol_factor]
//   dem_reference yardstick-from-case OUTDIR CASE.json   the tight solution of a stored case's input
//   dem_reference yardstick-from-snapshot OUTDIR SNAPSHOT AGGREGATE_ID DURATION NAME [Y]
//       the yardstick of a population aggregate meeting a monomer (the bench's placement,
//       bench_dem_population, or its y offset Y R_ij instead of 0.35 R_ij), over DURATION
//       (1/gammadot): for cases that need a real aggregate (restructuring, yields,
//       captures); the stored file holds its input positions.
// compare re-runs every stored case of DIR (name containing filter) with the given
// settings ("-": the configuration's default) and prints, per case, steps, wall time,
// outcome agreement (bonded graph) and the largest final displacement from the stored
// result, as a Markdown table (docs/dem.md, docs/performance.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/atomic_file.hpp"
#include "population/snapshot_io.hpp"
#include "reference_cases.hpp"

using namespace shearagg;
using namespace shearagg::testing;
namespace fs = std::filesystem;

namespace {

double arg_or(int argc, char** argv, int i, double def) {
  if (argc <= i || std::string(argv[i]) == "-") return def;
  return std::atof(argv[i]);
}

int write(const std::string& dir, const std::vector<ReferenceCase>& cases, const RunOverrides& o,
          const std::string& filter) {
  fs::create_directories(dir);
  for (const auto& c : cases) {
    if (c.name.find(filter) == std::string::npos) continue;
    const auto t0 = std::chrono::steady_clock::now();
    const StoredResult r = run_case(c, o);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j = to_json(r);
    j["generated_by"] = "build/bench/dem_reference (tests/dem/dem_reference.cpp)";
    write_text_atomically(dir + "/" + c.name + ".json", j.dump(1) + "\n");
    std::printf("%-28s N=%zu steps %lld bonds %zu wall %.1f s\n", c.name.c_str(), r.x.size(),
                static_cast<long long>(r.steps), r.bonds.size(), wall);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: dem_reference golden|yardstick OUTDIR [filter] | compare DIR [integrator] [tol] "
                 "[far_field_refresh] [filter] [exact|reused] [yield_tol_factor] [run_in_tol_factor] [FLAGS: follow,lag,nolag,pcg,nopcg,verbose,gap=X,legs=T,rlegs=T]\n");
    return 2;
  }
  const std::string mode = argv[1], dir = argv[2];
  try {
    if (mode == "golden") return write(dir, golden_cases(), {}, argc > 3 ? argv[3] : "");
    if (mode == "yardstick" || mode == "golden-tight") {
      // golden-tight: the golden cases at the yardstick's settings (to judge a golden
      // difference without storing it).
      RunOverrides o;
      o.tol = 1e-6;
      o.far_field_refresh = 0;
      o.yield_tol_factor = o.run_in_tol_factor = 1;  // the yardstick: one tight tolerance throughout
      o.dev_flags = "norigid";                       // ... and the flexible integrator throughout
      return write(dir, mode == "yardstick" ? yardstick_cases() : golden_cases(), o, argc > 3 ? argv[3] : "");
    }
    if (mode == "yardstick-from-snapshot" && argc > 6) {
      const Population pop = read_population(argv[3]);
      const std::int64_t id = std::atoll(argv[4]);
      const Aggregate* big = nullptr;
      for (const auto& a : pop.aggregates)
        if (a.id == id) big = &a;
      if (!big) fail(ErrorKind::Input, std::string(argv[3]) + ": no aggregate " + argv[4]);
      ReferenceCase c;
      c.name = argv[6];
      c.population = pop.population_label;
      const Vec3 cm = centre_of_mass(*big);
      for (const auto& p : big->x) c.xi.push_back(p - cm);
      c.xj = {bench_offset(outer_radius(*big) + 1.0)};  // a monomer, as bench_dem_population places it
      if (argc > 7) {  // ... or at another y (a fraction of R_ij), e.g. for a capture
        const double R = outer_radius(*big) + 1.0;
        c.xj[0].y() = std::atof(argv[7]) * R;
      }
      c.duration = std::atof(argv[5]);
      RunOverrides o;
      o.tol = 1e-6;
      o.far_field_refresh = 0;
      o.yield_tol_factor = o.run_in_tol_factor = 1;  // the yardstick: one tight tolerance throughout
      o.dev_flags = "norigid";                       // ... and the flexible integrator throughout
      return write(dir, {c}, o, "");
    }
    if (mode == "yardstick-from-case" && argc > 3) {
      // The tight solution of the input of a stored case (positions, duration, population,
      // name; its results are ignored): a case made by hand, e.g. two aggregates.
      RunOverrides o;
      o.tol = 1e-6;
      o.far_field_refresh = 0;
      o.yield_tol_factor = o.run_in_tol_factor = 1;  // the yardstick: one tight tolerance throughout
      o.dev_flags = "norigid";                       // ... and the flexible integrator throughout
      return write(dir, {read_stored(argv[3]).input}, o, "");
    }
    if (mode == "compare") {
      RunOverrides o;
      if (argc > 3 && std::string(argv[3]) != "-") o.integrator = integrator_from_name(argv[3]);
      o.tol = arg_or(argc, argv, 4, -1);
      o.far_field_refresh = arg_or(argc, argv, 5, -1);
      const std::string filter = argc > 6 ? argv[6] : "";
      if (argc > 7 && std::string(argv[7]) != "-") o.coupling = argv[7];
      o.yield_tol_factor = arg_or(argc, argv, 8, -1);
      o.run_in_tol_factor = arg_or(argc, argv, 9, -1);
      if (argc > 10) o.dev_flags = argv[10];
      std::printf(
          "| case | N | stored steps | steps (rejected) | wall (s) | same graph | bonds | max final \\|dx\\| (a) | "
          "notes |\n");
      std::printf("|---|---|---|---|---|---|---|---|---|\n");
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".json") files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        const StoredResult ref = read_stored(f.string());
        if (ref.input.name.find(filter) == std::string::npos) continue;
        const auto t0 = std::chrono::steady_clock::now();
        dem::DemReport rep;
        const StoredResult r = run_case(ref.input, o, &rep);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::string notes = std::to_string(rep.far_field_builds) + " far-field builds; steps in contact run-ins " +
                            std::to_string(rep.steps_in_run_in) + ", after yields " +
                            std::to_string(rep.steps_after_yield) + " (" + std::to_string(rep.contacts_formed) +
                            " contacts formed, " + std::to_string(rep.yields) + " yields)";
        if (rep.rigid_used) {
          char buf[256];
          std::snprintf(buf, sizeof buf, "max spring load %.0f%% of yield; %d hand-overs, %.2f/gammadot flexible%s%s",
                        100 * rep.rigid_max_load_ratio, rep.rigid_handovers, rep.rigid_flexible_time,
                        rep.rigid_handovers ? "; last: " : "", rep.rigid_handover_reason.c_str());
          notes += std::string("; ") + buf;
        }
        std::printf("| %s | %zu | %lld | %lld (%lld) | %.2f | %s | %zu/%zu | %.2e | %s |\n", ref.input.name.c_str(),
                    r.x.size(), static_cast<long long>(ref.steps), static_cast<long long>(r.steps),
                    static_cast<long long>(rep.rejected), wall, r.bonds == ref.bonds ? "yes" : "NO", r.bonds.size(),
                    ref.bonds.size(), max_deviation(r.x, ref.x), notes.c_str());
        std::fflush(stdout);
      }
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_reference: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "dem_reference: unknown mode %s\n", mode.c_str());
  return 2;
}
