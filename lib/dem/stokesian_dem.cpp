#include "dem/stokesian_dem.hpp"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "contact/force_field.hpp"
#include "contact/params.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/rigid_clusters.hpp"
#include "dem/trajectory.hpp"
#include "hydro/stokesian_system.hpp"

namespace shearagg::dem {

namespace {

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;

constexpr double kGammaRos2 = 1.0 + 0.70710678118654752440;  // ROS2: gamma = 1 + 1/sqrt(2)

}  // namespace

hydro::HydroParams dem_hydro_params(const RunConfig& cfg) {
  hydro::HydroParams p;
  const double a = cfg.system.radius;
  p.lubrication_cutoff = cfg.hydro.lubrication_cutoff / a;
  p.lubrication_range = cfg.hydro.lubrication_range / a;
  // Full correction up to 2/3 of the range (at most 2a, the module's default), C2 taper beyond.
  p.lubrication_full_gap = std::min(2.0, 2.0 * p.lubrication_range / 3.0);
  p.refresh_fraction = cfg.hydro.far_field_refresh;
  p.stresslets = false;  // the DEM needs velocities only
  return p;
}

namespace {

// Undisturbed flow u = gammadot y e_z, omega = gammadot/2 e_x (MODEL.md section 1), gammadot = 1.
VecX undisturbed(const std::vector<Vec3>& x) {
  VecX v = VecX::Zero(6 * static_cast<Eigen::Index>(x.size()));
  for (size_t b = 0; b < x.size(); ++b) {
    v[6 * b + 2] = x[b].y();
    v[6 * b + 3] = 0.5;
  }
  return v;
}

bool finite(const VecX& v) { return v.allFinite(); }

// Factorization of the symmetric stage matrix: Cholesky when positive definite (half
// the cost of LU), partial-pivoting LU otherwise.
class StageSolver {
 public:
  explicit StageSolver(const MatX& A) : llt_(A) {
    if (llt_.info() != Eigen::Success) {
      lu_.compute(A);
      use_lu_ = true;
    }
  }
  VecX solve(const VecX& b) const { return use_lu_ ? VecX(lu_.solve(b)) : VecX(llt_.solve(b)); }

 private:
  Eigen::LLT<MatX> llt_;
  Eigen::PartialPivLU<MatX> lu_;
  bool use_lu_ = false;
};

class Engine {
 public:
  Engine(EncounterSystem& sys, const RunConfig& cfg, const DemSettings& s, TrajectoryWriter* traj, double t0 = 0)
      : sys_(sys),
        cfg_(cfg),
        s_(s),
        model_(contact::make_model(contact::params_from_config(cfg), cfg.units())),
        ff_(model_),
        hs_(dem_hydro_params(cfg)),
        n_(sys.size()) {
    x_ = sys.x;
    if (cfg.hydro.far_field_coupling == "exact") hs_.set_groups(sys.origin);
    contact::add_bonds(contacts_, sys.bonds, 0, model_);
    event_tol_ = s_.event_tol > 0 ? s_.event_tol : 0.1 * model_.z0;
    traj_ = traj;
    t_ = t0;
  }

  DemReport run(double duration) {
    const auto wall0 = Clock::now();
    auto last_progress = wall0;
    double h = s_.integrator == "implicit" ? 1e-3 : s_.dt_base;
    write_frame();
    try {
      loop(duration, last_progress, h);
    } catch (const Error& e) {
      // Failures detected inside lib/hydro or lib/contact get the same diagnostic dump.
      if (e.kind() == ErrorKind::Numerical && !failed_) numerical(e.what());
      throw;
    }
    finish(wall0);
    return rep_;
  }

