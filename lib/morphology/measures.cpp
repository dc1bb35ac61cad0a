#include "morphology/measures.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/error.hpp"

namespace shearagg::morphology {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

PairScan scan_pairs(const std::vector<Vec3>& x, const GeometryOptions& opt, bool want_bonds) {
  PairScan out;
  const int n = static_cast<int>(x.size());
  const double overlap_cut = 2.0 * (1.0 - opt.max_overlap);
  const double bond_cut = 2.0 * (1.0 + opt.bond_tol);
  const double cut = want_bonds ? std::max(bond_cut, overlap_cut) : overlap_cut;
  if (n < 2 || cut <= 0.0) return out;
  const double cut2 = cut * cut, bond2 = bond_cut * bond_cut, ov2 = overlap_cut * overlap_cut;
  // Sweep and prune along x: sort by x (ties by index, so the scan is deterministic).
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return x[a].x() < x[b].x() || (x[a].x() == x[b].x() && a < b); });
  for (int ii = 0; ii < n; ++ii) {
    const int i = order[ii];
    for (int jj = ii + 1; jj < n; ++jj) {
      const int j = order[jj];
      const double dx = x[j].x() - x[i].x();
      if (dx > cut) break;
      const double d2 = (x[j] - x[i]).squaredNorm();
      if (d2 > cut2) continue;
      const int p = std::min(i, j), q = std::max(i, j);
      if (want_bonds && d2 <= bond2) {
        Bond b;
        b.p = p;
        b.q = q;
        out.bonds.push_back(b);
      }
      if (d2 < ov2) {
        if (!out.has_overlap || p < out.overlap_p || (p == out.overlap_p && q < out.overlap_q)) {
          out.has_overlap = true;
          out.overlap_p = p;
          out.overlap_q = q;
          out.overlap_distance = std::sqrt(d2);
        }
      }
    }
  }
  std::sort(out.bonds.begin(), out.bonds.end(),
            [](const Bond& a, const Bond& b) { return a.p < b.p || (a.p == b.p && a.q < b.q); });
  return out;
}

std::vector<Bond> detect_bonds(const std::vector<Vec3>& x, double bond_tol) {
  GeometryOptions opt;
  opt.bond_tol = bond_tol;
  opt.max_overlap = 1.0;  // no overlap detection here: cut-off 0
  return scan_pairs(x, opt, true).bonds;
}

std::vector<std::pair<int, int>> checked_bond_pairs(const Aggregate& agg, const GeometryOptions& opt,
                                                    const std::string& context) {
  const int P = agg.size();
  const double bond_cut = 2.0 * (1.0 + opt.bond_tol);
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(agg.bonds.size());
  for (const Bond& b : agg.bonds) {
    if (b.p < 0 || b.q < 0 || b.p >= P || b.q >= P || b.p == b.q)
      fail(ErrorKind::Input, context + ": bond (" + std::to_string(b.p) + ", " + std::to_string(b.q) +
                                 ") has an invalid particle index (P = " + std::to_string(P) + ")");
    const double d = (agg.x[b.p] - agg.x[b.q]).norm();
    if (d > bond_cut)
      fail(ErrorKind::Input, context + ": bond (" + std::to_string(b.p) + ", " + std::to_string(b.q) +
                                 ") has centre distance " + fmt(d) + " a > 2a(1 + bond_tol) = " + fmt(bond_cut) + " a");
    pairs.emplace_back(std::min(b.p, b.q), std::max(b.p, b.q));
  }
  std::sort(pairs.begin(), pairs.end());
  for (std::size_t k = 1; k < pairs.size(); ++k)
    if (pairs[k] == pairs[k - 1])
      fail(ErrorKind::Input, context + ": bond (" + std::to_string(pairs[k].first) + ", " +
                                 std::to_string(pairs[k].second) + ") is listed twice");
  return pairs;
}

void check_particles(const Aggregate& agg, const std::string& context) {
  if (agg.size() == 0) fail(ErrorKind::Input, context + ": empty aggregate (no particles)");
  for (int k = 0; k < agg.size(); ++k)
    if (!agg.x[k].allFinite())
      fail(ErrorKind::Input, context + ": particle " + std::to_string(k) + " has a non-finite coordinate");
}

void check_overlap(const Aggregate& agg, const GeometryOptions& opt, const std::string& context) {
  const PairScan scan = scan_pairs(agg.x, opt, false);
  if (scan.has_overlap)
    fail(ErrorKind::Input, context + ": particles " + std::to_string(scan.overlap_p) + " and " +
                               std::to_string(scan.overlap_q) + " overlap: centre distance " +
                               fmt(scan.overlap_distance) +
                               " a < 2a(1 - max_overlap) = " + fmt(2.0 * (1.0 - opt.max_overlap)) + " a");
}

double mean_square_radius(const std::vector<Vec3>& x, const Vec3& cm) {
  double sum_r2 = 0.0;
  for (const Vec3& p : x) sum_r2 += (p - cm).squaredNorm();
  return sum_r2 / static_cast<double>(x.size());
}

double radius_of_gyration(double mean_square) { return std::sqrt(mean_square); }  // E21, point masses

double radius_of_gyration_sphere(double mean_square) { return std::sqrt(mean_square + 0.6); }  // + (3/5) a^2

