#include "dem/encounter_system.hpp"

#include <Eigen/Geometry>
#include <numeric>

#include "contact/springs.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "population/geometry.hpp"

namespace shearagg::dem {

namespace {

// Uniform random rotation from a uniform unit quaternion (Shoemake 1992).
Eigen::Matrix3d random_rotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  Eigen::Quaterniond q(b * std::cos(2 * M_PI * u3), a * std::sin(2 * M_PI * u2), a * std::cos(2 * M_PI * u2),
                       b * std::sin(2 * M_PI * u3));
  return q.normalized().toRotationMatrix();
}

const Aggregate& find(const Population& pop, std::int64_t id, int size) {
  for (const auto& a : pop.aggregates)
    if (a.id == id) {
      if (a.size() != size)
        fail(ErrorKind::Mismatch, "aggregate " + std::to_string(id) + " has " + std::to_string(a.size()) +
                                      " particles in the snapshot but " + std::to_string(size) + " in the event");
      return a;
    }
  fail(ErrorKind::Mismatch, "aggregate " + std::to_string(id) + " of the event is not in the snapshot");
}

}  // namespace

Bond new_bond(const std::vector<Vec3>& x, int p, int q, bool springs) {
  Bond b;
  b.p = std::min(p, q);
  b.q = std::max(p, q);
  b.has_springs = springs;
  if (springs) {
    // The creation rule of docs/model.md 4.3 lives in lib/contact (unstrained springs).
    const contact::SpringState st =
        contact::spring_at_creation((x[static_cast<size_t>(b.q)] - x[static_cast<size_t>(b.p)]).normalized());
    b.rod_p = st.rod_a;
    b.rod_q = st.rod_b;
    b.torsion = st.torsion;
  }
  return b;
}

EncounterSystem place_pair(const Population& pop, const Event& ev, const RunConfig& cfg) {
  if (ev.snapshot_digest.empty()) fail(ErrorKind::Mismatch, "event has no snapshot digest");
  Aggregate ai = find(pop, ev.id_i, ev.size_i);
  Aggregate aj = find(pop, ev.id_j, ev.size_j);
  if (cfg.mc.orientation == Orientation::Random) {
    Rng rng(pop.seed, static_cast<std::uint64_t>(ev.event_index), StreamPurpose::Orientation);
    rotate_about_com(ai, random_rotation(rng));
    rotate_about_com(aj, random_rotation(rng));
  }
  translate(ai, -centre_of_mass(ai));
  translate(aj, ev.offset - centre_of_mass(aj));
  EncounterSystem s;
  s.id_i = ai.id;
  s.id_j = aj.id;
  s.n_i = ai.size();
  s.n_j = aj.size();
  for (const auto& x : ai.x) {
    s.x.push_back(x);
    s.origin.push_back(0);
  }
  for (const auto& x : aj.x) {
    s.x.push_back(x);
    s.origin.push_back(1);
  }
  for (const auto& b : ai.bonds) s.bonds.push_back(b);
  for (Bond b : aj.bonds) {
    b.p += s.n_i;
    b.q += s.n_i;
    s.bonds.push_back(b);
  }
  return s;
}

std::vector<Aggregate> split_components(const EncounterSystem& sys, std::string* outcome) {
  const int n = sys.size();
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int a) {
    while (parent[static_cast<size_t>(a)] != a)
      a = parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(parent[static_cast<size_t>(a)])];
    return a;
  };
  for (const auto& b : sys.bonds) parent[static_cast<size_t>(root(b.p))] = root(b.q);
  // Components in order of their lowest particle index (deterministic).
  std::vector<int> comp_of(static_cast<size_t>(n), -1), local(static_cast<size_t>(n), -1);
  std::vector<Aggregate> out;
  std::vector<std::vector<int>> origin;
  std::vector<int> comp_index_of_root(static_cast<size_t>(n), -1);
  for (int p = 0; p < n; ++p) {
    const int r = root(p);
    int& c = comp_index_of_root[static_cast<size_t>(r)];
    if (c < 0) {
      c = static_cast<int>(out.size());
      out.emplace_back();
      origin.emplace_back();
    }
    comp_of[static_cast<size_t>(p)] = c;
    local[static_cast<size_t>(p)] = out[static_cast<size_t>(c)].size();
    out[static_cast<size_t>(c)].x.push_back(sys.x[static_cast<size_t>(p)]);
    origin[static_cast<size_t>(c)].push_back(sys.origin[static_cast<size_t>(p)]);
  }
  for (Bond b : sys.bonds) {
    const int c = comp_of[static_cast<size_t>(b.p)];
    b.p = local[static_cast<size_t>(b.p)];
    b.q = local[static_cast<size_t>(b.q)];
    if (b.p > b.q) {
      std::swap(b.p, b.q);
      std::swap(b.rod_p, b.rod_q);
      // The torsion stays: by E15 phi accumulates (Omega_q - Omega_p) . n_pq, and swapping
      // the ends flips both factors (as lib/contact reads it, ForceField::add_bonds).
    }
    out[static_cast<size_t>(c)].bonds.push_back(b);
  }
  const std::string oc = classify_outcome(origin, sys.n_i, sys.n_j);
  for (size_t c = 0; c < out.size(); ++c) {
    const auto& o = origin[c];
    const bool all_i = std::all_of(o.begin(), o.end(), [](int v) { return v == 0; });
    const bool all_j = std::all_of(o.begin(), o.end(), [](int v) { return v == 1; });
    if (all_i && static_cast<int>(o.size()) == sys.n_i)
      out[c].id = sys.id_i;
    else if (all_j && static_cast<int>(o.size()) == sys.n_j)
      out[c].id = sys.id_j;
    else
      out[c].id = -1;
  }
  if (outcome) *outcome = oc;
  return out;
}

EncounterResult make_encounter_result(const EncounterSystem& sys, const Event& ev, const RunConfig& cfg,
                                      const std::string& model, const std::string& integrator, double simulated_time,
                                      std::int64_t steps) {
  EncounterResult r;
  r.event_index = ev.event_index;
  r.input_i = ev.id_i;
  r.input_j = ev.id_j;
  r.aggregates = split_components(sys, &r.outcome);
  r.simulated_time = simulated_time;
  r.n_steps = steps;
  r.model = model;
  r.integrator = integrator;
  r.population = setting_name(cfg.population);
  r.snapshot_digest = ev.snapshot_digest;
  r.event_digest = ev.digest;
  r.config_digest = cfg.digest;
  r.units = ev.units;
  r.viscosity = cfg.system.viscosity;
  return r;
}

}  // namespace shearagg::dem
