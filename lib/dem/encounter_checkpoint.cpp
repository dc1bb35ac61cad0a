#include "dem/encounter_checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_text.hpp"

namespace shearagg::dem {

namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

[[noreturn]] void bad(const std::string& path, const std::string& field, const std::string& why) {
  fail(ErrorKind::Input, path + ": " + field + ": " + why);
}

const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& path, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) bad(path, where + key, "missing");
  return j.at(key);
}

double num(const nlohmann::json& j, const char* key, const std::string& path, const std::string& where = "") {
  const auto& v = at(j, key, path, where);
  if (!v.is_number()) bad(path, where + key, "not a number");
  return v.get<double>();
}

std::int64_t integer(const nlohmann::json& j, const char* key, const std::string& path, const std::string& where = "") {
  const auto& v = at(j, key, path, where);
  if (!v.is_number_integer()) bad(path, where + key, "not an integer");
  return v.get<std::int64_t>();
}

// Every object of the file holds only the fields this build writes (docs/formats.md: unknown
// fields are refused, as in every reader of the project's files).
void only(const nlohmann::json& j, std::initializer_list<const char*> known, const std::string& path,
          const std::string& where) {
  if (!j.is_object()) bad(path, where.empty() ? "(top level)" : where.substr(0, where.size() - 1), "not an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; }))
      bad(path, where + it.key(), "unknown field");
}

Vec3 vec3(const nlohmann::json& v, const std::string& path, const std::string& field) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    bad(path, field, "not a vector of three numbers");
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

nlohmann::json report_json(const DemReport& r) {
  return {{"steps", r.steps},
          {"rejected", r.rejected},
          {"contacts_formed", r.contacts_formed},
          {"contacts_broken", r.contacts_broken},
          {"yields", r.yields},
          {"min_gap_seen", r.min_gap_seen},
          {"far_field_builds", r.far_field_builds},
          {"far_field_rotations", r.far_field_rotations},
          {"iterative_solves", r.iterative_solves},
          {"iterative_fallbacks", r.iterative_fallbacks},
          {"limited_by", r.limited_by},
          {"rejected_by", r.rejected_by},
          {"steps_in_run_in", r.steps_in_run_in},
          {"steps_after_yield", r.steps_after_yield},
          {"simulated_time", r.simulated_time},
          {"wall_seconds", r.wall_seconds}};
}

DemReport report_from(const nlohmann::json& j, const std::string& path) {
  const std::string w = "report.";
  only(j,
       {"steps", "rejected", "contacts_formed", "contacts_broken", "yields", "min_gap_seen", "far_field_builds",
        "far_field_rotations", "iterative_solves", "iterative_fallbacks", "limited_by", "rejected_by",
        "steps_in_run_in", "steps_after_yield", "simulated_time", "wall_seconds"},
       path, w);
  DemReport r;
  r.steps = integer(j, "steps", path, w);
  r.rejected = integer(j, "rejected", path, w);
  r.contacts_formed = static_cast<int>(integer(j, "contacts_formed", path, w));
  r.contacts_broken = static_cast<int>(integer(j, "contacts_broken", path, w));
  r.yields = static_cast<int>(integer(j, "yields", path, w));
  r.min_gap_seen = num(j, "min_gap_seen", path, w);
  r.far_field_builds = integer(j, "far_field_builds", path, w);
  r.far_field_rotations = integer(j, "far_field_rotations", path, w);
  r.iterative_solves = integer(j, "iterative_solves", path, w);
  r.iterative_fallbacks = integer(j, "iterative_fallbacks", path, w);
  const auto& lb = at(j, "limited_by", path, w);
  const auto& rb = at(j, "rejected_by", path, w);
  if (!lb.is_array() || lb.size() != r.limited_by.size()) bad(path, w + "limited_by", "not an array of 3 counts");
  if (!rb.is_array() || rb.size() != r.rejected_by.size()) bad(path, w + "rejected_by", "not an array of 5 counts");
  for (size_t i = 0; i < r.limited_by.size(); ++i) {
    if (!lb[i].is_number_integer()) bad(path, w + "limited_by", "not an array of 3 counts");
    r.limited_by[i] = lb[i].get<std::int64_t>();
  }
  for (size_t i = 0; i < r.rejected_by.size(); ++i) {
    if (!rb[i].is_number_integer()) bad(path, w + "rejected_by", "not an array of 5 counts");
    r.rejected_by[i] = rb[i].get<std::int64_t>();
  }
  r.steps_in_run_in = integer(j, "steps_in_run_in", path, w);
  r.steps_after_yield = integer(j, "steps_after_yield", path, w);
  r.simulated_time = num(j, "simulated_time", path, w);
  r.wall_seconds = num(j, "wall_seconds", path, w);
  return r;
}

// Population A's rigid networks: the hand-over loop's state and the report's rigid counts.
nlohmann::json rigid_json(const RigidNetworkState& g, const DemReport& r) {
  return {{"window", g.window},
          {"rigid_since", g.rigid_since},
          {"bodies", g.bodies},
          {"report",
           {{"max_load_over_yield", r.rigid_max_load_ratio},
            {"body_far_field_inversions", r.rigid_body_builds},
            {"handovers_to_flexible", r.rigid_handovers},
            {"reshapes", r.rigid_reshapes},
            {"flexible_time", r.rigid_flexible_time},
            {"last_handover_reason", r.rigid_handover_reason}}}};
}

RigidNetworkState rigid_from(const nlohmann::json& j, size_t n, const std::string& path, DemReport& r) {
  const std::string w = "rigid.";
  only(j, {"window", "rigid_since", "bodies", "report"}, path, w);
  RigidNetworkState g;
  g.window = num(j, "window", path, w);
  g.rigid_since = num(j, "rigid_since", path, w);
  if (!(g.window > 0)) bad(path, w + "window", "not positive");
  if (!(g.rigid_since >= 0)) bad(path, w + "rigid_since", "negative");
  const auto& bs = at(j, "bodies", path, w);
  if (!bs.is_array()) bad(path, w + "bodies", "not an array");
  std::vector<bool> seen(n, false);
  for (size_t b = 0; b < bs.size(); ++b) {
    const std::string f = w + "bodies[" + std::to_string(b) + "]";
    if (!bs[b].is_array() || bs[b].empty()) bad(path, f, "not a non-empty array of particle indices");
    std::vector<int> body;
    for (const auto& k : bs[b]) {
      if (!k.is_number_integer() || k.get<std::int64_t>() < 0 || k.get<std::int64_t>() >= static_cast<std::int64_t>(n))
        bad(path, f, "not particle indices of the checkpoint");
      const auto i = static_cast<size_t>(k.get<std::int64_t>());
      if (seen[i]) bad(path, f, "particle " + std::to_string(i) + " is in two bodies");
      seen[i] = true;
      body.push_back(static_cast<int>(i));
    }
    g.bodies.push_back(std::move(body));
  }
  const std::string wr = w + "report.";
  const auto& rj = at(j, "report", path, w);
  only(rj,
       {"max_load_over_yield", "body_far_field_inversions", "handovers_to_flexible", "reshapes", "flexible_time",
        "last_handover_reason"},
       path, wr);
  r.rigid_used = true;
  r.rigid_max_load_ratio = num(rj, "max_load_over_yield", path, wr);
  r.rigid_body_builds = static_cast<long>(integer(rj, "body_far_field_inversions", path, wr));
  r.rigid_handovers = static_cast<int>(integer(rj, "handovers_to_flexible", path, wr));
  r.rigid_reshapes = static_cast<long>(integer(rj, "reshapes", path, wr));
  r.rigid_flexible_time = num(rj, "flexible_time", path, wr);
  const auto& why = at(rj, "last_handover_reason", path, wr);
  if (!why.is_string()) bad(path, wr + "last_handover_reason", "not a string");
  r.rigid_handover_reason = why.get<std::string>();
  return g;
}

}  // namespace

