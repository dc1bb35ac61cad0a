// Deterministic number formatting and strict parsing shared by the morphology writers
// and readers: shortest round-trip decimal (std::to_chars), NaN -> empty field.
#pragma once
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace shearagg::morphology::detail {

inline void append_double(std::string& out, double v) {
  if (!std::isfinite(v)) return;  // NaN/Inf: empty CSV field
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

inline std::string double_str(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

// Whole token must be a number; returns nullopt otherwise (NaN/Inf are parsed and
// returned: the caller decides).
inline std::optional<double> parse_double(std::string_view t) {
  if (t.empty()) return std::nullopt;
  if (t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

inline std::optional<std::int64_t> parse_int(std::string_view t) {
  if (t.empty()) return std::nullopt;
  if (t.front() == '+') t.remove_prefix(1);
  std::int64_t v = 0;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

}  // namespace shearagg::morphology::detail
