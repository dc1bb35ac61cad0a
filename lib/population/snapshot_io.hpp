// HDF5 readers and writers of the population snapshot and the encounter result
// (docs/formats.md). Readers validate format, version, shapes, ids and finiteness
// and throw Error(Input) naming the file and the item; writers are atomic.
#pragma once
#include <string>

#include "population/population.hpp"

namespace shearagg {

Population read_population(const std::string& path);
void write_population(const std::string& path, const Population& pop);

// The invariants of a snapshot of a run (the Monte Carlo tools require them; analysis
// tools also read hand-made populations): N_p = N0 2^doublings. Error(Input) naming
// the file and the item.
void check_run_invariants(const Population& pop, const std::string& path);

}  // namespace shearagg
