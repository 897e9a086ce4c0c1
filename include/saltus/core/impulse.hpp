#pragma once
/// Impulsive energising with the toe pinned (section 3.2). Over an impulse the finite terms
/// (gravity, gyroscopic, centripetal, feedback) do no work and positions do not change:
///   M dW = Nd + Hd Gamma_d,   Hd' (W + dW) = 0,
/// where Nd are impulsive link torques (N m s) and Gamma_d the impulsive contact force (N s).

#include "saltus/core/dynamics.hpp"

namespace saltus {

template <typename Scalar, int N>
struct ImpulseTpl {
  VectorU<Scalar, N> W_plus;  ///< velocities after the impulse
  VectorU<Scalar, N> dW;      ///< jump in velocities
  Vector3<Scalar> Gamma_d;    ///< impulsive contact force, inertial, N s
  LinkTorques<Scalar, N> Nd;  ///< impulsive link torques, body frames, N m s
};

namespace detail {
template <typename Scalar, int N, typename DU, typename DW>
void prepare_impulse(const ModelTpl<Scalar>& model, DataTpl<Scalar, N>& data,
                     const Eigen::MatrixBase<DU>& U, const Eigen::MatrixBase<DW>& W_minus) {
  forward_kinematics(model, data, U, W_minus);
  mass_matrix(model, data);
  data.llt.compute(data.M);
}
}  // namespace detail

/// Case 1: given the impulsive link torques Nd, the velocity jump dW and Gamma_d.
/// W_minus need not satisfy the pin: W_plus always does.
template <typename Scalar, int N, typename DU, typename DW, typename DN>
ImpulseTpl<Scalar, N> impulse_from_torques(const ModelTpl<Scalar>& model, DataTpl<Scalar, N>& data,
                                           const Eigen::MatrixBase<DU>& U,
                                           const Eigen::MatrixBase<DW>& W_minus,
                                           const Eigen::MatrixBase<DN>& Nd) {
  detail::require_size(Nd, 3, N, "impulse_from_torques", "Nd");
  detail::prepare_impulse(model, data, U, W_minus);
  const auto Hd = Hd_matrix(model, data);
  VectorU<Scalar, N> g = VectorU<Scalar, N>::Zero();
  for (int i = 0; i < N; ++i) g.template segment<3>(3 + 3 * i) = Nd.col(i);
  const Eigen::Matrix<Scalar, 3 + 3 * N, 3> MinvHd = data.llt.solve(Hd);
  const VectorU<Scalar, N> Minvg = data.llt.solve(g);
  const Matrix3<Scalar> S = Hd.transpose() * MinvHd;
  ImpulseTpl<Scalar, N> out;
  out.Nd = Nd;
  out.Gamma_d = S.llt().solve(Vector3<Scalar>(-Hd.transpose() * (W_minus + Minvg)));
  out.dW = Minvg + MinvHd * out.Gamma_d;
  out.W_plus = W_minus + out.dW;
  return out;
}

/// Case 2: given the body angular velocities after the impulse (Omega_plus, 3N, body frames), the
/// toe's pin fixes V_1; returns Gamma_d and the impulsive link torques Nd that produce them.
template <typename Scalar, int N, typename DU, typename DW, typename DO>
ImpulseTpl<Scalar, N> impulse_from_rates(const ModelTpl<Scalar>& model, DataTpl<Scalar, N>& data,
                                         const Eigen::MatrixBase<DU>& U,
                                         const Eigen::MatrixBase<DW>& W_minus,
                                         const Eigen::MatrixBase<DO>& Omega_plus) {
  detail::require_size(Omega_plus, 3 * N, 1, "impulse_from_rates", "Omega_plus");
  detail::prepare_impulse(model, data, U, W_minus);
  ImpulseTpl<Scalar, N> out;
  out.W_plus.template tail<3 * N>() = Omega_plus;
  const Vector3<Scalar> w1 = Omega_plus.template head<3>();
  out.W_plus.template head<3>() = -data.A[0] * w1.cross(model.bodies[0].r);
  out.dW = out.W_plus - W_minus;
  const VectorU<Scalar, N> p = data.M * out.dW;  // generalised impulse
  out.Gamma_d = p.template head<3>();            // the translational rows carry no torque
  for (int i = 0; i < N; ++i) out.Nd.col(i) = p.template segment<3>(3 + 3 * i);
  out.Nd.col(0) -= skew(model.bodies[0].r) * data.A[0].transpose() * out.Gamma_d;
  return out;
}

}  // namespace saltus
