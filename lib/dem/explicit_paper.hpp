// "explicit-paper": the published integrator (docs/model.md E19), explicit Euler with
// dt = min(dt_b, dt_opt), dt_opt from the fastest closing pair. Of order 1e8 steps per
// encounter: the yardstick the default is checked against (tests/dem/test_dem_agreement).
#pragma once
#include "dem/flexible.hpp"

namespace shearagg::dem {

class ExplicitPaper final : public FlexibleIntegrator {
 public:
  using FlexibleIntegrator::FlexibleIntegrator;
  double first_step() const override { return st_.s.dt_base; }
  double attempt(double h, double t_end) override;  // h is unused: E19 sets every step
};

}  // namespace shearagg::dem
