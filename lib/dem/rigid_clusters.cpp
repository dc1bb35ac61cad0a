#include "dem/rigid_clusters.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include "contact/force_field.hpp"
#include "contact/springs.hpp"
#include "core/error.hpp"
#include "dem/failure_dump.hpp"
#include "hydro/rigid_bodies.hpp"

namespace shearagg::dem {

namespace {

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

// Dormand & Prince (1980) 5(4), the coefficients of Hairer, Norsett & Wanner I, II.5.
constexpr double kC[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
constexpr double kA[7][6] = {{0, 0, 0, 0, 0, 0},
                             {1.0 / 5, 0, 0, 0, 0, 0},
                             {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
                             {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
                             {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
                             {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
                             {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
// b (fifth order) - b* (fourth order).
constexpr double kE[7] = {71.0 / 57600, 0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525, -1.0 / 40};

// Connected components of the bond graph, the largest first (ties: lowest index first).
std::vector<std::vector<int>> components(int n, const contact::ContactSet& cs) {
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (const auto& c : cs.pairs()) parent[root(c.a)] = root(c.b);
  std::vector<std::vector<int>> g;
  std::vector<int> id(static_cast<size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    const int r = root(k);
    if (id[r] < 0) {
      id[r] = static_cast<int>(g.size());
      g.emplace_back();
    }
    g[id[r]].push_back(k);
  }
  std::stable_sort(g.begin(), g.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return g;
}

// All centres of `group` on one line (within 1e-9 a of the line through the first and the
// farthest from it).
bool collinear(const std::vector<Vec3>& x, const std::vector<int>& group) {
  if (group.size() < 3) return true;
  const Vec3 o = x[group.front()];
  Vec3 far = o;
  for (int k : group)
    if ((x[k] - o).squaredNorm() > (far - o).squaredNorm()) far = x[k];
  const Vec3 e = (far - o).normalized();
  for (int k : group)
    if ((x[k] - o).cross(e).norm() > 1e-9) return false;
  return true;
}

}  // namespace

int floppy_modes(const std::vector<Vec3>& x, const std::vector<int>& group, const contact::ContactSet& cs) {
  const int P = static_cast<int>(group.size());
  if (P < 2) return 0;
  std::vector<int> local(x.size(), -1);
  for (int i = 0; i < P; ++i) local[static_cast<size_t>(group[static_cast<size_t>(i)])] = i;
  std::vector<std::pair<int, int>> bars;
  for (const auto& c : cs.pairs())
    if (local[static_cast<size_t>(c.a)] >= 0 && local[static_cast<size_t>(c.b)] >= 0)
      bars.emplace_back(local[static_cast<size_t>(c.a)], local[static_cast<size_t>(c.b)]);
  // Rigidity matrix: one row per bar, n_ab^T in the columns of b and -n_ab^T in those of a
  // (the rate of change of the bar's length). Its null space is the framework's
  // infinitesimal motions: the rigid ones (6; 5 on a line) and the floppy modes.
  const int rigid = collinear(x, group) ? 5 : 6;
  if (bars.empty()) return 3 * P - rigid;
  MatX M = MatX::Zero(static_cast<Eigen::Index>(bars.size()), 3 * P);
  for (size_t r = 0; r < bars.size(); ++r) {
    const auto [a, b] = bars[r];
    const Vec3 n = (x[group[static_cast<size_t>(b)]] - x[group[static_cast<size_t>(a)]]).normalized();
    M.block<1, 3>(static_cast<Eigen::Index>(r), 3 * b) = n.transpose();
    M.block<1, 3>(static_cast<Eigen::Index>(r), 3 * a) = -n.transpose();
  }
  // Rank with a relative pivot threshold of 1e-8: a framework within ~1e-8 of a floppy
  // one counts as floppy (its elastic deformation under load would be ~1e8 times that of
  // a well-braced one; the load monitor would hand it over anyway).
  Eigen::ColPivHouseholderQR<MatX> qr(M);
  qr.setThreshold(1e-8);
  return 3 * P - rigid - static_cast<int>(qr.rank());
}

namespace {

// Population A: the bodies of the rigid description, from the connected components of
// the contact graph (groups, largest first). A rigid component is one body. A floppy
// one is split into its rigid core, what is left after particles with fewer than three
// bonds inside it are peeled off one after another (a particle with one or two bonds
// turns about them), and the peeled particles, each its own body held to the others by
// its bonds as length constraints. A floppy component without a rigid core that is made
// of bodies of `hint` (the last rigid description), each still rigid, keeps them: two
// aggregates just stuck together. A floppy component of at most kMaxSingles particles
// without a core (a bent trimer, a small floppy partner) is all single particles. Rigid
// bodies joined by their bonds as length constraints allow exactly the motions of the
// whole framework that keep every bond length, so every such split is exact in the
// rigid-bar limit. False, with the
// reason, when a larger floppy component has none of these, more than kMaxSingles
// particles are single, or the largest body has fewer than min_particles.
constexpr int kMaxSingles = 12;
bool network_bodies(const std::vector<Vec3>& x, const contact::ContactSet& cs, int min_particles,
                    const std::vector<std::vector<int>>& hint, std::vector<std::vector<int>>& groups,
                    std::string& why) {
  std::vector<int> owner(x.size(), -1);  // the hint body of each particle
  for (size_t h = 0; h < hint.size(); ++h)
    for (int k : hint[h]) owner[static_cast<size_t>(k)] = static_cast<int>(h);
  std::vector<std::vector<int>> out;
  int singles = 0;
  for (const auto& comp : groups) {
    const int f = comp.size() == 1 ? 0 : floppy_modes(x, comp, cs);
    if (f == 0) {
      out.push_back(comp);
      continue;
    }
    std::vector<char> in(x.size(), 0);
    for (int k : comp) in[static_cast<size_t>(k)] = 1;
    for (bool peeled = true; peeled;) {
      peeled = false;
      std::vector<int> degree(x.size(), 0);
      for (const auto& c : cs.pairs())
        if (in[static_cast<size_t>(c.a)] && in[static_cast<size_t>(c.b)]) {
          ++degree[static_cast<size_t>(c.a)];
          ++degree[static_cast<size_t>(c.b)];
        }
      for (int k : comp)
        if (in[static_cast<size_t>(k)] && degree[static_cast<size_t>(k)] < 3) {
          in[static_cast<size_t>(k)] = 0;
          peeled = true;
        }
    }
    std::vector<int> core, rest;
    for (int k : comp) (in[static_cast<size_t>(k)] ? core : rest).push_back(k);
    const int fc = core.size() >= 4 ? floppy_modes(x, core, cs) : -1;
    if (fc != 0 && !hint.empty()) {
      // No rigid core (rigid parts joined by too few bonds, e.g. two aggregates just
      // stuck together): the bodies of the last rigid description, where each is still a
      // rigid framework, are the bodies, the bonds between them constraints.
      std::map<int, std::vector<int>> pieces;
      std::vector<int> lone;
      for (int k : comp) {
        if (owner[static_cast<size_t>(k)] >= 0)
          pieces[owner[static_cast<size_t>(k)]].push_back(k);
        else
          lone.push_back(k);
      }
      bool ok = pieces.size() > 1;
      for (const auto& [h, piece] : pieces) ok = ok && (piece.size() == 1 || floppy_modes(x, piece, cs) == 0);
      if (ok) {
        for (const auto& [h, piece] : pieces) {
          out.push_back(piece);
          if (piece.size() == 1) ++singles;
        }
        for (int k : lone) out.push_back({k});
        singles += static_cast<int>(lone.size());
        continue;
      }
    }
    if (fc != 0) {
      // No rigid core: a small component (a floppy partner: a bent trimer, a chain, a
      // small cluster on a hinge) is all single particles; a large one is left to the
      // flexible integrator. (Up to 2026-12-22 only up to four particles: a 129-particle
      // rigid aggregate meeting a 9-particle cluster with one floppy mode then ran
      // flexible throughout, 490 s CPU; docs/dem.md "Rigid networks of population A".)
      if (comp.size() > static_cast<size_t>(kMaxSingles)) {
        why = "a cluster of " + std::to_string(comp.size()) + " particles has " + std::to_string(f) + " floppy mode" +
              (f > 1 ? "s" : "") + " and no rigid core";
        return false;
      }
      core.clear();
      rest = comp;
    } else {
      out.push_back(core);
    }
    for (int k : rest) out.push_back({k});
    singles += static_cast<int>(rest.size());
  }
  if (singles > kMaxSingles) {
    why = std::to_string(singles) + " particles outside rigid cores (more than " + std::to_string(kMaxSingles) + ")";
    return false;
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  if (static_cast<int>(out[0].size()) < min_particles) {
    why = "the largest rigid body has fewer than " + std::to_string(min_particles) + " particles";
    return false;
  }
  groups = std::move(out);
  return true;
}

class RigidEngine {
 public:
  RigidEngine(EncounterSystem& sys, const RunConfig& cfg, const DemSettings& s, TrajectoryWriter* traj, double t0,
              const std::vector<std::vector<int>>& hint)
      : hint_(hint),
        t_(t0),
        sys_(sys),
        cfg_(cfg),
        s_(s),
        model_(contact::make_model(contact::params_from_config(cfg), cfg.units())),
        ff_(model_),
        hydro_(dem_hydro_params(cfg)),
        traj_(traj),
        n_(sys.size()),
        network_(!model_.springs) {
    contact::add_bonds(contacts_, sys.bonds, 0, model_);
    event_tol_ = s_.event_tol > 0 ? s_.event_tol : 0.1 * model_.z0;
    set_bodies(sys.x);
  }

  RigidRun run(double duration, const RigidLeg& leg) {
    if (!handover_.empty()) return result();  // population A: the rigid description does not hold at the start
    double h = leg.h0 > 0 ? leg.h0 : 1e-2;
    // The end of this run: the encounter's, or the leg's (population A's legs).
    const double stop = leg.end > 0 ? std::min(leg.end, duration) : duration;
    double h_unclipped = h;  // the controller's step before the last step was clipped to `stop`
    bool clipped = false;
    if (leg.initial_frame) frame(sys_.x);
    try {
      // The rigid description must hold from the start (a resumed or pre-loaded cluster).
      if (!rhs(y_, k1_, true)) overlapping();
      k1_valid_ = true;
      monitor(positions());
      while (handover_.empty() && t_ < stop * (1 - 1e-14)) {
        if (rep_.steps + rep_.rejected >= s_.max_steps)
          fail(ErrorKind::Numerical,
               "rigid clusters: more than dem.max_steps = " + std::to_string(s_.max_steps) + " steps");
        if (h < s_.dt_min) fail(ErrorKind::Numerical, "rigid clusters: time step collapsed to " + std::to_string(h));
        clipped = stop - t_ < h;
        h_unclipped = h;
        h = step(clipped ? stop - t_ : h);
        if (!handover_.empty()) break;
        if (traj_ && rep_.steps % std::max(1, s_.trajectory_stride) == 0) frame(positions());
      }
    } catch (const Error& e) {
      // The same diagnostic as the flexible integrator's: the last accepted state to the
      // failure dump, the trajectory discarded.
      if (e.kind() != ErrorKind::Numerical) throw;
      if (traj_) traj_->discard();
      const auto x = positions();
      const contact::ContactSet lab = lab_contacts();
      std::string where;
      if (!s_.failure_dump_path.empty() &&
          write_failure_dump(s_.failure_dump_path, {e.what(), t_, rep_.steps, rep_.rejected, &x, &lab}, cfg_.units()))
        where = " (last state written to " + s_.failure_dump_path + ")";
      fail(ErrorKind::Numerical, "numerical failure at t = " + std::to_string(t_) + "/gammadot, step " +
                                     std::to_string(rep_.steps) + " (rigid description): " + e.what() + where);
    }
    if (handover_.empty() && stop < duration * (1 - 1e-14) && !(t_ < stop * (1 - 1e-14))) {
      // A leg's end: the rigid poses as they are (the next leg continues the rigid
      // description from them), the bonds in the lab frame.
      const auto x = positions();
      const contact::ContactSet lab = lab_contacts();
      if (!(traj_ && rep_.steps % std::max(1, s_.trajectory_stride) == 0)) frame(x);  // not twice
      sys_.x = x;
      sys_.bonds.clear();
      for (const auto& c : lab.pairs()) sys_.bonds.push_back(contact::bond_from_contact(c, c.a, c.b));
      RigidRun out = result();
      out.leg_end = true;
      // the step the controller wanted before the last one was clipped to the leg's end
      out.h_next = clipped ? h_unclipped : h;
      return out;
    }
    // The state handed back: the rigid poses plus the quasi-static elastic deformation
    // of the last monitor evaluation (what the flexible bonds would show under the
    // current loads), springs turned with it.
    const auto xr = stopped_x_.empty() ? positions() : stopped_x_;
    auto x = xr;
    contact::ContactSet lab = stopped_x_.empty() ? lab_contacts() : contacts_;
    if (def_x_.size() == x.size()) {
      for (int k = 0; k < n_; ++k) x[k] += def_x_[k];
      bool ok = true;
      for (const auto& [a, b] : cross_) ok = ok && (x[b] - x[a]).norm() - 2.0 >= event_tol_;
      if (ok) {
        ff_.advance_springs(xr, x, def_th_, lab);
      } else {
        x = xr;
      }
    }
    frame(x);
    sys_.x = x;
    sys_.bonds.clear();
    for (const auto& c : lab.pairs()) sys_.bonds.push_back(contact::bond_from_contact(c, c.a, c.b));
    return result();
  }

  // The report of this rigid run and where it stopped.
  RigidRun result() {
    RigidRun out;
    rep_.simulated_time = t_;
    rep_.rigid_used = true;
    rep_.rigid_max_load_ratio = max_ratio_;
    rep_.rigid_body_builds = hydro_.far_field_inversions();
    if (!handover_.empty()) {
      out.stopped_at = t_;
      out.reason = handover_;
      rep_.rigid_handovers = 1;
      rep_.rigid_handover_reason = handover_;
    }
    out.report = rep_;
    out.bodies = hint_;
    return out;
  }

 private:
  // ---------------------------------------------------------------- bodies
  void set_bodies(const std::vector<Vec3>& x) {
    groups_ = components(n_, contacts_);
    if (network_) {
      // Population A: rigid bodies (and bonds between them as constraints) where that
      // holds, checked before the far field is inverted.
      std::string why;
      if (!network_bodies(x, contacts_, s_.rigid_network_min_particles, hint_, groups_, why)) {
        handover_ = why;
        stopped_x_ = x;
        return;
      }
    }
    body_of_.assign(static_cast<size_t>(n_), 0);
    for (size_t g = 0; g < groups_.size(); ++g)
      for (int k : groups_[g]) body_of_[k] = static_cast<int>(g);
    const int G = static_cast<int>(groups_.size());
    // Pairs of particles of different bodies not bonded: the colloidal forces that move
    // bodies. Bonded pairs of different bodies (population A's peeled particles) are
    // length constraints at their present gap.
    cross_.clear();
    links_.clear();
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b)
        if (body_of_[a] != body_of_[b]) {
          if (contacts_.contains(a, b))
            links_.push_back({a, b, (x[b] - x[a]).norm() - 2.0});
          else
            cross_.emplace_back(a, b);
        }
    if (network_) {
      axis_.assign(static_cast<size_t>(G), Vec3::Zero());
      for (int g = 0; g < G; ++g)
        if (groups_[g].size() > 1 && collinear(x, groups_[g]))
          axis_[g] = (x[groups_[g].back()] - x[groups_[g].front()]).normalized();
      if (!network_gaps_ok(x)) {
        stopped_x_ = x;
        return;
      }
    }
    hydro_.set_bodies(groups_, x, network_);
    y_.resize(7 * G);
    for (int g = 0; g < G; ++g) {
      y_.segment<3>(7 * g) = hydro_.initial_centroid(g);
      y_.segment<4>(7 * g + 3) << 1, 0, 0, 0;  // w, x, y, z
    }
    k1_valid_ = false;
    if (!links_.empty()) {
      // The held bonds must be independent constraints (a floppy component braced twice
      // somewhere is not), else their multipliers are not defined.
      std::vector<Vec3> X(static_cast<size_t>(G));
      for (int g = 0; g < G; ++g) X[g] = hydro_.initial_centroid(g);
      MatX C;
      VecX d;
      link_rows(x, X, C, d);
      Eigen::ColPivHouseholderQR<MatX> qr(C.transpose());
      qr.setThreshold(1e-8);
      if (qr.rank() < C.rows()) {
        handover_ = "the bonds between rigid bodies are not independent constraints";
        stopped_x_ = x;
        return;
      }
    }
    hint_ = groups_;  // valid bodies: the hint of the next rigid description
  }

  // Population A: false (and the hand-over reason set) when a pair of different bodies is
  // within DemSettings::rigid_network_gap, where the approach is left to the flexible
  // integrator (van der Waals and lubrication make the contact run-in stiff for an
  // explicit method, and the bond that forms leaves the merged cluster floppy).
  bool network_gaps_ok(const std::vector<Vec3>& x) {
    for (const auto& [a, b] : cross_) {
      const double g = (x[b] - x[a]).norm() - 2.0;
      if (g < s_.rigid_network_gap) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "particles %d and %d of different clusters within %.3g a (gap %.3g a)", a, b,
                      s_.rigid_network_gap, g);
        handover_ = buf;
        return false;
      }
    }
    return true;
  }

  static Quat quat(const VecX& y, int g) {
    return Quat(y(7 * g + 3), y(7 * g + 4), y(7 * g + 5), y(7 * g + 6)).normalized();
  }
  void poses(const VecX& y, std::vector<Vec3>& X, std::vector<Mat3>& Q) const {
    const int G = static_cast<int>(groups_.size());
    X.resize(G);
    Q.resize(G);
    for (int g = 0; g < G; ++g) {
      X[g] = y.segment<3>(7 * g);
      Q[g] = quat(y, g).toRotationMatrix();
    }
  }
  std::vector<Vec3> positions(const VecX& y) const {
    std::vector<Vec3> X;
    std::vector<Mat3> Q;
    poses(y, X, Q);
    return hydro_.positions(X, Q);
  }
  std::vector<Vec3> positions() const { return positions(y_); }

  // Contacts with the rods turned from the body frames (lab at set_bodies) to the lab.
  contact::ContactSet lab_contacts() const {
    contact::ContactSet cs = contacts_;
    std::vector<Vec3> X;
    std::vector<Mat3> Q;
    poses(y_, X, Q);
    for (auto& c : cs.pairs()) {
      if (!c.has_springs) continue;
      const Mat3& R = Q[body_of_[c.a]];
      c.spring.rod_a = (R * c.spring.rod_a).normalized();
      c.spring.rod_b = (R * c.spring.rod_b).normalized();
    }
    return cs;
  }

  [[noreturn]] void overlapping() const {
    fail(ErrorKind::Numerical, "rigid clusters: particles of different clusters overlap at t = " + std::to_string(t_) +
                                   " (" + closest_cross() + ")");
  }
  std::string closest_cross() const {
    const auto x = positions();
    double g = 1e300;
    int pa = -1, pb = -1;
    for (const auto& [a, b] : cross_) {
      const double gg = (x[b] - x[a]).norm() - 2.0;
      if (gg < g) {
        g = gg;
        pa = a;
        pb = b;
      }
    }
    return "closest pair " + std::to_string(pa) + "-" + std::to_string(pb) + " at gap " + std::to_string(g) + " a";
  }

  // ---------------------------------------------------------------- right-hand side
  // d/dt [X_g, q_g]; false if a pair of different bodies overlaps beyond the vdW
  // singularity at this stage (the step is then rejected).
  bool rhs(const VecX& y, VecX& dy, bool keep) {
    std::vector<Vec3> X;
    std::vector<Mat3> Q;
    poses(y, X, Q);
    const std::vector<Vec3> x = hydro_.positions(X, Q);
    const int G = static_cast<int>(groups_.size());
    VecX Fc = VecX::Zero(hydro_.unknowns());
    for (const auto& [a, b] : cross_) {
      const Vec3 d = x[b] - x[a];
      const double r = d.norm(), gap = r - 2.0;
      if (gap <= -0.5 * model_.z0) return false;
      const Vec3 f = ff_.central_force(gap, false).force * (d / r);  // on b; positive = repulsion
      const int ca = hydro_.body_column(body_of_[a]), cb = hydro_.body_column(body_of_[b]);
      Fc.segment<3>(cb) += f;
      Fc.segment<3>(cb + 3) += (x[b] - X[body_of_[b]]).cross(f);
      Fc.segment<3>(ca) -= f;
      Fc.segment<3>(ca + 3) -= (x[a] - X[body_of_[a]]).cross(f);
    }
    MatX A;
    VecX b;
    hydro_.evaluate(X, Q, 1.0, A, b);
    // A body of collinear centres with free spins (a population-A dimer) does not move
    // when it turns about its axis: that column of A is zero, and so is its right-hand
    // side (no lever about the axis). n n^T in that block makes A definite and sets the
    // axial turn to zero, the rest of the solution unchanged.
    if (network_)
      for (int g = 0; g < G; ++g)
        if (axis_[g].squaredNorm() > 0) {
          const int c = hydro_.body_column(g) + 3;
          const Vec3 nax = Q[g] * axis_[g];
          A.block<3, 3>(c, c) += A.block<3, 3>(c, c).trace() * nax * nax.transpose();
        }
    const Eigen::LLT<MatX> llt(A);
    if (llt.info() != Eigen::Success)
      fail(ErrorKind::Numerical, "rigid clusters: body resistance not positive definite");
    VecX dV = llt.solve(Fc + b);
    if (!links_.empty()) {
      // Bond lengths held (population A's peeled particles): C dV = d, with C dV the rate
      // of change of each linked gap through the body velocities relative to the
      // undisturbed flow, d that rate's undisturbed part taken away, plus the drift
      // correction -(h - h0)/tau. Lagrange multipliers mu (the bond's normal force, > 0
      // pushing apart): A dV = F + C^T mu, (C A^-1 C^T) mu = d - C A^-1 F.
      MatX C;
      VecX d;
      link_rows(x, X, C, d);
      const MatX Y = llt.solve(C.transpose());
      const Eigen::LLT<MatX> sl(C * Y);
      if (sl.info() != Eigen::Success)
        fail(ErrorKind::Numerical, "rigid clusters: the bond constraints are not independent");
      const VecX mu = sl.solve(d - C * dV);
      dV += Y * mu;
      if (keep) mu_last_ = mu;
    }
    if (!dV.allFinite()) fail(ErrorKind::Numerical, "rigid clusters: non-finite body velocity");
    if (keep) dV_last_ = dV;
    dy.resize(7 * G);
    for (int g = 0; g < G; ++g) {
      const int c = hydro_.body_column(g);
      const Vec3 V = dV.segment<3>(c) + Vec3(0, 0, X[g].y());  // u_inf = gammadot y e_z, gammadot = 1
      const Vec3 W = dV.segment<3>(c + 3) + Vec3(0.5, 0, 0);   // omega_inf = gammadot/2 e_x
      dy.segment<3>(7 * g) = V;
      // dq/dt = (1/2) (0, W) * q (W in the lab frame).
      const Eigen::Vector4d q = y.segment<4>(7 * g + 3);
      dy(7 * g + 3) = 0.5 * (-W.x() * q(1) - W.y() * q(2) - W.z() * q(3));
      dy.segment<3>(7 * g + 4) = 0.5 * (q(0) * W + W.cross(Vec3(q(1), q(2), q(3))));
    }
    return true;
  }

  // The held bonds' rows: C dV = d, with C dV the rate of change of each linked gap
  // through the body velocities relative to the undisturbed flow, d that rate's
  // undisturbed part taken away, plus the drift correction -(h - h0)/tau.
  void link_rows(const std::vector<Vec3>& x, const std::vector<Vec3>& X, MatX& C, VecX& d) const {
    const int L = static_cast<int>(links_.size());
    C = MatX::Zero(L, hydro_.unknowns());
    d.resize(L);
    for (int r = 0; r < L; ++r) {
      const Link& l = links_[static_cast<size_t>(r)];
      const Vec3 dx = x[l.b] - x[l.a];
      const Vec3 n = dx.normalized();
      const int ga = body_of_[l.a], gb = body_of_[l.b];
      const Vec3 ra = x[l.a] - X[ga], rb = x[l.b] - X[gb];
      const int ca = hydro_.body_column(ga), cb = hydro_.body_column(gb);
      C.block<1, 3>(r, cb) += n.transpose();
      C.block<1, 3>(r, cb + 3) += rb.cross(n).transpose();
      C.block<1, 3>(r, ca) -= n.transpose();
      C.block<1, 3>(r, ca + 3) -= ra.cross(n).transpose();
      // Undisturbed part of a particle's velocity in its body's motion: u_inf(x_k) - E r_k
      // (u_inf = gammadot y e_z, E its rate of strain).
      auto w = [](const Vec3& xk, const Vec3& rk) -> Vec3 {
        return Vec3(0, 0, xk.y()) - Vec3(0, 0.5 * rk.z(), 0.5 * rk.y());
      };
      d(r) = -(dx.norm() - 2.0 - l.h0) / kLinkRelaxation - n.dot(w(x[l.b], rb) - w(x[l.a], ra));
    }
  }

  // ---------------------------------------------------------------- one step
  double step(double h) {
    const int G = static_cast<int>(groups_.size());
    VecX k[7];
    if (!k1_valid_) {
      if (!rhs(y_, k1_, true)) overlapping();
      k1_valid_ = true;
    }
    k[0] = k1_;
    VecX ys;
    for (int i = 1; i < 7; ++i) {
      ys = y_;
      for (int j = 0; j < i; ++j)
        if (kA[i][j] != 0) ys += h * kA[i][j] * k[j];
      if (!rhs(ys, k[i], i == 6)) return reject(h * 0.5, RejectCause::StageOverlap);
    }
    const VecX y5 = ys;  // stage 7 is at the fifth-order solution (FSAL)
    VecX err = VecX::Zero(7 * G);
    for (int i = 0; i < 7; ++i)
      if (kE[i] != 0) err += h * kE[i] * k[i];
    // Error: the largest particle displacement error of each body, |dX| + R |d angle|
    // (a unit quaternion's error dq turns the body by ~2 |dq|), against tol (a).
    double e = 0;
    for (int g = 0; g < G; ++g) {
      const double eg = err.segment<3>(7 * g).norm() + 2.0 * hydro_.body_radius(g) * err.segment<4>(7 * g + 3).norm();
      e = std::max(e, eg / s_.tol);
    }
    if (!std::isfinite(e)) fail(ErrorKind::Numerical, "rigid clusters: non-finite error estimate");
    // Event location and approach resolution for pairs of different bodies (as the
    // flexible integrator): no pair passes h = 0 by more than event_tol, and a pair not
    // in contact closes at most approach_fraction of its gap per step.
    const auto x0 = positions(y_), x1 = positions(y5);
    double frac_event = 1, frac_approach = 1;
    for (const auto& [a, b] : cross_) {
      const double g0 = (x0[b] - x0[a]).norm() - 2.0, g1 = (x1[b] - x1[a]).norm() - 2.0;
      if (g1 < -event_tol_) frac_event = std::min(frac_event, std::max(0.0, (g0 + 0.5 * event_tol_) / (g0 - g1)));
      if (g0 < 1.0) {
        const double closing = g0 - g1, allowed = s_.approach_fraction * std::max(g0, 0.0) + event_tol_;
        if (closing > allowed) frac_approach = std::min(frac_approach, allowed / closing);
      }
    }
    if (frac_event < 1) return reject(h * std::max(0.02, 0.98 * frac_event), RejectCause::ContactEvent);
    if (frac_approach < 1) return reject(h * std::max(0.05, 0.95 * frac_approach), RejectCause::Gap);
    if (!(e <= 1.0))
      return reject(h * std::max(0.2, 0.9 * std::pow(std::max(e, 1e-300), -0.2)), RejectCause::Translation);
    // Accept.
    y_ = y5;
    for (int g = 0; g < G; ++g) y_.segment<4>(7 * g + 3).normalize();
    k1_ = k[6];
    t_ += h;
    ++rep_.steps;
    ++rep_.limited_by[0];
    const bool merged = form_contacts(x1);
    if (!merged && (!network_ || network_gaps_ok(x1))) {
      monitor(x1);
      if (handover_.empty() && !network_) reshape_if_needed();
    }
    const double grow_max = after_reject_ ? 1.0 : 5.0;
    after_reject_ = false;
    const double grow = e > 0 ? 0.9 * std::pow(e, -0.2) : grow_max;
    return std::min(s_.dt_max, h * std::min(grow_max, std::max(0.2, grow)));
  }

  double reject(double h_new, RejectCause why) {
    after_reject_ = true;
    ++rep_.rejected;
    ++rep_.rejected_by[static_cast<size_t>(why)];
    return h_new;
  }

  // Pairs of different bodies at h <= 0 bond (unstrained springs, docs/model.md 4.3) and their
  // bodies merge; the body frames restart at the lab frame of this configuration.
  bool form_contacts(const std::vector<Vec3>& x) {
    std::vector<std::pair<int, int>> formed;
    for (const auto& [a, b] : cross_)
      if ((x[b] - x[a]).norm() - 2.0 <= 0) formed.emplace_back(a, b);
    if (formed.empty()) return false;
    contacts_ = lab_contacts();
    for (const auto& [a, b] : formed) {
      contact::ContactPair c;
      c.a = a;
      c.b = b;
      c.has_springs = model_.springs;
      if (c.has_springs) c.spring = contact::spring_at_creation((x[b] - x[a]).normalized());
      contacts_.insert(c);
      rep_.min_gap_seen = std::min(rep_.min_gap_seen, (x[b] - x[a]).norm() - 2.0);
    }
    rep_.contacts_formed += static_cast<int>(formed.size());
    set_bodies(x);
    def_x_.clear();
    def_th_.clear();
    return true;
  }

  // The bodies take the shape of their quasi-static deformation when it exceeds
  // reshape_tol somewhere (the hydrodynamics and the contacts then see the deformed
  // shape; a new far-field inversion).
  void reshape_if_needed() {
    double worst = 0;
    for (const auto& d : def_x_) worst = std::max(worst, d.norm());
    if (worst <= reshape_tol()) return;
    const auto xr = positions();
    auto x = xr;
    contact::ContactSet lab = lab_contacts();
    for (int k = 0; k < n_; ++k) x[k] += def_x_[k];
    // Each body's deformation ignores the others: not where it would carry a pair of
    // different bodies to contact (the event location handles that pair rigidly).
    for (const auto& [a, b] : cross_)
      if ((x[b] - x[a]).norm() - 2.0 < event_tol_) return;
    ff_.advance_springs(xr, x, def_th_, lab);
    contacts_ = lab;
    set_bodies(x);
    def_x_.clear();
    def_th_.clear();
    ++rep_.rigid_reshapes;
  }
  double reshape_tol() const { return s_.rigid_reshape_tol; }

  // ---------------------------------------------------------------- yield monitor
  // Quasi-static elastic deformation of every body with bonds under the loads of the
  // rigid motion: K delta = f, K = the bonds' stiffness (JKR normal, E13-E15 springs,
  // symmetrized), f = hydrodynamic + colloidal load on each particle (zero in sum over a
  // body). The first particle of each body is held (it takes the rigid modes). Springs
  // and gaps are then evaluated at x + delta.
  void monitor(const std::vector<Vec3>& x) {
    if (network_) return monitor_network(x);
    const contact::ContactSet cs = lab_contacts();
    if (cs.empty()) return;
    VecX fc;
    contact::Jacobian J;
    ff_.evaluate(x, cs, fc, &J);
    const VecX f = fc + hydro_.particle_loads(dV_last_);
    // Held DOFs: the first particle of every body; the others are numbered in order.
    std::vector<int> dof(static_cast<size_t>(n_), -1);
    int m = 0;
    for (const auto& grp : groups_)
      for (size_t i = 1; i < grp.size(); ++i) dof[grp[i]] = 6 * (m++);
    if (m == 0) return;
    std::vector<Eigen::Triplet<double>> t;
    auto add = [&](int p, int q, int r0, int c0, const Eigen::Ref<const MatX>& blk) {
      if (dof[p] < 0 || dof[q] < 0) return;
      for (int i = 0; i < blk.rows(); ++i)
        for (int j = 0; j < blk.cols(); ++j)
          if (blk(i, j) != 0) t.emplace_back(dof[p] + r0 + i, dof[q] + c0 + j, blk(i, j));
    };
    for (const auto& c : cs.pairs()) {  // JKR normal stiffness k n n^T (K = -dF/dx)
      const Vec3 d = x[c.b] - x[c.a];
      const double r = d.norm();
      const Vec3 nrm = d / r;
      const Mat3 kn = -ff_.central_force(r - 2.0, true).slope * nrm * nrm.transpose();
      add(c.a, c.a, 0, 0, kn);
      add(c.b, c.b, 0, 0, kn);
      add(c.a, c.b, 0, 0, -kn);
      add(c.b, c.a, 0, 0, -kn);
    }
    // Van der Waals between unbonded particles of one body: a negative stiffness,
    // comparable with the springs' within a fraction of a radius (2 A'/h^3).
    for (const auto& cb : J.central) {
      if (body_of_[cb.a] != body_of_[cb.b] || cs.contains(cb.a, cb.b)) continue;
      const Mat3 kv = -cb.k;
      add(cb.a, cb.a, 0, 0, kv);
      add(cb.b, cb.b, 0, 0, kv);
      add(cb.a, cb.b, 0, 0, -kv);
      add(cb.b, cb.a, 0, 0, -kv);
    }
    for (const auto& sb : J.springs) {
      const Eigen::Matrix<double, 12, 12> Ks = -0.5 * (sb.j + sb.j.transpose());
      const int ids[2] = {sb.a, sb.b};
      for (int u = 0; u < 2; ++u)
        for (int v = 0; v < 2; ++v) add(ids[u], ids[v], 0, 0, Ks.block<6, 6>(6 * u, 6 * v));
    }
    Eigen::SparseMatrix<double> K(6 * m, 6 * m);
    K.setFromTriplets(t.begin(), t.end());
    VecX rhs(6 * m);
    for (int k = 0; k < n_; ++k)
      if (dof[k] >= 0) rhs.segment<6>(dof[k]) = f.segment<6>(6 * k);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
      // A van der Waals pair inside a body is stiffer than the bonds that hold it
      // apart: the cluster restructures, which only the flexible integrator describes.
      handover_ = "a cluster is not stable under its loads (stiffness not positive definite)";
      def_x_.clear();
      def_th_.clear();
      return;
    }
    const VecX delta = ldlt.solve(rhs);
    std::vector<Vec3> dx(static_cast<size_t>(n_), Vec3::Zero()), dth(static_cast<size_t>(n_), Vec3::Zero());
    for (int k = 0; k < n_; ++k)
      if (dof[k] >= 0) {
        dx[k] = delta.segment<3>(dof[k]);
        dth[k] = delta.segment<3>(dof[k] + 3);
      }
    // The deformation without its rigid part (held particles), per body: best-fit
    // translation and infinitesimal rotation of the particle displacements removed.
    for (const auto& grp : groups_) {
      if (grp.size() < 2) continue;
      Vec3 c = Vec3::Zero(), t = Vec3::Zero();
      for (int k : grp) {
        c += x[k];
        t += dx[k];
      }
      c /= static_cast<double>(grp.size());
      t /= static_cast<double>(grp.size());
      Mat3 I = Mat3::Zero();
      Vec3 L = Vec3::Zero();
      for (int k : grp) {
        const Vec3 r = x[k] - c;
        I += r.squaredNorm() * Mat3::Identity() - r * r.transpose();
        L += r.cross(dx[k] - t);
      }
      const Vec3 w = I.ldlt().solve(L);
      for (int k : grp) {
        dx[k] -= t + w.cross(x[k] - c);
        dth[k] -= w;
      }
    }
    def_x_ = dx;
    def_th_ = dth;
    double ratio = 0;
    for (const auto& c : cs.pairs()) {
      const Vec3 d1 = (x[c.b] + dx[c.b]) - (x[c.a] + dx[c.a]);
      if (d1.norm() - 2.0 < kMinBondGap || d1.norm() - 2.0 > 0.5 * model_.h_po) {
        handover_ = "the linear deformation of a bond leaves the JKR range";
        def_x_.clear();
        def_th_.clear();
        return;
      }
      contact::SpringState st = c.spring;
      st.rod_a = contact::rotate(dth[c.a], st.rod_a);
      st.rod_b = contact::rotate(dth[c.b], st.rod_b);
      st.torsion += (dth[c.b] - dth[c.a]).dot(d1.normalized());
      const contact::SpringStrain xi = contact::spring_strain(model_, d1, st);
      ratio = std::max({ratio, xi.xi_ab.norm() / model_.xi_max, xi.xi_ba.norm() / model_.xi_max,
                        std::abs(st.torsion) / model_.phi_max});
    }
    for (const auto& grp : groups_)
      for (size_t i = 0; i < grp.size(); ++i)
        for (size_t j = i + 1; j < grp.size(); ++j) {
          const int a = grp[i], b = grp[j];
          if ((x[b] - x[a]).norm() - 2.0 > 0.5 || cs.contains(std::min(a, b), std::max(a, b))) continue;
          if (((x[b] + dx[b]) - (x[a] + dx[a])).norm() - 2.0 <= 0) {
            handover_ = "an unbonded pair of one cluster would come into contact";
            def_x_.clear();  // the linear deformation would overlap them: not handed over
            def_th_.clear();
            return;
          }
        }
    max_ratio_ = std::max(max_ratio_, ratio);
    if (ratio > kYieldFraction) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "a spring would reach %.0f%% of its yield limit", 100 * ratio);
      handover_ = buf;
      return;
    }
  }

  // Population A (docs/dem.md "A rigid network with free spins"): the normal forces that
  // the bonds of each rigid framework carry under the loads of the rigid motion. With K
  // the bonds' normal stiffness (and the negative stiffness of van der Waals pairs inside
  // a body), K delta = f gives the elastic deformation delta under the particle loads f
  // (hydrodynamic + colloidal; balanced on every body, so six pinned components per body,
  // a statically determinate support, carry no reaction and only fix the rigid modes).
  // The bond forces at x + delta are F(h) + F'(h) dh; a bond in tension beyond
  // kYieldFraction of the JKR pull-off force F_adh, a bond leaving the linear range, an
  // unbonded pair of one body reaching contact or a K that is not positive definite
  // (restructuring) ends the rigid description.
  void monitor_network(const std::vector<Vec3>& x) {
    VecX fc;
    contact::Jacobian J;
    ff_.evaluate(x, contacts_, fc, &J);
    VecX f = fc + hydro_.particle_loads(dV_last_);
    // A held bond carries its constraint force mu, not the JKR force at its gap; a bond in
    // tension beyond kYieldFraction of the pull-off force ends the rigid description.
    double ratio = 0;
    for (size_t r = 0; r < links_.size(); ++r) {
      const Link& l = links_[r];
      const Vec3 dx = x[l.b] - x[l.a];
      const Vec3 n = dx.normalized();
      const double mu = mu_last_.size() == static_cast<Eigen::Index>(links_.size()) ? mu_last_(static_cast<Eigen::Index>(r)) : 0.0;
      const double corr = mu - ff_.central_force(dx.norm() - 2.0, true).force;
      f.segment<3>(6 * l.b) += corr * n;
      f.segment<3>(6 * l.a) -= corr * n;
      ratio = std::max(ratio, -mu / model_.f_adh);
    }
    std::vector<int> dof(static_cast<size_t>(n_), -1);
    int m = 0;
    for (const auto& grp : groups_)
      if (grp.size() > 1)
        for (int k : grp) {
          dof[k] = m;
          m += 3;
        }
    if (m == 0) return finish_monitor(ratio);
    std::vector<Eigen::Triplet<double>> t;
    auto add_pair = [&](int a, int b, const Mat3& k) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          if (k(i, j) == 0) continue;
          t.emplace_back(dof[a] + i, dof[a] + j, k(i, j));
          t.emplace_back(dof[b] + i, dof[b] + j, k(i, j));
          t.emplace_back(dof[a] + i, dof[b] + j, -k(i, j));
          t.emplace_back(dof[b] + i, dof[a] + j, -k(i, j));
        }
    };
    struct Bar {
      int a, b;
      double gap, force, slope;
      Vec3 n;
    };
    std::vector<Bar> bars;
    double kscale = 0;
    for (const auto& c : contacts_.pairs()) {  // K = -dF/dx = -F'(h) n n^T
      if (body_of_[c.a] != body_of_[c.b]) continue;  // a held bond (above)
      const Vec3 d = x[c.b] - x[c.a];
      const double r = d.norm();
      const auto fs = ff_.central_force(r - 2.0, true);
      bars.push_back({c.a, c.b, r - 2.0, fs.force, fs.slope, d / r});
      add_pair(c.a, c.b, -fs.slope * bars.back().n * bars.back().n.transpose());
      kscale = std::max(kscale, -fs.slope);
    }
    for (const auto& cb : J.central)
      if (body_of_[cb.a] == body_of_[cb.b] && !contacts_.contains(cb.a, cb.b)) add_pair(cb.a, cb.b, -cb.k);
    if (!(kscale > 0)) {
      handover_ = "a bond has no normal stiffness (at the pull-off gap)";
      return;
    }
    // Six pinned components per body (five on a line): all of its first particle, the
    // two across the line to the particle farthest from it, and the one off the plane
    // of the three.
    for (const auto& grp : groups_) {
      if (grp.size() < 2) continue;
      const int p0 = grp[0];
      int p1 = grp[1];
      for (int k : grp)
        if ((x[k] - x[p0]).squaredNorm() > (x[p1] - x[p0]).squaredNorm()) p1 = k;
      const Vec3 e = (x[p1] - x[p0]).normalized();
      int p2 = -1;
      double off = 1e-6;
      for (int k : grp) {
        const double o = (x[k] - x[p0]).cross(e).norm();
        if (o > off) {
          off = o;
          p2 = k;
        }
      }
      const Vec3 u = e.unitOrthogonal(), v = e.cross(u);
      Mat3 pin1 = u * u.transpose() + v * v.transpose();
      for (int i = 0; i < 3; ++i) {
        t.emplace_back(dof[p0] + i, dof[p0] + i, kscale);
        for (int j = 0; j < 3; ++j) t.emplace_back(dof[p1] + i, dof[p1] + j, kscale * pin1(i, j));
      }
      if (p2 >= 0) {
        const Vec3 nz = e.cross(x[p2] - x[p0]).normalized();
        const Mat3 pin2 = nz * nz.transpose();
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) t.emplace_back(dof[p2] + i, dof[p2] + j, kscale * pin2(i, j));
      }
    }
    Eigen::SparseMatrix<double> K(m, m);
    K.setFromTriplets(t.begin(), t.end());
    VecX rhs(m);
    for (int k = 0; k < n_; ++k)
      if (dof[k] >= 0) rhs.segment<3>(dof[k]) = f.segment<3>(6 * k);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
      handover_ = "a cluster is not stable under its loads (stiffness not positive definite)";
      return;
    }
    const VecX delta = ldlt.solve(rhs);
    auto disp = [&](int k) { return Vec3(delta.segment<3>(dof[k])); };
    for (const auto& bar : bars) {
      const double dh = bar.n.dot(disp(bar.b) - disp(bar.a));
      const double h1 = bar.gap + dh;
      if (h1 < kMinBondGap || h1 > 0.5 * model_.h_po) {
        handover_ = "the linear deformation of a bond leaves the JKR range";
        return;
      }
      ratio = std::max(ratio, -(bar.force + bar.slope * dh) / model_.f_adh);
    }
    for (const auto& grp : groups_)
      for (size_t i = 0; i < grp.size(); ++i)
        for (size_t j = i + 1; j < grp.size(); ++j) {
          const int a = grp[i], b = grp[j];
          if ((x[b] - x[a]).norm() - 2.0 > 0.5 || contacts_.contains(std::min(a, b), std::max(a, b))) continue;
          if (((x[b] + disp(b)) - (x[a] + disp(a))).norm() - 2.0 <= 0) {
            handover_ = "an unbonded pair of one cluster would come into contact";
            return;
          }
        }
    finish_monitor(ratio);
  }
  void finish_monitor(double ratio) {
    max_ratio_ = std::max(max_ratio_, ratio);
    if (ratio > kYieldFraction) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "a bond would carry %.0f%% of the JKR pull-off force", 100 * ratio);
      handover_ = buf;
    }
  }

  void frame(const std::vector<Vec3>& x) {
    if (traj_) traj_->frame(t_, rep_.steps, x, contacts_);
  }


  // A spring within this fraction of its yield limit ends the rigid description: the
  // quasi-static estimate is evaluated once per step, and a load can grow within one
  // step; 0.8 leaves that margin.
  static constexpr double kYieldFraction = 0.8;
  // A bond predicted below this gap (units of a; the JKR zero-load gap is -6.3e-4 a),
  // or beyond half the pull-off gap, is outside the linear regime of the monitor.
  static constexpr double kMinBondGap = -0.005;

  std::vector<std::vector<int>> hint_;  // population A: the bodies of the last rigid description
  double t_ = 0;
  EncounterSystem& sys_;
  const RunConfig& cfg_;
  DemSettings s_;
  contact::ContactModel model_;
  contact::ForceField ff_;
  hydro::RigidBodyHydro hydro_;
  TrajectoryWriter* traj_;
  int n_;
  contact::ContactSet contacts_;  // rods in the body frames (the lab at the last set_bodies)
  std::vector<std::vector<int>> groups_;
  std::vector<int> body_of_;
  std::vector<std::pair<int, int>> cross_;
  // Population A: bonds between different bodies, held at the gap h0 they had when the
  // bodies were made; their normal forces of the last kept evaluation.
  struct Link {
    int a, b;
    double h0;
  };
  std::vector<Link> links_;
  VecX mu_last_;
  // Drift correction of the held bond lengths (1/gammadot): slow beside every step.
  static constexpr double kLinkRelaxation = 1.0;
  VecX y_, k1_, dV_last_;
  std::vector<Vec3> def_x_, def_th_;  // last quasi-static deformation (lab, rigid part removed)
  bool k1_valid_ = false, after_reject_ = false;
  double event_tol_ = 0, max_ratio_ = 0;
  std::string handover_;
  DemReport rep_;
  // Population A (no springs): bodies are rigid frameworks of centres whose spheres spin
  // freely; axis_[g] the body-frame axis of a body of collinear centres (else zero).
  bool network_ = false;
  std::vector<Vec3> axis_;
  std::vector<Vec3> stopped_x_;  // positions at a hand-over decided in set_bodies
};

}  // namespace

