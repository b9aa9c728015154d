// The motion primitives of Werling et al. (ICRA 2010): a quintic from a start state
// (x, ẋ, ẍ) to an end state (x1, ẋ1, ẍ1) at time T, for the lateral offset; a quartic from a
// start state to an end velocity and acceleration (ẋ1, ẍ1), for velocity keeping.
#pragma once

#include <array>

namespace tentacles {

struct Polynomial {
  std::array<double, 6> c{};  // x(t) = Σ c[k] tᵏ
  double x(double t) const;
  double dx(double t) const;
  double ddx(double t) const;
  double dddx(double t) const;
};

Polynomial quintic(double x0, double v0, double a0, double x1, double v1, double a1, double T);
Polynomial quartic(double x0, double v0, double a0, double v1, double a1, double T);

}  // namespace tentacles
