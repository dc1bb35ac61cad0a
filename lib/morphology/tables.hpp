// Output formats of analyze-morphology and fit-fractal and the reader of the per-aggregate
// CSV table (docs/morphology.md, "Output formats"). All writers are deterministic (same
// input -> identical bytes); numbers use the shortest round-trip decimal form.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "morphology/fractal_fit.hpp"
#include "morphology/measures.hpp"
#include "morphology/statistics.hpp"

namespace shearagg::morphology {

// Where a set of aggregates came from (recorded in every output).
struct SourceInfo {
  std::string path;
  std::string kind;                // "snapshot", "encounter" or "text"
  std::string population;          // population label ("A", "B") or "" if unknown
  std::string realization;         // realization label (snapshot: its seed)
  std::int64_t event = -1;         // encounter events completed (snapshot: next_event), -1 unknown
  std::optional<double> time;      // population time gammadot*t (dimensionless)
  std::optional<double> time_s;    // population time t in s
  std::optional<double> radius_m;  // primary radius a in m (SI columns empty if unknown)
  std::string bonds;               // "stored", "file" (text bond lines) or "distance"
  GeometryOptions geometry;
};

// Labels go into CSV fields unquoted: Error(Config) if they contain , " or a line break.
void check_label(const std::string& what, const std::string& label);

// Column names of the per-aggregate CSV, in order.
const std::vector<std::string>& aggregate_csv_columns();

std::string aggregates_csv(const SourceInfo& src, const std::vector<AggregateMorphology>& m);
nlohmann::json aggregates_json(const SourceInfo& src, const std::vector<AggregateMorphology>& m);
nlohmann::json statistics_json(const SourceInfo& src, const SnapshotStatistics& st);

// One row of a per-aggregate CSV table as used by fit-fractal.
struct TableRow {
  std::string population, realization;
  std::int64_t event = -1;
  std::int64_t aggregate_id = -1;
  int size = 0;
  double rg = 0.0, rg_sphere = 0.0;  // units of a
  long line = 0;                     // line in the file
};

// Reads a per-aggregate CSV table written by aggregates_csv (columns located by name;
// extra columns ignored). Error(Input) naming file and line on malformed content.
std::vector<TableRow> parse_aggregates_csv(const std::string& text, const std::string& source);
std::vector<TableRow> read_aggregates_csv(const std::string& path);

// One input set of a fractal fit, as recorded in the fit's JSON.
struct FitInputInfo {
  std::string path, population, realization;
  std::int64_t event = -1;
  std::size_t n_used = 0;  // aggregates taken from this input
};

struct FitSettings {
  int min_size = 8;
  std::int64_t every = 100;
  std::string rg_definition = "point";  // "point" (E21) or "sphere"
};

nlohmann::json fit_json(const FractalFit& fit, const FitSettings& settings, const std::vector<FitInputInfo>& inputs,
                        const std::vector<FitPoint>& points);

// JSON text with two-space indent and a final newline.
std::string dump_json(const nlohmann::json& j);

}  // namespace shearagg::morphology
