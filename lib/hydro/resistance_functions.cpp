// Two-sphere resistance functions, equal spheres (lambda = 1). docs/model.md section 3.
//
// Each function F(s) is a power series F = pref * sum_{m in parity} c_m t^m, t = 2/s,
// whose coefficients c_m follow from the Jeffrey & Onishi (1984, "JO") and Jeffrey
// (1992, "J92") recurrences for the multipole coefficients P_npq, V_npq, Q_npq (here
// in the corrected form of Townsend 2018, arXiv:1802.08226, his eqs (5)-(8), (18),
// and J92 eqs 58, 73-76). With lambda = 1, c_m = 2^-m sum_q P_{n0}(k-q, q) (times the
// family constant), i.e. F = pref * sum_m (sum_q P) s^-m.
//
// Near contact c_m -> g1 + 2 g2/m - 4 g3/(m(m+2)) (m -> infinity), the signature of the
// singular part g1/xi + g2 ln(1/xi) + g3 xi ln(1/xi) of the near-field form (JO 3.17,
// 4.15, ...; J92 19, 27, 35, 48, 64, 79; values at lambda = 1 below). We therefore sum
//   F = pref * [ sum_m r_m t^m + g1 S1(t) + g2 S2(t) - g3 S3(t) ],
//   r_m = c_m - (g1 + 2 g2/m - 4 g3/(m(m+2)))  (m >= 1),  r_0 = c_0,
// with S1 = sum t^m, S2 = sum (2/m) t^m, S3 = sum 4/(m(m+2)) t^m over the parity in
// closed form. r_m = O(m^-3), so truncating at m = K costs O(1/K^2) at contact and
// nothing measurable for s >= 2.1 (t^K). This is the JO "near-field form" with its
// constant computed from the series (JO 3.22-3.23) plus all the O(xi) terms the
// asymptotic form drops, so one formula serves the whole range s > 2.
//
// XC: the axisymmetric swirl problem is solved by reflections of the harmonic
// potential chi (u = grad chi x e_z); see xc_series() (resistance_functions_series.cpp)
// for the derivation.
//
// The series c_m and remainders r_m are computed from the recurrences at build time
// (resistance_functions_series.cpp, run by gen_resistance_table) and compiled in, so
// that a process does not pay ~0.4 s CPU to rebuild them; this file evaluates them.
#include "hydro/resistance_functions.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "hydro/resistance_functions_series.hpp"

namespace shearagg::hydro {

namespace {

const char* kNames[kFamilies] = {"XA", "YA", "YB", "XC", "YC", "XG", "YG", "YH", "XM", "YM", "ZM"};

// The series compiled in at build time (c_m, r_m; resistance_functions_series.hpp).
const SeriesTable& table() { return compiled_series_table(); }

double evaluate(const FunctionSeries& fn, double s) {
  const int K = static_cast<int>(fn.c.size()) - 1;
  const double t = 2.0 / s;
  if (t < 0.5) {  // far field: the plain series converges like 0.5^m
    double sum = 0.0, tp = (fn.parity == 0) ? 1.0 : t;
    const double t2 = t * t;
    for (int m = fn.parity; m <= K; m += 2) {
      sum += fn.c[m] * tp;
      tp *= t2;
    }
    return fn.pref * sum;
  }
  // Closed-form singular sums. 1 - t = xi/s with xi = s - 2 (no cancellation).
  const double xi = s - 2.0;
  const double one_m_t = xi / s, one_p_t = 1.0 + t;
  double S1, S2, S3;
  if (fn.parity == 0) {
    S1 = t * t / (one_m_t * one_p_t);
    S2 = -std::log(one_m_t * one_p_t);
    S3 = S2 - S2 / (t * t) + 1.0;
  } else {
    S1 = t / (one_m_t * one_p_t);
    S2 = std::log(one_p_t / one_m_t);
    S3 = S2 - (S2 - 2.0 * t) / (t * t);
  }
  double sum = 0.0, tp = (fn.parity == 0) ? 1.0 : t;
  const double t2 = t * t;
  for (int m = fn.parity; m <= K; m += 2) {
    sum += fn.r[m] * tp;
    tp *= t2;
  }
  return fn.pref * (sum + fn.g1 * S1 + fn.g2 * S2 - fn.g3 * S3);
}

void check_s(double s) {
  if (!std::isfinite(s)) fail(ErrorKind::Numerical, "two-sphere resistance: non-finite separation");
  if (s <= 2.0)
    fail(ErrorKind::Numerical, "two-sphere resistance: s = r/a must exceed 2 (got " + std::to_string(s) + ")");
}

}  // namespace

const char* family_name(Family f) { return kNames[static_cast<int>(f)]; }

int series_order() { return kSeriesOrder; }

PairScalars exact_resistance(double s) {
  check_s(s);
  const SeriesTable& T = table();
  PairScalars out;
  for (int f = 0; f < kFamilies; ++f)
    for (int w = 0; w < 2; ++w) out.v[2 * f + w] = evaluate(T.f[f][w], s);
  return out;
}

double exact_resistance(Family f, int which, double s) {
  check_s(s);
  return evaluate(table().f[static_cast<int>(f)][which], s);
}

double remainder_tail(Family f, int which) {
  const FunctionSeries& fn = table().f[static_cast<int>(f)][which];
  const int K = static_cast<int>(fn.c.size()) - 1;
  const int m = (K % 2 == fn.parity) ? K : K - 1;
  double scale = 0.0;
  for (int i = 0; i <= K; ++i) scale = std::max(scale, std::abs(fn.c[i]));
  return std::abs(fn.r[m]) / scale;
}

}  // namespace shearagg::hydro