nlohmann::json checkpoint_identity(const Event& ev, const RunConfig& cfg, const DemSettings& s, double duration) {
  nlohmann::json id = {{"event_index", ev.event_index},   {"event_digest", ev.digest},
                       {"snapshot_digest", ev.snapshot_digest}, {"config_digest", cfg.digest},
                       {"integrator", setting_name(s.integrator)}, {"leg_duration", s.leg_duration},
                       {"duration", duration}};
  // population A's rigid networks run legs of their own length (population B's files unchanged)
  if (!cfg.springs_enabled()) id["rigid_leg_duration"] = s.rigid_leg_duration;
  return id;
}

void write_checkpoint(const std::string& path, const EncounterCheckpoint& c, const nlohmann::json& identity,
                      const Units& u) {
  nlohmann::json d;
  d["format"] = kCheckpointFormat;
  d["format_version"] = kCheckpointVersion;
  d["identity"] = identity;
  d["units"] = {{"length", "a (particle radius)"},
                {"time", "1/gammadot"},
                {"a_m", u.length},
                {"gammadot_per_s", 1.0 / u.time}};
  d["t"] = c.t;
  d["h"] = c.h;
  d["last_yield_t"] = c.last_yield_t;
  d["x"] = nlohmann::json::array();
  for (const auto& p : c.x) d["x"].push_back(vec(p));
  d["bonds"] = nlohmann::json::array();
  for (const auto& b : c.bonds)
    d["bonds"].push_back({{"p", b.p},
                          {"q", b.q},
                          {"has_springs", b.has_springs},
                          {"rod_p", vec(b.rod_p)},
                          {"rod_q", vec(b.rod_q)},
                          {"torsion", b.torsion}});
  d["report"] = report_json(c.report);
  if (c.rigid) d["rigid"] = rigid_json(*c.rigid, c.report);
  write_text_atomically(path, d.dump() + "\n");
}

