// stokes-probe core (see probe.hpp).
#include "hydro/probe.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "hydro/stokesian_system.hpp"
#include "hydro/tensors.hpp"

namespace shearagg::hydro {

namespace {
using nlohmann::json;

// Every message names the input ("file: key 'k': ...") and is Error(Input) (exit 3).
struct Src {
  std::string name;
  [[noreturn]] void err(const std::string& key, const std::string& what) const {
    fail(ErrorKind::Input, name + ": key '" + key + "': " + what);
  }
};

double finite_number(const Src& src, const json& j, const std::string& key) {
  if (!j.is_number()) src.err(key, "expected a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v)) src.err(key, "must be finite");
  return v;
}

Eigen::Vector3d vec3(const Src& src, const json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 3) src.err(key, "must be [x, y, z]");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v(k) = finite_number(src, j[static_cast<size_t>(k)], key);
  return v;
}

std::vector<Eigen::Vector3d> vec3_list(const Src& src, const json& in, const std::string& key, size_t n,
                                       bool required) {
  std::vector<Eigen::Vector3d> out;
  if (!in.contains(key)) {
    if (required) src.err(key, "missing");
    out.assign(n, Eigen::Vector3d::Zero());
    return out;
  }
  const json& a = in.at(key);
  if (!a.is_array()) src.err(key, "must be an array of [x, y, z]");
  if (required && a.empty()) src.err(key, "needs at least one particle");
  if (!required && a.size() != n)
    src.err(key, "has " + std::to_string(a.size()) + " entries, expected " + std::to_string(n) + " (one per particle)");
  for (size_t i = 0; i < a.size(); ++i) out.push_back(vec3(src, a[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

json to_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json tensor_json(const Eigen::Matrix3d& S) {
  json t = json::array();
  for (int i = 0; i < 3; ++i) t.push_back(json::array({S(i, 0), S(i, 1), S(i, 2)}));
  return t;
}
}  // namespace

json run_probe(const json& in, const std::string& source) {
  const Src src{source};
  if (!in.is_object()) fail(ErrorKind::Input, source + ": the top level must be a JSON object");
  static const char* const known[] = {"positions", "groups", "forces", "torques", "shear_rate", "params"};
  for (auto it = in.begin(); it != in.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) src.err(it.key(), "unknown key (known: positions, groups, forces, torques, shear_rate, params)");
  }
  const auto x = vec3_list(src, in, "positions", 0, true);
  const size_t n = x.size();
  const auto F = vec3_list(src, in, "forces", n, false);
  const auto T = vec3_list(src, in, "torques", n, false);
  double gd = 1.0;
  if (in.contains("shear_rate")) gd = finite_number(src, in["shear_rate"], "shear_rate");
  HydroParams p;
  if (in.contains("params")) {
    const json& jp = in["params"];
    if (!jp.is_object()) src.err("params", "must be an object");
    for (auto it = jp.begin(); it != jp.end(); ++it) {
      const std::string key = "params." + it.key();
      const double v = finite_number(src, it.value(), key);
      if (it.key() == "radius")
        p.radius = v;
      else if (it.key() == "viscosity")
        p.viscosity = v;
      else if (it.key() == "lubrication_cutoff")
        p.lubrication_cutoff = v;
      else if (it.key() == "lubrication_full_gap")
        p.lubrication_full_gap = v;
      else if (it.key() == "lubrication_range")
        p.lubrication_range = v;
      else if (it.key() == "min_gap")
        p.min_gap = v;
      else
        src.err(key,
                "unknown key (known: radius, viscosity, lubrication_cutoff, lubrication_full_gap, "
                "lubrication_range, min_gap)");
    }
  }
  std::vector<std::vector<int>> groups;
  if (in.contains("groups")) {
    const json& g = in["groups"];
    if (!g.is_array()) src.err("groups", "must be an array of index arrays");
    std::vector<int> seen(n, 0);
    for (size_t i = 0; i < g.size(); ++i) {
      const std::string key = "groups[" + std::to_string(i) + "]";
      if (!g[i].is_array() || g[i].empty()) src.err(key, "must be a non-empty array of particle indices");
      std::vector<int> grp;
      for (const auto& k : g[i]) {
        if (!k.is_number_integer()) src.err(key, "has a non-integer " + k.dump());
        const std::int64_t idx = k.is_number_unsigned() && k.get<std::uint64_t>() > static_cast<std::uint64_t>(n)
                                     ? static_cast<std::int64_t>(n)
                                     : k.get<std::int64_t>();
        if (idx < 0 || idx >= static_cast<std::int64_t>(n))
          src.err(key, "index " + k.dump() + " is not a particle (0.." + std::to_string(n - 1) + ")");
        if (seen[static_cast<size_t>(idx)]++) src.err(key, "particle " + k.dump() + " is in more than one group");
        grp.push_back(static_cast<int>(idx));
      }
      groups.push_back(grp);
    }
  }
  // The hydrodynamics' own checks of the parameters are configuration errors there; here
  // the parameters are keys of the input file (exit 3, documented for stokes-probe).
  try {
    StokesianSystem check(p);
    (void)check;
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Config) throw;
    src.err("params", e.what());
  }
  StokesianSystem sys(p);
  sys.set_positions(x);
  Eigen::VectorXd FT(6 * n);
  for (size_t k = 0; k < n; ++k) FT.segment<6>(6 * k) << F[k], T[k];
  const RigidMotion rm = sys.solve_rigid(groups, FT, gd);
  json out;
  out["units"] = "internal: length a, time 1/gammadot, force 6 pi mu a^2 gammadot (unless params change a, mu)";
  out["shear_rate"] = gd;
  out["flow"] = "u_inf = shear_rate * y * e_z, omega_inf = shear_rate/2 e_x";
  out["lubrication_pairs"] = sys.lubrication_pairs();
  json U = json::array(), W = json::array(), S = json::array(), S5 = json::array();
  for (size_t k = 0; k < n; ++k) {
    U.push_back(to_json(rm.particles.U_Omega.segment<3>(6 * k)));
    W.push_back(to_json(rm.particles.U_Omega.segment<3>(6 * k + 3)));
    const Vec5 c = rm.particles.stresslet.segment<5>(5 * k);
    S.push_back(tensor_json(from_basis(c)));
    S5.push_back(json::array({c(0), c(1), c(2), c(3), c(4)}));
  }
  out["velocities"] = U;
  out["angular_velocities"] = W;
  out["stresslets"] = S;
  out["stresslets_basis5"] = S5;
  json G = json::array();
  for (size_t g = 0; g < groups.size(); ++g) {
    json jg;
    jg["particles"] = groups[g];
    jg["reference_point"] = to_json(rm.centroid[g]);
    jg["velocity"] = to_json(rm.velocity[g]);
    jg["angular_velocity"] = to_json(rm.angular_velocity[g]);
    G.push_back(jg);
  }
  out["groups"] = G;
  return out;
}

}  // namespace shearagg::hydro
