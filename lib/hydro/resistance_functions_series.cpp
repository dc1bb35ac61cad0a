// The coefficient series of the two-sphere resistance functions from the recurrences
// (resistance_functions_series.hpp; the method in resistance_functions.cpp and
// docs/hydro.md). With lambda = 1, c_m = 2^-m sum_q P_{n0}(k-q, q) (times the family
// constant) from the Jeffrey & Onishi (1984, "JO") and Jeffrey (1992, "J92") recurrences
// for the multipole coefficients P_npq, V_npq, Q_npq, in the corrected form of Townsend
// 2018, arXiv:1802.08226 (his eqs (5)-(8), (18), and J92 eqs 58, 73-76); XC from a
// method-of-reflections series (xc_series() below).
//
// This is the slow part (~0.4 s CPU): it runs at build time in gen_resistance_table,
// whose output the library compiles, and in the test that checks that output.
#include "hydro/resistance_functions_series.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace shearagg::hydro {

namespace {

constexpr int K = kSeriesOrder;  // series order of the JO/J92 recurrences (max p + q); docs/hydro.md
constexpr int Kxc = 200;         // order of the (cheap, O(K^3)) X^C reflection series

// Binomial coefficients as doubles, C(a, b) for a <= 2K + 4.
struct Binom {
  std::vector<double> c;
  int n;
  Binom() : n(2 * K + 6) {
    c.assign(n * n, 0.0);
    for (int a = 0; a < n; ++a) {
      c[a * n] = 1.0;
      for (int b = 1; b <= a; ++b) c[a * n + b] = c[(a - 1) * n + b - 1] + (b <= a - 1 ? c[(a - 1) * n + b] : 0.0);
    }
  }
  double operator()(int a, int b) const { return (b < 0 || b > a) ? 0.0 : c[a * n + b]; }
};
const Binom& binom() {
  static const Binom b;
  return b;
}

// Memo of P, V, Q over (n, p, q) with 0 <= n <= K + 2, 0 <= p, q <= K.
class Memo {
 public:
  Memo() : data_(3 * kN * kP * kP, std::numeric_limits<double>::quiet_NaN()) {}
  double* slot(int which, int n, int p, int q) { return &data_[((which * kN + n) * kP + p) * kP + q]; }
  static constexpr int kN = K + 3, kP = K + 1;

 private:
  std::vector<double> data_;
};

// Recurrence families. kind: 0 = axisymmetric (X^A / X^G / X^M; JO section 3,
// Townsend eqs 5-8), 1 = transverse m = 1 (Y^A, Y^B, Y^C, Y^G, Y^H, Y^M; JO section 4
// and 7, J92 eq 58), 2 = m = 2 (Z^M; J92 eqs 73-76). Initial conditions:
// P_n00 = p0[n], V_n00 = p0[n], Q_n00 = q0[n] (delta functions on n = 1 or 2).
class Recurrence {
 public:
  Recurrence(int kind, int p_init_n, int q_init_n) : kind_(kind), pn_(p_init_n), qn_(q_init_n) {}

  double P(int n, int p, int q) { return get(0, n, p, q); }
  double V(int n, int p, int q) { return get(1, n, p, q); }
  double Q(int n, int p, int q) { return get(2, n, p, q); }

 private:
  double get(int which, int n, int p, int q) {
    if (p < 0 || q < 0) return 0.0;
    if (p == 0 && q == 0) {
      if (which == 2) return n == qn_ ? 1.0 : 0.0;
      return n == pn_ ? 1.0 : 0.0;
    }
    double* s = memo_.slot(which, n, p, q);
    if (!std::isnan(*s)) return *s;
    double v = 0.0;
    switch (which) {
      case 0:
        v = compute_P(n, p, q);
        break;
      case 1:
        v = compute_V(n, p, q);
        break;
      default:
        v = compute_Q(n, p, q);
        break;
    }
    *s = v;
    return v;
  }

