// Baseline resolvers without hydrodynamics or colloidal forces:
//  - ballistic: aggregate j translates along its undisturbed streamline (straight
//    line in z at fixed x, y; u = gammadot y e_z) and sticks rigidly at the first
//    contact with i (Smoluchowski's own assumption); no contact: a miss.
//  - merge: always aggregates (j is swept head-on into i). A VERIFICATION stand-in
//    for the constant/sum/product kernels only; it is not a physical model.
#pragma once
#include "dem/encounter_system.hpp"

namespace shearagg::dem {

// Smallest travel s >= 0 of j along unit direction d at which some particle of j
// touches (centre distance 2) some particle of i; negative if none.
double first_contact_travel(const EncounterSystem& sys, const Vec3& d);

// Both return the encounter result with aggregates, outcome and travel time.
EncounterResult resolve_ballistic(EncounterSystem sys, const Event& ev, const RunConfig& cfg);
EncounterResult resolve_merge(EncounterSystem sys, const Event& ev, const RunConfig& cfg);

}  // namespace shearagg::dem
