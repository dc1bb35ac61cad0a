// The history table of a population snapshot as CSV, SI units (docs/formats.md, "History
// CSV"): the one writer (population-update --history-csv).
#pragma once
#include <string>

#include "population/population.hpp"

namespace shearagg {

// The header line of the history CSV (no newline).
extern const char* const kHistoryCsvHeader;

// The whole table: the header, then one row per history row, numbers in the shortest form
// that reads back to the same double.
std::string history_csv(const Population& pop);

}  // namespace shearagg
