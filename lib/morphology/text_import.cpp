#include "morphology/text_import.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "morphology/numfmt.hpp"

namespace shearagg::morphology {

namespace {

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  auto sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && sep(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !sep(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

struct Pending {
  std::vector<Vec3> x;
  std::vector<long> line;  // line number of each particle
  std::vector<Bond> bonds;
};

}  // namespace

TextImport parse_aggregate_text(const std::string& text, const std::string& source, const TextImportOptions& opt) {
  auto where = [&](long line) { return source + ":" + std::to_string(line) + ": "; };
  std::optional<LengthUnit> file_units;
  std::optional<double> file_radius;
  std::map<std::int64_t, Pending> aggs;  // ordered by id: deterministic output order
  struct BondLine {
    std::int64_t id;
    std::int64_t p, q;
    long line;
  };
  std::vector<BondLine> bond_lines;
  bool seen_particle = false;
  long lineno = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++lineno;
    if (auto h = line.find('#'); h != std::string_view::npos) line = line.substr(0, h);
    const auto t = tokens(line);
    if (t.empty()) {
      if (end == text.size()) break;
      continue;
    }
    if (t[0] == "units") {
      if (seen_particle) fail(ErrorKind::Input, where(lineno) + "directive 'units' after the first particle line");
      if (file_units) fail(ErrorKind::Input, where(lineno) + "directive 'units' given twice");
      if (t.size() != 2 || (t[1] != "a" && t[1] != "m"))
        fail(ErrorKind::Input, where(lineno) + "expected 'units a' or 'units m'");
      file_units = t[1] == "a" ? LengthUnit::A : LengthUnit::Metre;
    } else if (t[0] == "radius") {
      if (seen_particle) fail(ErrorKind::Input, where(lineno) + "directive 'radius' after the first particle line");
      if (file_radius) fail(ErrorKind::Input, where(lineno) + "directive 'radius' given twice");
      std::optional<double> r = t.size() == 2 ? detail::parse_double(t[1]) : std::nullopt;
      if (!r || !std::isfinite(*r) || *r <= 0.0)
        fail(ErrorKind::Input, where(lineno) + "expected 'radius <primary radius a in metres, > 0>'");
      file_radius = *r;
    } else if (t[0] == "bond") {
      std::optional<std::int64_t> id, p, q;
      if (t.size() == 4) {
        id = detail::parse_int(t[1]);
        p = detail::parse_int(t[2]);
        q = detail::parse_int(t[3]);
      }
      if (!id || !p || !q) fail(ErrorKind::Input, where(lineno) + "expected 'bond <aggregate_id> <p> <q>' (integers)");
      bond_lines.push_back({*id, *p, *q, lineno});
    } else {
      if (t.size() != 4)
        fail(ErrorKind::Input,
             where(lineno) + "expected '<aggregate_id> <x> <y> <z>', found " + std::to_string(t.size()) + " fields");
      auto id = detail::parse_int(t[0]);
      if (!id) fail(ErrorKind::Input, where(lineno) + "aggregate id '" + std::string(t[0]) + "' is not an integer");
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        auto d = detail::parse_double(t[1 + k]);
        if (!d) fail(ErrorKind::Input, where(lineno) + "coordinate '" + std::string(t[1 + k]) + "' is not a number");
        if (!std::isfinite(*d))
          fail(ErrorKind::Input, where(lineno) + "non-finite coordinate '" + std::string(t[1 + k]) + "'");
        v[k] = *d;
      }
      Pending& pa = aggs[*id];
      pa.x.push_back(v);
      pa.line.push_back(lineno);
      seen_particle = true;
    }
    if (end == text.size()) break;
  }
  if (aggs.empty()) fail(ErrorKind::Input, source + ": no particle lines (empty aggregate list)");

