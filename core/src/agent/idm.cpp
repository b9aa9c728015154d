#include "tentacles/agent/idm.hpp"

#include <algorithm>
#include <cmath>

namespace tentacles {

namespace {
constexpr double kMinDesired = 0.01;  // [m/s] the desired speed where v0 stands
}

double idm_desired_gap(const IdmParams& p, double v, double closing) {
  return p.min_gap +
         std::max(0.0, v * p.headway + v * closing / (2.0 * std::sqrt(p.accel_max * p.decel_max)));
}

double idm_accel(const IdmParams& p, double v, double v0, double gap, double lead_speed) {
  const double s_star = idm_desired_gap(p, v, v - lead_speed);
  const double a = 1.0 - std::pow(v / std::max(v0, kMinDesired), 4.0) -
                   std::pow(s_star / std::max(gap, p.min_gap), 2.0);
  return std::clamp(p.accel_max * a, -p.decel_max, p.accel_max);
}

}  // namespace tentacles
