// Loading aggregates for analysis: project population snapshots (HDF5, via
// population/snapshot_io.hpp) or the plain-text
// aggregate list (morphology/text_import.hpp). docs/morphology.md, "Inputs".
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "morphology/tables.hpp"
#include "morphology/text_import.hpp"
#include "population/snapshot_io.hpp"

namespace shearagg::morphology {

// Auto: an HDF5 file is a snapshot or an encounter result according to its root
// attribute "format" ("shearagg-population" / "shearagg-encounter"); anything else is text.
enum class InputFormat { Auto, Snapshot, Encounter, Text };

struct LoadOptions {
  InputFormat format = InputFormat::Auto;
  TextImportOptions text;                  // units, radius, geometry options
  std::optional<std::string> realization;  // overrides the label (default: snapshot seed, else "default")
  std::optional<std::int64_t> event;       // overrides the event count (default: snapshot next_event,
                                           // encounter event_index + 1, text -1)
};

struct LoadedInput {
  SourceInfo source;
  std::vector<Aggregate> aggregates;  // coordinates in units of a
};

// is_hdf5_file and project_file_kind (the sniff of Auto) are population/snapshot_io.hpp's.
LoadedInput load_aggregates(const std::string& path, const LoadOptions& opt);

}  // namespace shearagg::morphology
