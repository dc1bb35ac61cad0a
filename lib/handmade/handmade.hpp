// Users' own input to a run (docs/tools.md, "Users' own aggregates and hand-made events"):
// the initial snapshot built from aggregates in the text format that analyze-morphology
// reads (docs/morphology.md, "Text aggregate list"), and an event with a chosen pair and
// offset. It applies the DEM's contact rule (lib/contact) and bound (lib/dem) and reads
// the text format (lib/morphology), so it sits above those modules: its own target,
// shearagg_handmade, used by population-update and mc-schedule.
#pragma once
#include <cstdint>
#include <string>

#include "core/config.hpp"
#include "population/encounter.hpp"
#include "population/population.hpp"

namespace shearagg {

// population-update --init --aggregates FILE. `text` is the file's content, `source` its
// name in messages, `config_path` the configuration's. The snapshot is the one --init
// writes for N0 monomers (scales, DeltaV = N0 (4/3) pi a^3 / phi, seed, digests, history
// row 0) with the file's aggregates instead:
//  - ids: the file's aggregate ids (>= 0), next_id = largest + 1; lineage -1 (initial);
//  - geometry: the file's (units a, or m with the radius), each aggregate translated to
//    put its centre of mass at the origin;
//  - bonds: the DEM's contact switch (contact::ForceField::update_contacts, docs/model.md
//    4.2) applied to the file's geometry with the file's "bond" lines as the contacts
//    already present: every pair with gap h <= 0 is bonded, a listed pair is kept while
//    h <= h_po (E12); population B bonds carry unstrained springs (docs/model.md 4.3,
//    contact::spring_at_creation).
// Error(Input) naming the file and the line: a malformed line, a non-finite coordinate,
// no particles, a negative id, two particles closer than the DEM's overlap bound
// (gap < DemSettings::min_gap, the bound population-update applies to encounter results),
// a listed bond that is no contact (h > h_po) or listed twice, an aggregate that the
// contact rule does not connect. Error(Mismatch): system.n0 is not the file's number of
// primary particles, or the file's radius is not system.radius.
Population population_from_text(const RunConfig& cfg, const std::string& text, const std::string& source,
                                const std::string& config_path);
Population read_population_text(const RunConfig& cfg, const std::string& path, const std::string& config_path);

// mc-schedule --pair I J --offset X Y Z: the event mc-schedule draws from `pop` (the same
// stream (seed, next_event): waiting time E4, time after, f_tot E3), with the pair
// (id_i, id_j) and the offset (x0, y0, z0) of j's centre of mass from i's (internal
// units) chosen instead of drawn (E5-E7); sizes, outer radii (E1) and eps (E2) are
// those of the chosen pair. Digests as for a drawn event, so dem-encounter and
// population-update accept it. Error(Usage) naming --pair / --offset: an id that is not
// in the snapshot, i = j, a non-finite offset, or an offset that puts j's centre of
// mass within R_i + R_j of i's (the two could overlap at the start).
Event hand_made_event(const Population& pop, const RunConfig& cfg, std::int64_t id_i, std::int64_t id_j,
                      const Vec3& offset, const std::string& snapshot_path);

}  // namespace shearagg
