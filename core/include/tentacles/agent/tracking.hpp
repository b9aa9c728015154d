// Tracking the selected tentacle: the I&I lateral controller (the paper's eq. 12) and pure
// pursuit, on the tentacle fixed in the world frame at plan time.
#pragma once

#include <string>
#include <vector>

#include "tentacles/agent/vehicle.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/geometry/clothoid.hpp"
#include "tentacles/geometry/geometry.hpp"

namespace tentacles {

// Immersion & Invariance (eq. 12), or pure pursuit.
enum class SteeringLaw { ii, pure_pursuit };
template <>
struct EnumNames<SteeringLaw> {
  static constexpr std::array<const char*, 2> names{"ii", "pure_pursuit"};
};

// Where the tracked tentacle leaves the car (ControllerParams::path_frame).
enum class PathFrame { heading, velocity };
template <>
struct EnumNames<PathFrame> {
  static constexpr std::array<const char*, 2> names{"heading", "velocity"};
};

struct ControllerParams {
  SteeringLaw law{SteeringLaw::ii};
  double K{2.0};       // [1/s] I&I: convergence rate of z = ė + λe
  double lambda{2.0};  // [1/s] I&I: convergence rate of e
  // [s] I&I: ρ is read this far ahead of the projection point (preview_time·v along the path);
  // 0 reads it at the projection point itself, as eq. 12 is written. The default of 1 s makes up
  // for the steering lag and the yaw response, which a replan every 100 ms would otherwise reset
  // (measured: with 0, the Fig. 7 scenario ends stopped in front of the obstacle).
  double preview_time{1.0};
  // Where the tracked tentacle leaves the car: "heading" (the paper: along the body axis) or
  // "velocity" (along the CoG velocity, ψ + β). The fan is drawn for a car that moves along its
  // axis; the CoG of a real one slides at the sideslip β (≈ lr·δ/ℓ at low speed, 0.07 rad in a
  // 17 m bend), which eq. 12 reads as lateral error rate ė and steers out of the bend against.
  // Measured on Budapest at 10 m/s, adaptive: "heading" stops in the first 17 m bend, running
  // wide at δ = 0.117 while the tentacle asks for 0.13; "velocity" completes the lap.
  PathFrame path_frame{PathFrame::velocity};
  double lookahead_time{0.8};  // [s] pure pursuit: look-ahead = max(min, time·v)
  double lookahead_min{3.0};   // [m]
  double period{0.01};         // [s] control period (the vehicle integrates at its own step)
};

const FieldTable<ControllerParams>& controller_fields();  // field_table.hpp
void validate(const ControllerParams& p);

// A path in the world frame, sampled densely: the selected tentacle, or any reference.
struct TrackedPath {
  std::vector<Vec2> points;             // world frame [m]
  std::vector<double> s, theta, kappa;  // arc length [m], heading [rad], curvature [1/m]

  static TrackedPath from_tentacle(const ClothoidPath& tentacle, const Pose2& at, double step);
  // The same from the tentacle already sampled (sample(tentacle, step)).
  static TrackedPath from_samples(const SampledPath& samples, const Pose2& at);
  struct Projection {
    double e;        // signed lateral error of the point, positive to the left of the path [m]
    double heading;  // path heading there [rad]
    double kappa;    // path curvature there [1/m]
    double s;        // arc length of the projection [m]
  };
  double kappa_at(double s) const;  // curvature at arc length s (the last value beyond the end)
  // The polyline projection (nearest_on_segments); beyond the end the path continues straight
  // along its last segment. Heading, curvature and s are interpolated from the samples.
  Projection project(const Vec2& p) const;
  Vec2 point_at(double s) const;
};

// δ = −m(K+λ)/Cf·ė − mKλ/Cf·e + (Cf+Cr)/Cf·β + (Lf·Cf − Lr·Cr)/(Cf·Vx)·ψ̇ + m·Vx²/Cf·ρ, with
// ė = vx sin(ψ − θ) + vy cos(ψ − θ). Gives ë + (K+λ)ė + Kλe = 0 on the linear bicycle model.
// ρ is the path curvature the law feeds forward (at the projection point, or previewed).
double ii_steering(const ControllerParams& c, const VehicleParams& v, const VehicleState& s,
                   const TrackedPath::Projection& proj, double rho);

// δ = atan(2ℓ sin α / Ld) toward the path point Ld ahead of the projection.
double pure_pursuit_steering(const ControllerParams& c, const VehicleParams& v,
                             const VehicleState& s, const TrackedPath& path,
                             const TrackedPath::Projection& proj);

double steering_command(const ControllerParams& c, const VehicleParams& v, const VehicleState& s,
                        const TrackedPath& path);
// The same, with the vehicle's projection onto the path already made.
double steering_command(const ControllerParams& c, const VehicleParams& v, const VehicleState& s,
                        const TrackedPath& path, const TrackedPath::Projection& proj);

}  // namespace tentacles
