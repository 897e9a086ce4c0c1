#pragma once
/// Kinematics of the chain: the projection of eq. 8 from the 15 coordinates U to the 24 free-body
/// coordinates, its velocity operator Ha (eq. 14), the centripetal terms Hb, and the contact
/// operators Hd (eq. 16) and He (eq. 18).

#include <stdexcept>
#include <string>
#include <type_traits>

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

namespace detail {
/// forward_kinematics, or with kHa = false only what positions and velocities need.
template <bool kHa, typename MScalar, typename Scalar, int N, typename DU, typename DW>
void chain_kinematics(const ModelTpl<MScalar, N>& model, DataTpl<Scalar, N>& data,
                      const Eigen::MatrixBase<DU>& U, const Eigen::MatrixBase<DW>& W) {
  static_assert(DU::RowsAtCompileTime == Eigen::Dynamic || DU::RowsAtCompileTime == 3 + 3 * N,
                "U has 3 + 3N entries");
  static_assert(DW::RowsAtCompileTime == Eigen::Dynamic || DW::RowsAtCompileTime == 3 + 3 * N,
                "W has 3 + 3N entries");
  require_size(U, 3 + 3 * N, 1, kHa ? "forward_kinematics" : "position_kinematics", "U");
  require_size(W, 3 + 3 * N, 1, kHa ? "forward_kinematics" : "position_kinematics", "W");
  // Written coefficient by coefficient: the 3-vectors and 3 x 3 blocks are too small for
  // packet arithmetic to pay.
  // Running sums along the chain: position, velocity and centripetal acceleration of the upper
  // joint of body i-1.
  Scalar xj[3], vj[3], aj[3];
  for (int k = 0; k < 3; ++k) {
    xj[k] = U(k);
    vj[k] = W(k);
    aj[k] = Scalar(0);
    data.X[0](k) = xj[k];
    data.V[0](k) = vj[k];
    if constexpr (kHa) data.Hb[0](k) = Scalar(0);
  }
  if constexpr (kHa) data.Q[0].setZero();
  // The sines and cosines of all 3N angles, for double in one batch.
  if constexpr (std::is_same_v<Scalar, double>) {
    double theta[3 * N], sv[3 * N], cv[3 * N];
    for (int k = 0; k < 3 * N; ++k) theta[k] = U(3 + k);
    sin_cos_batch<3 * N>(theta, sv, cv);
    for (int i = 0; i < N; ++i) data.trig[i] = angle_trig_from(sv + 3 * i, cv + 3 * i);
  } else {
    for (int i = 0; i < N; ++i) data.trig[i] = angle_trig(U.template segment<3>(3 + 3 * i));
  }
  detail::unroll<0, N>([&](auto I) {
    constexpr int i = decltype(I)::value;
    Matrix3<Scalar>& A = data.A[i];
    set_attitude_matrix(data.trig[i], A);
    const Scalar w0 = W(3 + 3 * i), w1 = W(4 + 3 * i), w2 = W(5 + 3 * i);
    data.omega[i](0) = w0;
    data.omega[i](1) = w1;
    data.omega[i](2) = w2;
    // A v and w x v, coefficient by coefficient
    const auto Av = [&A](int k, const Scalar& v0, const Scalar& v1, const Scalar& v2) -> Scalar {
      return A(k, 0) * v0 + A(k, 1) * v1 + A(k, 2) * v2;
    };
    const Vector3<MScalar>& s = model.bodies[i].s;
    const MScalar s0 = s(0), s1 = s(1), s2 = s(2);
    if constexpr (i > 0) {
      const Vector3<MScalar>& r = model.bodies[i].r;
      const MScalar r0 = r(0), r1 = r(1), r2 = r(2);
      if constexpr (kHa) {
        set_mul_skew(data.Q[i], A, r0, r1, r2);
        set_mul_skew(data.P[i], A, MScalar(r0 - s0), MScalar(r1 - s1), MScalar(r2 - s2));  // -A l~
      }
      const Scalar wr0 = w1 * r2 - w2 * r1, wr1 = w2 * r0 - w0 * r2, wr2 = w0 * r1 - w1 * r0;
      for (int k = 0; k < 3; ++k) {
        data.X[i](k) = xj[k] - Av(k, r0, r1, r2);
        data.V[i](k) = vj[k] - Av(k, wr0, wr1, wr2);
      }
      if constexpr (kHa) {
        const Scalar a0 = w1 * wr2 - w2 * wr1, a1 = w2 * wr0 - w0 * wr2, a2 = w0 * wr1 - w1 * wr0;
        for (int k = 0; k < 3; ++k) data.Hb[i](k) = aj[k] - Av(k, a0, a1, a2);
      }
    } else if constexpr (kHa) {
      set_mul_skew(data.P[0], A, MScalar(-s0), MScalar(-s1), MScalar(-s2));  // -A l~ with l = s
    }
    // Upper joint of body i: X_i + A_i s_i.
    const Scalar ws0 = w1 * s2 - w2 * s1, ws1 = w2 * s0 - w0 * s2, ws2 = w0 * s1 - w1 * s0;
    for (int k = 0; k < 3; ++k) {
      xj[k] = data.X[i](k) + Av(k, s0, s1, s2);
      vj[k] = data.V[i](k) + Av(k, ws0, ws1, ws2);
    }
    if constexpr (kHa) {
      const Scalar b0 = w1 * ws2 - w2 * ws1, b1 = w2 * ws0 - w0 * ws2, b2 = w0 * ws1 - w1 * ws0;
      for (int k = 0; k < 3; ++k) aj[k] = data.Hb[i](k) + Av(k, b0, b1, b2);
    }
  });
}
}  // namespace detail

