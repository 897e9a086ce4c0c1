#pragma once
/// Kinematics of the chain: the projection of eq. 8 from the 15 coordinates U to the 24 free-body
/// coordinates, its velocity operator Ha (eq. 14), the centripetal terms Hb, and the contact
/// operators Hd (eq. 16) and He (eq. 18).

#include <stdexcept>
#include <string>

#include "saltus/core/attitude.hpp"
#include "saltus/core/data.hpp"

namespace saltus {

namespace detail {
/// Sizes are checked at compile time for fixed-size arguments and here, at run time, for
/// dynamic ones (Eigen::VectorXd, maps): a wrong size is an exception, never an out-of-bounds
/// read.
template <typename D>
void require_size(const Eigen::MatrixBase<D>& v, Eigen::Index rows, Eigen::Index cols,
                  const char* function, const char* what) {
  if (v.rows() != rows || v.cols() != cols)
    throw std::invalid_argument(std::string(function) + ": " + what + " must be " +
                                std::to_string(rows) + " x " + std::to_string(cols) + " (got " +
                                std::to_string(v.rows()) + " x " + std::to_string(v.cols()) + ")");
}

/// l_j: vector from the reference point of body j's velocity to its upper joint (body frame).
template <typename Scalar, int N>
Vector3<Scalar> link_vector(const ModelTpl<Scalar, N>& model, int j) {
  return j == 0 ? Vector3<Scalar>(model.bodies[0].s)
                : Vector3<Scalar>(model.bodies[j].s - model.bodies[j].r);
}
}  // namespace detail

/// Fills A_i, X_i, V_i, Omega_i, the Ha blocks P, Q and Hb for the state (U, W).
template <typename Scalar, int N, typename DU, typename DW>
void forward_kinematics(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                        const Eigen::MatrixBase<DU>& U, const Eigen::MatrixBase<DW>& W) {
  static_assert(DU::RowsAtCompileTime == Eigen::Dynamic || DU::RowsAtCompileTime == 3 + 3 * N,
                "U has 3 + 3N entries");
  static_assert(DW::RowsAtCompileTime == Eigen::Dynamic || DW::RowsAtCompileTime == 3 + 3 * N,
                "W has 3 + 3N entries");
  detail::require_size(U, 3 + 3 * N, 1, "forward_kinematics", "U");
  detail::require_size(W, 3 + 3 * N, 1, "forward_kinematics", "W");
  for (int i = 0; i < N; ++i) {
    data.A[i] = attitude_matrix(U.template segment<3>(3 + 3 * i));
    data.omega[i] = W.template segment<3>(3 + 3 * i);
  }
  data.X[0] = U.template head<3>();
  data.V[0] = W.template head<3>();
  data.Hb[0].setZero();
  data.Q[0].setZero();
  // Running sums along the chain: position, velocity and centripetal acceleration of the upper
  // joint of body i-1.
  Vector3<Scalar> xj = data.X[0], vj = data.V[0], aj = Vector3<Scalar>::Zero();
  for (int i = 0; i < N; ++i) {
    const Vector3<Scalar> l = detail::link_vector(model, i);
    const Matrix3<Scalar>& A = data.A[i];
    const Vector3<Scalar>& w = data.omega[i];
    if (i > 0) {
      const Vector3<Scalar>& r = model.bodies[i].r;
      data.Q[i] = A * skew(r);
      const Vector3<Scalar> wr = w.cross(r);
      data.X[i] = xj - A * r;
      data.V[i] = vj - A * wr;
      data.Hb[i] = aj - A * w.cross(wr);
    }
    data.P[i] = -A * skew(l);
    // Upper joint of body i: X_i + A_i s_i (for body 1, l_1 = s_1).
    const Vector3<Scalar>& s = model.bodies[i].s;
    const Vector3<Scalar> ws = w.cross(s);
    xj = data.X[i] + A * s;
    vj = data.V[i] + A * ws;
    aj = data.Hb[i] + A * w.cross(ws);
  }
}

/// dU/dt = [V_1; B(Theta_i) Omega_i].
template <typename Scalar, int N, typename DU, typename DW>
VectorU<Scalar, N> configuration_rates(const Eigen::MatrixBase<DU>& U,
                                       const Eigen::MatrixBase<DW>& W) {
  detail::require_size(U, 3 + 3 * N, 1, "configuration_rates", "U");
  detail::require_size(W, 3 + 3 * N, 1, "configuration_rates", "W");
  VectorU<Scalar, N> dU;
  dU.template head<3>() = W.template head<3>();
  for (int i = 0; i < N; ++i)
    dU.template segment<3>(3 + 3 * i) =
        rates_from_omega(U.template segment<3>(3 + 3 * i)) * W.template segment<3>(3 + 3 * i);
  return dU;
}

/// Toe position X_1 + A_1 r_1 (inertial, m).
template <typename Scalar, int N>
Vector3<Scalar> toe_position(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data) {
  return data.X[0] + data.A[0] * model.bodies[0].r;
}

/// Toe velocity Hd' W (inertial, m/s).
template <typename Scalar, int N>
Vector3<Scalar> toe_velocity(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data) {
  return data.V[0] + data.A[0] * data.omega[0].cross(model.bodies[0].r);
}

/// Overwrites X_1 and V_1 so that the toe is at the origin and at rest (the contact constraint,
/// eq. 1, and its derivative).
template <typename Scalar, int N, typename DU, typename DW>
void pin_toe(const ModelTpl<Scalar, N>& model, Eigen::MatrixBase<DU>& U, Eigen::MatrixBase<DW>& W) {
  detail::require_size(U, 3 + 3 * N, 1, "pin_toe", "U");
  detail::require_size(W, 3 + 3 * N, 1, "pin_toe", "W");
  const Matrix3<Scalar> A1 = attitude_matrix(U.template segment<3>(3));
  const Vector3<Scalar>& r1 = model.bodies[0].r;
  const Vector3<Scalar> w1 = W.template segment<3>(3);
  U.template head<3>() = -A1 * r1;
  W.template head<3>() = -A1 * w1.cross(r1);
}

/// Ha (eq. 14) as a dense 6N x (3+3N) matrix: [V_1..V_N; Omega_1..Omega_N] = Ha W.
/// For inspection and tests; the algorithms use the blocks P, Q directly.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 6 * N, 3 + 3 * N> Ha_matrix(const DataTpl<Scalar, N>& data) {
  Eigen::Matrix<Scalar, 6 * N, 3 + 3 * N> Ha;
  Ha.setZero();
  for (int i = 0; i < N; ++i) {
    Ha.template block<3, 3>(3 * i, 0).setIdentity();
    for (int j = 0; j < i; ++j) Ha.template block<3, 3>(3 * i, 3 + 3 * j) = data.P[j];
    if (i > 0) Ha.template block<3, 3>(3 * i, 3 + 3 * i) = data.Q[i];
    Ha.template block<3, 3>(3 * N + 3 * i, 3 + 3 * i).setIdentity();
  }
  return Ha;
}

