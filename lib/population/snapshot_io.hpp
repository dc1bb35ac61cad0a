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

// True if the file starts with the HDF5 signature. Error(Input) if it cannot be opened.
bool is_hdf5_file(const std::string& path);

// The project's HDF5 files, told apart by their root attribute "format".
enum class ProjectFileKind { Snapshot, Encounter };
// Error(Input) naming the file for an HDF5 file that is neither a population snapshot
// nor an encounter result. The attribute is read in a forked child first
// (h5::probe_read): a corrupted one can crash HDF5 1.10 itself.
ProjectFileKind project_file_kind(const std::string& path);

}  // namespace shearagg
