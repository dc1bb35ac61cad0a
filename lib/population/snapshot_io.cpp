// HDF5 layout of the population snapshot and of the encounter result
// (docs/formats.md). SI in the file, internal units in memory; the conversion is
// done here through Units only.
#include "population/snapshot_io.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_text.hpp"
#include "core/formats.hpp"
#include "core/version.hpp"
#include "io/h5.hpp"
#include "population/encounter.hpp"
#include "population/geometry.hpp"

namespace shearagg {

namespace {

constexpr std::int64_t kPopulationFormatVersion = formats::kPopulation;  // core/formats.hpp
constexpr std::int64_t kEncounterFormatVersion = formats::kEncounter;

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  fail(ErrorKind::Input, where + ": " + what);
}

// Content digest (root attribute `content_digest`): FNV-1a 64 of each item (name and
// the exact values in the file: SI doubles, int64s, strings), summed over the items so
// that the order in which writer and reader visit them does not matter. The writer
// digests what it writes, the reader what it reads; a difference is corruption that
// HDF5's checksums do not see (attributes, metadata).
class ContentDigest {
 public:
  void add(const std::string& name, const void* p, size_t n) {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](const unsigned char* b, size_t k) {
      for (size_t i = 0; i < k; ++i) {
        h ^= b[i];
        h *= 1099511628211ull;
      }
    };
    mix(reinterpret_cast<const unsigned char*>(name.data()), name.size());
    const unsigned char sep = 0;
    mix(&sep, 1);
    mix(static_cast<const unsigned char*>(p), n);
    sum_ += h;
  }
  void add(const std::string& name, const std::vector<double>& v) { add(name, v.data(), v.size() * sizeof(double)); }
  void add(const std::string& name, const std::vector<std::int64_t>& v) {
    add(name, v.data(), v.size() * sizeof(std::int64_t));
  }
  void add(const std::string& name, const std::vector<std::string>& v) {
    std::string joined;
    for (const auto& x : v) joined += std::to_string(x.size()) + ":" + x;
    add(name, joined.data(), joined.size());
  }
  void add(const std::string& name, const std::string& v) { add(name, v.data(), v.size()); }
  void add(const std::string& name, double v) { add(name, &v, sizeof v); }
  void add(const std::string& name, std::int64_t v) { add(name, &v, sizeof v); }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(sum_));
    return buf;
  }

 private:
  std::uint64_t sum_ = 0;
};

// Root attributes written and read through these keep the digest in step.
template <class T>
void put_attr(const h5::Group& g, ContentDigest& d, const std::string& name, const T& v) {
  g.set_attr(name, v);
  d.add("@" + name, v);
}
double get_double(const h5::Group& g, ContentDigest& d, const std::string& name) {
  const double v = g.attr_double(name);
  d.add("@" + name, v);
  return v;
}
std::int64_t get_int(const h5::Group& g, ContentDigest& d, const std::string& name) {
  const std::int64_t v = g.attr_int(name);
  d.add("@" + name, v);
  return v;
}
std::string get_string(const h5::Group& g, ContentDigest& d, const std::string& name) {
  std::string v = g.attr_string(name);
  d.add("@" + name, v);
  return v;
}

void write_content_digest(const h5::Group& root, const ContentDigest& d) { root.set_attr("content_digest", d.hex()); }
void check_content_digest(const h5::Group& root, const ContentDigest& d) {
  const std::string stored = root.attr_string("content_digest");
  if (stored != d.hex())
    bad(root.where("@content_digest"), "the file's content does not match its digest (" + stored + " stored, " +
                                           d.hex() + " read): the file is corrupt");
}

