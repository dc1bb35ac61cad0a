// Fixed encounters with stored results (tests/data/dem/):
//  - golden/: the default integrator at its default settings, re-run by
//    test_dem_golden so that any change that moves results shows (regression, not
//    accuracy);
//  - yardstick/: tight settings (tol 1e-6, far field rebuilt at every evaluation),
//    the accuracy reference against which every integrator and every approximation is
//    measured (bench dem_reference compare; docs/dem.md "Yardstick").
// A stored case holds its input (positions, n_i, duration, population), so the results
// do not depend on the generators below staying the same; bonds are rebuilt from the
// positions by make_system's touching rule (positions are stored round-trip exact).
#pragma once
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "dem_test_util.hpp"
#include "population/geometry.hpp"

namespace shearagg::testing {

struct ReferenceCase {
  std::string name;
  std::string population;
  std::vector<Vec3> xi, xj;
  double duration = 0;  // 1/gammadot
};

// Aggregate j translated along z (downstream from far upstream) until its smallest gap
// to i first falls below `gap`.
inline std::vector<Vec3> approach_until(const std::vector<Vec3>& xi, std::vector<Vec3> xj, double x0, double y0,
                                        double gap) {
  Vec3 c = Vec3::Zero();
  for (const auto& p : xj) c += p;
  c /= static_cast<double>(xj.size());
  for (auto& p : xj) p -= c;
  for (double z = -60.0; z < 60.0; z += 1e-3) {
    double g = 1e300;
    for (const auto& p : xj)
      for (const auto& q : xi) g = std::min(g, (p + Vec3(x0, y0, z) - q).norm() - 2.0);
    if (g < gap) {
      for (auto& p : xj) p += Vec3(x0, y0, z);
      return xj;
    }
  }
  fail(ErrorKind::Internal, "approach_until: no approach");
}

// Whole E20 encounter as bench_dem_encounter places it: offset (0.2, 0.35) R_ij, 5 R_ij upstream.
inline ReferenceCase whole_encounter(const std::string& name, const std::string& pop, int ni, int nj) {
  ReferenceCase c;
  c.name = name;
  c.population = pop;
  c.xi = random_cluster(ni, 11);
  c.xj = random_cluster(nj, 12);
  Aggregate ai, aj;
  ai.x = c.xi;
  aj.x = c.xj;
  const double R = outer_radius(ai) + outer_radius(aj);
  const Vec3 off = bench_offset(R);
  for (auto& p : c.xj) p += off;
  Event ev;
  ev.offset = off;
  ev.radius_i = outer_radius(ai);
  ev.radius_j = outer_radius(aj);
  c.duration = dem::encounter_duration(ev, 8.0);
  return c;
}

inline std::vector<ReferenceCase> golden_cases() {
  std::vector<ReferenceCase> v;
  for (const char* pop : {"A", "B"}) {
    const std::string p = pop;
    v.push_back({"monomer-dimer-" + p, p, {Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(0.4, 0.8, -3.8)}, 6.0});
    const auto cl = random_cluster(9, 11);
    v.push_back({"cluster9-monomer-" + p, p, cl, approach_until(cl, {Vec3::Zero()}, 1.0, 1.0, 0.3), 3.0});
    auto w = whole_encounter("monomer-monomer-whole-" + p, p, 1, 1);
    v.push_back(w);
  }
  return v;
}

inline std::vector<ReferenceCase> yardstick_cases() {
  std::vector<ReferenceCase> v;
  for (const char* pop : {"A", "B"}) {
    const std::string p = pop;
    v.push_back(whole_encounter("whole-1+1-" + p, p, 1, 1));
    v.push_back(whole_encounter("whole-9+1-" + p, p, 9, 1));
    v.push_back(whole_encounter("whole-5+5-" + p, p, 5, 5));
    // A big aggregate (random tree: the worst case for A, which collapses) meeting a
    // monomer, from 0.3 a before contact, over 4/gammadot (capture, the new bond, a
    // quarter of a tumble).
    const auto cl = random_cluster(49, 11);
    v.push_back({"cluster49-monomer-4-" + p, p, cl, approach_until(cl, {Vec3::Zero()}, 1.5, 2.5, 0.3), 4.0});
  }
  return v;
}

inline nlohmann::json vec_json(const std::vector<Vec3>& x) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : x) a.push_back({p.x(), p.y(), p.z()});
  return a;
}
inline std::vector<Vec3> json_vec(const nlohmann::json& a) {
  std::vector<Vec3> x;
  for (const auto& p : a) x.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
  return x;
}