  double compute_P(int n, int p, int q) {
    const Binom& C = binom();
    const double nn = n;
    double sum = 0.0;
    if (kind_ == 0) {
      for (int s = 1; s <= q; ++s) {
        const double ss = s;
        sum += C(n + s, n) * (nn * (2 * nn + 1) * (2 * nn * ss - nn - ss + 2) /
                                  (2 * (nn + 1) * (2 * ss - 1) * (nn + ss)) * P(s, q - s, p - n + 1) -
                              nn * (2 * nn - 1) / (2 * (nn + 1)) * P(s, q - s, p - n - 1) -
                              nn * (4 * nn * nn - 1) / (2 * (nn + 1) * (2 * ss + 1)) * V(s, q - s - 2, p - n + 1));
      }
    } else if (kind_ == 1) {
      for (int s = 1; s <= q; ++s) {
        const double ss = s;
        sum += C(n + s, n + 1) *
               ((2 * nn + 1) / (2 * (nn + 1)) * (3 * (nn + ss) - (nn * ss + 1) * (2 * nn * ss - ss - nn + 2)) /
                    (ss * (nn + ss) * (2 * ss - 1)) * P(s, q - s, p - n + 1) +
                nn * (2 * nn - 1) / (2 * (nn + 1)) * P(s, q - s, p - n - 1) +
                nn * (4 * nn * nn - 1) / (2 * (nn + 1) * (2 * ss + 1)) * V(s, q - s - 2, p - n + 1) -
                2 * (4 * nn * nn - 1) / (3 * (nn + 1)) * Q(s, q - s - 1, p - n + 1));
      }
    } else {
      for (int s = 2; s <= q; ++s) {
        const double ss = s;
        sum += C(n + s, n + 2) *
               (-2 * (2 * nn + 1) * (2 * nn - 1) / (nn + 1) * Q(s, q - s - 1, p - n + 1) +
                nn * (2 * nn + 1) * (2 * nn - 1) / (2 * (nn + 1) * (2 * ss + 1)) * V(s, q - s - 2, p - n + 1) +
                (2 * nn + 1) / (nn + 1) *
                    (nn * ss * (nn + ss - 2 * nn * ss - 2) - 4 * (2 * nn * ss - 4 * ss - 4 * nn + 2)) /
                    (2 * ss * (nn + ss) * (2 * ss - 1)) * P(s, q - s, p - n + 1) +
                nn * (2 * nn - 1) / (2 * (nn + 1)) * P(s, q - s, p - n - 1));
      }
    }
    return sum;
  }

  double compute_V(int n, int p, int q) {
    const Binom& C = binom();
    const double nn = n;
    double sum = 0.0;
    const int s0 = kind_ == 2 ? 2 : 1;
    const int lower = kind_ == 0 ? n : (kind_ == 1 ? n + 1 : n + 2);
    for (int s = s0; s <= q; ++s) sum += C(n + s, lower) * P(s, q - s, p - n - 1);
    const double sign = kind_ == 0 ? -1.0 : 1.0;
    return P(n, p, q) + sign * 2 * nn / ((nn + 1) * (2 * nn + 3)) * sum;
  }

  double compute_Q(int n, int p, int q) {
    if (kind_ == 0) return 0.0;
    const Binom& C = binom();
    const double nn = n;
    double sum = 0.0;
    if (kind_ == 1) {
      for (int s = 1; s <= q; ++s) {
        const double ss = s;
        sum += C(n + s, n + 1) *
               (ss / (nn + 1) * Q(s, q - s - 1, p - n) - 3 / (2 * nn * ss * (nn + 1)) * P(s, q - s, p - n));
      }
    } else {
      for (int s = 2; s <= q; ++s) {
        const double ss = s;
        sum +=
            C(n + s, n + 2) * (ss / (nn + 1) * Q(s, q - s - 1, p - n) - 2 / (nn * ss * (nn + 1)) * P(s, q - s, p - n));
      }
    }
    return sum;
  }

