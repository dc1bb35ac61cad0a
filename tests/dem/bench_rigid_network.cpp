// Development bench (issue 11; not an integrator of the DEM): a candidate reduced model for
// population A, measured against a stored yardstick case. The larger aggregate (the
// case's first, n_i particles) moves as a rigid network of particle centres, each of its
// spheres spinning freely (population A's JKR contacts carry no tangential or rolling
// load, docs/model.md section 4), the partner's particles freely; velocities from the
// overdamped balance E18 projected on those motions (principle of virtual work:
// Sigma^T R_FU Sigma q = Sigma^T (F + R_FE : E_inf - R_FU w), w the strain part of the
// undisturbed flow on the network), the far field rebuilt at every evaluation (or
// reused with the given fraction), classical RK4 with a fixed step. "locked" spins move
// every sphere of the network with the network's rotation (a rigid body, as the
// rigid-cluster integrator does for population B).
//
//   bench_rigid_network STORED.json H free|locked|free-body [far_field_refresh]
//
// free-body: free spins through hydro::RigidBodyHydro (the network's far field inverted
// once in its frame, the partner coupled exactly at every evaluation), the fast form.
//
// Prints the steps, evaluations and the largest distance of a final position from the
// stored one (docs/dem.md "A rigid network with free spins"). No contact can form or
// break in this model: use it only on cases whose aggregates stay intact and apart.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "contact/force_field.hpp"
#include "dem/rigid_clusters.hpp"
#include "dem/stokesian_dem.hpp"
#include "hydro/rigid_bodies.hpp"
#include "hydro/stokesian_system.hpp"
#include "reference_cases.hpp"
using namespace shearagg;
using Vec3 = Eigen::Vector3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

struct State {
  Vec3 X;
  Eigen::Quaterniond q;
  std::vector<Vec3> free;
};

