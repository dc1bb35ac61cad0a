// HDF5 layout of the population snapshot and of the encounter result
// (docs/formats.md). SI in the file, internal units in memory; the conversion is
// done here through Units only.
#include "population/snapshot_io.hpp"

#include <cmath>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/h5.hpp"
#include "population/encounter.hpp"
#include "population/geometry.hpp"

namespace shearagg {

namespace {

constexpr std::int64_t kPopulationFormatVersion = 1;
constexpr std::int64_t kEncounterFormatVersion = 1;

[[noreturn]] void bad(const std::string& where, const std::string& what) { fail(ErrorKind::Input, where + ": " + what); }

void write_units(const h5::Group& root, const Units& u, double viscosity) {
  root.set_attr("radius", u.length);
  root.set_attr("shear_rate", 1.0 / u.time);
  root.set_attr("viscosity", viscosity);
  root.set_attr("units_note", "SI in every dataset (see its 'unit' attribute); in memory lengths are in units of "
                              "the radius, time in 1/shear_rate");
}

Units read_units(const h5::Group& root, double* viscosity) {
  const double a = root.attr_double("radius");
  const double g = root.attr_double("shear_rate");
  const double mu = root.attr_double("viscosity");
  if (!(a > 0 && std::isfinite(a))) bad(root.where("@radius"), "must be positive and finite");
  if (!(g > 0 && std::isfinite(g))) bad(root.where("@shear_rate"), "must be positive and finite");
  if (!(mu > 0 && std::isfinite(mu))) bad(root.where("@viscosity"), "must be positive and finite");
  *viscosity = mu;
  return Units::from_physical(a, g, mu);
}

void check_format(const h5::Group& root, const std::string& expected, std::int64_t version) {
  if (!root.has_attr("format")) bad(root.file(), "missing attribute 'format' (not a shearagg " + expected + " file)");
  const std::string f = root.attr_string("format");
  if (f != expected) bad(root.where("@format"), "expected '" + expected + "', got '" + f + "'");
  const std::int64_t v = root.attr_int("format_version");
  if (v != version)
    bad(root.where("@format_version"),
        "unsupported version " + std::to_string(v) + " (this program reads version " + std::to_string(version) + ")");
}

void write_aggregates(const h5::Group& root, const std::vector<Aggregate>& aggs, const Units& u) {
  h5::Group g = root.create_group("aggregates");
  const hsize_t na = aggs.size();
  std::vector<std::int64_t> id, pa, pb, born, clone, off{0}, boff{0}, pairs, springs;
  std::vector<double> pos, rodp, rodq, tors;
  for (const auto& a : aggs) {
    id.push_back(a.id);
    pa.push_back(a.parent_a);
    pb.push_back(a.parent_b);
    born.push_back(a.born_event);
    clone.push_back(a.clone_of);
    for (const auto& x : a.x)
      for (int k = 0; k < 3; ++k) pos.push_back(x[k] * u.length);
    off.push_back(off.back() + a.size());
    for (const auto& b : a.bonds) {
      pairs.push_back(b.p);
      pairs.push_back(b.q);
      springs.push_back(b.has_springs ? 1 : 0);
      for (int k = 0; k < 3; ++k) rodp.push_back(b.rod_p[k]);
      for (int k = 0; k < 3; ++k) rodq.push_back(b.rod_q[k]);
      tors.push_back(b.torsion);
    }
    boff.push_back(boff.back() + static_cast<std::int64_t>(a.bonds.size()));
  }
  const hsize_t np = static_cast<hsize_t>(off.back()), nb = static_cast<hsize_t>(boff.back());
  g.write("id", id, {na});
  g.write("parent_a", pa, {na});
  g.write("parent_b", pb, {na});
  g.write("born_event", born, {na});
  g.write("clone_of", clone, {na});
  g.write("particle_offset", off, {na + 1});
  g.write("position", pos, {np, 3}, "m");
  g.write("bond_offset", boff, {na + 1});
  g.write("bond_pairs", pairs, {nb, 2});
  g.write("bond_has_springs", springs, {nb});
  g.write("bond_rod_p", rodp, {nb, 3}, "1");
  g.write("bond_rod_q", rodq, {nb, 3}, "1");
  g.write("bond_torsion", tors, {nb}, "rad");
}

void expect_shape(const h5::Group& g, const std::string& name, const std::vector<hsize_t>& got,
                  const std::vector<hsize_t>& want) {
  if (got != want) {
    auto str = [](const std::vector<hsize_t>& s) {
      std::string r = "(";
      for (size_t i = 0; i < s.size(); ++i) r += (i ? "," : "") + std::to_string(s[i]);
      return r + ")";
    };
    bad(g.where(name), "shape " + str(got) + ", expected " + str(want));
  }
}

// allow_new_ids: encounter results mark new aggregates with id -1 (possibly several).
std::vector<Aggregate> read_aggregates(const h5::Group& root, const Units& u, bool allow_new_ids) {
  h5::Group g = root.open_group("aggregates");
  std::vector<hsize_t> sh;
  auto id = g.read_ints("id", &sh);
  const hsize_t na = id.size();
  expect_shape(g, "id", sh, {na});
  auto get_ints = [&](const std::string& name, std::vector<hsize_t> want) {
    auto v = g.read_ints(name, &sh);
    expect_shape(g, name, sh, want);
    return v;
  };
  auto get_doubles = [&](const std::string& name, std::vector<hsize_t> want, const std::string& unit) {
    auto v = g.read_doubles(name, &sh);
    expect_shape(g, name, sh, want);
    for (size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k])) bad(g.where(name), "non-finite value at flat index " + std::to_string(k));
    if (!unit.empty()) {
      const std::string un = g.dataset_attr_string(name, "unit");
      if (un != unit) bad(g.where(name), "unit '" + un + "', expected '" + unit + "'");
    }
    return v;
  };
  auto pa = get_ints("parent_a", {na}), pb = get_ints("parent_b", {na}), born = get_ints("born_event", {na});
  auto clone = get_ints("clone_of", {na});
  auto off = get_ints("particle_offset", {na + 1});
  auto boff = get_ints("bond_offset", {na + 1});
  if (off[0] != 0 || boff[0] != 0) bad(g.where("particle_offset"), "offsets must start at 0");
  for (hsize_t k = 0; k < na; ++k) {
    if (off[k + 1] <= off[k]) bad(g.where("particle_offset"), "aggregate " + std::to_string(k) + " is empty or offsets decrease");
    if (boff[k + 1] < boff[k]) bad(g.where("bond_offset"), "offsets decrease at aggregate " + std::to_string(k));
  }
  const hsize_t np = static_cast<hsize_t>(off[na]), nb = static_cast<hsize_t>(boff[na]);
  auto pos = get_doubles("position", {np, 3}, "m");
  auto pairs = get_ints("bond_pairs", {nb, 2});
  auto springs = get_ints("bond_has_springs", {nb});
  auto rodp = get_doubles("bond_rod_p", {nb, 3}, "1");
  auto rodq = get_doubles("bond_rod_q", {nb, 3}, "1");
  auto tors = get_doubles("bond_torsion", {nb}, "rad");
  std::set<std::int64_t> seen;
  std::vector<Aggregate> out(na);
  for (hsize_t k = 0; k < na; ++k) {
    Aggregate& a = out[k];
    a.id = id[k];
    const bool is_new = allow_new_ids && a.id == -1;
    if (!is_new && (a.id < 0 || !seen.insert(a.id).second))
      bad(g.where("id"), "aggregate " + std::to_string(k) + " has a negative or duplicate id " + std::to_string(a.id));
    a.parent_a = pa[k];
    a.parent_b = pb[k];
    a.born_event = born[k];
    a.clone_of = clone[k];
    for (std::int64_t p = off[k]; p < off[k + 1]; ++p)
      a.x.emplace_back(pos[3 * p] / u.length, pos[3 * p + 1] / u.length, pos[3 * p + 2] / u.length);
    const int n = a.size();
    std::set<std::pair<int, int>> pairset;
    for (std::int64_t b = boff[k]; b < boff[k + 1]; ++b) {
      Bond bd;
      bd.p = static_cast<int>(pairs[2 * b]);
      bd.q = static_cast<int>(pairs[2 * b + 1]);
      if (!(0 <= bd.p && bd.p < bd.q && bd.q < n))
        bad(g.where("bond_pairs"), "bond " + std::to_string(b) + " of aggregate id " + std::to_string(a.id) +
                                       " has particle indices outside 0 <= p < q < " + std::to_string(n));
      if (!pairset.insert({bd.p, bd.q}).second)
        bad(g.where("bond_pairs"), "duplicate bond " + std::to_string(b) + " in aggregate id " + std::to_string(a.id));
      bd.has_springs = springs[b] != 0;
      bd.rod_p = Vec3(rodp[3 * b], rodp[3 * b + 1], rodp[3 * b + 2]);
      bd.rod_q = Vec3(rodq[3 * b], rodq[3 * b + 1], rodq[3 * b + 2]);
      bd.torsion = tors[b];
      if (bd.has_springs && (std::abs(bd.rod_p.norm() - 1) > 1e-6 || std::abs(bd.rod_q.norm() - 1) > 1e-6))
        bad(g.where("bond_rod_p"), "bond " + std::to_string(b) + ": rods must be unit vectors");
      a.bonds.push_back(bd);
    }
  }
  return out;
}

