#include "tentacles/peers/polynomial.hpp"

namespace tentacles {

double Polynomial::x(double t) const {
  return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
}
double Polynomial::dx(double t) const {
  return c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
}
double Polynomial::ddx(double t) const {
  return 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]));
}
double Polynomial::dddx(double t) const {
  return 6 * c[3] + t * (24 * c[4] + t * 60 * c[5]);
}

Polynomial quintic(double x0, double v0, double a0, double x1, double v1, double a1, double T) {
  // The end conditions on c3, c4, c5 (the first three are the start state), solved in closed form.
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double h = x1 - x0 - v0 * T - 0.5 * a0 * T2;
  const double dv = v1 - v0 - a0 * T;
  const double da = a1 - a0;
  Polynomial p;
  p.c = {x0,
         v0,
         0.5 * a0,
         (10 * h - 4 * dv * T + 0.5 * da * T2) / T3,
         (-15 * h + 7 * dv * T - da * T2) / T4,
         (6 * h - 3 * dv * T + 0.5 * da * T2) / T5};
  return p;
}

Polynomial quartic(double x0, double v0, double a0, double v1, double a1, double T) {
  // ẋ(T) = v1 and ẍ(T) = a1 on c3, c4: 3c3T² + 4c4T³ = dv, 6c3T + 12c4T² = da.
  const double T2 = T * T, T3 = T2 * T;
  const double dv = v1 - v0 - a0 * T;
  const double da = a1 - a0;
  Polynomial p;
  p.c = {x0, v0, 0.5 * a0, (3 * dv - da * T) / (3 * T2), (da * T - 2 * dv) / (4 * T3), 0.0};
  return p;
}

}  // namespace tentacles