 private:
  void loop(double duration, Clock::time_point last_progress, double h) {
    while (t_ < duration * (1 - 1e-14)) {
      const std::int64_t steps_before = rep_.steps;  // a frame only after an accepted step
      if (rep_.steps + rep_.rejected >= s_.max_steps)
        numerical("more than dem.max_steps = " + std::to_string(s_.max_steps) + " steps");
      if (s_.integrator == "explicit-paper") {
        explicit_step(duration);
      } else {
        // The collapse check applies to the controller's step, not to the clip at the end.
        if (h < s_.dt_min) numerical("time step collapsed to " + std::to_string(h) + " (1/gammadot)");
        h = implicit_step(std::min(h, duration - t_));
      }
      if (!s_.quiet && std::chrono::duration<double>(Clock::now() - last_progress).count() > s_.progress_seconds) {
        last_progress = Clock::now();
        std::fprintf(stderr, "dem-encounter: t %.4g/%.4g (%.1f%%), steps %lld (rejected %lld), contacts %zu\n", t_,
                     duration, 100 * t_ / duration, static_cast<long long>(rep_.steps),
                     static_cast<long long>(rep_.rejected), contacts_.size());
      }
      if (traj_ && rep_.steps != steps_before && rep_.steps % std::max(1, s_.trajectory_stride) == 0) write_frame();
    }
  }

  void finish(Clock::time_point wall0) {
    write_frame();
    // Hand the final state back: positions and the contact graph with spring states.
    sys_.x = x_;
    sys_.bonds.clear();
    for (const auto& c : contacts_.pairs()) sys_.bonds.push_back(contact::bond_from_contact(c, c.a, c.b));
    rep_.simulated_time = t_;
    rep_.far_field_builds = hs_.reuse_stats().far_field_builds;
    rep_.far_field_rotations = hs_.reuse_stats().far_field_rotations;
    rep_.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  }

  // ---------------------------------------------------------------- explicit (E19)
  void explicit_step(double duration) {
    hs_.set_positions(x_);
    ff_.evaluate(x_, contacts_, f_);
    const VecX V = hs_.solve_free(f_, 1.0).U_Omega;
    if (!finite(V)) numerical("non-finite velocity");
    // E19: dt_opt = min over pairs of c z0 / |u_a - u_b|, c = 0.02 (h < 10 z0),
    // 0.5 (h < 100 z0), 5 otherwise; dt = min(dt_b, dt_opt).
    double dt = s_.dt_base;
    const double z0 = model_.z0;
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        const double gap = (x_[b] - x_[a]).norm() - 2.0;
        const double c = gap < 10 * z0 ? 0.02 : (gap < 100 * z0 ? 0.5 : 5.0);
        const double du = (V.segment<3>(6 * b) - V.segment<3>(6 * a)).norm();
        if (du > 0) dt = std::min(dt, c * z0 / du);
      }
    if (dt < s_.dt_min) numerical("time step collapsed to " + std::to_string(dt) + " (1/gammadot)");
    dt = std::min(dt, duration - t_);
    std::vector<Vec3> xn(x_), theta(static_cast<size_t>(n_));
    for (int b = 0; b < n_; ++b) {
      xn[b] += dt * V.segment<3>(6 * b);
      theta[b] = dt * V.segment<3>(6 * b + 3);
    }
    accept(xn, theta, dt);
  }

