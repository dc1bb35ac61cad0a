// Does an encounter result belong to its snapshot, event and configuration, and is
// it a result the DEM could have produced? population-update asks this before it
// applies a result (docs/formats.md, "Encounter result": the checks and their bounds).
#pragma once
#include <string>

#include "core/config.hpp"
#include "population/encounter.hpp"
#include "population/population.hpp"

namespace shearagg::dem {

// The sanity bounds on the geometry of a result (internal units, length a).
struct ResultBounds {
  // No pair of particles may overlap more than the DEM tolerates before it stops with a
  // runaway overlap (DemSettings::min_gap): gap >= min_gap.
  double min_gap;
  // A bond is a JKR contact: its gap is at most the pull-off gap h_po (E12) plus
  // `bond_slack`. The DEM updates the contact state after every accepted step and its
  // event location overshoots a switch gap by at most 0.1 z0 (~1e-3 a); 0.05 a leaves
  // a wide margin for round-off and is still far below any separated pair (a broken
  // contact separates, a forged bond between separated particles is typically > 0.1 a).
  double max_bond_gap;
  static ResultBounds from_config(const RunConfig& cfg);
};

// Throws Error(Mismatch) "<event_path>: <field>: ..." unless the event was drawn from
// this snapshot (event index, snapshot digest) with this configuration (config digest).
void check_event_belongs(const Population& pop, const Event& ev, const RunConfig& cfg, const std::string& snapshot_path,
                         const std::string& event_path);

// Throws Error(Mismatch) "<encounter_path>: <item>: <what>" when the result does not
// belong or is not sane:
//  - digests: @config_digest = the configuration's, @event_digest = the event file's,
//    @snapshot_digest = the snapshot's (and the event's);
//  - @radius, @shear_rate, @viscosity and @population = the configuration's;
//  - @event_index, @input_i, @input_j = the event's;
//  - /aggregates/id: only -1 (new) or an id of the pair, each kept id once and with
//    the size the event gives it; the pair's primary particles conserved;
//  - /aggregates/position: no two particles closer than the DEM's overlap bound;
//  - /aggregates/bond_pairs: every bond a contact (gap <= max_bond_gap) and every
//    aggregate connected by its bonds;
//  - @outcome agrees with the aggregates (one: aggregation; the two inputs unchanged:
//    miss; two others: exchange; more: split).
void check_result_belongs(const Population& pop, const Event& ev, const EncounterResult& res, const RunConfig& cfg,
                          const std::string& encounter_path);

}  // namespace shearagg::dem
