#include "core/json_text.hpp"

#include <cmath>
#include <set>
#include <vector>

namespace shearagg {

using nlohmann::json;

namespace {

// Thrown from the parser callback; carries our message past nlohmann's parser.
struct Rejected {
  std::string what;
};

// nlohmann reports a number that overflows a double as out_of_range 406 after the
// last key seen; the path of keys gives the message its item.
std::string path_string(const std::vector<std::string>& keys) {
  std::string p;
  for (const auto& k : keys) p += (k == "[]" || p.empty()) ? k : "." + k;
  return p.empty() ? "<root>" : p;
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& source, ErrorKind kind) {
  // One set of keys per open object (arrays push an empty marker so depths line up).
  std::vector<std::set<std::string>> seen;
  std::vector<bool> is_object;
  std::vector<std::string> path;  // current key per open object level
  std::string last_key;
  json::parser_callback_t cb = [&](int /*depth*/, json::parse_event_t ev, json& parsed) -> bool {
    switch (ev) {
      case json::parse_event_t::object_start:
        seen.emplace_back();
        is_object.push_back(true);
        path.push_back("");
        break;
      case json::parse_event_t::array_start:
        seen.emplace_back();
        is_object.push_back(false);
        path.push_back("[]");
        break;
      case json::parse_event_t::key: {
        const std::string k = parsed.get<std::string>();
        if (!seen.empty() && is_object.back()) {
          path.back() = k;
          if (!seen.back().insert(k).second) {
            std::vector<std::string> p(path.begin(), path.end());
            throw Rejected{"key '" + path_string(p) + "': duplicate key"};
          }
        }
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!seen.empty()) {
          seen.pop_back();
          is_object.pop_back();
          path.pop_back();
        }
        break;
      case json::parse_event_t::value:
        if (parsed.is_number_float() && !std::isfinite(parsed.get<double>())) {
          std::vector<std::string> p(path.begin(), path.end());
          throw Rejected{"key '" + path_string(p) + "': number out of range"};
        }
        break;
    }
    return true;
  };
  try {
    return json::parse(text, cb);
  } catch (const Rejected& r) {
    fail(kind, source + ": " + r.what);
  } catch (const json::out_of_range& e) {
    // A number literal beyond the range of double (e.g. 1e400): name the key being read.
    std::vector<std::string> p(path.begin(), path.end());
    fail(kind, source + ": key '" + path_string(p) + "': number out of range (" + e.what() + ")");
  } catch (const json::exception& e) {
    fail(kind, source + ": not valid JSON: " + e.what());
  }
}

std::int64_t json_to_int64(const json& v, const std::string& source, const std::string& key, ErrorKind kind) {
  auto err = [&](const std::string& what) { fail(kind, source + ": key '" + key + "': " + what); };
  if (v.is_number_integer()) {
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
      err("integer out of range, got " + v.dump());
    return v.get<std::int64_t>();
  }
  if (!v.is_number()) err("expected an integer, got " + v.dump());
  const double x = v.get<double>();
  // 2^63 is exactly representable; every double below it in magnitude converts exactly.
  if (!std::isfinite(x) || std::floor(x) != x || !(x >= -9223372036854775808.0 && x < 9223372036854775808.0))
    err("expected an integer in the int64 range, got " + v.dump());
  return static_cast<std::int64_t>(x);
}

}  // namespace shearagg
