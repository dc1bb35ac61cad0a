// HDF5 readers and writers of the population snapshot and the encounter result
// (docs/formats.md). Readers validate format, version, shapes, ids and finiteness
// and throw Error(Input) naming the file and the item; writers are atomic.
#pragma once
#include <string>

#include "population/population.hpp"

namespace shearagg {

Population read_population(const std::string& path);
void write_population(const std::string& path, const Population& pop);

}  // namespace shearagg
