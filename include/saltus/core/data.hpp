#pragma once
/// DataTpl: every buffer the rigid-body algorithms write. One Data per thread; built from a model
/// once, then reused without allocation.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>

#include "saltus/core/model.hpp"

namespace saltus {

/// Generalised coordinates U = [X_1; Theta_1; ...; Theta_N] and velocities
/// W = [V_1; Omega_1; ...; Omega_N] (Omega_i in body-i coordinates): 3 + 3N each.
template <typename Scalar, int N>
using VectorU = Eigen::Matrix<Scalar, 3 + 3 * N, 1>;
/// Link torques N_i, one column per body, in body-i coordinates (N m).
template <typename Scalar, int N>
using LinkTorques = Eigen::Matrix<Scalar, 3, N>;
/// Forces on the bodies, one column per body, inertial frame (N).
template <typename Scalar, int N>
using BodyForces = Eigen::Matrix<Scalar, 3, N>;

template <typename Scalar, int N>
struct DataTpl {
  static constexpr int kDof = 3 + 3 * N;
  using MatrixW = Eigen::Matrix<Scalar, kDof, kDof>;
  using VectorW = Eigen::Matrix<Scalar, kDof, 1>;

  explicit DataTpl(const ModelTpl<Scalar, N>& /*model*/ = {}) {
    M.setZero();
    rhs.setZero();
    Wdot.setZero();
    Gamma1.setZero();
    for (auto& g : Gamma) g.setZero();
  }

  // --- kinematics (forward_kinematics) ---
  std::array<Matrix3<Scalar>, N> A;      ///< A_i: body i -> inertial
  std::array<Vector3<Scalar>, N> X;      ///< CoG positions X_i, m
  std::array<Vector3<Scalar>, N> V;      ///< CoG velocities V_i, m/s
  std::array<Vector3<Scalar>, N> omega;  ///< Omega_i, body-i coordinates, rad/s
  /// Blocks of Ha: V_i = V_1 + sum_{j<i} P_j Omega_j + Q_i Omega_i, with
  /// P_j = -A_j l~_j (l_1 = s_1, l_j = s_j - r_j) and Q_i = A_i r~_i (Q_1 = 0).
  std::array<Matrix3<Scalar>, N> P;
  std::array<Matrix3<Scalar>, N> Q;
  std::array<Vector3<Scalar>, N> Hb;  ///< Hb_i: centripetal part of dV_i/dt, m/s^2

  // --- dynamics ---
  MatrixW M;                         ///< M = Ha' J Ha (mass_matrix)
  VectorW rhs;                       ///< Ha'(f + N + G) - Ha' J Hb (generalized_forces)
  std::array<Vector3<Scalar>, N> F;  ///< G_i - m_i Hb_i, N
  Eigen::LLT<MatrixW> llt;           ///< Cholesky factor of M (impulses)
  /// The 3N x 3N system left for dOmega/dt once V_1 is eliminated (solve_dynamics), and its
  /// Cholesky factor.
  Eigen::Matrix<Scalar, 3 * N, 3 * N> M_reduced;
  Eigen::LLT<Eigen::Matrix<Scalar, 3 * N, 3 * N>> llt_reduced;
  VectorW Wdot;            ///< dW/dt
  Vector3<Scalar> Gamma1;  ///< Gamma_1: force of the ground on the toe, inertial, N
  /// Gamma_i, i = 1..N: force body i-1 exerts on body i at r_i (Gamma[0] = Gamma_1), inertial, N.
  std::array<Vector3<Scalar>, N> Gamma;
  std::array<Vector3<Scalar>, N> accel;  ///< CoG accelerations dV_i/dt (joint_forces), m/s^2
};

using Data = DataTpl<double, 4>;

}  // namespace saltus
