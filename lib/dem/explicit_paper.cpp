#include "dem/explicit_paper.hpp"

#include <algorithm>

namespace shearagg::dem {

double ExplicitPaper::attempt(double /*h*/, double t_end) {
  FlexibleState& st = st_;
  st.hs.set_positions(st.x);
  Eigen::VectorXd f;
  st.ff.evaluate(st.x, st.contacts, f);
  const Eigen::VectorXd V = st.hs.solve_free(f, 1.0).U_Omega;
  if (!V.allFinite()) st.numerical("non-finite velocity");
  // E19: dt_opt = min over pairs of c z0 / |u_a - u_b|, c = 0.02 (h < 10 z0),
  // 0.5 (h < 100 z0), 5 otherwise; dt = min(dt_b, dt_opt).
  double dt = st.s.dt_base;
  const double z0 = st.model.z0;
  for (int a = 0; a < st.n; ++a)
    for (int b = a + 1; b < st.n; ++b) {
      const double gap = (st.x[b] - st.x[a]).norm() - 2.0;
      const double c = gap < 10 * z0 ? 0.02 : (gap < 100 * z0 ? 0.5 : 5.0);
      const double du = (V.segment<3>(6 * b) - V.segment<3>(6 * a)).norm();
      if (du > 0) dt = std::min(dt, c * z0 / du);
    }
  if (dt < st.s.dt_min) st.numerical("time step collapsed to " + std::to_string(dt) + " (1/gammadot)");
  dt = std::min(dt, t_end - st.t);
  std::vector<Vec3> xn(st.x), theta(static_cast<size_t>(st.n));
  for (int b = 0; b < st.n; ++b) {
    xn[b] += dt * V.segment<3>(6 * b);
    theta[b] = dt * V.segment<3>(6 * b + 3);
  }
  st.accept(xn, theta, dt);
  return st.s.dt_base;
}

}  // namespace shearagg::dem
