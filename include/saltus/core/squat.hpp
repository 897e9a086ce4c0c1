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
VectorU<double, N> pinned_posture(const ModelTpl<double, N>& model,
                                  const Eigen::Matrix<double, 3, N>& theta) {
  VectorU<double, N> U = VectorU<double, N>::Zero(), W = VectorU<double, N>::Zero();
  for (int i = 0; i < N; ++i) U.template segment<3>(3 + 3 * i) = theta.col(i);
  pin_toe(model, U, W);
  return U;
}

/// A state at rest in a pure-pitch posture with the toe pinned at the origin.
template <int N>
VectorU<double, N> pinned_pitch_posture(const ModelTpl<double, N>& model,
                                        const Eigen::Matrix<double, N, 1>& pitch) {
  Eigen::Matrix<double, 3, N> theta = Eigen::Matrix<double, 3, N>::Zero();
  theta.row(kPitch) = pitch.transpose();
  return pinned_posture(model, theta);
}

}  // namespace saltus