/// Hb as a 6N vector: free-body accelerations = Ha dW/dt + Hb.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 6 * N, 1> Hb_vector(const DataTpl<Scalar, N>& data) {
  Eigen::Matrix<Scalar, 6 * N, 1> hb;
  hb.setZero();
  for (int i = 0; i < N; ++i) hb.template segment<3>(3 * i) = data.Hb[i];
  return hb;
}

/// Hd (eq. 16): the (3+3N) x 3 coefficient of Gamma_1, [I3; r~_1 A_1'; 0 ...].
/// Its transpose maps W to the toe velocity.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 3 + 3 * N, 3> Hd_matrix(const ModelTpl<Scalar, N>& model,
                                              const DataTpl<Scalar, N>& data) {
  Eigen::Matrix<Scalar, 3 + 3 * N, 3> Hd;
  Hd.setZero();
  Hd.template topRows<3>().setIdentity();
  Hd.template middleRows<3>(3) = skew(model.bodies[0].r) * data.A[0].transpose();
  return Hd;
}

/// He (eq. 18): Hd' dW/dt = He keeps the toe's acceleration zero, He = -A_1 Omega~_1^2 r_1.
template <typename Scalar, int N>
Vector3<Scalar> He_vector(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data) {
  const Vector3<Scalar>& w = data.omega[0];
  return -data.A[0] * w.cross(w.cross(model.bodies[0].r));
}

/// Position of a point on the chain: k = 0 the toe (r_1), k = 1..N-1 the joint between bodies k
/// and k+1 (ankle, knee, hip for N = 4), k = N the top of the last body (s_N).
template <typename Scalar, int N>
Vector3<Scalar> chain_point(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                            int k) {
  if (k < 0 || k > N) throw std::out_of_range("chain_point: k must be in [0, N]");
  if (k == 0) return toe_position(model, data);
  return data.X[k - 1] + data.A[k - 1] * model.bodies[k - 1].s;
}

}  // namespace saltus
