#include "core/schema.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/json_text.hpp"

namespace shearagg {

using nlohmann::json;

namespace {

bool has_type(const json& v, const std::string& t) {
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  if (t == "integer") {
    if (v.is_number_integer()) return true;
    // JSON has one number type: 3.0 is an integer to JSON Schema.
    return v.is_number_float() && std::isfinite(v.get<double>()) && std::floor(v.get<double>()) == v.get<double>();
  }
  if (t == "number") return v.is_number();
  return false;
}

std::string type_list(const json& types) {
  if (types.is_string()) return types.get<std::string>();
  std::string s;
  for (const auto& t : types) s += (s.empty() ? "" : " or ") + t.get<std::string>();
  return s;
}

void check(json& v, const json& schema, const std::string& key, const std::string& source) {
  auto err = [&](const std::string& what) {
    fail(ErrorKind::Config, source + ": key '" + (key.empty() ? "<root>" : key) + "': " + what);
  };
  if (schema.contains("type")) {
    const json& types = schema["type"];
    bool ok = false;
    if (types.is_string())
      ok = has_type(v, types.get<std::string>());
    else
      for (const auto& t : types) ok = ok || has_type(v, t.get<std::string>());
    if (!ok) err("expected " + type_list(types) + ", got " + v.dump());
    // Normalise integral floats to integers so later reads see an integer.
    // The range is checked before the conversion (a cast of 1e30 is undefined behaviour).
    if (!v.is_number_integer() && v.is_number() && types.is_string() && types == "integer")
      v = json_to_int64(v, source, key.empty() ? "<root>" : key, ErrorKind::Config);
    if (v.is_number_unsigned() && types.is_string() && types == "integer")
      v = json_to_int64(v, source, key.empty() ? "<root>" : key, ErrorKind::Config);
  }
  if (v.is_number()) {
    double x = v.get<double>();
    if (!std::isfinite(x)) err("must be finite");
    if (schema.contains("minimum") && x < schema["minimum"].get<double>())
      err("must be >= " + schema["minimum"].dump() + ", got " + v.dump());
    if (schema.contains("maximum") && x > schema["maximum"].get<double>())
      err("must be <= " + schema["maximum"].dump() + ", got " + v.dump());
    if (schema.contains("exclusiveMinimum") && !(x > schema["exclusiveMinimum"].get<double>()))
      err("must be > " + schema["exclusiveMinimum"].dump() + ", got " + v.dump());
    if (schema.contains("exclusiveMaximum") && !(x < schema["exclusiveMaximum"].get<double>()))
      err("must be < " + schema["exclusiveMaximum"].dump() + ", got " + v.dump());
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || (e == v);
    if (!found) err("must be one of " + schema["enum"].dump() + ", got " + v.dump());
  }
  if (v.is_object()) {
    const json empty = json::object();
    const json& props = schema.contains("properties") ? schema["properties"] : empty;
    if (schema.value("additionalProperties", true) == false) {
      for (auto it = v.begin(); it != v.end(); ++it)
        if (!props.contains(it.key())) {
          std::string known;
          for (auto p = props.begin(); p != props.end(); ++p) known += (known.empty() ? "" : ", ") + p.key();
          fail(ErrorKind::Config, source + ": unknown key '" + (key.empty() ? "" : key + ".") + it.key() +
                                      "' (known keys here: " + known + ")");
        }
    }
    if (schema.contains("required"))
      for (const auto& r : schema["required"])
        if (!v.contains(r.get<std::string>()))
          fail(ErrorKind::Config,
               source + ": missing required key '" + (key.empty() ? "" : key + ".") + r.get<std::string>() + "'");
    for (auto p = props.begin(); p != props.end(); ++p) {
      const std::string sub = key.empty() ? p.key() : key + "." + p.key();
      if (!v.contains(p.key())) {
        if (!p.value().contains("default")) continue;
        v[p.key()] = p.value()["default"];
      }
      check(v[p.key()], p.value(), sub, source);
    }
  }
}

}  // namespace

void validate_and_fill(json& doc, const json& schema, const std::string& source) { check(doc, schema, "", source); }

}  // namespace shearagg
