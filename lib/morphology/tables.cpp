#include "morphology/tables.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "morphology/numfmt.hpp"

namespace shearagg::morphology {

using nlohmann::json;

namespace {

json opt_num(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json source_json(const SourceInfo& s) {
  return json{{"path", s.path},
              {"kind", s.kind},
              {"population", s.population},
              {"realization", s.realization},
              {"event", s.event},
              {"time_gammadot_t", opt_num(s.time)},
              {"time_s", opt_num(s.time_s)},
              {"radius_m", opt_num(s.radius_m)},
              {"bonds", s.bonds},
              {"bond_tol", s.geometry.bond_tol},
              {"max_overlap", s.geometry.max_overlap}};
}

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (true) {
    std::size_t j = line.find(',', i);
    if (j == std::string_view::npos) {
      out.push_back(line.substr(i));
      break;
    }
    out.push_back(line.substr(i, j - i));
    i = j + 1;
  }
  return out;
}

}  // namespace

void check_label(const std::string& what, const std::string& label) {
  if (label.find_first_of(",\"\r\n") != std::string::npos)
    fail(ErrorKind::Config, what + " '" + label + "' must not contain a comma, a quote or a line break");
}

const std::vector<std::string>& aggregate_csv_columns() {
  static const std::vector<std::string> cols = {"population",
                                                "realization",
                                                "event",
                                                "aggregate_id",
                                                "P",
                                                "n_bonds",
                                                "mean_coordination",
                                                "n_chains",
                                                "mean_theta_deg",
                                                "n_components",
                                                "R_a",
                                                "Rg_a",
                                                "Rg_sphere_a",
                                                "a1_a",
                                                "a2_a",
                                                "a3_a",
                                                "AR",
                                                "R_m",
                                                "Rg_m",
                                                "Rg_sphere_m",
                                                "a1_m",
                                                "a2_m",
                                                "a3_m"};
  return cols;
}

std::string aggregates_csv(const SourceInfo& src, const std::vector<AggregateMorphology>& m) {
  check_label("population label", src.population);
  check_label("realization label", src.realization);
  std::string s;
  const auto& cols = aggregate_csv_columns();
  for (std::size_t k = 0; k < cols.size(); ++k) s += (k ? "," : "") + cols[k];
  s += '\n';
  const double L = src.radius_m.value_or(std::nan(""));  // NaN -> empty SI fields
  for (const auto& a : m) {
    s += src.population + ',' + src.realization + ',' + std::to_string(src.event) + ',' + std::to_string(a.id) + ',' +
         std::to_string(a.size) + ',' + std::to_string(a.n_bonds) + ',';
    auto d = [&](double v, bool last = false) {
      detail::append_double(s, v);
      s += last ? '\n' : ',';
    };
    d(a.mean_coordination);
    s += std::to_string(a.n_chains) + ',';
    d(a.mean_theta_deg);
    s += std::to_string(a.n_components) + ',';
    d(a.outer_radius);
    d(a.rg);
    d(a.rg_sphere);
    d(a.semi_axes[0]);
    d(a.semi_axes[1]);
    d(a.semi_axes[2]);
    d(a.aspect_ratio);
    d(a.outer_radius * L);
    d(a.rg * L);
    d(a.rg_sphere * L);
    d(a.semi_axes[0] * L);
    d(a.semi_axes[1] * L);
    d(a.semi_axes[2] * L, true);
  }
  return s;
}

json aggregates_json(const SourceInfo& src, const std::vector<AggregateMorphology>& m) {
  const double L = src.radius_m.value_or(std::nan(""));
  json arr = json::array();
  for (const auto& a : m) {
    arr.push_back(json{{"aggregate_id", a.id},
                       {"P", a.size},
                       {"n_bonds", a.n_bonds},
                       {"mean_coordination", a.mean_coordination},
                       {"n_chains", a.n_chains},
                       {"mean_theta_deg", num(a.mean_theta_deg)},
                       {"n_components", a.n_components},
                       {"R_a", a.outer_radius},
                       {"Rg_a", a.rg},
                       {"Rg_sphere_a", a.rg_sphere},
                       {"semi_axes_a", {a.semi_axes[0], a.semi_axes[1], a.semi_axes[2]}},
                       {"AR", a.aspect_ratio},
                       {"R_m", num(a.outer_radius * L)},
                       {"Rg_m", num(a.rg * L)},
                       {"Rg_sphere_m", num(a.rg_sphere * L)},
                       {"semi_axes_m", {num(a.semi_axes[0] * L), num(a.semi_axes[1] * L), num(a.semi_axes[2] * L)}}});
  }
  return json{{"format", "shearagg-morphology-aggregates"},
              {"format_version", 1},
              {"length_unit", "m"},
              {"length_unit_note", "*_m: metres; *_a: units of the primary radius a (radius_m); null if a is unknown"},
              {"rg_definitions",
               {{"Rg", "E21: sqrt((1/P) sum |x_k - x_cm|^2), point masses"},
                {"Rg_sphere", "sqrt(Rg^2 + (3/5) a^2): includes each sphere's own moment"}}},
              {"source", source_json(src)},
              {"n_aggregates", m.size()},
              {"aggregates", arr}};
}

json statistics_json(const SourceInfo& src, const SnapshotStatistics& st) {
  const double L = src.radius_m.value_or(std::nan(""));
  json by = json::array();
  for (const auto& c : st.by_size)
    by.push_back(json{{"P", c.size},
                      {"count", c.count},
                      {"mean_coordination", c.mean_coordination},
                      {"sd_coordination", c.sd_coordination},
                      {"isostatic_coordination", c.isostatic_coordination},
                      {"theta_count", c.theta_count},
                      {"mean_theta_deg", num(c.mean_theta_deg)},
                      {"sd_theta_deg", num(c.sd_theta_deg)},
                      {"mean_AR", c.mean_aspect_ratio},
                      {"mean_Rg_a", c.mean_rg}});
  json edges = json::array();
  for (std::size_t k = 0; k <= st.ar_histogram.size(); ++k) edges.push_back(1.0 + k * st.options.ar_bin_width);
  return json{{"format", "shearagg-morphology-statistics"},
              {"format_version", 1},
              {"length_unit", "m"},
              {"source", source_json(src)},
              {"n_aggregates", st.n_aggregates},
              {"n_particles", st.n_particles},
              {"mean_size", st.mean_size},
              {"max_size", st.max_size},
              {"monomer_fraction", st.monomer_fraction},
              {"dimer_fraction", st.dimer_fraction},
              {"d32_m", num(st.d32 * L)},
              {"d32_a", st.d32},
              {"ar_distribution",
               {{"min_size", st.options.ar_min_size},
                {"count", st.ar_values.size()},
                {"values", st.ar_values},
                {"bin_width", st.options.ar_bin_width},
                {"bin_edges", edges},
                {"counts", st.ar_histogram}}},
              {"by_size", by}};
}

std::vector<TableRow> parse_aggregates_csv(const std::string& text, const std::string& source) {
  std::vector<TableRow> rows;
  std::map<std::string, std::size_t> col;
  std::size_t ncols = 0;
  long lineno = 0;
  std::size_t pos = 0;
  const std::vector<std::string> need = {"population", "realization", "event",      "aggregate_id",
                                         "P",          "Rg_a",        "Rg_sphere_a"};
  std::vector<std::size_t> ix(need.size());
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const auto f = split_csv(line);
    auto where = source + ":" + std::to_string(lineno) + ": ";
    if (ncols == 0) {
      ncols = f.size();
      for (std::size_t k = 0; k < f.size(); ++k) col[std::string(f[k])] = k;
      for (std::size_t k = 0; k < need.size(); ++k) {
        auto it = col.find(need[k]);
        if (it == col.end())
          fail(ErrorKind::Input, where + "not a morphology table: header lacks column '" + need[k] + "'");
        ix[k] = it->second;
      }
      continue;
    }
    if (f.size() != ncols)
      fail(ErrorKind::Input,
           where + "expected " + std::to_string(ncols) + " fields, found " + std::to_string(f.size()));
    TableRow r;
    r.line = lineno;
    r.population = std::string(f[ix[0]]);
    r.realization = std::string(f[ix[1]]);
    auto ev = detail::parse_int(f[ix[2]]);
    auto id = detail::parse_int(f[ix[3]]);
    auto P = detail::parse_int(f[ix[4]]);
    auto rg = detail::parse_double(f[ix[5]]);
    auto rgs = detail::parse_double(f[ix[6]]);
    if (!ev || !id || !P || *P < 1 || *P > (1 << 30))
      fail(ErrorKind::Input, where + "event, aggregate_id and P must be integers (P >= 1)");
    if (!rg || !rgs || !std::isfinite(*rg) || !std::isfinite(*rgs) || *rg < 0.0 || *rgs < 0.0)
      fail(ErrorKind::Input, where + "Rg_a and Rg_sphere_a must be finite numbers >= 0");
    r.event = *ev;
    r.aggregate_id = *id;
    r.size = static_cast<int>(*P);
    r.rg = *rg;
    r.rg_sphere = *rgs;
    rows.push_back(std::move(r));
  }
  if (ncols == 0) fail(ErrorKind::Input, source + ": empty file (no header)");
  return rows;
}

