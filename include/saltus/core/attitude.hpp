#pragma once
/// Attitude of one body: three angles Theta = [roll, pitch, yaw] (rad), composed pitch first,
///   A(Theta) = Ry(pitch) Rx(roll) Rz(yaw)   (body -> inertial),
/// so that a pure pitch theta gives A = Ry(theta) and "pitch" is the angle relative to the
/// vertical. The sequence is singular only at roll = +-pi/2; a flat foot (pitch = -pi/2) is
/// regular.

#include <cmath>
#include <stdexcept>

#include "saltus/core/math.hpp"

namespace saltus {

/// Index of each angle inside Theta_i.
enum AngleIndex : int { kRoll = 0, kPitch = 1, kYaw = 2 };

/// A(Theta): rotation from body to inertial coordinates.
template <typename Derived>
Matrix3<typename Derived::Scalar> attitude_matrix(const Eigen::MatrixBase<Derived>& theta) {
  return rot_y(theta(kPitch)) * rot_x(theta(kRoll)) * rot_z(theta(kYaw));
}

/// C(Theta): body angular velocity from angle rates, Omega = C dTheta/dt.
template <typename Derived>
Matrix3<typename Derived::Scalar> omega_from_rates(const Eigen::MatrixBase<Derived>& theta) {
  using S = typename Derived::Scalar;
  using std::cos;
  using std::sin;
  const S cr = cos(theta(kRoll)), sr = sin(theta(kRoll));
  const S cy = cos(theta(kYaw)), sy = sin(theta(kYaw));
  Matrix3<S> c;
  c << cy, sy * cr, S(0), -sy, cy * cr, S(0), S(0), -sr, S(1);
  return c;
}

/// B(Theta) = C(Theta)^-1: angle rates from body angular velocity, dTheta/dt = B Omega.
/// Undefined at roll = +-pi/2 (cos(roll) = 0), the one singularity of the sequence.
template <typename Derived>
Matrix3<typename Derived::Scalar> rates_from_omega(const Eigen::MatrixBase<Derived>& theta) {
  using S = typename Derived::Scalar;
  using std::cos;
  using std::sin;
  const S cr = cos(theta(kRoll)), sr = sin(theta(kRoll));
  const S cy = cos(theta(kYaw)), sy = sin(theta(kYaw));
  const S sec = S(1) / cr;
  Matrix3<S> b;
  b << cy, -sy, S(0), sy * sec, cy * sec, S(0), sr * sy * sec, sr * cy * sec, S(1);
  return b;
}

/// |cos(roll)|: distance of an attitude from the convention's singularity (1 = far, 0 = on it).
template <typename Derived>
typename Derived::Scalar attitude_regularity(const Eigen::MatrixBase<Derived>& theta) {
  using std::abs;
  using std::cos;
  return abs(cos(theta(kRoll)));
}

}  // namespace saltus
