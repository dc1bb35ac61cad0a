// The coefficient series of the two-sphere resistance functions (resistance_functions.hpp,
// docs/model.md section 3), internal to lib/hydro:
//   compute_series_table()  c_m and r_m from the Jeffrey & Onishi / Jeffrey recurrences and the XC
//                           reflection series (resistance_functions_series.cpp): ~0.4 s;
//   compiled_series_table() the same numbers, written out to the bit (hexadecimal
//                           floating-point literals) at build time by
//                           gen_resistance_table and compiled into the library, so a
//                           process does not recompute them.
// ResistanceFunctions.CompiledSeriesAreTheRecurrencesToTheBit checks that the two agree.
#pragma once
#include <vector>

#include "hydro/resistance_functions.hpp"

namespace shearagg::hydro {

inline constexpr int kSeriesOrder = 100;  // order K of the JO/J92 recurrences (max p + q); docs/hydro.md

// One function f_11 or f_12 of a family: F = pref * sum_m c_m t^m (t = 2/s, m of the
// given parity), with the singular coefficients g1, g2, g3 of its near-contact form
// (c_m -> g1 + 2 g2/m - 4 g3/(m(m+2)); resistance_functions.cpp).
struct FunctionSeries {
  int parity = 0;  // 0: even m, 1: odd m
  double pref = 1.0;
  double g1 = 0, g2 = 0, g3 = 0;
  std::vector<double> c;  // c_m, m = 0..K (K = kSeriesOrder, 200 for XC)
  std::vector<double> r;  // remainder r_m = c_m - (g1 + 2 g2/m - 4 g3/(m(m+2))), r_0 = c_0
};

struct SeriesTable {
  FunctionSeries f[kFamilies][2];  // [family][0: f_11, 1: f_12]
};

// From the recurrences (slow; the generator and the test).
SeriesTable compute_series_table();

// The table compiled in at build time (generated source resistance_series_data.cpp).
const SeriesTable& compiled_series_table();

}  // namespace shearagg::hydro
