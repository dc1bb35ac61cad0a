// Event location of the flexible integrators (docs/model.md section 4.2, docs/dem.md "Event
// location"): how far along a straight move x0 -> x1 the particles may go before a pair
// passes its contact switch (formation at h = 0, rupture at h = h_po, the rule of
// contact::ForceField::switch_gap) or closes its gap too fast to resolve vdW capture.
#pragma once
#include <vector>

#include "contact/force_field.hpp"
#include "core/units.hpp"

namespace shearagg::dem {

// Largest fraction s in (0, 1] of the move that keeps every pair not in contact at
// gap >= switch_gap(false) - allow and every pair in contact at gap <= switch_gap(true)
// + allow; 1 if the whole move is admissible. The closest approach along the segment is
// checked, so a pair cannot tunnel through contact within one step. A rejected move is
// aimed inside the window (at half the allowance).
double crossing_fraction(const contact::ForceField& ff, const contact::ContactSet& contacts,
                         const std::vector<Vec3>& x0, const std::vector<Vec3>& x1, double allow);

// Approach resolution: largest fraction of the move for which no pair not in contact
// within 1 a closes by more than `fraction` of its gap plus `event_tol`.
double approach_fraction(const contact::ContactSet& contacts, const std::vector<Vec3>& x0, const std::vector<Vec3>& x1,
                         double fraction, double event_tol);

}  // namespace shearagg::dem
