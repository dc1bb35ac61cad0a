// stokes-probe core (see probe.hpp).
#include "hydro/probe.hpp"

#include <string>

#include "core/error.hpp"
#include "hydro/stokesian_system.hpp"
#include "hydro/tensors.hpp"

namespace shearagg::hydro {

namespace {
using nlohmann::json;

Eigen::Vector3d vec3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) fail(ErrorKind::Input, "stokes-probe input: " + what + " must be [x, y, z]");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) fail(ErrorKind::Input, "stokes-probe input: " + what + " has a non-number");
    v(k) = j[k].get<double>();
  }
  return v;
}

std::vector<Eigen::Vector3d> vec3_list(const json& in, const std::string& key, size_t n, bool required) {
  std::vector<Eigen::Vector3d> out;
  if (!in.contains(key)) {
    if (required) fail(ErrorKind::Input, "stokes-probe input: missing key \"" + key + "\"");
    out.assign(n, Eigen::Vector3d::Zero());
    return out;
  }
  const json& a = in.at(key);
  if (!a.is_array()) fail(ErrorKind::Input, "stokes-probe input: \"" + key + "\" must be an array of [x, y, z]");
  if (!required && a.size() != n)
    fail(ErrorKind::Input, "stokes-probe input: \"" + key + "\" has " + std::to_string(a.size()) + " entries, expected " +
                               std::to_string(n) + " (one per particle)");
  for (size_t i = 0; i < a.size(); ++i) out.push_back(vec3(a[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

json to_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json tensor_json(const Eigen::Matrix3d& S) {
  json t = json::array();
  for (int i = 0; i < 3; ++i) t.push_back(json::array({S(i, 0), S(i, 1), S(i, 2)}));
  return t;
}
}  // namespace

json run_probe(const json& in) {
  if (!in.is_object()) fail(ErrorKind::Input, "stokes-probe input: top level must be a JSON object");
  const auto x = vec3_list(in, "positions", 0, true);
  const size_t n = x.size();
  const auto F = vec3_list(in, "forces", n, false);
  const auto T = vec3_list(in, "torques", n, false);
  double gd = 1.0;
  if (in.contains("shear_rate")) {
    if (!in["shear_rate"].is_number()) fail(ErrorKind::Input, "stokes-probe input: \"shear_rate\" must be a number");
    gd = in["shear_rate"].get<double>();
  }
  HydroParams p;
  if (in.contains("params")) {
    const json& jp = in["params"];
    if (!jp.is_object()) fail(ErrorKind::Input, "stokes-probe input: \"params\" must be an object");
    for (auto it = jp.begin(); it != jp.end(); ++it) {
      if (!it.value().is_number()) fail(ErrorKind::Input, "stokes-probe input: params." + it.key() + " must be a number");
      const double v = it.value().get<double>();
      if (it.key() == "radius") p.radius = v;
      else if (it.key() == "viscosity") p.viscosity = v;
      else if (it.key() == "lubrication_cutoff") p.lubrication_cutoff = v;
      else if (it.key() == "lubrication_full_gap") p.lubrication_full_gap = v;
      else if (it.key() == "lubrication_range") p.lubrication_range = v;
      else if (it.key() == "min_gap") p.min_gap = v;
      else fail(ErrorKind::Input, "stokes-probe input: unknown params key \"" + it.key() + "\"");
    }
  }
  std::vector<std::vector<int>> groups;
  if (in.contains("groups")) {
    const json& g = in["groups"];
    if (!g.is_array()) fail(ErrorKind::Input, "stokes-probe input: \"groups\" must be an array of index arrays");
    for (size_t i = 0; i < g.size(); ++i) {
      if (!g[i].is_array()) fail(ErrorKind::Input, "stokes-probe input: groups[" + std::to_string(i) + "] must be an array");
      std::vector<int> grp;
      for (const auto& k : g[i]) {
        if (!k.is_number_integer()) fail(ErrorKind::Input, "stokes-probe input: groups[" + std::to_string(i) + "] has a non-integer");
        grp.push_back(k.get<int>());
      }
      groups.push_back(grp);
    }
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
