// The version of each file format the tools write (docs/formats.md). A reader accepts only
// its own version; the --version line of every tool is made from these numbers.
#pragma once
#include <cstdint>
#include <string>

namespace shearagg::formats {

// 2: chunked datasets with Fletcher32 checksums, @content_digest, @radius_unit,
//    @shear_rate_unit, @viscosity_unit
inline constexpr std::int64_t kPopulation = 2;
// 2: as the population, plus @event_digest, @config_digest
inline constexpr std::int64_t kEncounter = 2;
inline constexpr std::int64_t kEvent = 1;       // the event JSON of mc-schedule
inline constexpr std::int64_t kTrajectory = 1;  // dem-encounter --trajectory
inline constexpr std::int64_t kCheckpoint = 1;  // dem-encounter --checkpoint (JSON)

// "formats: population 2, encounter 2, event 1, trajectory 1, checkpoint 1"
inline std::string version_note() {
  return "formats: population " + std::to_string(kPopulation) + ", encounter " + std::to_string(kEncounter) +
         ", event " + std::to_string(kEvent) + ", trajectory " + std::to_string(kTrajectory) + ", checkpoint " +
         std::to_string(kCheckpoint);
}

}  // namespace shearagg::formats