void write_common(const h5::Group& root, const std::string& format, std::int64_t version) {
  root.set_attr("format", format);
  root.set_attr("format_version", version);
  root.set_attr("program", std::string("shearagg ") + kVersion);
}

}  // namespace

// ---------------------------------------------------------------- population
void write_population(const std::string& path, const Population& pop) {
  write_atomically(path, [&](const std::string& tmp) {
    h5::Group root = h5::create_file(tmp);
    write_common(root, "shearagg-population", kPopulationFormatVersion);
    write_units(root, pop.units, pop.viscosity);
    root.set_attr("time", pop.time * pop.units.time);
    root.set_attr("next_event", pop.next_event);
    root.set_attr("delta_v", pop.delta_v * pop.units.volume());
    root.set_attr("n0", pop.n0);
    root.set_attr("next_id", pop.next_id);
    root.set_attr("n_doublings", static_cast<std::int64_t>(pop.doubling_events.size()));
    root.set_attr("seed", static_cast<std::int64_t>(pop.seed));
    root.set_attr("rng", "xoshiro256**/splitmix64(seed, event, purpose)");
    root.set_attr("population", pop.population_label);
    root.set_attr("config_digest", pop.config_digest);
    root.set_attr("time_unit", "s");
    root.set_attr("delta_v_unit", "m^3");
    write_aggregates(root, pop.aggregates, pop.units);
    h5::Group d = root.create_group("doublings");
    d.write("event", pop.doubling_events, {pop.doubling_events.size()});
    h5::Group h = root.create_group("history");
    const hsize_t n = pop.history.size();
    std::vector<std::int64_t> ev, na, nd;
    std::vector<double> t, dv, mp, d32, fm, fd;
    std::vector<std::string> oc;
    for (const auto& r : pop.history) {
      ev.push_back(r.event_index);
      t.push_back(r.time * pop.units.time);
      na.push_back(r.n_aggregates);
      dv.push_back(r.delta_v * pop.units.volume());
      mp.push_back(r.mean_size);
      d32.push_back(r.d32 * pop.units.length);
      fm.push_back(r.monomer_fraction);
      fd.push_back(r.dimer_fraction);
      oc.push_back(r.outcome);
      nd.push_back(r.n_doublings);
    }
    h.write("event_index", ev, {n});
    h.write("time", t, {n}, "s");
    h.write("n_aggregates", na, {n});
    h.write("delta_v", dv, {n}, "m^3");
    h.write("mean_size", mp, {n}, "1");
    h.write("d32", d32, {n}, "m");
    h.write("monomer_fraction", fm, {n}, "1");
    h.write("dimer_fraction", fd, {n}, "1");
    h.write("n_doublings", nd, {n});
    h.write_strings("outcome", oc);
  });
}

