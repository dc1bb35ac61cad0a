// Plain-text aggregate list (docs/morphology.md, "Text aggregate list"): one line per
// particle "<aggregate_id> <x> <y> <z>" (whitespace- or comma-separated), '#' comments,
// optional directives "units a|m" and "radius <metres>" before the first particle, and
// optional "bond <aggregate_id> <p> <q>" lines (local 0-based particle indices). Files
// without bond lines get their bonds from the distance criterion (GeometryOptions::bond_tol).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "morphology/measures.hpp"
#include "population/aggregate.hpp"

namespace shearagg::morphology {

enum class LengthUnit { A, Metre };

struct TextImportOptions {
  std::optional<LengthUnit> units;  // used when the file has no "units" directive
  std::optional<double> radius_m;   // used when the file has no "radius" directive
  GeometryOptions geometry;
};

struct TextImport {
  std::vector<Aggregate> aggregates;     // sorted by id, coordinates in units of a
  LengthUnit units = LengthUnit::A;      // unit of the file's coordinates
  std::optional<double> radius_m;        // primary radius a in metres, if known
  bool bonds_from_file = false;          // true: "bond" lines; false: distance criterion
  std::vector<std::vector<long>> lines;  // source line of each particle, per aggregate (for messages)
};

// Parses `text` (named `source` in messages). Throws Error(Input) naming source and line
// for malformed lines, non-finite numbers, particle overlap beyond the bound, a bond line
// that names an unknown aggregate or particle, or a file without particles; Error(Mismatch)
// when a directive contradicts the options.
TextImport parse_aggregate_text(const std::string& text, const std::string& source, const TextImportOptions& opt);

TextImport read_aggregate_text(const std::string& path, const TextImportOptions& opt);

// Writes aggregates (units of a) in the same format (with bond lines), e.g. to export a
// snapshot for another program. Shortest round-trip number formatting.
std::string format_aggregate_text(const std::vector<Aggregate>& aggs, std::optional<double> radius_m);

}  // namespace shearagg::morphology
