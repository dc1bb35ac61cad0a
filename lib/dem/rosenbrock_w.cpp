#include "dem/rosenbrock_w.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "dem/event_location.hpp"

namespace shearagg::dem {

namespace {

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

// Factorization of the symmetric stage matrix, in place in the caller's buffer:
// Cholesky when positive definite (half the cost of LU; it reads and overwrites the
// lower triangle only), partial-pivoting LU of the refilled full matrix otherwise.
class StageSolver {
 public:
  // fill(A, full): writes the stage matrix into A, its lower triangle (full = false) or
  // all of it (full = true, for the LU fallback).
  template <class Fill>
  StageSolver(MatX& A, const Fill& fill) : llt_((fill(A, false), A)) {
    if (llt_.info() != Eigen::Success) {
      fill(A, true);
      lu_.compute(A);
      use_lu_ = true;
    }
  }
  VecX solve(const VecX& b) const { return use_lu_ ? VecX(lu_.solve(b)) : VecX(llt_.solve(b)); }

 private:
  Eigen::LLT<Eigen::Ref<MatX>> llt_;
  Eigen::PartialPivLU<MatX> lu_;
  bool use_lu_ = false;
};

}  // namespace

RosenbrockTableau RosenbrockTableau::from_classical(std::string name, const MatX& alpha, const MatX& Gamma,
                                                    const VecX& b, const VecX& bhat, int embedded_order) {
  RosenbrockTableau t;
  t.name = std::move(name);
  t.stages = static_cast<int>(b.size());
  t.gamma = Gamma(0, 0);
  t.embedded_order = embedded_order;
  const MatX Ginv = t.gamma * Gamma.triangularView<Eigen::Lower>().solve(MatX::Identity(t.stages, t.stages));
  const MatX a = alpha * Ginv;
  const VecX m = Ginv.transpose() * b, e = Ginv.transpose() * (b - bhat);
  t.a.assign(static_cast<size_t>(t.stages), {});
  t.c.assign(static_cast<size_t>(t.stages), {});
  for (int i = 0; i < t.stages; ++i)
    for (int j = 0; j < i; ++j) {
      t.a[i].push_back(a(i, j));
      t.c[i].push_back(-Ginv(i, j));
    }
  t.m.assign(m.data(), m.data() + m.size());
  t.e.assign(e.data(), e.data() + e.size());
  return t;
}

// ROS2 in the form of Verwer et al. (1999), which is already the transformed one:
// Y_2 = y_n + h v_1, (I - gamma h W) v_2 = f(Y_2) - 2 v_1, y_{n+1} = y_n + h (3/2 v_1 +
// 1/2 v_2); embedded first-order solution y_n + h v_1.
const RosenbrockTableau& ros2_tableau() {
  static const RosenbrockTableau t = [] {
    RosenbrockTableau r;
    r.name = "ROS2";
    r.stages = 2;
    r.gamma = 1.0 + 0.70710678118654752440;  // 1 + 1/sqrt(2)
    r.a = {{}, {1.0}};
    r.c = {{}, {-2.0}};
    r.m = {1.5, 0.5};
    r.e = {0.5, 0.5};
    r.embedded_order = 1;
    return r;
  }();
  return t;
}

// ROS34PW2, Rang & Angermann (2005), BIT Numer. Math. 45:761-787 (the classical
// coefficients alpha_ij, gamma_ij, b_i and the embedded bhat_i, 16 digits as published).
const RosenbrockTableau& ros34pw2_tableau() {
  static const RosenbrockTableau t = [] {
    const double g = 4.3586652150845900e-01;
    MatX alpha = MatX::Zero(4, 4), Gam = MatX::Zero(4, 4);
    alpha(1, 0) = 8.7173304301691801e-01;
    alpha(2, 0) = 8.4457060015369423e-01;
    alpha(2, 1) = -1.1299064236484185e-01;
    alpha(3, 2) = 1.0;
    Gam.diagonal().setConstant(g);
    Gam(1, 0) = -8.7173304301691801e-01;
    Gam(2, 0) = -9.0338057013044082e-01;
    Gam(2, 1) = 5.4180672388095326e-02;
    Gam(3, 0) = 2.4212380706095346e-01;
    Gam(3, 1) = -1.2232505839045147e+00;
    Gam(3, 2) = 5.4526025533510214e-01;
    VecX b(4), bh(4);
    b << 2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00, 4.3586652150845900e-01;
    bh << 3.7810903145819369e-01, -9.6042292212423178e-02, 0.5, 2.1793326075422950e-01;
    RosenbrockTableau r = RosenbrockTableau::from_classical("ROS34PW2", alpha, Gam, b, bh, 2);
    r.project_stage_chords = true;
    r.smooth_far_field = true;
    return r;
  }();
  return t;
}

double RosenbrockW::attempt(double h, double t_end) {
  // The collapse check applies to the controller's step, not to the clip at the end.
  if (h < st_.s.dt_min) st_.numerical("time step collapsed to " + std::to_string(h) + " (1/gammadot)");
  return step(std::min(h, t_end - st_.t));
}

// One attempted step of size h; returns the next step size to try.
double RosenbrockW::step(double h) {
  using FarFieldUpdate = hydro::StokesianSystem::FarFieldUpdate;
  if (!hydro_current_) {
    st_.hs.set_positions(st_.x, tab_.smooth_far_field ? FarFieldUpdate::Turn : FarFieldUpdate::KeepOrTurn);
    R_ = st_.hs.R_FU();
    rfe_ = st_.hs.R_FE_E(1.0);
    st_.ff.evaluate(st_.x, st_.contacts, f_, &jac_);
    normal_stiffness_only(jac_);
    b0_ = R_ * undisturbed_velocity(st_.x) + f_ + rfe_;  // R f(y_n)
    hydro_current_ = true;
  }
  // Stage matrix A = R - gamma h sym(J_c): the W-method's Jacobian approximation is
  // R^-1 sym(J_c). Left out, measured to change neither accuracy nor step counts
  // (docs/dem.md): the shear advection G = dV_inf/dX (nilpotent, rate gammadot: not
  // stiff) and the antisymmetric part of the population-B spring blocks (E13-E14 are a
  // gradient up to O(|xi|/2a)). A is then symmetric, and positive definite unless an
  // attractive vdW pair is stiffer than its resistance over gamma h: Cholesky, with LU
  // as the fallback. A W-method keeps its order for any such approximation.
  // Built in the buffer A_ (allocated once per N): R_ + (-gamma h) J_c, then sym() as
  // 0.5 (A_ij + A_ji) in the lower triangle (and mirrored for LU), the same operations
  // in the same order as forming 0.5 (A + A^T) in a new matrix (bit-identical).
  const double gh = tab_.gamma * h;
  auto fill = [&](MatX& A, bool full) {
    A = R_;
    jac_.add_to(A, -gh);
    const Eigen::Index n = A.rows();
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = j + 1; i < n; ++i) {
        A(i, j) = 0.5 * (A(i, j) + A(j, i));
        if (full) A(j, i) = A(i, j);
      }
  };
  const StageSolver stage(A_, fill);
  const int ns = tab_.stages;
  std::vector<VecX> v(static_cast<size_t>(ns));
  v[0] = stage.solve(b0_);
  if (!v[0].allFinite()) st_.numerical("non-finite stage 1 of the implicit step");
  std::vector<Vec3> xs, ths(static_cast<size_t>(st_.n));
  for (int i = 1; i < ns; ++i) {
    // Stage point Y_i = y_n + h sum_j a_ij v_j (rods turned with it); guard the vdW
    // singularity there.
    VecX dy = tab_.a[i][0] * v[0];
    for (int j = 1; j < i; ++j) dy += tab_.a[i][j] * v[static_cast<size_t>(j)];
    xs = st_.x;
    for (int b = 0; b < st_.n; ++b) {
      xs[b] += h * dy.segment<3>(6 * b);
      ths[b] = h * dy.segment<3>(6 * b + 3);
    }
    const double frac = crossing_fraction(st_.ff, st_.contacts, st_.x, xs, 0.5 * st_.model.z0);
    if (frac < 1) return reject(h * std::max(0.02, 0.9 * frac), RejectCause::StageOverlap);
    // The stiff JKR normal mode and the chord of a turning bond: either the stage point
    // is put back on the bond lengths (projected stages, the exact force there) or the
    // contact force is linearized at the straight stage point (ROS2); see
    // linearize_contacts and docs/dem.md "Third-order W-method".
    if (tab_.project_stage_chords) remove_bond_chords(xs);
    contact::ContactSet cs = st_.contacts;
    if (st_.model.springs) st_.ff.advance_springs(st_.x, xs, ths, cs);
    VecX fs;
    st_.ff.evaluate(xs, cs, fs);
    if (!tab_.project_stage_chords) linearize_contacts(xs, fs);
    // f(Y_i) = V(Y_i): the hydrodynamics is re-evaluated at the stage point (the
    // lubrication of a rotating contact must turn with the pair; a resistance frozen at
    // y_n would resist the rotation in the old normal direction). With the exact
    // coupling of two aggregates the larger one's far field follows the start's choice
    // smoothly (Follow): on a compact population-A aggregate meeting a monomer 5x closer
    // to the yardstick than with the reuse rule at the stage (2.2e-3 against 1.05e-2 a;
    // docs/dem.md "The far field at the stage points").
    const bool follow = st_.s.stage_far_field_follow || st_.hs.groups_coupled();
    st_.hs.set_positions(xs, tab_.smooth_far_field ? FarFieldUpdate::TurnNoRebuild
                             : follow              ? FarFieldUpdate::Follow
                                                   : FarFieldUpdate::KeepOrTurn);
    VecX rhs = st_.hs.solve_free(fs, 1.0).U_Omega;
    for (int j = 0; j < i; ++j) rhs += tab_.c[i][j] * v[static_cast<size_t>(j)];
    v[static_cast<size_t>(i)] = stage.solve(R_ * rhs);
    if (!v[static_cast<size_t>(i)].allFinite())
      st_.numerical("non-finite stage " + std::to_string(i + 1) + " of the implicit step");
  }
  // The first two terms as one expression: for ROS2 this is the rounding of the
  // two-stage code it replaced (golden encounters bit-identical).
  VecX incr = tab_.m[0] * v[0] + tab_.m[1] * v[1];
  for (int i = 2; i < ns; ++i) incr += tab_.m[i] * v[static_cast<size_t>(i)];
  const VecX step = h * incr;
  // Embedded estimate y_high - y_low, filtered through the stage matrix (Shampine's
  // filter: err <- (I - gamma h J)^-1 err, i.e. A^-1 R err here) so that stiff
  // components in quasi-equilibrium (JKR normal mode, springs) do not dictate the step.
  VecX eincr = tab_.e[0] * v[0] + tab_.e[1] * v[1];
  for (int i = 2; i < ns; ++i) eincr += tab_.e[i] * v[static_cast<size_t>(i)];
  VecX err_raw = h * eincr;
  // ROS2's embedded solution y + h k1 is the linearly implicit Euler step: on a mode the
  // stage matrix holds with rate lambda (gamma h lambda of order 0.005-1: the bending of
  // spring-bonded arms) it lags the flow by gamma h^2 lambda v, a first-order error of the
  // stage that the second-order solution does not have (a W-method is second order for
  // any stage Jacobian). Taking y + h k1 - gamma h^2 A^-1 sym(J_s) k1 instead (J_s: the
  // spring blocks) removes that lag to O(h^3) on those modes and stays bounded on stiff
  // ones (docs/dem.md "The embedded solution on spring modes").
  if (tab_.embedded_order == 1 && st_.s.spring_lag_correction && !jac_.springs.empty())
    err_raw += (tab_.gamma * h * h) * stage.solve(jac_.apply_springs_symmetric(v[0]));
  const VecX err = stage.solve(R_ * err_raw);
  std::vector<Vec3> xn(st_.x), theta(static_cast<size_t>(st_.n));
  for (int b = 0; b < st_.n; ++b) {
    xn[b] += step.segment<3>(6 * b);
    theta[b] = step.segment<3>(6 * b + 3);
  }
  remove_bond_chords(xn);
  // Event location: no pair may pass a switch gap by more than event_tol.
  double frac = crossing_fraction(st_.ff, st_.contacts, st_.x, xn, st_.event_tol);
  if (frac < 1) return reject(h * std::max(0.02, 0.98 * frac), RejectCause::ContactEvent);
  // Approach resolution: a pair not in contact closes at most approach_fraction of
  // its gap per step (plus event_tol), so vdW capture near contact is resolved.
  frac = approach_fraction(st_.contacts, st_.x, xn, st_.s.approach_fraction, st_.event_tol);
  if (frac < 1) return reject(h * std::max(0.05, 0.95 * frac), RejectCause::Gap);
  int which = 0;
  const double e = error_norm(err, err_raw, &which);
  if (!(e <= 1.0))
    return reject(h * std::max(0.2, 0.9 / error_root(std::max(e, 1e-300))), static_cast<RejectCause>(which));
  ++st_.rep.limited_by[static_cast<size_t>(which)];
  st_.accept(xn, theta, h);
  hydro_current_ = false;
  // No growth right after a rejection (Hairer, Norsett & Wanner I, II.4). A PI
  // controller (Gustafsson) was measured: fewer rejections but as many attempts.
  const double grow_max = after_reject_ ? 1.0 : 4.0;
  after_reject_ = false;
  const double grow = e > 0 ? 0.9 / error_root(e) : 4.0;
  return std::min(st_.s.dt_max, h * std::min(grow_max, std::max(0.2, grow)));
}

