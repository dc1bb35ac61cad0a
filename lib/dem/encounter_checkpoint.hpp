// The checkpoint of an encounter between two legs (DemSettings::leg_duration,
// stokesian_dem.hpp; docs/dem.md "Legs and checkpoints"): a JSON file that dem-encounter
// --checkpoint writes after a leg and continues from when it is started again with the
// same inputs (docs/formats.md "Encounter checkpoint").
//
// Units: internal (lengths in a, times in 1/gammadot), declared in the file. The file's
// purpose is a resume that is bit for bit the uninterrupted run, and a conversion to SI
// and back is not exact in floating point; the numbers are written as the shortest
// decimal that reads back to the same double.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/config.hpp"
#include "core/formats.hpp"
#include "dem/stokesian_dem.hpp"

namespace shearagg::dem {

inline constexpr const char* kCheckpointFormat = "shearagg-encounter-checkpoint";
inline constexpr std::int64_t kCheckpointVersion = formats::kCheckpoint;

// What makes a checkpoint belong to one encounter: the event (index and digest of its
// file's content), the snapshot and configuration digests, the integrator and the
// encounter's duration. Compared key by key on reading.
nlohmann::json checkpoint_identity(const Event& ev, const RunConfig& cfg, const DemSettings& s, double duration);

// Writes the checkpoint atomically (temporary in the same folder, then rename).
void write_checkpoint(const std::string& path, const EncounterCheckpoint& c, const nlohmann::json& identity,
                      const Units& units);

// The checkpoint at `path` if the file exists (nullopt if not). Error(Input) for an
// unreadable or malformed file (naming the file and the field: also a bond whose springs
// do not match `springs`, the population's contact model, a rod that is not a unit
// vector, a pair given twice), Error(Mismatch) for one of another encounter (naming the
// file and the first identity key that differs).
std::optional<EncounterCheckpoint> read_checkpoint(const std::string& path, const nlohmann::json& identity,
                                                   bool springs);

}  // namespace shearagg::dem
