// Benchmark: one full E20 encounter of a big aggregate taken from a
// population snapshot with a monomer, as the reference run's workload (a big aggregate
// meeting a monomer: its rate grows as R_ij^3).
// Usage: bench_dem_population SNAPSHOT.h5 AGGREGATE_ID [integrator=implicit] [fraction=1] [tol=config]
//                             [far_field_refresh=config] [far_field_coupling=config]
//                             [yield_tol_factor] [run_in_tol_factor] [FLAGS]   ("-": the default;
//                             FLAGS: comma-separated development flags, reference_cases.hpp
//                             apply_dev_flags: follow, lag, nolag, pcg, nopcg, verbose, gap=X, ...) [Y]
// Placement: E7 offset (0.2, Y = 0.35) R_ij, 5 R_ij upstream; orientation as stored.
// fraction < 1 simulates that fraction of the E20 duration and extrapolates linearly
// (marked ~). Prints one Markdown row; the diagnostics go to stderr.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dem_test_util.hpp"
#include "reference_cases.hpp"
#include "population/geometry.hpp"
#include "population/snapshot_io.hpp"

using namespace shearagg;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_dem_population SNAPSHOT AGGREGATE_ID [integrator] [fraction] [tol]\n");
    return 2;
  }
  try {
    const Population pop = read_population(argv[1]);
    const std::int64_t id = std::atoll(argv[2]);
    const DemIntegrator integrator = testing::integrator_from_name(argc > 3 ? argv[3] : "implicit");
    const double fraction = argc > 4 ? std::atof(argv[4]) : 1.0;
    const Aggregate* big = nullptr;
    for (const auto& a : pop.aggregates)
      if (a.id == id) big = &a;
    if (!big) {
      std::fprintf(stderr, "no aggregate %lld\n", static_cast<long long>(id));
      return 2;
    }
    nlohmann::json extra = nlohmann::json::object();
    if (argc > 6 && std::string(argv[6]) != "-") extra["hydrodynamics"]["far_field_refresh"] = std::atof(argv[6]);
    if (argc > 7 && std::string(argv[7]) != "-") extra["hydrodynamics"]["far_field_coupling"] = argv[7];
    const RunConfig cfg = testing::dem_config(pop.population_label, extra);
    dem::DemSettings s = dem::DemSettings::from_config(cfg);
    s.integrator = integrator;
    if (argc > 5 && std::string(argv[5]) != "-") s.tol = std::atof(argv[5]);
    if (argc > 8 && std::string(argv[8]) != "-") s.yield_tol_factor = std::atof(argv[8]);
    if (argc > 9 && std::string(argv[9]) != "-") s.run_in_tol_factor = std::atof(argv[9]);
    if (argc > 10) testing::apply_dev_flags(argv[10], s);
    Aggregate mono;
    mono.x = {Vec3::Zero()};
    const double R = outer_radius(*big) + 1.0;
    Vec3 off = testing::bench_offset(R);
    if (argc > 11 && std::string(argv[11]) != "-") off.y() = std::atof(argv[11]) * R;  // e.g. a capture
    dem::EncounterSystem sys;
    sys.id_i = big->id;
    sys.id_j = -2;
    sys.n_i = big->size();
    sys.n_j = 1;
    const Vec3 c = centre_of_mass(*big);
    for (const auto& p : big->x) {
      sys.x.push_back(p - c);
      sys.origin.push_back(0);
    }
    sys.bonds = big->bonds;
    sys.x.push_back(off);
    sys.origin.push_back(1);
    Event ev;
    ev.offset = off;
    ev.radius_i = outer_radius(*big);
    ev.radius_j = 1.0;
    const double duration = dem::encounter_duration(ev, cfg.dem.n_rot);
    const dem::DemReport rep = dem::simulate(sys, fraction * duration, cfg, s);
    std::fprintf(stderr, "%s\n", rep.to_json().dump().c_str());
    std::string oc;
    dem::split_components(sys, &oc);
    const char* mark = fraction < 1 ? "~" : "";
    std::printf("| %s | %d + 1 | %s, tol %g (x%g yields, x%g run-ins), refresh %g, %s | %s | %s%.0f | %ld | %s%.1f |\n",
                pop.population_label.c_str(), big->size(), setting_name(integrator), s.tol, s.yield_tol_factor,
                s.run_in_tol_factor, cfg.hydro.far_field_refresh, setting_name(cfg.hydro.far_field_coupling),
                fraction < 1 ? "(partial)" : oc.c_str(), mark, rep.steps / fraction, rep.far_field_builds, mark,
                rep.wall_seconds / fraction);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_population: %s\n", e.what());
    return 1;
  }
}