double RosenbrockW::error_root(double e) const {
  return tab_.embedded_order == 1 ? std::sqrt(e) : std::pow(e, 1.0 / (tab_.embedded_order + 1));
}

// The JKR normal force of pairs in contact is the stiff part of the problem
// (relaxation ~1e-7 s). At the stage point its magnitude is replaced by its
// linearization about y_n in the normal displacement, F(h_n) + dF/dh n_n.(dx_b - dx_a),
// and it acts along the stage point's own normal n*: the straight stage move lengthens
// a rotating bond by its chord, O((Omega h)^2 r), and the nonlinear force would turn
// that geometric error into a large force pulse on the stiff mode (and, through the
// hydrodynamic coupling, on the slow ones). The direction must turn with the pair: a
// loaded contact whose force kept the direction n_n would push its particles sideways
// by F (n* - n_n) = O(F Omega h), a first-order error in f at the stage point
// (measured: 2.3-2.9x more steps for 8-30x larger errors, docs/dem.md). The next step evaluates
// the full nonlinear force again, so the bond length is restored.
void RosenbrockW::linearize_contacts(const std::vector<Vec3>& xs, VecX& fs) const {
  for (const auto& c : st_.contacts.pairs()) {
    const Vec3 ds = xs[c.b] - xs[c.a];
    const double rs = ds.norm();
    const Vec3 ns = ds / rs;
    const double fnl = st_.ff.central_force(rs - 2.0, true).force;
    const Vec3 d0 = st_.x[c.b] - st_.x[c.a];
    const double r0 = d0.norm();
    const Vec3 n0 = d0 / r0;
    const auto f0 = st_.ff.central_force(r0 - 2.0, true);
    const Vec3 dd = (xs[c.b] - st_.x[c.b]) - (xs[c.a] - st_.x[c.a]);
    // On b; positive force = repulsion along n_ab. Normal stiffness as in normal_stiffness_only.
    const Vec3 flin = (f0.force + contact_stiffness(r0 - 2.0, f0) * n0.dot(dd)) * ns;
    const Vec3 corr = flin - fnl * ns;
    fs.segment<3>(6 * c.b) += corr;
    fs.segment<3>(6 * c.a) -= corr;
  }
}

