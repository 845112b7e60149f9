#pragma once
// Where gravity points in a DUT's sensor frame, given the turntable angle and the fixture's
// orientation. An accelerometer at rest measures the specific force: +g on the axis pointing up.
//
// Convention (the recipe's "default mount"):
//   Z sweep (flip 0 deg):  f = g·(cos θ, sin θ, 0)   — Z along the horizontal rotation axis
//   Y sweep (flip 90 deg): f = g·(cos θ, 0, sin θ)   — Y along the rotation axis
//   X sweep (remount only): f = g·(0, cos θ, sin θ)  — X along the rotation axis
// so stops at multiples of 90 deg put the swept axes along ±gravity (θ = 0: X up, or Y up in the
// X sweep; Z sweep θ = 90: Y up; Y and X sweep θ = 90: Z up). In between Z and Y, the flip is a
// rotation about the sensor X axis, which never brings X onto the rotation axis: the X orientation
// is a remount (config::sweep_plane holds the three planes).
#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "config/recipe.hpp"

namespace tr::sim {

inline Eigen::Vector3d specific_force(double table_deg, double flip_deg, double g_mps2) {
  const double th = table_deg * std::numbers::pi / 180.0;
  const double ph = flip_deg * std::numbers::pi / 180.0;
  const double c = std::cos(th), s = std::sin(th);
  // R_x(φ) · g(cos θ, sin θ, 0)
  return {g_mps2 * c, g_mps2 * s * std::cos(ph), g_mps2 * s * std::sin(ph)};
}

// The fixture remounted by the operator for a sweep about `mount`.
inline Eigen::Vector3d specific_force(double table_deg, config::SweepAxis mount, double g_mps2) {
  const double th = table_deg * std::numbers::pi / 180.0;
  const config::SweepPlane p = config::sweep_plane(mount);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  f[p.first] = g_mps2 * std::cos(th);
  f[p.second] = g_mps2 * std::sin(th);
  return f;
}

}  // namespace tr::sim
