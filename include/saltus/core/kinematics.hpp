#pragma once
/// Kinematics of the tree: the projection of eq. 8 from the 3 + 3N coordinates U to the 6N
/// free-body coordinates, its velocity operator Ha (eq. 14), the centripetal terms Hb, and the
/// contact operators Hd (eq. 16) and He (eq. 18).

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

/// A model of N bodies, for the data of N bodies.
template <typename Scalar>
void require_bodies(const ModelTpl<Scalar>& model, int n, const char* function) {
  if (model.size() != n)
    throw std::invalid_argument(std::string(function) + ": the model has " +
                                std::to_string(model.size()) + " bodies, the data " +
                                std::to_string(n));
}
}  // namespace detail

namespace detail {
/// forward_kinematics, or with kHa = false only what positions and velocities need. Root to
/// leaves: body i's joint point, its velocity and centripetal acceleration come from its parent p,
///   x_joint = X_p + A_p at_i,  X_i = x_joint - A_i r_i  (eq. 8 for a chain),
/// and the same differentiated once (V_i) and for the velocity-squared terms (Hb_i).
template <bool kHa, typename MScalar, typename Scalar, int N, typename DU, typename DW>
void tree_kinematics(const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data,
                     const Eigen::MatrixBase<DU>& U, const Eigen::MatrixBase<DW>& W) {
  static_assert(DU::RowsAtCompileTime == Eigen::Dynamic || DU::RowsAtCompileTime == 3 + 3 * N,
                "U has 3 + 3N entries");
  static_assert(DW::RowsAtCompileTime == Eigen::Dynamic || DW::RowsAtCompileTime == 3 + 3 * N,
                "W has 3 + 3N entries");
  const char* function = kHa ? "forward_kinematics" : "position_kinematics";
  require_bodies(model, N, function);
  require_size(U, 3 + 3 * N, 1, function, "U");
  require_size(W, 3 + 3 * N, 1, function, "W");
  // Written coefficient by coefficient: the 3-vectors and 3 x 3 blocks are too small for
  // packet arithmetic to pay.
  for (int k = 0; k < 3; ++k) {
    data.X[0](k) = U(k);
    data.V[0](k) = W(k);
    if constexpr (kHa) data.Hb[0](k) = Scalar(0);
  }
  if constexpr (kHa) {
    data.Q[0].setZero();
    data.P[0].setZero();
  }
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
    if constexpr (i > 0) {
      // A v, coefficient by coefficient
      const auto Av = [](const Matrix3<Scalar>& R, int k, const auto& v0, const auto& v1,
                         const auto& v2) -> Scalar {
        return R(k, 0) * v0 + R(k, 1) * v1 + R(k, 2) * v2;
      };
      const int p = model.bodies[i].parent;
      const Matrix3<Scalar>& Ap = data.A[p];
      const Vector3<Scalar>& wp = data.omega[p];
      // The joint on the parent: x_joint = X_p + A_p at, its velocity and centripetal part.
      const Vector3<MScalar>& at = model.joint_on_parent(i);
      const MScalar t0 = at(0), t1 = at(1), t2 = at(2);
      const Scalar wt0 = wp(1) * t2 - wp(2) * t1, wt1 = wp(2) * t0 - wp(0) * t2,
                   wt2 = wp(0) * t1 - wp(1) * t0;
      Scalar xj[3], vj[3];
      for (int k = 0; k < 3; ++k) {
        xj[k] = data.X[p](k) + Av(Ap, k, t0, t1, t2);
        vj[k] = data.V[p](k) + Av(Ap, k, wt0, wt1, wt2);
      }
      // Body i from its joint point r_i.
      const Vector3<MScalar>& r = model.bodies[i].r;
      const MScalar r0 = r(0), r1 = r(1), r2 = r(2);
      const Scalar wr0 = w1 * r2 - w2 * r1, wr1 = w2 * r0 - w0 * r2, wr2 = w0 * r1 - w1 * r0;
      for (int k = 0; k < 3; ++k) {
        data.X[i](k) = xj[k] - Av(A, k, r0, r1, r2);
        data.V[i](k) = vj[k] - Av(A, k, wr0, wr1, wr2);
      }
      if constexpr (kHa) {
        // Ha's blocks: Q_i = A_i r~_i, P_i = -A_p l~_i (l_i = at_i - r_p, or at_i on the root).
        set_mul_skew(data.Q[i], A, r0, r1, r2);
        if (p == 0) {
          set_mul_skew(data.P[i], Ap, MScalar(-t0), MScalar(-t1), MScalar(-t2));
        } else {
          const Vector3<MScalar>& rp = model.bodies[p].r;
          set_mul_skew(data.P[i], Ap, MScalar(rp(0) - t0), MScalar(rp(1) - t1),
                       MScalar(rp(2) - t2));
        }
        const Scalar b0 = wp(1) * wt2 - wp(2) * wt1, b1 = wp(2) * wt0 - wp(0) * wt2,
                     b2 = wp(0) * wt1 - wp(1) * wt0;
        const Scalar a0 = w1 * wr2 - w2 * wr1, a1 = w2 * wr0 - w0 * wr2, a2 = w0 * wr1 - w1 * wr0;
        for (int k = 0; k < 3; ++k) {
          const Scalar aj = data.Hb[p](k) + Av(Ap, k, b0, b1, b2);
          data.Hb[i](k) = aj - Av(A, k, a0, a1, a2);
        }
      }
    }
  });
}
}  // namespace detail

