#pragma once
/// The paper's squat (section 4.1): the posture every jump starts from.

#include <numbers>

#include "saltus/core/kinematics.hpp"

namespace saltus {

/// Pitch angles of the paper's squat: foot, leg, thigh, trunk (rad).
inline Eigen::Vector4d paper_squat_pitch() {
  constexpr double pi = std::numbers::pi;
  return {-3.0 * pi / 8.0, pi / 4.0, -pi / 3.0, pi / 3.0};
}

/// A state at rest with the given Theta_i (3 x N, columns [roll, pitch, yaw]) and the toe pinned
/// at the origin. Returns U; W is zero.
template <int N>
VectorU<double, N> pinned_posture(const ModelTpl<double>& model,
                                  const Eigen::Matrix<double, 3, N>& theta) {
  VectorU<double, N> U = VectorU<double, N>::Zero(), W = VectorU<double, N>::Zero();
  for (int i = 0; i < N; ++i) U.template segment<3>(3 + 3 * i) = theta.col(i);
  pin_toe(model, U, W);
  return U;
}

/// A state at rest in a pure-pitch posture with the toe pinned at the origin.
template <int N>
VectorU<double, N> pinned_pitch_posture(const ModelTpl<double>& model,
                                        const Eigen::Matrix<double, N, 1>& pitch) {
  Eigen::Matrix<double, 3, N> theta = Eigen::Matrix<double, 3, N>::Zero();
  theta.row(kPitch) = pitch.transpose();
  return pinned_posture(model, theta);
}

/// The body standing at rest: the foot flat, its toe (r_1) and ankle (s_1) both at ground height
/// with the ankle behind the toe, every other body upright, the toe pinned at the origin. The
/// reference posture of a jump height. Returns U; W is zero.
template <int N>
VectorU<double, N> standing_posture(const ModelTpl<double>& model) {
  using std::atan2;
  constexpr double pi = std::numbers::pi;
  // A pitch p maps the foot's toe-to-ankle vector d (body frame) to
  // (cos p d_x + sin p d_z, d_y, -sin p d_x + cos p d_z): level at p = atan2(d_z, d_x) - pi,
  // the branch whose ankle lies behind the toe.
  const Vector3<double> d = model.bodies[0].s - model.bodies[0].r;
  double pitch = atan2(d.z(), d.x()) - pi;
  if (pitch <= -pi) pitch += 2 * pi;
  Eigen::Matrix<double, 3, N> theta = Eigen::Matrix<double, 3, N>::Zero();
  theta(kPitch, 0) = pitch;
  return pinned_posture(model, theta);
}

}  // namespace saltus
