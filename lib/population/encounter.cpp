#include "population/encounter.hpp"

#include <cmath>
#include <set>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/formats.hpp"
#include "core/json_text.hpp"
#include "core/version.hpp"

namespace shearagg {

using nlohmann::json;

namespace {
constexpr std::int64_t kEventFormatVersion = formats::kEvent;  // core/formats.hpp
// Sizes above this cannot come from a valid population (system.n0 <= 10000, and the
// sub-volume doublings keep the number of aggregates, not their sizes, growing).
constexpr std::int64_t kMaxEventSize = 100000000;
}  // namespace

std::string event_digest(const json& j) { return fnv1a_hex(j.dump()); }

json event_to_json(const Event& e) {
  const Units& u = e.units;
  json j;
  j["format"] = "shearagg-event";
  j["format_version"] = kEventFormatVersion;
  j["program"] = std::string("shearagg ") + kVersion;
  j["event_index"] = e.event_index;
  j["waiting_time"] = e.waiting_time * u.time;
  j["time_after"] = e.time_after * u.time;
  j["f_tot"] = e.f_tot / u.time;
  j["pair"] = {e.id_i, e.id_j};
  j["sizes"] = {e.size_i, e.size_j};
  j["outer_radii"] = {e.radius_i * u.length, e.radius_j * u.length};
  j["eps"] = e.eps;
  j["offset"] = {e.offset.x() * u.length, e.offset.y() * u.length, e.offset.z() * u.length};
  j["random_stream"] = {{"seed", e.seed}, {"event_index", e.event_index}, {"generator", e.rng}};
  j["kernel"] = e.kernel;
  j["config_digest"] = e.config_digest;
  j["snapshot_digest"] = e.snapshot_digest;
  j["scales"] = {{"radius", u.length}, {"shear_rate", 1.0 / u.time}, {"force", u.force}};
  j["units"] = {{"waiting_time", "s"}, {"time_after", "s"}, {"f_tot", "1/s"},       {"outer_radii", "m"},
                {"offset", "m"},       {"eps", "1"},        {"scales.radius", "m"}, {"scales.shear_rate", "1/s"},
                {"scales.force", "N"}};
  return j;
}

Event event_from_json(const json& j, const std::string& src) {
  auto err = [&](const std::string& key, const std::string& what) {
    fail(ErrorKind::Input, src + ": field '" + key + "': " + what);
  };
  auto need = [&](const std::string& key) -> const json& {
    if (!j.contains(key)) err(key, "missing");
    return j.at(key);
  };
  auto num = [&](const std::string& key) {
    const json& v = need(key);
    if (!v.is_number()) err(key, "expected a number");
    double x = v.get<double>();
    if (!std::isfinite(x)) err(key, "must be finite");
    return x;
  };
  auto vec = [&](const std::string& key, size_t n) {
    const json& v = need(key);
    if (!v.is_array() || v.size() != n) err(key, "expected an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto& x : v) {
      if (!x.is_number() || !std::isfinite(x.get<double>())) err(key, "expected finite numbers");
      out.push_back(x.get<double>());
    }
    return out;
  };
  if (!j.is_object()) fail(ErrorKind::Input, src + ": not a JSON object");
  if (need("format") != "shearagg-event") err("format", "expected 'shearagg-event'");
  if (need("format_version") != kEventFormatVersion)
    err("format_version", "unsupported version " + need("format_version").dump());
  static const std::set<std::string> known = {
      "format",        "format_version", "program",       "event_index",     "waiting_time", "time_after",
      "f_tot",         "pair",           "sizes",         "outer_radii",     "eps",          "offset",
      "random_stream", "kernel",         "config_digest", "snapshot_digest", "scales",       "units"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key())) err(it.key(), "unknown field");
  Event e;
  const json& sc = need("scales");
  if (!sc.is_object() || !sc.contains("radius") || !sc.contains("shear_rate") || !sc.contains("force"))
    err("scales", "expected {radius, shear_rate, force}");
  e.units.length = sc["radius"].get<double>();
  e.units.time = 1.0 / sc["shear_rate"].get<double>();
  e.units.force = sc["force"].get<double>();
  if (!(e.units.length > 0 && e.units.time > 0 && e.units.force > 0)) err("scales", "must be positive");
  const Units& u = e.units;
  if (!need("event_index").is_number_integer()) err("event_index", "expected an integer >= 0");
  e.event_index = json_to_int64(j["event_index"], src, "event_index", ErrorKind::Input);
  if (e.event_index < 0) err("event_index", "expected an integer >= 0");
  e.waiting_time = num("waiting_time") / u.time;
  e.time_after = num("time_after") / u.time;
  e.f_tot = num("f_tot") * u.time;
  if (e.waiting_time < 0) err("waiting_time", "must be >= 0");
  const json& pair = need("pair");
  if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number_integer() || !pair[1].is_number_integer())
    err("pair", "expected two integer ids");
  e.id_i = json_to_int64(pair[0], src, "pair", ErrorKind::Input);
  e.id_j = json_to_int64(pair[1], src, "pair", ErrorKind::Input);
  if (e.id_i < 0 || e.id_j < 0 || e.id_i == e.id_j) err("pair", "ids must be distinct and >= 0");
  const json& sz = need("sizes");
  if (!sz.is_array() || sz.size() != 2) err("sizes", "expected two integers");
  for (int k = 0; k < 2; ++k) {
    const std::int64_t n = json_to_int64(sz[static_cast<size_t>(k)], src, "sizes", ErrorKind::Input);
    if (n < 1 || n > kMaxEventSize) err("sizes", "must be in 1.." + std::to_string(kMaxEventSize));
    (k == 0 ? e.size_i : e.size_j) = static_cast<int>(n);
  }
  auto r = vec("outer_radii", 2);
  e.radius_i = r[0] / u.length;
  e.radius_j = r[1] / u.length;
  e.eps = num("eps");
  auto o = vec("offset", 3);
  e.offset = Vec3(o[0], o[1], o[2]) / u.length;
  const json& rs = need("random_stream");
  if (!rs.is_object() || !rs.contains("seed")) err("random_stream", "expected {seed, event_index, generator}");
  e.seed = rs["seed"].get<std::uint64_t>();
  e.rng = rs.value("generator", "");
  e.kernel = need("kernel").get<std::string>();
  e.config_digest = need("config_digest").get<std::string>();
  e.snapshot_digest = need("snapshot_digest").get<std::string>();
  return e;
}

Event read_event(const std::string& path) {
  const json j = parse_json_text(read_text_file(path), path, ErrorKind::Input);
  try {
    Event e = event_from_json(j, path);
    e.digest = event_digest(j);
    return e;
  } catch (const json::exception& e) {
    fail(ErrorKind::Input, path + ": malformed event: " + e.what());
  }
}

void write_event(const std::string& path, const Event& e) {
  write_text_atomically(path, event_to_json(e).dump(2) + "\n");
}

std::string classify_outcome(const std::vector<std::vector<int>>& origin, int n_i, int n_j) {
  if (origin.size() == 1) return "aggregation";
  if (origin.size() == 2) {
    auto pure = [](const std::vector<int>& o, int who) {
      for (int x : o)
        if (x != who) return false;
      return true;
    };
    for (int first = 0; first < 2; ++first) {
      const auto& a = origin[first];
      const auto& b = origin[1 - first];
      if (pure(a, 0) && pure(b, 1) && static_cast<int>(a.size()) == n_i && static_cast<int>(b.size()) == n_j)
        return "miss";
    }
    return "exchange";
  }
  return "split";
}

}  // namespace shearagg