// The W-method may use any approximation of the Jacobian. For pairs in JKR contact
// only the normal stiffness dF/dh n n^T is kept: the geometric term (F/r)(I - n n^T)
// rotates the force with the pair, but F there is the residual load of the stiff
// normal mode, which changes from step to step (chord error); kept in the stage
// matrix it damps the slow rotation of bonded pairs spuriously and ruins the error
// estimate (measured: 300x more steps for a tumbling doublet next to a monomer).
void RosenbrockW::normal_stiffness_only(contact::Jacobian& J) const {
  for (auto& blk : J.central) {
    if (!st_.contacts.contains(blk.a, blk.b)) continue;
    const Vec3 d = st_.x[blk.b] - st_.x[blk.a];
    const double r = d.norm();
    const Vec3 n = d / r;
    blk.k = contact_stiffness(r - 2.0, st_.ff.central_force(r - 2.0, true)) * n * n.transpose();
  }
}

// The normal stiffness a contact enters the stage with. Steps are far longer than the
// relaxation of the JKR normal mode (~1e-7 s), so the stage lands on the zero of the
// linearized force: a Newton step. From the tensile side of the zero-load equilibrium
// h_eq (a contact just formed at h = 0) the tangent is softer than the curve between h
// and h_eq, and that Newton step overshoots (0 -> -0.55 nm against h_eq = -0.317 nm,
// then back in three steps). There the secant to h_eq, F(h) / (h - h_eq), is used
// instead: it lands on h_eq at zero load, and tends to the tangent as h -> h_eq. Any
// stiffness keeps the W-method's order; the tangent is kept everywhere else (the
// compressed side, where Newton converges monotonically, and the pull-off branch,
// where the tangent is what lets a loaded contact break).
double RosenbrockW::contact_stiffness(double h, const contact::ForceAndSlope& f) const {
  if (h <= h_eq_ || f.slope >= 0) return f.slope;
  const double secant = f.force / (h - h_eq_);
  return secant < f.slope ? secant : f.slope;
}