/// Fills A_i, X_i, V_i, Omega_i, the Ha blocks P, Q and Hb for the state (U, W). The model's
/// scalar MScalar may differ from the state's Scalar: a double model with an AD state keeps the
/// constants out of the derivative arithmetic.
template <typename MScalar, typename Scalar, int N, typename DU, typename DW>
void forward_kinematics(const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data,
                        const Eigen::MatrixBase<DU>& U, const Eigen::MatrixBase<DW>& W) {
  detail::tree_kinematics<true>(model, data, U, W);
}

/// Fills A_i, X_i, V_i, Omega_i (and the angles' sines and cosines) for the state (U, W), but
/// not P, Q and Hb: what positions, velocities, momenta and energies need, not the dynamics.
template <typename MScalar, typename Scalar, int N, typename DU, typename DW>
void position_kinematics(const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data,
                         const Eigen::MatrixBase<DU>& U, const Eigen::MatrixBase<DW>& W) {
  detail::tree_kinematics<false>(model, data, U, W);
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
Vector3<Scalar> toe_position(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data) {
  return data.X[0] + data.A[0] * model.bodies[0].r;
}

/// Toe velocity Hd' W (inertial, m/s).
template <typename Scalar, int N>
Vector3<Scalar> toe_velocity(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data) {
  return data.V[0] + data.A[0] * data.omega[0].cross(model.bodies[0].r);
}

/// Overwrites X_1 and V_1 so that the toe is at the origin and at rest (the contact constraint,
/// eq. 1, and its derivative).
template <typename MScalar, typename DU, typename DW>
void pin_toe(const ModelTpl<MScalar>& model, Eigen::MatrixBase<DU>& U, Eigen::MatrixBase<DW>& W) {
  using Scalar = typename DU::Scalar;
  detail::require_size(U, model.dof(), 1, "pin_toe", "U");
  detail::require_size(W, model.dof(), 1, "pin_toe", "W");
  const Matrix3<Scalar> A1 = attitude_matrix(U.template segment<3>(3));
  const Vector3<Scalar> r1 = model.bodies[0].r.template cast<Scalar>();
  const Vector3<Scalar> w1 = W.template segment<3>(3);
  U.template head<3>() = -A1 * r1;
  W.template head<3>() = -A1 * w1.cross(r1);
}

/// Ha (eq. 14) as a dense 6N x (3+3N) matrix: [V_1..V_N; Omega_1..Omega_N] = Ha W, with
/// V_i = V_1 + sum_c P_c Omega_parent(c) + Q_i Omega_i over the bodies c on the path from the root
/// to i. For inspection and tests; the algorithms use the blocks P, Q directly.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 6 * N, 3 + 3 * N> Ha_matrix(const ModelTpl<double>& model,
                                                  const DataTpl<Scalar, N>& data) {
  Eigen::Matrix<Scalar, 6 * N, 3 + 3 * N> Ha;
  Ha.setZero();
  for (int i = 0; i < N; ++i) {
    Ha.template block<3, 3>(3 * i, 0).setIdentity();
    for (int c = i; c > 0; c = model.bodies[c].parent)
      Ha.template block<3, 3>(3 * i, 3 + 3 * model.bodies[c].parent) = data.P[c];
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
Eigen::Matrix<Scalar, 3 + 3 * N, 3> Hd_matrix(const ModelTpl<Scalar>& model,
                                              const DataTpl<Scalar, N>& data) {
  Eigen::Matrix<Scalar, 3 + 3 * N, 3> Hd;
  Hd.setZero();
  Hd.template topRows<3>().setIdentity();
  Hd.template middleRows<3>(3) = skew(model.bodies[0].r) * data.A[0].transpose();
  return Hd;
}

/// He (eq. 18): Hd' dW/dt = He keeps the toe's acceleration zero, He = -A_1 Omega~_1^2 r_1.
template <typename MScalar, typename Scalar, int N>
Vector3<Scalar> He_vector(const ModelTpl<MScalar>& model, const DataTpl<Scalar, N>& data) {
  const Vector3<Scalar>& w = data.omega[0];
  const Vector3<Scalar> r1 = model.bodies[0].r.template cast<Scalar>();
  return -data.A[0] * w.cross(w.cross(r1));
}

/// Position of point k of the bodies' joints: k = 0 the toe (r_1), k = 1..N-1 the joint of body
/// k+1 to its parent (ankle, knee, hip for the paper's body), k = N the top of the last body
/// (s_N). Joints are computed on the parent, X_p + A_p at.
template <typename Scalar, int N>
Vector3<Scalar> chain_point(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data, int k) {
  if (k < 0 || k > N) throw std::out_of_range("chain_point: k must be in [0, N]");
  if (k == 0) return toe_position(model, data);
  if (k == N) return data.X[N - 1] + data.A[N - 1] * model.bodies[N - 1].s;
  const int p = model.bodies[k].parent;
  return data.X[p] + data.A[p] * model.joint_on_parent(k);
}

/// Velocity of chain_point k (inertial, m/s): V_b + A_b (Omega_b x p_b) for the point p_b on
/// body b.
template <typename Scalar, int N>
Vector3<Scalar> chain_point_velocity(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data,
                                     int k) {
  if (k < 0 || k > N) throw std::out_of_range("chain_point_velocity: k must be in [0, N]");
  const int b = k == 0 ? 0 : k == N ? N - 1 : model.bodies[k].parent;
  const Vector3<Scalar>& p = k == 0   ? model.bodies[0].r
                             : k == N ? model.bodies[N - 1].s
                                      : model.joint_on_parent(k);
  return data.V[b] + data.A[b] * data.omega[b].cross(p);
}

/// Toe acceleration (inertial, m/s^2) for the accelerations data.Wdot (solve_dynamics):
/// dV_1/dt + A_1 (dOmega_1/dt x r_1 + Omega_1 x (Omega_1 x r_1)); zero when the toe is pinned.
template <typename Scalar, int N>
Vector3<Scalar> toe_acceleration(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data) {
  const Vector3<Scalar>& w = data.omega[0];
  const Vector3<Scalar>& r1 = model.bodies[0].r;
  const Vector3<Scalar> dw = data.Wdot.template segment<3>(3);
  return data.Wdot.template head<3>() + data.A[0] * (dw.cross(r1) + w.cross(w.cross(r1)));
}

}  // namespace saltus