std::optional<EncounterCheckpoint> read_checkpoint(const std::string& path, const nlohmann::json& identity,
                                                   bool springs) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  // the project's strict reader: a duplicate key or a number beyond a double is an error
  const nlohmann::json d = parse_json_text(read_text_file(path), path, ErrorKind::Input);
  if (!d.is_object() || !d.contains("format") || !d["format"].is_string() ||
      d["format"].get<std::string>() != kCheckpointFormat)
    bad(path, "format", "not an encounter checkpoint");
  if (integer(d, "format_version", path) != kCheckpointVersion)
    bad(path, "format_version", "version " + d["format_version"].dump() + ", this build reads " +
                                    std::to_string(kCheckpointVersion));
  // The identity first: another encounter's file (also another build's, whose fields may
  // differ) is a mismatch, which the workflow answers by starting afresh, not bad input.
  const auto& id = at(d, "identity", path, "");
  if (!id.is_object()) bad(path, "identity", "not an object");
  const auto mismatch = [&](const std::string& key, const std::string& have, const std::string& want) {
    fail(ErrorKind::Mismatch, path + ": identity." + key + " is " + have + ", this encounter's is " + want +
                                  ": the checkpoint belongs to another encounter (remove it to start afresh)");
  };
  for (const auto& [key, want] : identity.items())
    if (!id.contains(key) || id.at(key) != want) mismatch(key, id.contains(key) ? id.at(key).dump() : "missing", want.dump());
  for (auto it = id.begin(); it != id.end(); ++it)  // a key this build does not write: another build's encounter
    if (!identity.contains(it.key())) mismatch(it.key(), it.value().dump(), "not defined");
  only(d, {"format", "format_version", "identity", "units", "t", "h", "last_yield_t", "x", "bonds", "report", "rigid"},
       path, "");
  only(at(d, "units", path, ""), {"length", "time", "a_m", "gammadot_per_s"}, path, "units.");
  EncounterCheckpoint c;
  c.t = num(d, "t", path);
  c.h = num(d, "h", path);
  c.last_yield_t = num(d, "last_yield_t", path);
  const auto& xs = at(d, "x", path, "");
  if (!xs.is_array()) bad(path, "x", "not an array");
  for (size_t i = 0; i < xs.size(); ++i) c.x.push_back(vec3(xs[i], path, "x[" + std::to_string(i) + "]"));
  const auto& bs = at(d, "bonds", path, "");
  if (!bs.is_array()) bad(path, "bonds", "not an array");
  std::set<std::pair<int, int>> seen;
  for (size_t i = 0; i < bs.size(); ++i) {
    const std::string w = "bonds[" + std::to_string(i) + "].";
    only(bs[i], {"p", "q", "has_springs", "rod_p", "rod_q", "torsion"}, path, w);
    Bond b;
    b.p = static_cast<int>(integer(bs[i], "p", path, w));
    b.q = static_cast<int>(integer(bs[i], "q", path, w));
    const auto& hs = at(bs[i], "has_springs", path, w);
    if (!hs.is_boolean()) bad(path, w + "has_springs", "not a boolean");
    b.has_springs = hs.get<bool>();
    b.rod_p = vec3(at(bs[i], "rod_p", path, w), path, w + "rod_p");
    b.rod_q = vec3(at(bs[i], "rod_q", path, w), path, w + "rod_q");
    b.torsion = num(bs[i], "torsion", path, w);
    if (b.p < 0 || b.q >= static_cast<int>(c.x.size()) || b.p >= b.q)
      bad(path, w + "p/q", "not two particles p < q of the checkpoint");
    if (!seen.insert({b.p, b.q}).second) bad(path, w + "p/q", "the pair is given twice");
    if (b.has_springs != springs)
      bad(path, w + "has_springs", springs ? "false, but the population's bonds have springs"
                                           : "true, but the population's bonds have no springs");
    for (const auto& [rod, name] : {std::pair{&b.rod_p, "rod_p"}, std::pair{&b.rod_q, "rod_q"}})
      if (springs && !(std::fabs(rod->norm() - 1.0) <= 1e-6))  // the contact model's own bound
        bad(path, w + name, "not a unit vector");
    c.bonds.push_back(b);
  }
  c.report = report_from(at(d, "report", path, ""), path);
  if (d.contains("rigid")) {
    if (springs) bad(path, "rigid", "rigid networks are population A's (bonds without springs)");
    c.rigid = rigid_from(d.at("rigid"), c.x.size(), path, c.report);
    if (!(c.rigid->rigid_since <= c.t)) bad(path, "rigid.rigid_since", "later than t");
    if (c.report.rigid_handovers < 0 || c.report.rigid_body_builds < 0 || c.report.rigid_reshapes < 0 ||
        !(c.report.rigid_flexible_time >= 0))
      bad(path, "rigid.report", "a negative count");
  }
  return c;
}

}  // namespace shearagg::dem