Population read_population(const std::string& path) {
  h5::Group root = h5::open_file(path);
  check_format(root, "shearagg-population", kPopulationFormatVersion);
  Population p;
  p.units = read_units(root, &p.viscosity);
  p.time = root.attr_double("time") / p.units.time;
  p.next_event = root.attr_int("next_event");
  p.delta_v = root.attr_double("delta_v") / p.units.volume();
  p.n0 = root.attr_int("n0");
  p.next_id = root.attr_int("next_id");
  p.seed = static_cast<std::uint64_t>(root.attr_int("seed"));
  p.population_label = root.attr_string("population");
  p.config_digest = root.attr_string("config_digest");
  if (!(std::isfinite(p.time) && p.time >= 0)) bad(root.where("@time"), "must be finite and >= 0");
  if (!(std::isfinite(p.delta_v) && p.delta_v > 0)) bad(root.where("@delta_v"), "must be positive");
  if (p.next_event < 0) bad(root.where("@next_event"), "must be >= 0");
  p.aggregates = read_aggregates(root, p.units, false);
  for (const auto& a : p.aggregates)
    if (a.id >= p.next_id) bad(root.where("aggregates/id"), "id " + std::to_string(a.id) + " >= next_id");
  h5::Group d = root.open_group("doublings");
  p.doubling_events = d.read_ints("event");
  if (static_cast<std::int64_t>(p.doubling_events.size()) != root.attr_int("n_doublings"))
    bad(root.where("doublings/event"), "length does not match @n_doublings");
  h5::Group h = root.open_group("history");
  auto ev = h.read_ints("event_index");
  const size_t n = ev.size();
  auto col = [&](const std::string& name) {
    auto v = h.read_doubles(name);
    if (v.size() != n) bad(h.where(name), "length " + std::to_string(v.size()) + ", expected " + std::to_string(n));
    return v;
  };
  auto t = col("time"), dv = col("delta_v"), mp = col("mean_size"), d32 = col("d32"), fm = col("monomer_fraction"),
       fd = col("dimer_fraction");
  auto na = h.read_ints("n_aggregates"), nd = h.read_ints("n_doublings");
  auto oc = h.read_strings("outcome");
  if (na.size() != n || nd.size() != n || oc.size() != n) bad(h.where("outcome"), "history columns differ in length");
  for (size_t k = 0; k < n; ++k) {
    HistoryRow r;
    r.event_index = ev[k];
    r.time = t[k] / p.units.time;
    r.n_aggregates = na[k];
    r.delta_v = dv[k] / p.units.volume();
    r.mean_size = mp[k];
    r.d32 = d32[k] / p.units.length;
    r.monomer_fraction = fm[k];
    r.dimer_fraction = fd[k];
    r.outcome = oc[k];
    r.n_doublings = nd[k];
    p.history.push_back(r);
  }
  return p;
}