inline std::vector<std::pair<int, int>> bond_graph(const dem::EncounterSystem& s) {
  std::vector<std::pair<int, int>> g;
  for (const auto& b : s.bonds) g.emplace_back(b.p, b.q);
  std::sort(g.begin(), g.end());
  return g;
}

struct StoredResult {
  ReferenceCase input;
  std::vector<Vec3> x;                     // final positions (units of a)
  std::vector<std::pair<int, int>> bonds;  // final contact graph
  std::int64_t steps = 0;
  nlohmann::json settings, diagnostics;
};

inline nlohmann::json to_json(const StoredResult& r) {
  nlohmann::json j;
  j["name"] = r.input.name;
  j["population"] = r.input.population;
  j["duration"] = r.input.duration;
  j["xi"] = vec_json(r.input.xi);
  j["xj"] = vec_json(r.input.xj);
  j["final_x"] = vec_json(r.x);
  j["final_bonds"] = r.bonds;
  j["steps"] = r.steps;
  j["settings"] = r.settings;
  j["diagnostics"] = r.diagnostics;
  j["units"] = {{"length", "a (primary radius)"}, {"time", "1/gammadot"}};
  return j;
}

inline StoredResult stored_from_json(const nlohmann::json& j) {
  StoredResult r;
  r.input.name = j.at("name");
  r.input.population = j.at("population");
  r.input.duration = j.at("duration");
  r.input.xi = json_vec(j.at("xi"));
  r.input.xj = json_vec(j.at("xj"));
  r.x = json_vec(j.at("final_x"));
  r.bonds = j.at("final_bonds").get<std::vector<std::pair<int, int>>>();
  r.steps = j.at("steps");
  r.settings = j.at("settings");
  r.diagnostics = j.value("diagnostics", nlohmann::json::object());
  return r;
}