  TextImport out;
  if (file_units && opt.units && *file_units != *opt.units)
    fail(ErrorKind::Mismatch, source + ": file declares 'units " +
                                  std::string(*file_units == LengthUnit::A ? "a" : "m") + "' but the option asks for " +
                                  (*opt.units == LengthUnit::A ? "a" : "m"));
  if (file_radius && opt.radius_m && std::abs(*file_radius - *opt.radius_m) > 1e-12 * *file_radius)
    fail(ErrorKind::Mismatch, source + ": file declares 'radius " + detail::double_str(*file_radius) +
                                  "' but the option gives " + detail::double_str(*opt.radius_m));
  out.units = file_units ? *file_units : opt.units.value_or(LengthUnit::A);
  out.radius_m = file_radius ? file_radius : opt.radius_m;
  if (out.radius_m && (!std::isfinite(*out.radius_m) || *out.radius_m <= 0.0))
    fail(ErrorKind::Config, source + ": primary radius must be finite and > 0");
  if (out.units == LengthUnit::Metre && !out.radius_m)
    fail(ErrorKind::Input, source + ": coordinates in metres need the primary radius ('radius <m>' line or --radius)");
  const double scale = out.units == LengthUnit::Metre ? 1.0 / *out.radius_m : 1.0;

  for (const BondLine& b : bond_lines) {
    auto it = aggs.find(b.id);
    if (it == aggs.end())
      fail(ErrorKind::Input,
           where(b.line) + "bond names aggregate " + std::to_string(b.id) + ", which has no particles");
    const auto n = static_cast<std::int64_t>(it->second.x.size());
    if (b.p < 0 || b.q < 0 || b.p >= n || b.q >= n || b.p == b.q)
      fail(ErrorKind::Input,
           where(b.line) + "bond particle indices must be distinct and in [0, " + std::to_string(n) + ")");
    Bond bond;
    bond.p = static_cast<int>(std::min(b.p, b.q));
    bond.q = static_cast<int>(std::max(b.p, b.q));
    it->second.bonds.push_back(bond);
  }
  out.bonds_from_file = !bond_lines.empty();

  for (auto& [id, pa] : aggs) {
    Aggregate a;
    a.id = id;
    a.x.reserve(pa.x.size());
    for (const Vec3& v : pa.x) {
      a.x.push_back(v * scale);
      if (!a.x.back().allFinite())
        fail(ErrorKind::Input,
             source + ": aggregate " + std::to_string(id) + ": coordinate overflow after unit conversion");
    }
    const PairScan scan = scan_pairs(a.x, opt.geometry, !out.bonds_from_file);
    if (scan.has_overlap)
      fail(ErrorKind::Input,
           source + ": aggregate " + std::to_string(id) + ": particles on lines " +
               std::to_string(pa.line[scan.overlap_p]) + " and " + std::to_string(pa.line[scan.overlap_q]) +
               " overlap: centre distance " + detail::double_str(scan.overlap_distance) +
               " a < 2a(1 - max_overlap) = " + detail::double_str(2.0 * (1.0 - opt.geometry.max_overlap)) + " a");
    a.bonds = out.bonds_from_file ? pa.bonds : scan.bonds;
    out.aggregates.push_back(std::move(a));
    out.lines.push_back(pa.line);
  }
  return out;
}

TextImport read_aggregate_text(const std::string& path, const TextImportOptions& opt) {
  return parse_aggregate_text(read_text_file(path), path, opt);
}

std::string format_aggregate_text(const std::vector<Aggregate>& aggs, std::optional<double> radius_m) {
  std::string s = "# shearagg aggregate list: <aggregate_id> <x> <y> <z>, then bond lines\nunits a\n";
  if (radius_m) s += "radius " + detail::double_str(*radius_m) + "\n";
  for (const Aggregate& a : aggs)
    for (const Vec3& v : a.x) {
      s += std::to_string(a.id);
      for (int k = 0; k < 3; ++k) {
        s += ' ';
        detail::append_double(s, v[k]);
      }
      s += '\n';
    }
  for (const Aggregate& a : aggs)
    for (const Bond& b : a.bonds)
      s += "bond " + std::to_string(a.id) + " " + std::to_string(b.p) + " " + std::to_string(b.q) + "\n";
  return s;
}

}  // namespace shearagg::morphology