  // ---------------------------------------------------------------- implicit (ROS2)
  // One attempted step of size h; returns the next step size to try.
  double implicit_step(double h) {
    if (!hydro_current_) {
      hs_.set_positions(x_);
      R_ = hs_.R_FU();
      rfe_ = hs_.R_FE_E(1.0);
      ff_.evaluate(x_, contacts_, f_, &jac_);
      normal_stiffness_only(jac_);
      b0_ = R_ * undisturbed(x_) + f_ + rfe_;
      hydro_current_ = true;
    }
    // Stage matrix A = R - gamma h sym(J_c): the W-method's Jacobian approximation is
    // R^-1 sym(J_c). Left out, measured to change neither accuracy nor step counts
    // (docs/dem.md): the shear advection G = dV_inf/dX (nilpotent, rate gammadot: not
    // stiff) and the antisymmetric part of the population-B spring blocks (E13-E14 are a
    // gradient up to O(|xi|/2a)). A is then symmetric, and positive definite unless an
    // attractive vdW pair is stiffer than its resistance over gamma h: Cholesky, with LU
    // as the fallback.
    MatX A = R_;
    const double gh = kGammaRos2 * h;
    jac_.add_to(A, -gh);
    A = (0.5 * (A + A.transpose())).eval();
    const StageSolver stage(A);
    const VecX k1 = stage.solve(b0_);
    if (!finite(k1)) numerical("non-finite stage 1 of the implicit step");
    // Stage point y_n + h k1 (rods turned with it); guard the vdW singularity there.
    std::vector<Vec3> xs(x_), ths(static_cast<size_t>(n_));
    for (int b = 0; b < n_; ++b) {
      xs[b] += h * k1.segment<3>(6 * b);
      ths[b] = h * k1.segment<3>(6 * b + 3);
    }
    double frac = crossing_fraction(x_, xs, 0.5 * model_.z0);
    if (frac < 1) return reject(h * std::max(0.02, 0.9 * frac), RejectCause::StageOverlap);
    contact::ContactSet cs = contacts_;
    if (model_.springs) ff_.advance_springs(x_, xs, ths, cs);
    VecX fs;
    ff_.evaluate(xs, cs, fs);
    linearize_contacts(xs, fs);
    // Stage 2 needs f(y_n + h k1) = V(y*): the hydrodynamics is re-evaluated at the
    // stage point (the lubrication of a rotating contact must turn with the pair; a
    // resistance frozen at y_n would resist the rotation in the old normal direction).
    hs_.set_positions(xs);
    const VecX fstar = hs_.solve_free(fs, 1.0).U_Omega;
    const VecX b1 = R_ * (fstar - 2.0 * k1);
    const VecX k2 = stage.solve(b1);
    if (!finite(k2)) numerical("non-finite stage 2 of the implicit step");
    const VecX step = h * (1.5 * k1 + 0.5 * k2);
    // Embedded first-order estimate y_high - (y_n + h k1), filtered through the stage
    // matrix (Shampine's filter: err <- (I - gamma h J)^-1 err, i.e. A^-1 R err here) so
    // that stiff components in quasi-equilibrium (JKR normal mode, springs) do not
    // dictate the step.
    const VecX err_raw = 0.5 * h * (k1 + k2);
    const VecX err = stage.solve(R_ * err_raw);
    std::vector<Vec3> xn(x_), theta(static_cast<size_t>(n_));
    for (int b = 0; b < n_; ++b) {
      xn[b] += step.segment<3>(6 * b);
      theta[b] = step.segment<3>(6 * b + 3);
    }
    remove_bond_chords(xn);
    // Event location: no pair may pass a switch gap by more than event_tol.
    frac = crossing_fraction(x_, xn, event_tol_);
    if (frac < 1) return reject(h * std::max(0.02, 0.98 * frac), RejectCause::ContactEvent);
    // Approach resolution: a pair not in contact closes at most approach_fraction of
    // its gap per step (plus event_tol), so vdW capture near contact is resolved.
    frac = approach_fraction(x_, xn);
    if (frac < 1) return reject(h * std::max(0.05, 0.95 * frac), RejectCause::Gap);
    int which = 0;
    const double e = error_norm(err, err_raw, &which);
    if (!(e <= 1.0))
      return reject(h * std::max(0.2, 0.9 / std::sqrt(std::max(e, 1e-300))), static_cast<RejectCause>(which));
    ++rep_.limited_by[static_cast<size_t>(which)];
    accept(xn, theta, h);
    // No growth right after a rejection (Hairer, Norsett & Wanner I, II.4). A PI
    // controller (Gustafsson) was measured: fewer rejections but as many attempts.
    const double grow_max = after_reject_ ? 1.0 : 4.0;
    after_reject_ = false;
    const double grow = e > 0 ? 0.9 / std::sqrt(e) : 4.0;
    return std::min(s_.dt_max, h * std::min(grow_max, std::max(0.2, grow)));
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
  void linearize_contacts(const std::vector<Vec3>& xs, VecX& fs) const {
    for (const auto& c : contacts_.pairs()) {
      const Vec3 ds = xs[c.b] - xs[c.a];
      const double rs = ds.norm();
      const Vec3 ns = ds / rs;
      const double fnl = ff_.central_force(rs - 2.0, true).force;
      const Vec3 d0 = x_[c.b] - x_[c.a];
      const double r0 = d0.norm();
      const Vec3 n0 = d0 / r0;
      const auto f0 = ff_.central_force(r0 - 2.0, true);
      const Vec3 dd = (xs[c.b] - x_[c.b]) - (xs[c.a] - x_[c.a]);
      // On b; positive force = repulsion along n_ab. Normal stiffness as in normal_stiffness_only.
      const Vec3 flin = (f0.force + f0.slope * n0.dot(dd)) * ns;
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
  void normal_stiffness_only(contact::Jacobian& J) const {
    for (auto& blk : J.central) {
      if (!contacts_.contains(blk.a, blk.b)) continue;
      const Vec3 d = x_[blk.b] - x_[blk.a];
      const double r = d.norm();
      const Vec3 n = d / r;
      blk.k = ff_.central_force(r - 2.0, true).slope * n * n.transpose();
    }
  }

  // A straight (Cartesian) step of a bonded pair that turns by an angle alpha
  // lengthens it by its chord, r alpha^2 / 2, which the linearized stiff normal mode
  // does not see; against the JKR stiffness (~1e9 force/a) that is a load of hundreds
  // of force units after every step, relaxed by the next one, and it drives the error
  // estimate. The chord is removed along the new normal (half on each particle): the
  // normal gap then follows the linearized normal motion, n_old . (dx_b - dx_a), which
  // is what the implicit stage solved for. O(h^2), geometric, no physics changed.
  void remove_bond_chords(std::vector<Vec3>& xn) const {
    for (const auto& c : contacts_.pairs()) {
      const Vec3 r0 = x_[c.b] - x_[c.a];
      const Vec3 n0 = r0.normalized();
      const Vec3 r1 = xn[c.b] - xn[c.a];
      const double lin = r0.norm() + n0.dot(r1 - r0);  // linearized new length
      const double chord = r1.norm() - lin;
      const Vec3 n1 = r1 / r1.norm();
      xn[c.b] -= 0.5 * chord * n1;
      xn[c.a] += 0.5 * chord * n1;
    }
  }

  double reject(double h_new, RejectCause why) {
    after_reject_ = true;
    ++rep_.rejected;
    ++rep_.rejected_by[static_cast<size_t>(why)];
    return h_new;
  }

  // Scaled local error: particle displacements against tol (a), rotations against tol
  // (rad, population B only: rotation matters through the rods), and the normal gap of
  // close pairs not in contact against gap_rtol * gap + event_tol.
  double approach_fraction(const std::vector<Vec3>& x0, const std::vector<Vec3>& x1) const {
    double frac = 1.0;
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        const Vec3 r0 = x0[b] - x0[a];
        const double r = r0.norm(), gap = r - 2.0;
        if (gap > 1.0 || contacts_.contains(a, b)) continue;
        const double closing = -((x1[b] - x1[a]) - r0).dot(r0 / r);  // > 0: approaching
        const double allowed = s_.approach_fraction * std::max(gap, 0.0) + event_tol_;
        if (closing > allowed) frac = std::min(frac, allowed / closing);
      }
    return frac;
  }

  double error_norm(const VecX& err, const VecX& err_raw, int* which) const {
    double e = 0;
    *which = 0;
    auto take = [&](double v, int w) {
      if (v > e) {
        e = v;
        *which = w;
      }
    };
    for (int b = 0; b < n_; ++b) {
      take(err.segment<3>(6 * b).norm() / s_.tol, 0);
      if (model_.springs) take(err.segment<3>(6 * b + 3).norm() / s_.tol, 1);
    }
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        const Vec3 d = x_[b] - x_[a];
        const double r = d.norm(), gap = r - 2.0;
        if (gap > 0.5 || contacts_.contains(a, b)) continue;
        const double dn = (err_raw.segment<3>(6 * b) - err_raw.segment<3>(6 * a)).dot(d / r);
        take(std::abs(dn) / (s_.gap_rtol * std::max(gap, 0.0) + event_tol_), 2);
      }
    return e;
  }

  // Largest fraction s in (0, 1] of the straight move x0 -> x1 that keeps every pair
  // not in contact at gap >= -allow and every pair in contact at gap <= h_po + allow;
  // 1 if the whole move is admissible. The closest approach along the segment is
  // checked, so a pair cannot tunnel through contact within one step.
  double crossing_fraction(const std::vector<Vec3>& x0, const std::vector<Vec3>& x1, double allow) const {
    double frac = 1.0;
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        const Vec3 r0 = x0[b] - x0[a];
        const Vec3 dr = (x1[b] - x1[a]) - r0;
        if (contacts_.contains(a, b)) {
          const double g0 = r0.norm() - 2.0, g1 = (r0 + dr).norm() - 2.0;
          const double lim = model_.h_po + allow;
          if (g1 > lim && g1 > g0) frac = std::min(frac, std::max(0.0, (model_.h_po + 0.5 * allow - g0) / (g1 - g0)));
          continue;
        }
        const double dd = dr.squaredNorm();
        if (dd == 0) continue;
        const double s_min = std::clamp(-r0.dot(dr) / dd, 0.0, 1.0);
        const double closest = (r0 + s_min * dr).norm() - 2.0;
        if (closest >= -allow) continue;
        // First s with |r0 + s dr| = 2 - allow/2 (aim inside the admissible window).
        const double D = 2.0 - 0.5 * allow;
        const double bq = r0.dot(dr), cq = r0.squaredNorm() - D * D;
        const double disc = bq * bq - dd * cq;
        const double s = disc > 0 ? (-bq - std::sqrt(disc)) / dd : s_min;
        frac = std::min(frac, std::max(0.0, s));
      }
    return frac;
  }

