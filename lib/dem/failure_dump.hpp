// The diagnostic dump of a numerical failure (docs/dem.md "Failure dump"): the last
// accepted state of an encounter as JSON in SI units, written through the atomic writer.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "contact/force_field.hpp"
#include "core/units.hpp"

namespace shearagg::dem {

struct FailureState {
  std::string message;
  double time = 0;  // internal (1/gammadot)
  std::int64_t steps = 0, rejected = 0;
  const std::vector<Vec3>* positions = nullptr;  // internal (units of a)
  const contact::ContactSet* contacts = nullptr;
};

// Writes the dump to `path`; returns false (and writes nothing) if it cannot: the dump
// must never hide the failure it reports.
bool write_failure_dump(const std::string& path, const FailureState& s, const Units& u);

}  // namespace shearagg::dem