// ---------------------------------------------------------------- encounter
void write_encounter(const std::string& path, const EncounterResult& r) {
  write_atomically(path, [&](const std::string& tmp) {
    h5::Group root = h5::create_file(tmp);
    write_common(root, "shearagg-encounter", kEncounterFormatVersion);
    write_units(root, r.units, r.viscosity);
    root.set_attr("event_index", r.event_index);
    root.set_attr("input_i", r.input_i);
    root.set_attr("input_j", r.input_j);
    root.set_attr("outcome", r.outcome);
    root.set_attr("simulated_time", r.simulated_time * r.units.time);
    root.set_attr("simulated_time_unit", "s");
    root.set_attr("n_steps", r.n_steps);
    root.set_attr("model", r.model);
    root.set_attr("integrator", r.integrator);
    root.set_attr("population", r.population);
    root.set_attr("snapshot_digest", r.snapshot_digest);
    root.set_attr("diagnostics", r.diagnostics.dump());
    write_aggregates(root, r.aggregates, r.units);
  });
}

EncounterResult read_encounter(const std::string& path) {
  h5::Group root = h5::open_file(path);
  check_format(root, "shearagg-encounter", kEncounterFormatVersion);
  EncounterResult r;
  r.units = read_units(root, &r.viscosity);
  r.event_index = root.attr_int("event_index");
  r.input_i = root.attr_int("input_i");
  r.input_j = root.attr_int("input_j");
  r.outcome = root.attr_string("outcome");
  if (r.outcome != "aggregation" && r.outcome != "miss" && r.outcome != "exchange" && r.outcome != "split")
    bad(root.where("@outcome"), "unknown outcome '" + r.outcome + "'");
  r.simulated_time = root.attr_double("simulated_time") / r.units.time;
  r.n_steps = root.attr_int("n_steps");
  r.model = root.attr_string("model");
  r.integrator = root.attr_string("integrator");
  r.population = root.attr_string("population");
  r.snapshot_digest = root.attr_string("snapshot_digest");
  try {
    r.diagnostics = nlohmann::json::parse(root.attr_string("diagnostics"));
  } catch (const nlohmann::json::parse_error&) {
    bad(root.where("@diagnostics"), "not valid JSON");
  }
  r.aggregates = read_aggregates(root, r.units, true);
  return r;
}

}  // namespace shearagg