  void accept(const std::vector<Vec3>& xn, const std::vector<Vec3>& theta, double dt) {
    for (const auto& p : xn)
      if (!p.allFinite()) numerical("non-finite position");
    const std::vector<Vec3> xo = x_;
    x_ = xn;
    const contact::StepReport r = ff_.advance(xo, x_, theta, contacts_);
    rep_.contacts_formed += static_cast<int>(r.formed.size());
    rep_.contacts_broken += static_cast<int>(r.broken.size());
    rep_.yields += r.yielded_tangential + r.yielded_torsion;
    t_ += dt;
    ++rep_.steps;
    hydro_current_ = false;
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        const double gap = (x_[b] - x_[a]).norm() - 2.0;
        rep_.min_gap_seen = std::min(rep_.min_gap_seen, gap);
        if (gap < s_.min_gap)
          numerical("runaway overlap: particles " + std::to_string(a) + " and " + std::to_string(b) + " at gap " +
                    std::to_string(gap) + " a (bound " + std::to_string(s_.min_gap) + " a)");
      }
  }

  void write_frame() {
    if (traj_) traj_->frame(t_, rep_.steps, x_, contacts_);
  }

  [[noreturn]] void numerical(const std::string& what) {
    failed_ = true;
    if (traj_) traj_->discard();
    std::string where;
    if (!s_.failure_dump_path.empty()) {
      const Units u = cfg_.units();
      nlohmann::json d;
      d["message"] = what;
      d["time"] = t_ * u.time;
      d["steps"] = rep_.steps;
      d["rejected"] = rep_.rejected;
      d["positions"] = nlohmann::json::array();
      for (const auto& p : x_) d["positions"].push_back({p.x() * u.length, p.y() * u.length, p.z() * u.length});
      d["contacts"] = nlohmann::json::array();
      for (const auto& c : contacts_.pairs()) d["contacts"].push_back({c.a, c.b});
      d["units"] = {{"time", "s"}, {"positions", "m"}};
      try {
        write_text_atomically(s_.failure_dump_path, d.dump(1) + "\n");
        where = " (last state written to " + s_.failure_dump_path + ")";
      } catch (const Error&) {
      }
    }
    fail(ErrorKind::Numerical, "numerical failure at t = " + std::to_string(t_) + "/gammadot, step " +
                                   std::to_string(rep_.steps) + ": " + what + where);
  }