RosenbrockW::RosenbrockW(FlexibleState& st, const RosenbrockTableau& tab) : FlexibleIntegrator(st), tab_(tab) {
  // Zero-load equilibrium gap of a contact (F_JKR(h_eq) = 0, E10-E11), by bisection
  // between a compressed state (repulsive) and h = 0 (adhesive).
  double lo = -0.05, hi = 0.0;  // units of a; h_eq ~ -6e-4 a for the reference particles
  if (!(st_.ff.central_force(lo, true).force > 0 && st_.ff.central_force(hi, true).force < 0)) {
    h_eq_ = -std::numeric_limits<double>::infinity();  // no bracket: tangent stiffness everywhere
    return;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (st_.ff.central_force(mid, true).force > 0 ? lo : hi) = mid;
  }
  h_eq_ = 0.5 * (lo + hi);
}

// A straight (Cartesian) step of a bonded pair that turns by an angle alpha
// lengthens it by its chord, r alpha^2 / 2, which the linearized stiff normal mode
// does not see; against the JKR stiffness (~1e9 force/a) that is a load of hundreds
// of force units after every step, relaxed by the next one, and it drives the error
// estimate. The chord is removed along the new normal (half on each particle): the
// normal gap then follows the linearized normal motion, n_old . (dx_b - dx_a), which
// is what the implicit stage solved for. O(h^2), geometric, no physics changed.
void RosenbrockW::remove_bond_chords(std::vector<Vec3>& xn) const {
  for (const auto& c : st_.contacts.pairs()) {
    const Vec3 r0 = st_.x[c.b] - st_.x[c.a];
    const Vec3 n0 = r0.normalized();
    const Vec3 r1 = xn[c.b] - xn[c.a];
    const double lin = r0.norm() + n0.dot(r1 - r0);  // linearized new length
    const double chord = r1.norm() - lin;
    const Vec3 n1 = r1 / r1.norm();
    xn[c.b] -= 0.5 * chord * n1;
    xn[c.a] += 0.5 * chord * n1;
  }
}