  int kind_, pn_, qn_;
  Memo memo_;
};

// Series c_m (m = 0..K) of sum_q X(n, k - q, q) for one array of one recurrence.
template <class Get>
std::vector<double> coefficient_series(Get get) {
  std::vector<double> c(K + 1, 0.0);
  for (int k = 0; k <= K; ++k) {
    double s = 0.0;
    for (int q = 0; q <= k; ++q) s += get(k - q, q);
    c[k] = s * std::ldexp(1.0, -k);  // c_k = 2^-k (1+lambda)^-k f_k with f_k = 2^k sum
  }
  return c;
}

// X^C by reflections (derived for this project). Swirl flows about the line of
// centres are u = grad(chi) x e_z with chi harmonic and axisymmetric. For a sphere of
// radius a = 1 at the origin: an interior term A_n r^n P_n gives u_phi = A_n r^(n-1)
// P^1_(n-1) and an exterior term B_m r^(-m-1) P_m gives u_phi = B_m r^(-m-2) P^1_(m+1).
// A_2 is a rigid rotation with angular velocity A_2, A_0 and A_1 give no flow. No slip
// on a sphere spinning at Omega: B_0 = Omega - A_2 and B_m = -A_(m+2) (m >= 1). The
// torque exerted on the fluid is 8 pi mu B_0 (B_0 is the rotlet strength). The exterior
// field of sphere 2 (at +d e_z) seen from sphere 1 is
//   r2^(-m-1) P_m(cos th2) = (-1)^m sum_k C(m+k, k) r1^k P_k(cos th1) / d^(m+k+1),
// and of sphere 1 seen from sphere 2: the same with (-1)^k instead of (-1)^m.
// Sphere 1 spins at 1, sphere 2 is held: B1_0 = X11C, B2_0 = X21C = X12C, as power
// series in u = 1/d (each reflection raises the power by at least 3).
void xc_series(std::vector<double>& c11, std::vector<double>& c12) {
  const int K = Kxc;
  std::vector<double> binom_row((K + 3) * (K + 3), 0.0);  // C(a, b), a <= K + 2
  for (int a = 0; a <= K + 2; ++a) {
    binom_row[a * (K + 3)] = 1.0;
    for (int b = 1; b <= a; ++b)
      binom_row[a * (K + 3) + b] =
          binom_row[(a - 1) * (K + 3) + b - 1] + (b <= a - 1 ? binom_row[(a - 1) * (K + 3) + b] : 0.0);
  }
  auto C = [&](int a, int b) { return binom_row[a * (K + 3) + b]; };
  const int M = K + 1;
  // B[sphere][m][j]: coefficient of u^j in B_m of that sphere.
  std::vector<double> B(2 * M * (K + 1), 0.0);
  auto at = [&](int sph, int m, int j) -> double& { return B[(sph * M + m) * (K + 1) + j]; };
  at(0, 0, 0) = 1.0;
  for (int j = 1; j <= K; ++j) {
    for (int sph = 0; sph < 2; ++sph) {
      const int other = 1 - sph;
      // A_n(j) of sphere sph from the other sphere's B_m(j - (m + n + 1)).
      auto A = [&](int n) {
        double a = 0.0;
        for (int m = 0; m + n + 1 <= j; ++m) {
          const double sign = (sph == 0) ? ((m % 2) ? -1.0 : 1.0) : ((n % 2) ? -1.0 : 1.0);
          a += sign * C(m + n, n) * at(other, m, j - (m + n + 1));
        }
        return a;
      };
      for (int m = 0; m + 3 <= j; ++m) at(sph, m, j) = -A(m + 2);
    }
  }
  c11.assign(K + 1, 0.0);
  c12.assign(K + 1, 0.0);
  for (int j = 0; j <= K; ++j) {
    c11[j] = at(0, 0, j) * std::ldexp(1.0, -j);  // u^j = (t/2)^j
    c12[j] = at(1, 0, j) * std::ldexp(1.0, -j);
  }
}

struct Function {
  int parity = 0;  // 0: even m, 1: odd m
  double pref = 1.0;
  double g1 = 0, g2 = 0, g3 = 0;
  std::vector<double> c;  // c_m
  std::vector<double> r;  // remainder r_m
};

struct Table {
  Function f[kFamilies][2];
};

void finish(Function& fn) {
  const int K = static_cast<int>(fn.c.size()) - 1;
  fn.r.assign(K + 1, 0.0);
  for (int m = 0; m <= K; ++m) {
    if (m % 2 != fn.parity) continue;
    if (m == 0) {
      fn.r[0] = fn.c[0];
      continue;
    }
    fn.r[m] = fn.c[m] - (fn.g1 + 2 * fn.g2 / m - 4 * fn.g3 / (double(m) * (m + 2)));
  }
}

Table build_table() {
  Table T;
  auto set = [&](Family fam, int which, int parity, double pref, double g1, double g2, double g3,
                 std::vector<double> c) {
    Function& fn = T.f[static_cast<int>(fam)][which];
    fn.parity = parity;
    fn.pref = pref;
    fn.g1 = g1;
    fn.g2 = g2;
    fn.g3 = g3;
    fn.c = std::move(c);
    finish(fn);
  };
  // Singular coefficients at lambda = 1 (JO 3.17-3.19, 4.16, 5.6, 7.10; J92 19b, 27b,
  // 35b, 48b, 64b, 79b; Townsend 2018 eqs 10-12, 30), in the form
  // c_m -> g1 + 2 g2/m - 4 g3/(m(m+2)) of the series that carries the prefactor pref.
  {
    Recurrence ax(0, 1, -1);  // X^A and X^G
    auto cA = coefficient_series([&](int p, int q) { return ax.P(1, p, q); });
    auto cG = coefficient_series([&](int p, int q) { return 0.75 * ax.P(2, p, q); });
    set(Family::XA, 0, 0, 1.0, 1.0 / 4, 9.0 / 40, 3.0 / 112, cA);
    set(Family::XA, 1, 1, -1.0, 1.0 / 4, 9.0 / 40, 3.0 / 112, cA);
    set(Family::XG, 0, 1, 1.0, 3.0 / 8, 27.0 / 80, 117.0 / 560, cG);
    set(Family::XG, 1, 0, -1.0, 3.0 / 8, 27.0 / 80, 117.0 / 560, cG);
  }
  {
    Recurrence ay(1, 1, -1);  // Y^A, Y^B, Y^G
    auto cA = coefficient_series([&](int p, int q) { return ay.P(1, p, q); });
    auto cB = coefficient_series([&](int p, int q) { return 2.0 * ay.Q(1, p, q); });
    auto cG = coefficient_series([&](int p, int q) { return 0.75 * ay.P(2, p, q); });
    set(Family::YA, 0, 0, 1.0, 0, 1.0 / 6, 0, cA);
    set(Family::YA, 1, 1, -1.0, 0, 1.0 / 6, 0, cA);
    set(Family::YB, 0, 1, 1.0, 0, -1.0 / 4, -1.0 / 8, cB);
    set(Family::YB, 1, 0, -1.0, 0, -1.0 / 4, -1.0 / 8, cB);
    set(Family::YG, 0, 1, 1.0, 0, 1.0 / 8, 1.0 / 16, cG);
    set(Family::YG, 1, 0, -1.0, 0, 1.0 / 8, 1.0 / 16, cG);
  }
  {
    Recurrence yc(1, -1, 1);  // Y^C, Y^H
    auto cC = coefficient_series([&](int p, int q) { return yc.Q(1, p, q); });
    auto cH = coefficient_series([&](int p, int q) { return -0.375 * yc.P(2, p, q); });
    set(Family::YC, 0, 0, 1.0, 0, 1.0 / 5, 47.0 / 250, cC);
    set(Family::YC, 1, 1, 1.0, 0, 1.0 / 20, 31.0 / 500, cC);
    set(Family::YH, 0, 0, 1.0, 0, 1.0 / 40, 137.0 / 2000, cH);
    set(Family::YH, 1, 1, 1.0, 0, 1.0 / 10, 113.0 / 2000, cH);
  }
  {
    Recurrence xm(0, 2, -1);
    auto cM = coefficient_series([&](int p, int q) { return xm.P(2, p, q); });
    set(Family::XM, 0, 0, 1.0, 3.0 / 20, 27.0 / 200, 353.0 / 2800, cM);
    set(Family::XM, 1, 1, 1.0, 3.0 / 20, 27.0 / 200, 493.0 / 2800, cM);
  }
  {
    Recurrence ym(1, 2, -1);
    auto cM = coefficient_series([&](int p, int q) { return ym.P(2, p, q); });
    set(Family::YM, 0, 0, 1.0, 0, 3.0 / 25, 57.0 / 2500, cM);
    set(Family::YM, 1, 1, 1.0, 0, 3.0 / 100, 333.0 / 2500, cM);
  }
  {
    Recurrence zm(2, 2, -1);
    auto cM = coefficient_series([&](int p, int q) { return zm.P(2, p, q); });
    set(Family::ZM, 0, 0, 1.0, 0, 0, -3.0 / 40, cM);
    set(Family::ZM, 1, 1, -1.0, 0, 0, -3.0 / 40, cM);
  }
  {
    std::vector<double> c11, c12;
    xc_series(c11, c12);
    // X11C = const - (1/8) xi ln(1/xi), X12C = const + (1/8) xi ln(1/xi) (JO 6.?;
    // Townsend eqs 26-27 at lambda = 1); X11C has only even powers, X12C only odd.
    set(Family::XC, 0, 0, 1.0, 0, 0, -1.0 / 8, c11);
    set(Family::XC, 1, 1, 1.0, 0, 0, 1.0 / 8, c12);
  }
  return T;
}

}  // namespace

// The table is built as the library built it at run time before it was compiled in
// (build_table, finish: the same code in one translation unit), because the compiler
// contracts a * b + c into fused multiply-adds differently in another arrangement of
// the same source (measured: 210 of 2422 coefficients, up to 256 ulp in the resistance
// values), which moved the golden DEM results.
SeriesTable compute_series_table() {
  const Table T = build_table();
  SeriesTable S;
  for (int f = 0; f < kFamilies; ++f)
    for (int w = 0; w < 2; ++w) {
      const Function& fn = T.f[f][w];
      S.f[f][w] = {fn.parity, fn.pref, fn.g1, fn.g2, fn.g3, fn.c, fn.r};
    }
  return S;
}

}  // namespace shearagg::hydro