  EncounterSystem& sys_;
  const RunConfig& cfg_;
  DemSettings s_;
  contact::ContactModel model_;
  contact::ForceField ff_;
  hydro::StokesianSystem hs_;
  int n_;
  std::vector<Vec3> x_;
  contact::ContactSet contacts_;
  double t_ = 0;
  double event_tol_ = 0;
  bool failed_ = false;
  DemReport rep_;
  // Per-step cache (valid until a step is accepted).
  bool hydro_current_ = false;
  bool after_reject_ = false;
  MatX R_;
  VecX rfe_, b0_, f_;
  contact::Jacobian jac_;
  TrajectoryWriter* traj_ = nullptr;
};

}  // namespace

DemSettings DemSettings::from_config(const RunConfig& cfg) {
  DemSettings s;
  s.integrator = cfg.dem.integrator;
  s.dt_base = cfg.dem.dt_base * cfg.system.shear_rate;  // s -> 1/gammadot
  s.tol = cfg.dem.rel_tol;
  s.max_steps = cfg.dem.max_steps;
  return s;
}

nlohmann::json DemReport::to_json() const {
  nlohmann::json j = {{"steps", steps},
          {"rejected_steps", rejected},
          {"contacts_formed", contacts_formed},
          {"contacts_broken", contacts_broken},
          {"spring_yields", yields},
          {"min_gap_over_radius", min_gap_seen},
          {"far_field_builds", far_field_builds},
          {"far_field_rotations", far_field_rotations},
          {"accepted_limited_by", {{"translation", limited_by[0]}, {"rotation", limited_by[1]}, {"gap", limited_by[2]}}},
          {"rejected_by",
           {{"translation", rejected_by[0]}, {"rotation", rejected_by[1]}, {"gap", rejected_by[2]},
            {"stage_overlap", rejected_by[3]}, {"contact_event", rejected_by[4]}}},
          {"wall_seconds", wall_seconds}};
  if (rigid_used)
    j["rigid_clusters"] = {{"max_load_over_yield", rigid_max_load_ratio},
                           {"body_far_field_inversions", rigid_body_builds},
                           {"handovers_to_flexible", rigid_handovers},
                           {"reshapes", rigid_reshapes},
                           {"flexible_time", rigid_flexible_time},
                           {"last_handover_reason", rigid_handover_reason}};
  return j;
}