BondGraph bond_graph(int P, const std::vector<std::pair<int, int>>& pairs) {
  BondGraph g;
  g.start.assign(P + 1, 0);
  g.nbr.resize(2 * pairs.size());
  for (const auto& pq : pairs) {
    ++g.start[pq.first + 1];
    ++g.start[pq.second + 1];
  }
  for (int k = 0; k < P; ++k) g.start[k + 1] += g.start[k];
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (const auto& pq : pairs) {
    g.nbr[fill[pq.first]++] = pq.second;
    g.nbr[fill[pq.second]++] = pq.first;
  }
  return g;
}

TrimerAngles trimer_angles(const std::vector<Vec3>& x, const BondGraph& g) {
  // E22: theta = 2 asin(d_ab / (4a)) for every chain a-c-b. The argument is capped at 1
  // (bonded centres may be up to 2a(1 + bond_tol) apart, so d_ab can exceed 4a).
  double sum_theta = 0.0;
  TrimerAngles t;
  const int P = static_cast<int>(g.start.size()) - 1;
  for (int c = 0; c < P; ++c) {
    for (int i = g.start[c]; i < g.start[c + 1]; ++i) {
      for (int j = i + 1; j < g.start[c + 1]; ++j) {
        const double d = (x[g.nbr[i]] - x[g.nbr[j]]).norm();
        sum_theta += 2.0 * std::asin(std::min(1.0, d / 4.0));
        ++t.n_chains;
      }
    }
  }
  t.mean_theta_deg = t.n_chains > 0 ? (sum_theta / t.n_chains) * (180.0 / M_PI) : std::nan("");
  return t;
}

int bond_components(int P, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> parent(P);
  std::iota(parent.begin(), parent.end(), 0);
  int comps = P;
  for (const auto& pq : pairs) {
    int a = find_root(parent, pq.first), b = find_root(parent, pq.second);
    if (a != b) {
      parent[std::max(a, b)] = std::min(a, b);
      --comps;
    }
  }
  return comps;
}

Eigen::Matrix3d inertia_tensor(const std::vector<Vec3>& x, const Vec3& cm) {
  // E23-E24 with m = 1, a = 1: I_p' = (2/5) Id + (|r|^2 Id - r r^T), summed.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (const Vec3& p : x) {
    const Vec3 r = p - cm;
    const double r2 = r.squaredNorm();
    inertia -= r * r.transpose();
    inertia.diagonal().array() += 0.4 + r2;
  }
  return inertia;
}

std::array<double, 3> ellipsoid_semi_axes(const Eigen::Matrix3d& inertia, int P) {
  // Inertia-equivalent ellipsoid E25-E26: s_k = sqrt(5/2 (I_1 + I_2 + I_3 - 2 I_k) / M),
  // M = P m; the largest semi-axis belongs to the smallest moment. Sorted a1 >= a2 >= a3
  // (the sorted form is the intended one, docs/model.md section 6).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d mom = es.eigenvalues();
  const double tr = mom.sum();
  std::array<double, 3> s{};
  for (int k = 0; k < 3; ++k) s[k] = std::sqrt(std::max(0.0, 2.5 * (tr - 2.0 * mom[k]) / P));
  std::sort(s.begin(), s.end(), [](double a, double b) { return a > b; });
  return s;
}

double aspect_ratio(const std::array<double, 3>& s) { return 2.0 * s[0] / (s[1] + s[2]); }  // E26

AggregateMorphology analyze_aggregate(const Aggregate& agg, const GeometryOptions& opt, const std::string& context) {
  check_particles(agg, context);
  const std::vector<std::pair<int, int>> pairs = checked_bond_pairs(agg, opt, context);
  check_overlap(agg, opt, context);
  const int P = agg.size();
  AggregateMorphology m;
  m.id = agg.id;
  m.size = P;
  const Vec3 cm = centre_of_mass(agg.x);
  m.outer_radius = outer_radius(agg.x, cm);
  const double r2 = mean_square_radius(agg.x, cm);
  m.rg = radius_of_gyration(r2);
  m.rg_sphere = radius_of_gyration_sphere(r2);
  m.n_bonds = static_cast<int>(pairs.size());
  m.mean_coordination = 2.0 * m.n_bonds / P;  // <n_c> = 2 n_b / P
  const TrimerAngles t = trimer_angles(agg.x, bond_graph(P, pairs));
  m.n_chains = t.n_chains;
  m.mean_theta_deg = t.mean_theta_deg;
  m.n_components = bond_components(P, pairs);
  m.semi_axes = ellipsoid_semi_axes(inertia_tensor(agg.x, cm), P);
  m.aspect_ratio = aspect_ratio(m.semi_axes);
  return m;
}

std::vector<AggregateMorphology> analyze_aggregates(const std::vector<Aggregate>& aggs, const GeometryOptions& opt,
                                                    const std::string& source) {
  std::vector<AggregateMorphology> out;
  out.reserve(aggs.size());
  for (std::size_t k = 0; k < aggs.size(); ++k)
    out.push_back(analyze_aggregate(aggs[k], opt, source + ": aggregate " + std::to_string(aggs[k].id)));
  return out;
}

}  // namespace shearagg::morphology
