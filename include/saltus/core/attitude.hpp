#pragma once
/// Attitude of one body: three angles Theta = [roll, pitch, yaw] (rad), composed pitch first,
///   A(Theta) = Ry(pitch) Rx(roll) Rz(yaw)   (body -> inertial),
/// so that a pure pitch theta gives A = Ry(theta) and "pitch" is the angle relative to the
/// vertical. The sequence is singular only at roll = +-pi/2; a flat foot (pitch = -pi/2) is
/// regular.

#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "saltus/core/math.hpp"

namespace saltus {

/// Index of each angle inside Theta_i.
enum AngleIndex : int { kRoll = 0, kPitch = 1, kYaw = 2 };

/// Sines and cosines of the three angles of one Theta, each evaluated once.
template <typename Scalar>
struct AngleTrig {
  Scalar cr, sr;  ///< roll
  Scalar cp, sp;  ///< pitch
  Scalar cy, sy;  ///< yaw
};

/// The AngleTrig of one Theta from its sines s[0..2] and cosines c[0..2], ordered roll, pitch,
/// yaw (as sin_cos_batch gives them).
inline AngleTrig<double> angle_trig_from(const double* s, const double* c) {
  return {c[kRoll], s[kRoll], c[kPitch], s[kPitch], c[kYaw], s[kYaw]};
}

/// The sines and cosines of Theta = [roll, pitch, yaw] (for double, sin_cos_batch).
template <typename Derived>
EIGEN_STRONG_INLINE AngleTrig<typename Derived::Scalar> angle_trig(
    const Eigen::MatrixBase<Derived>& theta) {
  using S = typename Derived::Scalar;
  AngleTrig<S> t;
  if constexpr (std::is_same_v<S, double>) {
    const double th[3] = {theta(kRoll), theta(kPitch), theta(kYaw)};
    double s[3], c[3];
    detail::sin_cos_batch<3>(th, s, c);
    t = angle_trig_from(s, c);
  } else {
    sin_cos(theta(kRoll), t.sr, t.cr);
    sin_cos(theta(kPitch), t.sp, t.cp);
    sin_cos(theta(kYaw), t.sy, t.cy);
  }
  return t;
}

/// Writes A = Ry(pitch) Rx(roll) Rz(yaw), from the angles' sines and cosines, into a.
template <typename Scalar, typename Dst>
EIGEN_STRONG_INLINE void set_attitude_matrix(const AngleTrig<Scalar>& t, Dst& a) {
  const Scalar spsr = t.sp * t.sr, cpsr = t.cp * t.sr;
  a(0, 0) = t.cp * t.cy + spsr * t.sy;
  a(1, 0) = t.cr * t.sy;
  a(2, 0) = cpsr * t.sy - t.sp * t.cy;
  a(0, 1) = spsr * t.cy - t.cp * t.sy;
  a(1, 1) = t.cr * t.cy;
  a(2, 1) = t.sp * t.sy + cpsr * t.cy;
  a(0, 2) = t.sp * t.cr;
  a(1, 2) = -t.sr;
  a(2, 2) = t.cp * t.cr;
}

/// A = Ry(pitch) Rx(roll) Rz(yaw) from the angles' sines and cosines.
template <typename Scalar>
EIGEN_STRONG_INLINE Matrix3<Scalar> attitude_matrix(const AngleTrig<Scalar>& t) {
  Matrix3<Scalar> a;
  set_attitude_matrix(t, a);
  return a;
}

/// A(Theta): rotation from body to inertial coordinates.
template <typename Derived>
Matrix3<typename Derived::Scalar> attitude_matrix(const Eigen::MatrixBase<Derived>& theta) {
  return attitude_matrix(angle_trig(theta));
}

/// C(Theta): body angular velocity from angle rates, Omega = C dTheta/dt.
template <typename Derived>
Matrix3<typename Derived::Scalar> omega_from_rates(const Eigen::MatrixBase<Derived>& theta) {
  using S = typename Derived::Scalar;
  S cr, sr, cy, sy;
  sin_cos(theta(kRoll), sr, cr);
  sin_cos(theta(kYaw), sy, cy);
  Matrix3<S> c;
  c << cy, sy * cr, S(0), -sy, cy * cr, S(0), S(0), -sr, S(1);
  return c;
}

/// B(Theta) = C(Theta)^-1: angle rates from body angular velocity, dTheta/dt = B Omega.
/// Undefined at roll = +-pi/2 (cos(roll) = 0), the one singularity of the sequence.
template <typename Derived>
Matrix3<typename Derived::Scalar> rates_from_omega(const Eigen::MatrixBase<Derived>& theta) {
  using S = typename Derived::Scalar;
  S cr, sr, cy, sy;
  sin_cos(theta(kRoll), sr, cr);
  sin_cos(theta(kYaw), sy, cy);
  const S sec = S(1) / cr;
  Matrix3<S> b;
  b << cy, -sy, S(0), sy * sec, cy * sec, S(0), sr * sy * sec, sr * cy * sec, S(1);
  return b;
}

/// B from the angles' sines and cosines (see rates_from_omega(theta)).
template <typename Scalar>
EIGEN_STRONG_INLINE Matrix3<Scalar> rates_from_omega(const AngleTrig<Scalar>& t) {
  const Scalar sec = Scalar(1) / t.cr;
  Matrix3<Scalar> b;
  b << t.cy, -t.sy, Scalar(0), t.sy * sec, t.cy * sec, Scalar(0), t.sr * t.sy * sec,
      t.sr * t.cy * sec, Scalar(1);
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