double encounter_duration(const Event& ev, double n_rot) {
  const double y0 = std::max(std::abs(ev.offset.y()), 1e-12);
  return std::max(0.0, std::abs(ev.offset.z()) - (ev.radius_i + ev.radius_j)) / y0 + 4.0 * M_PI * n_rot;
}

DemReport simulate(EncounterSystem& sys, double duration, const RunConfig& cfg, const DemSettings& s) {
  if (s.integrator != "implicit" && s.integrator != "explicit-paper" && s.integrator != "rigid")
    fail(ErrorKind::Usage, "unknown integrator '" + s.integrator + "' (implicit, explicit-paper, rigid)");
  const auto wall0 = Clock::now();
  std::unique_ptr<TrajectoryWriter> traj;
  if (!s.trajectory_path.empty())
    traj = std::make_unique<TrajectoryWriter>(s.trajectory_path, cfg.units(), sys.origin,
                                              std::array<std::int64_t, 2>{sys.id_i, sys.id_j});
  DemReport rep;
  if (s.integrator == "rigid") {
    // Rigid clusters while the yield monitor allows; a flexible window (the implicit
    // integrator) where it does not, then rigid again. A window that is followed by
    // less than kMinRigid of rigid motion doubles for the next time, so that a cluster
    // that stays near yield is not re-made rigid (one far-field inversion each) over
    // and over.
    constexpr double kFirstWindow = 0.5, kMinRigid = 1.0;  // 1/gammadot
    double t = 0, window = kFirstWindow;
    bool first = true;
    while (t < duration * (1 - 1e-14)) {
      const RigidRun rr = simulate_rigid(sys, t, duration, cfg, s, traj.get());
      if (!s.quiet && rr.stopped_at >= 0)
        std::fprintf(stderr, "dem-encounter: rigid clusters handed over to the flexible integrator at t = %g: %s\n",
                     rr.stopped_at, rr.reason.c_str());
      if (first) {
        rep = rr.report;
      } else {
        rep.append(rr.report);
      }
      first = false;
      if (rr.stopped_at < 0) break;
      if (rr.stopped_at - t < kMinRigid && t > 0) window = std::min(2 * window, duration);
      DemSettings si = s;
      si.integrator = "implicit";
      const double t_end = std::min(duration, rr.stopped_at + window);
      Engine e(sys, cfg, si, traj.get(), rr.stopped_at);
      rep.append(e.run(t_end));
      rep.rigid_flexible_time += t_end - rr.stopped_at;
      t = t_end;
    }
  } else {
    Engine e(sys, cfg, s, traj.get());
    rep = e.run(duration);
  }
  if (traj) traj->close();
  rep.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  return rep;
}