/// Fills A_i, X_i, V_i, Omega_i, the Ha blocks P, Q and Hb for the state (U, W). The model's
/// scalar MScalar may differ from the state's Scalar: a double model with an AD state keeps the
/// constants out of the derivative arithmetic.
template <typename MScalar, typename Scalar, int N, typename DU, typename DW>
void forward_kinematics(const ModelTpl<MScalar, N>& model, DataTpl<Scalar, N>& data,
                        const Eigen::MatrixBase<DU>& U, const Eigen::MatrixBase<DW>& W) {
  detail::chain_kinematics<true>(model, data, U, W);
}

/// Fills A_i, X_i, V_i, Omega_i (and the angles' sines and cosines) for the state (U, W), but
/// not P, Q and Hb: what positions, velocities, momenta and energies need, not the dynamics.
template <typename MScalar, typename Scalar, int N, typename DU, typename DW>
void position_kinematics(const ModelTpl<MScalar, N>& model, DataTpl<Scalar, N>& data,
                         const Eigen::MatrixBase<DU>& U, const Eigen::MatrixBase<DW>& W) {
  detail::chain_kinematics<false>(model, data, U, W);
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

/// dU/dt = [V_1; B(Theta_i) Omega_i] for the state whose kinematics data holds
/// (forward_kinematics), from the sines and cosines stored there.
template <typename Scalar, int N, typename DW>
VectorU<Scalar, N> configuration_rates(const DataTpl<Scalar, N>& data,
                                       const Eigen::MatrixBase<DW>& W) {
  detail::require_size(W, 3 + 3 * N, 1, "configuration_rates", "W");
  VectorU<Scalar, N> dU;
  dU.template head<3>() = W.template head<3>();
  for (int i = 0; i < N; ++i)
    dU.template segment<3>(3 + 3 * i) =
        rates_from_omega(data.trig[i]) * W.template segment<3>(3 + 3 * i);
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
template <typename MScalar, int N, typename DU, typename DW>
void pin_toe(const ModelTpl<MScalar, N>& model, Eigen::MatrixBase<DU>& U,
             Eigen::MatrixBase<DW>& W) {
  using Scalar = typename DU::Scalar;
  detail::require_size(U, 3 + 3 * N, 1, "pin_toe", "U");
  detail::require_size(W, 3 + 3 * N, 1, "pin_toe", "W");
  const Matrix3<Scalar> A1 = attitude_matrix(U.template segment<3>(3));
  const Vector3<Scalar> r1 = model.bodies[0].r.template cast<Scalar>();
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
template <typename MScalar, typename Scalar, int N>
Vector3<Scalar> He_vector(const ModelTpl<MScalar, N>& model, const DataTpl<Scalar, N>& data) {
  const Vector3<Scalar>& w = data.omega[0];
  const Vector3<Scalar> r1 = model.bodies[0].r.template cast<Scalar>();
  return -data.A[0] * w.cross(w.cross(r1));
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

/// Velocity of chain_point k (inertial, m/s): V_b + A_b (Omega_b x p_b) for the point p_b on
/// body b (the toe r_1 on body 1, joint k and the head s_k on body k).
template <typename Scalar, int N>
Vector3<Scalar> chain_point_velocity(const ModelTpl<Scalar, N>& model,
                                     const DataTpl<Scalar, N>& data, int k) {
  if (k < 0 || k > N) throw std::out_of_range("chain_point_velocity: k must be in [0, N]");
  const int b = k == 0 ? 0 : k - 1;
  const Vector3<Scalar>& p = k == 0 ? model.bodies[0].r : model.bodies[b].s;
  return data.V[b] + data.A[b] * data.omega[b].cross(p);
}

/// Toe acceleration (inertial, m/s^2) for the accelerations data.Wdot (solve_dynamics):
/// dV_1/dt + A_1 (dOmega_1/dt x r_1 + Omega_1 x (Omega_1 x r_1)); zero when the toe is pinned.
template <typename Scalar, int N>
Vector3<Scalar> toe_acceleration(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data) {
  const Vector3<Scalar>& w = data.omega[0];
  const Vector3<Scalar>& r1 = model.bodies[0].r;
  const Vector3<Scalar> dw = data.Wdot.template segment<3>(3);
  return data.Wdot.template head<3>() + data.A[0] * (dw.cross(r1) + w.cross(w.cross(r1)));
}

}  // namespace saltus
