// Two-sphere resistance functions for equal spheres (docs/model.md section 3), computed by
// the project's own code:
//   * far-field series in t = 2/s (s = r/a) whose coefficients come from the
//     recurrence relations of Jeffrey & Onishi, J. Fluid Mech. 139 (1984) 261 (A, B, C
//     families) and Jeffrey, Phys. Fluids A 4 (1992) 16 (G, H, M families), in the
//     corrected form collected by A. J. K. Townsend, arXiv:1802.08226 (2018); XC from a
//     method-of-reflections series of the axisymmetric swirl problem (derived here);
//   * near contact, the known singular parts g1/xi + g2 ln(1/xi) + g3 xi ln(1/xi)
//     (xi = s - 2) are summed in closed form and only the regular remainder is summed
//     as a series, so one formula is valid from s = 2 (exclusive) to infinity.
// See docs/hydro.md for the method, ranges and the accuracy reached.
//
// Normalisation (Kim & Karrila, Microhydrodynamics, section 11.3): A by 6 pi mu a,
// B by 4 pi mu a^2, C by 8 pi mu a^3, G by 4 pi mu a^2, H by 8 pi mu a^3,
// M by (20/3) pi mu a^3.
#pragma once
#include <array>
#include <string>

namespace shearagg::hydro {

// The 11 families in the column order of the reference tables.
enum class Family { XA = 0, YA, YB, XC, YC, XG, YG, YH, XM, YM, ZM };
inline constexpr int kFamilies = 11;
const char* family_name(Family f);

// 22 scalars of one equal-sphere pair: value(f, 0) = f_11, value(f, 1) = f_12 (the sign
// convention of Jeffrey & Onishi / Kim & Karrila: d points from sphere 1 to sphere 2).
struct PairScalars {
  std::array<double, 2 * kFamilies> v{};
  double& operator()(Family f, int which) { return v[2 * static_cast<int>(f) + which]; }
  double operator()(Family f, int which) const { return v[2 * static_cast<int>(f) + which]; }
  PairScalars operator-(const PairScalars& o) const {
    PairScalars r;
    for (size_t i = 0; i < v.size(); ++i) r.v[i] = v[i] - o.v[i];
    return r;
  }
  PairScalars operator*(double w) const {
    PairScalars r;
    for (size_t i = 0; i < v.size(); ++i) r.v[i] = v[i] * w;
    return r;
  }
};

// Exact two-sphere resistance scalars at s = r/a > 2 (equal spheres).
// Throws Error(Numerical) for s <= 2 or non-finite s.
PairScalars exact_resistance(double s);

// One scalar (for tests and docs): f_11 (which = 0) or f_12 (which = 1).
double exact_resistance(Family f, int which, double s);

// Number of series terms used (the order of the recurrences).
int series_order();

// Largest |remainder coefficient| / |first coefficient| at the last order, per
// function: a diagnostic that the singular parts were removed correctly (it must be
// small; see docs/hydro.md).
double remainder_tail(Family f, int which);

}  // namespace shearagg::hydro