void write_units(const h5::Group& root, ContentDigest& dg, const Units& u, double viscosity) {
  put_attr(root, dg, "radius", u.length);
  put_attr(root, dg, "shear_rate", 1.0 / u.time);
  put_attr(root, dg, "viscosity", viscosity);
  // Attributes cannot carry attributes: the unit of a root attribute X is the string
  // attribute X_unit (as time_unit, delta_v_unit).
  put_attr(root, dg, "radius_unit", std::string("m"));
  put_attr(root, dg, "shear_rate_unit", std::string("1/s"));
  put_attr(root, dg, "viscosity_unit", std::string("Pa s"));
  root.set_attr("units_note",
                "SI in every dataset (see its 'unit' attribute); in memory lengths are in units of "
                "the radius, time in 1/shear_rate");
}

void expect_unit(const h5::Group& root, ContentDigest& dg, const std::string& name, const std::string& unit) {
  const std::string u = get_string(root, dg, name);
  if (u != unit) bad(root.where("@" + name), "'" + u + "', expected '" + unit + "'");
}

Units read_units(const h5::Group& root, ContentDigest& dg, double* viscosity) {
  const double a = get_double(root, dg, "radius");
  const double g = get_double(root, dg, "shear_rate");
  const double mu = get_double(root, dg, "viscosity");
  expect_unit(root, dg, "radius_unit", "m");
  expect_unit(root, dg, "shear_rate_unit", "1/s");
  expect_unit(root, dg, "viscosity_unit", "Pa s");
  if (!(a > 0 && std::isfinite(a))) bad(root.where("@radius"), "must be positive and finite");
  if (!(g > 0 && std::isfinite(g))) bad(root.where("@shear_rate"), "must be positive and finite");
  if (!(mu > 0 && std::isfinite(mu))) bad(root.where("@viscosity"), "must be positive and finite");
  *viscosity = mu;
  return Units::from_physical(a, g, mu);
}

void check_format(const h5::Group& root, ContentDigest& dg, const std::string& expected, std::int64_t version) {
  if (!root.has_attr("format")) bad(root.file(), "missing attribute 'format' (not a shearagg " + expected + " file)");
  const std::string f = get_string(root, dg, "format");
  if (f != expected) bad(root.where("@format"), "expected '" + expected + "', got '" + f + "'");
  const std::int64_t v = get_int(root, dg, "format_version");
  if (v != version)
    bad(root.where("@format_version"),
        "unsupported version " + std::to_string(v) + " (this program reads version " + std::to_string(version) + ")");
}