double RosenbrockW::reject(double h_new, RejectCause why) {
  after_reject_ = true;
  ++st_.rep.rejected;
  ++st_.rep.rejected_by[static_cast<size_t>(why)];
  return h_new;
}

// Scaled local error: particle displacements against tol (a), rotations against tol
// (rad, population B only: rotation matters through the rods), and the normal gap of
// close pairs not in contact against gap_rtol * gap + event_tol.
double RosenbrockW::error_norm(const VecX& err, const VecX& err_raw, int* which) const {
  double e = 0;
  *which = 0;
  auto take = [&](double v, int w) {
    if (v > e) {
      e = v;
      *which = w;
    }
  };
  double tol = st_.s.tol;
  if (st_.in_yield_relaxation()) tol *= st_.s.yield_tol_factor;
  if (st_.in_run_in()) tol *= st_.s.run_in_tol_factor;
  for (int b = 0; b < st_.n; ++b) {
    take(err.segment<3>(6 * b).norm() / tol, 0);
    if (st_.model.springs) take(err.segment<3>(6 * b + 3).norm() / tol, 1);
  }
  for (int a = 0; a < st_.n; ++a)
    for (int b = a + 1; b < st_.n; ++b) {
      const Vec3 d = st_.x[b] - st_.x[a];
      const double r = d.norm(), gap = r - 2.0;
      if (gap > 0.5 || st_.contacts.contains(a, b)) continue;
      const double dn = (err_raw.segment<3>(6 * b) - err_raw.segment<3>(6 * a)).dot(d / r);
      take(std::abs(dn) / (st_.s.gap_rtol * std::max(gap, 0.0) + st_.event_tol), 2);
    }
  return e;
}

}  // namespace shearagg::dem