bool NetworkResume::operator()(double t, const std::vector<Vec3>& x, const contact::ContactSet& cs) {
  std::vector<std::pair<int, int>> graph;
  for (const auto& c : cs.pairs()) graph.emplace_back(c.a, c.b);
  std::sort(graph.begin(), graph.end());
  const int n = static_cast<int>(x.size());
  if (!checked_ || graph != graph_) {
    if (checked_) changed_at_ = t;
    graph_ = graph;
    checked_ = true;
    auto groups = components(n, cs);
    std::string why;
    rigid_ = network_bodies(x, cs, min_particles_, hint_, groups, why);
    body_of_.assign(static_cast<size_t>(n), 0);
    for (size_t g = 0; g < groups.size(); ++g)
      for (int k : groups[g]) body_of_[k] = static_cast<int>(g);
  }
  if (!rigid_ || t - changed_at_ < settle_) return false;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (body_of_[a] != body_of_[b] && (x[b] - x[a]).norm() - 2.0 < gap_ && !cs.contains(a, b)) return false;
  return true;
}

RigidRun simulate_rigid(EncounterSystem& sys, double t0, double duration, const RunConfig& cfg, const DemSettings& s,
                        TrajectoryWriter* traj, const std::vector<std::vector<int>>& hint, const RigidLeg& leg) {
  RigidEngine e(sys, cfg, s, traj, t0, hint);
  return e.run(duration, leg);
}

}  // namespace shearagg::dem