void write_aggregates(const h5::Group& root, ContentDigest& dg, const std::vector<Aggregate>& aggs, const Units& u) {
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
  auto w = [&](const std::string& name, const auto& v, std::vector<hsize_t> shape, const std::string& unit = "") {
    g.write(name, v, std::move(shape), unit);
    dg.add("aggregates/" + name, v);
  };
  w("id", id, {na});
  w("parent_a", pa, {na});
  w("parent_b", pb, {na});
  w("born_event", born, {na});
  w("clone_of", clone, {na});
  w("particle_offset", off, {na + 1});
  w("position", pos, {np, 3}, "m");
  w("bond_offset", boff, {na + 1});
  w("bond_pairs", pairs, {nb, 2});
  w("bond_has_springs", springs, {nb});
  w("bond_rod_p", rodp, {nb, 3}, "1");
  w("bond_rod_q", rodq, {nb, 3}, "1");
  w("bond_torsion", tors, {nb}, "rad");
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
std::vector<Aggregate> read_aggregates(const h5::Group& root, ContentDigest& dg, const Units& u, bool allow_new_ids) {
  h5::Group g = root.open_group("aggregates");
  std::vector<hsize_t> sh;
  auto id = g.read_ints("id", &sh);
  dg.add("aggregates/id", id);
  const hsize_t na = id.size();
  expect_shape(g, "id", sh, {na});
  auto get_ints = [&](const std::string& name, std::vector<hsize_t> want) {
    auto v = g.read_ints(name, &sh);
    expect_shape(g, name, sh, want);
    dg.add("aggregates/" + name, v);
    return v;
  };
  auto get_doubles = [&](const std::string& name, std::vector<hsize_t> want, const std::string& unit) {
    auto v = g.read_doubles(name, &sh);
    expect_shape(g, name, sh, want);
    dg.add("aggregates/" + name, v);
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
    if (off[k + 1] <= off[k])
      bad(g.where("particle_offset"), "aggregate " + std::to_string(k) + " is empty or offsets decrease");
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
      const std::int64_t bp = pairs[2 * b], bq = pairs[2 * b + 1];
      if (!(0 <= bp && bp < bq && bq < n))
        bad(g.where("bond_pairs"), "bond " + std::to_string(b) + " of aggregate id " + std::to_string(a.id) +
                                       " has particle indices outside 0 <= p < q < " + std::to_string(n));
      bd.p = static_cast<int>(bp);
      bd.q = static_cast<int>(bq);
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

void write_common(const h5::Group& root, ContentDigest& dg, const std::string& format, std::int64_t version) {
  put_attr(root, dg, "format", format);
  put_attr(root, dg, "format_version", version);
  root.set_attr("program", std::string("shearagg ") + kVersion);
}

}  // namespace

// ---------------------------------------------------------------- population
void write_population(const std::string& path, const Population& pop) {
  write_atomically(path, [&](const std::string& tmp) {
    h5::Group root = h5::create_file(tmp);
    ContentDigest dg;
    write_common(root, dg, "shearagg-population", kPopulationFormatVersion);
    write_units(root, dg, pop.units, pop.viscosity);
    put_attr(root, dg, "time", pop.time * pop.units.time);
    put_attr(root, dg, "next_event", pop.next_event);
    put_attr(root, dg, "delta_v", pop.delta_v * pop.units.volume());
    put_attr(root, dg, "n0", pop.n0);
    put_attr(root, dg, "next_id", pop.next_id);
    put_attr(root, dg, "n_doublings", static_cast<std::int64_t>(pop.doubling_events.size()));
    put_attr(root, dg, "seed", static_cast<std::int64_t>(pop.seed));
    root.set_attr("rng", "xoshiro256**/splitmix64(seed, event, purpose)");
    put_attr(root, dg, "population", pop.population_label);
    put_attr(root, dg, "config_digest", pop.config_digest);
    put_attr(root, dg, "time_unit", std::string("s"));
    put_attr(root, dg, "delta_v_unit", std::string("m^3"));
    write_aggregates(root, dg, pop.aggregates, pop.units);
    {
      h5::Group d = root.create_group("doublings");
      d.write("event", pop.doubling_events, {pop.doubling_events.size()});
      dg.add("doublings/event", pop.doubling_events);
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
      auto w = [&](const std::string& name, const auto& v, const std::string& unit = "") {
        h.write(name, v, {n}, unit);
        dg.add("history/" + name, v);
      };
      w("event_index", ev);
      w("time", t, "s");
      w("n_aggregates", na);
      w("delta_v", dv, "m^3");
      w("mean_size", mp, "1");
      w("d32", d32, "m");
      w("monomer_fraction", fm, "1");
      w("dimer_fraction", fd, "1");
      w("n_doublings", nd);
      h.write_strings("outcome", oc);
      dg.add("history/outcome", oc);
    }
    write_content_digest(root, dg);
    root.close_file();  // checked flush and close: a failed write is an error, not a truncated file
  });
}

namespace {
Population read_population_unguarded(const std::string& path) {
  h5::Group root = h5::open_file(path);
  ContentDigest dg;
  check_format(root, dg, "shearagg-population", kPopulationFormatVersion);
  Population p;
  p.units = read_units(root, dg, &p.viscosity);
  p.time = get_double(root, dg, "time") / p.units.time;
  p.next_event = get_int(root, dg, "next_event");
  p.delta_v = get_double(root, dg, "delta_v") / p.units.volume();
  p.n0 = get_int(root, dg, "n0");
  p.next_id = get_int(root, dg, "next_id");
  const std::int64_t n_doublings = get_int(root, dg, "n_doublings");
  p.seed = static_cast<std::uint64_t>(get_int(root, dg, "seed"));
  p.population_label = get_string(root, dg, "population");
  p.config_digest = get_string(root, dg, "config_digest");
  expect_unit(root, dg, "time_unit", "s");
  expect_unit(root, dg, "delta_v_unit", "m^3");
  if (!(std::isfinite(p.time) && p.time >= 0)) bad(root.where("@time"), "must be finite and >= 0");
  if (!(std::isfinite(p.delta_v) && p.delta_v > 0)) bad(root.where("@delta_v"), "must be positive");
  if (p.next_event < 0) bad(root.where("@next_event"), "must be >= 0");
  if (p.n0 < 1) bad(root.where("@n0"), "must be >= 1 (got " + std::to_string(p.n0) + ")");
  if (p.population_label != "A" && p.population_label != "B")
    bad(root.where("@population"), "expected 'A' or 'B', got '" + p.population_label + "'");
  p.aggregates = read_aggregates(root, dg, p.units, false);
  if (p.aggregates.empty()) bad(root.where("aggregates/id"), "no aggregates");
  for (const auto& a : p.aggregates)
    if (a.id >= p.next_id) bad(root.where("aggregates/id"), "id " + std::to_string(a.id) + " >= next_id");
  if (n_doublings < 0 || n_doublings > 62) bad(root.where("@n_doublings"), "must be in 0..62");
  h5::Group d = root.open_group("doublings");
  p.doubling_events = d.read_ints("event");
  dg.add("doublings/event", p.doubling_events);
  if (static_cast<std::int64_t>(p.doubling_events.size()) != n_doublings)
    bad(root.where("doublings/event"), "length does not match @n_doublings");
  h5::Group h = root.open_group("history");
  auto ints = [&](const std::string& name) {
    auto v = h.read_ints(name);
    dg.add("history/" + name, v);
    return v;
  };
  auto ev = ints("event_index");
  const size_t n = ev.size();
  auto col = [&](const std::string& name) {
    auto v = h.read_doubles(name);
    dg.add("history/" + name, v);
    if (v.size() != n) bad(h.where(name), "length " + std::to_string(v.size()) + ", expected " + std::to_string(n));
    return v;
  };
  auto t = col("time"), dv = col("delta_v"), mp = col("mean_size"), d32 = col("d32"), fm = col("monomer_fraction"),
       fd = col("dimer_fraction");
  auto na = ints("n_aggregates"), nd = ints("n_doublings");
  auto oc = h.read_strings("outcome");
  dg.add("history/outcome", oc);
  if (na.size() != n || nd.size() != n || oc.size() != n) bad(h.where("outcome"), "history columns differ in length");
  check_content_digest(root, dg);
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
}  // namespace

Population read_population(const std::string& path) {
  h5::probe_read(path, [&] { (void)read_population_unguarded(path); });
  return read_population_unguarded(path);
}

void check_run_invariants(const Population& p, const std::string& path) {
  // Every doubling keeps the particles and clones them: N_p = N0 2^doublings.
  const std::int64_t d = static_cast<std::int64_t>(p.doubling_events.size());
  const std::int64_t np = p.total_particles();
  if (d > 62 || (np >> d) != p.n0 || (np & ((std::int64_t{1} << d) - 1)) != 0)
    bad(path + ": /aggregates/particle_offset", std::to_string(np) +
                                                    " primary particles, but @n0 = " + std::to_string(p.n0) + " with " +
                                                    std::to_string(d) + " doublings (a run has N_p = N0 2^doublings)");
}

// ---------------------------------------------------------------- encounter
void write_encounter(const std::string& path, const EncounterResult& r) {
  write_atomically(path, [&](const std::string& tmp) {
    h5::Group root = h5::create_file(tmp);
    ContentDigest dg;
    write_common(root, dg, "shearagg-encounter", kEncounterFormatVersion);
    write_units(root, dg, r.units, r.viscosity);
    put_attr(root, dg, "event_index", r.event_index);
    put_attr(root, dg, "input_i", r.input_i);
    put_attr(root, dg, "input_j", r.input_j);
    put_attr(root, dg, "outcome", r.outcome);
    put_attr(root, dg, "simulated_time", r.simulated_time * r.units.time);
    put_attr(root, dg, "simulated_time_unit", std::string("s"));
    put_attr(root, dg, "n_steps", r.n_steps);
    put_attr(root, dg, "model", r.model);
    put_attr(root, dg, "integrator", r.integrator);
    put_attr(root, dg, "population", r.population);
    put_attr(root, dg, "snapshot_digest", r.snapshot_digest);
    put_attr(root, dg, "event_digest", r.event_digest);
    put_attr(root, dg, "config_digest", r.config_digest);
    put_attr(root, dg, "diagnostics", r.diagnostics.dump());
    write_aggregates(root, dg, r.aggregates, r.units);
    write_content_digest(root, dg);
    root.close_file();
  });
}

namespace {
EncounterResult read_encounter_unguarded(const std::string& path) {
  h5::Group root = h5::open_file(path);
  ContentDigest dg;
  check_format(root, dg, "shearagg-encounter", kEncounterFormatVersion);
  EncounterResult r;
  r.units = read_units(root, dg, &r.viscosity);
  r.event_index = get_int(root, dg, "event_index");
  r.input_i = get_int(root, dg, "input_i");
  r.input_j = get_int(root, dg, "input_j");
  r.outcome = get_string(root, dg, "outcome");
  if (r.outcome != "aggregation" && r.outcome != "miss" && r.outcome != "exchange" && r.outcome != "split")
    bad(root.where("@outcome"), "unknown outcome '" + r.outcome + "'");
  r.simulated_time = get_double(root, dg, "simulated_time") / r.units.time;
  expect_unit(root, dg, "simulated_time_unit", "s");
  r.n_steps = get_int(root, dg, "n_steps");
  r.model = get_string(root, dg, "model");
  r.integrator = get_string(root, dg, "integrator");
  r.population = get_string(root, dg, "population");
  r.snapshot_digest = get_string(root, dg, "snapshot_digest");
  r.event_digest = get_string(root, dg, "event_digest");
  r.config_digest = get_string(root, dg, "config_digest");
  const std::string diag = get_string(root, dg, "diagnostics");
  r.aggregates = read_aggregates(root, dg, r.units, true);
  check_content_digest(root, dg);
  r.diagnostics = parse_json_text(diag, root.where("@diagnostics"), ErrorKind::Input);
  if (!r.diagnostics.is_object()) bad(root.where("@diagnostics"), "expected a JSON object");
  return r;
}
}  // namespace

EncounterResult read_encounter(const std::string& path) {
  h5::probe_read(path, [&] { (void)read_encounter_unguarded(path); });
  return read_encounter_unguarded(path);
}

bool is_hdf5_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorKind::Input, path + ": cannot open file");
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::memcmp(sig, "\x89HDF\r\n\x1a\n", 8) == 0;
}

ProjectFileKind project_file_kind(const std::string& path) {
  auto sniff = [&] {
    const h5::Group root = h5::open_file(path);
    return root.has_attr("format") ? root.attr_string("format") : std::string();
  };
  h5::probe_read(path, [&] { (void)sniff(); });
  const std::string f = sniff();
  if (f == "shearagg-population") return ProjectFileKind::Snapshot;
  if (f == "shearagg-encounter") return ProjectFileKind::Encounter;
  fail(ErrorKind::Input, path +
                             ": HDF5 file is neither a population snapshot nor an encounter result "
                             "(root attribute 'format' = '" +
                             f + "')");
}

}  // namespace shearagg