inline StoredResult read_stored(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(ErrorKind::Input, "cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return stored_from_json(nlohmann::json::parse(ss.str()));
}

// Runs the case with the given overrides of the test configuration and settings.
struct RunOverrides {
  std::optional<DemIntegrator> integrator;  // unset: the configuration's default
  double tol = -1;                          // < 0: the configuration's default
  double far_field_refresh = -1;            // < 0: the configuration's default
  std::string coupling;                     // hydrodynamics.far_field_coupling; empty: the default
  double yield_tol_factor = -1;             // DemSettings::yield_tol_factor; < 0: the default
  double run_in_tol_factor = -1;            // DemSettings::run_in_tol_factor; < 0: the default
  bool stage_far_field_follow = false;      // DemSettings::stage_far_field_follow (development)
  int iterative_min_particles = -1;         // DemSettings::iterative_min_particles; -1: the default
  std::optional<bool> spring_lag_correction;  // DemSettings::spring_lag_correction; unset: the default
  std::string dev_flags;                     // apply_dev_flags, after the fields above
};

// Development flags of the benches, comma-separated: "follow"
// (DemSettings::stage_far_field_follow), "lag" / "nolag" (DemSettings::spring_lag_correction
// on / off), "pcg" / "nopcg" (DemSettings::iterative_min_particles 1 / 0: the stage-point
// mobility solves iterative at every size / never), "verbose" (hand-overs and progress
// on stderr), "norigid" (DemSettings::rigid_networks off: population A flexible
// throughout), "gap=X", "settle=X", "minp=N" (DemSettings::rigid_network_gap, _settle,
// _min_particles), "legs=T" (DemSettings::leg_duration; 0: one leg); "-" or empty: none.
inline void apply_dev_flags(const std::string& flags, dem::DemSettings& s) {
  std::size_t pos = 0;
  while (pos <= flags.size()) {
    const std::size_t end = std::min(flags.find(',', pos), flags.size());
    const std::string f = flags.substr(pos, end - pos);
    if (f == "follow") s.stage_far_field_follow = true;
    else if (f == "lag") s.spring_lag_correction = true;
    else if (f == "nolag") s.spring_lag_correction = false;
    else if (f == "pcg") s.iterative_min_particles = 1;
    else if (f == "nopcg") s.iterative_min_particles = 0;
    else if (f == "verbose") s.quiet = false;
    else if (f == "norigid") s.rigid_networks = false;
    else if (f.rfind("gap=", 0) == 0) s.rigid_network_gap = std::stod(f.substr(4));
    else if (f.rfind("settle=", 0) == 0) s.rigid_network_settle = std::stod(f.substr(7));
    else if (f.rfind("minp=", 0) == 0) s.rigid_network_min_particles = std::stoi(f.substr(5));
    else if (f.rfind("legs=", 0) == 0) s.leg_duration = std::stod(f.substr(5));
    else if (f.rfind("rlegs=", 0) == 0) s.rigid_leg_duration = std::stod(f.substr(6));
    else if (!f.empty() && f != "-") throw std::runtime_error("unknown development flag '" + f + "'");
    pos = end + 1;
  }
}

inline StoredResult run_case(const ReferenceCase& c, const RunOverrides& o, dem::DemReport* rep_out = nullptr,
                             nlohmann::json extra = nlohmann::json::object()) {
  if (o.far_field_refresh >= 0) extra["hydrodynamics"]["far_field_refresh"] = o.far_field_refresh;
  if (!o.coupling.empty()) extra["hydrodynamics"]["far_field_coupling"] = o.coupling;
  const RunConfig cfg = dem_config(c.population, extra);
  dem::DemSettings s = dem::DemSettings::from_config(cfg);
  if (o.integrator) s.integrator = *o.integrator;
  if (o.tol > 0) s.tol = o.tol;
  if (o.yield_tol_factor > 0) s.yield_tol_factor = o.yield_tol_factor;
  s.stage_far_field_follow = o.stage_far_field_follow;
  if (o.iterative_min_particles >= 0) s.iterative_min_particles = o.iterative_min_particles;
  if (o.spring_lag_correction) s.spring_lag_correction = *o.spring_lag_correction;
  if (o.run_in_tol_factor > 0) s.run_in_tol_factor = o.run_in_tol_factor;
  apply_dev_flags(o.dev_flags, s);
  auto sys = make_system(c.xi, c.xj, cfg.springs_enabled());
  const dem::DemReport rep = dem::simulate(sys, c.duration, cfg, s);
  if (rep_out) *rep_out = rep;
  StoredResult r;
  r.input = c;
  r.x = sys.x;
  r.bonds = bond_graph(sys);
  r.steps = rep.steps;
  r.settings = {{"integrator", setting_name(s.integrator)},
                {"tol", s.tol},
                {"far_field_refresh", cfg.hydro.far_field_refresh},
                {"far_field_coupling", setting_name(cfg.hydro.far_field_coupling)},
                {"yield_tol_factor", s.yield_tol_factor},
                {"run_in_tol_factor", s.run_in_tol_factor}};
  r.diagnostics = rep.to_json();
  r.diagnostics.erase("wall_seconds");
  return r;
}

inline double max_deviation(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0;
  for (size_t k = 0; k < a.size(); ++k) d = std::max(d, (a[k] - b[k]).norm());
  return d;
}

}  // namespace shearagg::testing