void DemReport::append(const DemReport& later) {
  simulated_time = later.simulated_time;
  steps += later.steps;
  rejected += later.rejected;
  contacts_formed += later.contacts_formed;
  contacts_broken += later.contacts_broken;
  yields += later.yields;
  min_gap_seen = std::min(min_gap_seen, later.min_gap_seen);
  far_field_builds += later.far_field_builds;
  far_field_rotations += later.far_field_rotations;
  for (size_t i = 0; i < limited_by.size(); ++i) limited_by[i] += later.limited_by[i];
  for (size_t i = 0; i < rejected_by.size(); ++i) rejected_by[i] += later.rejected_by[i];
  if (later.rigid_used) {
    rigid_used = true;
    rigid_max_load_ratio = std::max(rigid_max_load_ratio, later.rigid_max_load_ratio);
    rigid_body_builds += later.rigid_body_builds;
    rigid_handovers += later.rigid_handovers;
    rigid_reshapes += later.rigid_reshapes;
    if (!later.rigid_handover_reason.empty()) rigid_handover_reason = later.rigid_handover_reason;
  }
}

EncounterResult resolve_stokesian(EncounterSystem sys, const Event& ev, const RunConfig& cfg, const DemSettings& s,
                                  double duration_override) {
  const double duration = duration_override >= 0 ? duration_override : encounter_duration(ev, cfg.dem.n_rot);
  const DemReport rep = simulate(sys, duration, cfg, s);
  EncounterResult r;
  r.event_index = ev.event_index;
  r.input_i = ev.id_i;
  r.input_j = ev.id_j;
  r.aggregates = split_components(sys, &r.outcome);
  r.simulated_time = rep.simulated_time;
  r.n_steps = rep.steps;
  r.model = "stokesian";
  r.integrator = s.integrator;
  r.population = cfg.population;
  r.snapshot_digest = ev.snapshot_digest;
  r.diagnostics = rep.to_json();
  r.diagnostics["duration"] = duration * ev.units.time;
  r.diagnostics["duration_unit"] = "s";
  r.units = ev.units;
  r.viscosity = cfg.system.viscosity;
  return r;
}

}  // namespace shearagg::dem

namespace shearagg::dem {

EncounterResult simulate_single(const Population& pop, std::int64_t id, double duration, const RunConfig& cfg,
                                const DemSettings& s) {
  const Aggregate* agg = nullptr;
  for (const auto& a : pop.aggregates)
    if (a.id == id) agg = &a;
  if (!agg) fail(ErrorKind::Input, "aggregate id " + std::to_string(id) + " is not in the snapshot");
  EncounterSystem sys;
  sys.id_i = id;
  sys.n_i = agg->size();
  Vec3 c = Vec3::Zero();
  for (const auto& x : agg->x) c += x;
  c /= agg->size();
  for (const auto& x : agg->x) {
    sys.x.push_back(x - c);
    sys.origin.push_back(0);
  }
  sys.bonds = agg->bonds;
  const DemReport rep = simulate(sys, duration, cfg, s);
  EncounterResult r;
  r.event_index = -1;
  r.input_i = id;
  r.input_j = -1;
  std::string oc;
  r.aggregates = split_components(sys, &oc);
  r.outcome = r.aggregates.size() == 1 ? "miss" : "split";
  r.simulated_time = rep.simulated_time;
  r.n_steps = rep.steps;
  r.model = "stokesian-single";
  r.integrator = s.integrator;
  r.population = cfg.population;
  r.diagnostics = rep.to_json();
  r.units = pop.units;
  r.viscosity = pop.viscosity;
  return r;
}

}  // namespace shearagg::dem