int run(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s STORED.json H free|locked [far_field_refresh]\n", argv[0]);
    return 2;
  }
  const auto ref = testing::read_stored(argv[1]);
  const double h = std::atof(argv[2]);
  const std::string spins = argv[3];
  if (!(h > 0) || (spins != "free" && spins != "locked" && spins != "free-body")) {
    std::fprintf(stderr, "%s: H must be > 0 and the spins free, locked or free-body\n", argv[0]);
    return 2;
  }
  const bool free_spins = spins != "locked";
  const bool body_frame = spins == "free-body";  // hydro::RigidBodyHydro with free spins
  const double refresh = argc > 4 ? std::atof(argv[4]) : 0.0;
  const RunConfig cfg = testing::dem_config(ref.input.population);
  auto sys = testing::make_system(ref.input.xi, ref.input.xj, cfg.springs_enabled());
  const auto model = contact::make_model(contact::params_from_config(cfg), cfg.units());
  contact::ForceField ff(model);
  contact::ContactSet cs;
  contact::add_bonds(cs, sys.bonds, 0, model);
  hydro::HydroParams hp = dem::dem_hydro_params(cfg);
  hp.refresh_fraction = refresh;
  hydro::StokesianSystem hs(hp);
  const int N0 = sys.n_i, N = static_cast<int>(sys.x.size()), Nf = N - N0;
  Vec3 X0 = Vec3::Zero();
  for (int k = 0; k < N0; ++k) X0 += sys.x[k];
  X0 /= N0;
  std::vector<Vec3> rb(N0);
  for (int k = 0; k < N0; ++k) rb[k] = sys.x[k] - X0;
  State s{X0, Eigen::Quaterniond::Identity(), {}};
  for (int k = N0; k < N; ++k) s.free.push_back(sys.x[k]);
  const Eigen::Matrix3d G = hydro::StokesianSystem::shear_gradient(1.0);
  const Eigen::Matrix3d E = 0.5 * (G + G.transpose());
  const Vec3 om_inf(0.5 * (G(2, 1) - G(1, 2)), 0.5 * (G(0, 2) - G(2, 0)), 0.5 * (G(1, 0) - G(0, 1)));
  auto positions = [&](const State& st) {
    std::vector<Vec3> x(N);
    const Eigen::Matrix3d Q = st.q.toRotationMatrix();
    for (int k = 0; k < N0; ++k) x[k] = st.X + Q * rb[k];
    for (int l = 0; l < Nf; ++l) x[N0 + l] = st.free[l];
    return x;
  };
  const int nq = 6 + (free_spins ? 3 * N0 : 0) + 6 * Nf;
  long evals = 0;
  // The network's centroid velocity V and angular velocity Omega, the partner's particle velocities U.
  // free-body: the network's far field and internal near field in its own frame, the
  // partner's particles coupled through the Schur complement (hydro::RigidBodyHydro).
  hydro::RigidBodyHydro rbh(hp);
  std::vector<std::vector<int>> groups(1);
  for (int k = 0; k < N0; ++k) groups[0].push_back(k);
  for (int l = 0; l < Nf; ++l) groups.push_back({N0 + l});
  if (body_frame) rbh.set_bodies(groups, sys.x, true);
  auto rhs_body = [&](const State& st, Vec3& V, Vec3& Om, std::vector<Vec3>& U) {
    const auto x = positions(st);
    ++evals;
    std::vector<Vec3> Xs = {st.X};
    std::vector<Eigen::Matrix3d> Qs = {st.q.toRotationMatrix()};
    for (int l = 0; l < Nf; ++l) {
      Xs.push_back(st.free[l]);
      Qs.push_back(Eigen::Matrix3d::Identity());
    }
    MatX A;
    VecX b;
    rbh.evaluate(Xs, Qs, 1.0, A, b);
    VecX f;
    ff.evaluate(x, cs, f);
    VecX Fq = VecX::Zero(rbh.unknowns());
    for (int k = 0; k < N; ++k) {
      const int g = k < N0 ? 0 : 1 + (k - N0);
      const int c = rbh.body_column(g);
      Fq.segment<3>(c) += f.segment<3>(6 * k);
      Fq.segment<3>(c + 3) += (x[k] - Xs[g]).cross(Vec3(f.segment<3>(6 * k)));
      const int sc = rbh.spin_column(k);
      if (sc >= 0)
        Fq.segment<3>(sc) += f.segment<3>(6 * k + 3);
      else
        Fq.segment<3>(c + 3) += f.segment<3>(6 * k + 3);
    }
    const VecX q = A.llt().solve(Fq + b);
    V = q.segment<3>(0) + G * st.X;
    Om = q.segment<3>(3) + om_inf;
    U.resize(Nf);
    for (int l = 0; l < Nf; ++l) U[l] = q.segment<3>(rbh.body_column(1 + l)) + G * st.free[l];
  };
  auto rhs = [&](const State& st, Vec3& V, Vec3& Om, std::vector<Vec3>& U) {
    if (body_frame) return rhs_body(st, V, Om, U);
    const auto x = positions(st);
    hs.set_positions(x);
    ++evals;
    const MatX& R = hs.R_FU();
    const VecX rfe = hs.R_FE_E(1.0);
    VecX f;
    ff.evaluate(x, cs, f);
    MatX S = MatX::Zero(6 * N, nq);
    VecX w = VecX::Zero(6 * N);
    const Eigen::Matrix3d Q = st.q.toRotationMatrix();
    for (int k = 0; k < N0; ++k) {
      const Vec3 r = Q * rb[k];
      S.block<3, 3>(6 * k, 0).setIdentity();
      Eigen::Matrix3d cr;
      cr << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
      S.block<3, 3>(6 * k, 3) = -cr;
      if (free_spins)
        S.block<3, 3>(6 * k + 3, 6 + 3 * k).setIdentity();
      else
        S.block<3, 3>(6 * k + 3, 3).setIdentity();
      w.segment<3>(6 * k) = -E * r;
    }
    const int off = 6 + (free_spins ? 3 * N0 : 0);
    for (int l = 0; l < Nf; ++l) S.block<6, 6>(6 * (N0 + l), off + 6 * l).setIdentity();
    const MatX RS = R * S;
    const MatX A = S.transpose() * RS;
    const VecX b = S.transpose() * (f + rfe - R * w);
    const VecX q = A.llt().solve(b);
    V = q.segment<3>(0) + G * st.X;
    Om = q.segment<3>(3) + om_inf;
    U.resize(Nf);
    for (int l = 0; l < Nf; ++l) U[l] = q.segment<3>(off + 6 * l) + G * st.free[l];
  };
  auto advance = [&](const State& st, double dt, const Vec3& V, const Vec3& Om, const std::vector<Vec3>& U) {
    State o = st;
    o.X += dt * V;
    const double th = Om.norm() * dt;
    if (th > 0) o.q = Eigen::Quaterniond(Eigen::AngleAxisd(th, Om.normalized())) * st.q;
    for (int l = 0; l < Nf; ++l) o.free[l] += dt * U[l];
    return o;
  };
  // Floppy modes of the network (dem::floppy_modes, the rank of its rigidity matrix). The
  // model assumes none.
  std::vector<int> network(N0);
  for (int k = 0; k < N0; ++k) network[k] = k;
  const int floppy = dem::floppy_modes(sys.x, network, cs);
  std::printf("%s: network of %d particles, %d floppy modes\n", ref.input.name.c_str(), N0, floppy);
  std::fflush(stdout);
  const double T = ref.input.duration;
  double t = 0;
  int steps = 0;
  while (t < T - 1e-12) {
    const double dt = std::min(h, T - t);
    // RK4 on the centroid, the orientation (each stage turned by its angular velocity) and the partner
    Vec3 V1, O1, V2, O2, V3, O3, V4, O4;
    std::vector<Vec3> U1, U2, U3, U4;
    rhs(s, V1, O1, U1);
    rhs(advance(s, 0.5 * dt, V1, O1, U1), V2, O2, U2);
    rhs(advance(s, 0.5 * dt, V2, O2, U2), V3, O3, U3);
    rhs(advance(s, dt, V3, O3, U3), V4, O4, U4);
    std::vector<Vec3> U(Nf);
    for (int l = 0; l < Nf; ++l) U[l] = (U1[l] + 2 * U2[l] + 2 * U3[l] + U4[l]) / 6;
    s = advance(s, dt, (V1 + 2 * V2 + 2 * V3 + V4) / 6, (O1 + 2 * O2 + 2 * O3 + O4) / 6, U);
    s.q.normalize();
    t += dt;
    ++steps;
  }
  const auto x = positions(s);
  double worst = 0, worst_free = 0;
  for (int k = 0; k < N; ++k) {
    const double d = (x[k] - ref.x[k]).norm();
    worst = std::max(worst, d);
    if (k >= N0) worst_free = std::max(worst_free, d);
  }
  std::printf(
      "%s (%d particles, %d floppy modes) h %g spins %s: %d steps, %ld evaluations, max |dx| %.3e a "
      "(free partner %.3e a)\n",
      ref.input.name.c_str(), N0, floppy, h, spins.c_str(), steps, evals, worst, worst_free);
  return 0;
}

int main(int argc, char** argv) {
  // The model forms no contacts: a partner that reaches one ends the run with the force
  // field's error (overlap without contact), reported here.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_rigid_network: %s\n", e.what());
    return 5;
  }
}