std::vector<TableRow> read_aggregates_csv(const std::string& path) {
  return parse_aggregates_csv(read_text_file(path), path);
}

json fit_json(const FractalFit& fit, const FitSettings& settings, const std::vector<FitInputInfo>& inputs,
              const std::vector<FitPoint>& points) {
  auto interval = [](const Interval& iv) {
    if (!iv.available) return json(nullptr);
    return json{{"lo", iv.lo}, {"hi", iv.hi}};
  };
  json ins = json::array();
  for (const auto& i : inputs)
    ins.push_back(json{{"path", i.path},
                       {"population", i.population},
                       {"realization", i.realization},
                       {"event", i.event},
                       {"n_used", i.n_used}});
  json reals = json::array();
  for (std::size_t k = 0; k < fit.realizations.size(); ++k)
    reals.push_back(json{{"realization", fit.realizations[k]}, {"n_aggregates", fit.points_per_realization[k]}});
  json prg = json::array(), pP = json::array(), preal = json::array();
  double lo = INFINITY, hi = 0.0;
  for (const auto& p : points) {
    prg.push_back(p.rg);
    pP.push_back(p.size);
    preal.push_back(p.realization);
    lo = std::min(lo, p.rg);
    hi = std::max(hi, p.rg);
  }
  json lrg = json::array(), lP = json::array();
  const int nl = 50;  // fitted line, log-spaced over the Rg range of the data
  for (int k = 0; k < nl; ++k) {
    const double r = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * k / (nl - 1));
    lrg.push_back(r);
    lP.push_back(fit.k_f * std::pow(r, fit.d_f));
  }
  char eq[128];
  std::snprintf(eq, sizeof eq, "P = %.4g (Rg/a)^%.4g", fit.k_f, fit.d_f);
  const double z = fit.options.confidence;
  return json{
      {"format", "shearagg-fractal-fit"},
      {"format_version", 1},
      {"model", "E28: P = k_f (Rg/a)^d_f, OLS of ln P on ln(Rg/a)"},
      {"rg_definition",
       settings.rg_definition == "point" ? "point: E21, point masses" : "sphere: sqrt(Rg^2 + (3/5) a^2)"},
      {"min_size", settings.min_size},
      {"every", settings.every},
      {"d_f", fit.d_f},
      {"k_f", fit.k_f},
      {"ln_k_f", fit.ln_k_f},
      {"equation", eq},
      {"confidence", z},
      {"ci_bootstrap_aggregates",
       {{"d_f", interval(fit.d_f_ci_aggregates)},
        {"k_f", interval(fit.k_f_ci_aggregates)},
        {"replicates_used", fit.d_f_ci_aggregates.replicates_used},
        {"replicates_skipped", fit.d_f_ci_aggregates.replicates_skipped}}},
      {"ci_bootstrap_realizations",
       {{"d_f", interval(fit.d_f_ci_realizations)},
        {"k_f", interval(fit.k_f_ci_realizations)},
        {"replicates_used", fit.d_f_ci_realizations.replicates_used},
        {"replicates_skipped", fit.d_f_ci_realizations.replicates_skipped},
        {"note", fit.realizations.size() < 2   ? "needs at least 2 realizations"
                 : fit.realizations.size() < 6 ? "few realizations: the percentile interval is coarse"
                                               : ""}}},
      {"bootstrap", {{"method", "percentile"}, {"replicates", fit.options.n_bootstrap}, {"seed", fit.options.seed}}},
      {"ols_standard_errors", {{"d_f", fit.se_d_f}, {"ln_k_f", fit.se_ln_k_f}}},
      {"n_aggregates", fit.n_points},
      {"n_realizations", fit.realizations.size()},
      {"realizations", reals},
      {"residual_sd_ln_P", fit.residual_sd},
      {"residual_factor", std::exp(fit.residual_sd)},
      {"r_squared", fit.r_squared},
      {"inputs", ins},
      {"data", {{"rg_a", prg}, {"P", pP}, {"realization", preal}}},
      {"fit_line", {{"rg_a", lrg}, {"P", lP}}}};
}

std::string dump_json(const json& j) { return j.dump(2) + "\n"; }

}  // namespace shearagg::morphology
