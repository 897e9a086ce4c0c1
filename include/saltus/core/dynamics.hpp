#pragma once
/// Forward dynamics of the chain in reduced coordinates (eq. 15):
///   M dW/dt = Ha'(f + N + G) - Ha' J Hb + Hd Gamma_1,   M = Ha' J Ha,
/// with the toe either pinned at the origin (contact: Hd' dW/dt = He solved alongside, eqs. 17-18)
/// or free (flight: Gamma_1 = 0). The sums over Ha's blocks use the chain structure, so no
/// 24 x 15 product is formed.

#include "saltus/core/kinematics.hpp"

namespace saltus {

/// Whether the toe is held at the origin.
enum class Contact { pinned, flight };

/// M = Ha' J Ha, from the blocks of Ha (needs forward_kinematics).
/// Blocks: M_00 = m I, M_0j = mu_j P_j + m_j Q_j, M_jj = J_j + mu_j P_j'P_j + m_j Q_j'Q_j and
/// M_jk = P_j' M_0k for j < k, where mu_j is the mass above body j.
template <typename Scalar, int N>
const typename DataTpl<Scalar, N>::MatrixW& mass_matrix(const ModelTpl<Scalar, N>& model,
                                                        DataTpl<Scalar, N>& data) {
  auto& M = data.M;
  Scalar mu(0);  // mass above body j
  for (int j = N - 1; j >= 0; --j) {
    const auto& b = model.bodies[j];
    const Matrix3<Scalar>& P = data.P[j];
    const Matrix3<Scalar>& Q = data.Q[j];
    Matrix3<Scalar> Mjj = b.inertia.asDiagonal();
    Mjj.noalias() += mu * (P.transpose() * P);
    Matrix3<Scalar> M0j = mu * P;
    if (j > 0) {
      Mjj.noalias() += b.mass * (Q.transpose() * Q);
      M0j.noalias() += b.mass * Q;
    }
    M.template block<3, 3>(3 + 3 * j, 3 + 3 * j) = Mjj;
    M.template block<3, 3>(0, 3 + 3 * j) = M0j;
    M.template block<3, 3>(3 + 3 * j, 0) = M0j.transpose();
    mu += b.mass;
  }
  M.template block<3, 3>(0, 0) = mu * Matrix3<Scalar>::Identity();
  for (int j = 0; j < N; ++j)
    for (int k = j + 1; k < N; ++k) {
      const Matrix3<Scalar> Mjk = data.P[j].transpose() * M.template block<3, 3>(0, 3 + 3 * k);
      M.template block<3, 3>(3 + 3 * j, 3 + 3 * k) = Mjk;
      M.template block<3, 3>(3 + 3 * k, 3 + 3 * j) = Mjk.transpose();
    }
  return M;
}

/// rhs = Ha'(f + N + G) - Ha' J Hb, with f_i = -Omega_i x J_i Omega_i, G_i = m_i g, and N_i the
/// link torques (body-i coordinates). Needs forward_kinematics.
template <typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& generalized_forces(const ModelTpl<Scalar, N>& model,
                                                               DataTpl<Scalar, N>& data,
                                                               const Eigen::MatrixBase<DN>& Ni) {
  detail::require_size(Ni, 3, N, "generalized_forces", "the link torques N_i");
  Vector3<Scalar> above = Vector3<Scalar>::Zero();  // sum of F_i over the bodies above j
  for (int j = N - 1; j >= 0; --j) {
    const auto& b = model.bodies[j];
    data.F[j] = b.mass * (model.gravity - data.Hb[j]);
    const Vector3<Scalar>& w = data.omega[j];
    const Vector3<Scalar> Jw = b.inertia.cwiseProduct(w);
    Vector3<Scalar> rj = -w.cross(Jw) + Ni.col(j);
    rj.noalias() += data.P[j].transpose() * above;
    if (j > 0) rj.noalias() += data.Q[j].transpose() * data.F[j];
    data.rhs.template segment<3>(3 + 3 * j) = rj;
    above += data.F[j];
  }
  data.rhs.template head<3>() = above;
  return data.rhs;
}

/// dW/dt (and Gamma_1 when pinned) for the state whose kinematics data already holds
/// (forward_kinematics), under link torques N_i (3 x N, body frames). Returns data.Wdot.
///
/// Both modes solve a 3N x 3N system for the angular accelerations, eliminating V_1:
/// - flight: M_00 = m I, so dOmega/dt solves (M_ww - M_w0 M_0w / m) dOmega/dt = rhs_w - M_w0
/// rhs_0/m
///   and dV_1/dt = (rhs_0 - M_0w dOmega/dt) / m;
/// - contact: the pin gives V_1 = B Omega_1 with B = A_1 r~_1, so W = T Omega and
///   dV_1/dt = B dOmega_1/dt + He. Since T' Hd = 0, Gamma_1 drops out of T'(M dW/dt - rhs) = 0,
///   leaving (T' M T) dOmega/dt = T'(rhs - M [He; 0]); then Gamma_1 = (M dW/dt - rhs)_0. This is
///   the 18 x 18 system [M, -Hd; Hd', 0][dW/dt; Gamma_1] = [rhs; He] of eqs. 15-18, solved exactly.
template <typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& solve_dynamics(const ModelTpl<Scalar, N>& model,
                                                           DataTpl<Scalar, N>& data,
                                                           const Eigen::MatrixBase<DN>& Ni,
                                                           Contact contact) {
  constexpr int kW = 3 * N;
  mass_matrix(model, data);
  generalized_forces(model, data, Ni);
  const Scalar m = model.total_mass();
  const auto& M = data.M;
  const auto M0w = M.template block<3, kW>(0, 3);  // = M_w0'
  const auto Mww = M.template block<kW, kW>(3, 3);
  const Vector3<Scalar> rhs0 = data.rhs.template head<3>();
  auto& Mr = data.M_reduced;
  Eigen::Matrix<Scalar, kW, 1> rr;
  if (contact == Contact::flight) {
    Mr = Mww;
    Mr.noalias() -= (M0w.transpose() * M0w) / m;
    rr = data.rhs.template tail<kW>();
    rr.noalias() -= M0w.transpose() * rhs0 / m;
  } else {
    const Matrix3<Scalar> B = data.A[0] * skew(model.bodies[0].r);
    const Vector3<Scalar> He = He_vector(model, data);
    const Eigen::Matrix<Scalar, 3, kW> BtM0w = B.transpose() * M0w;
    Mr = Mww;
    Mr.template topRows<3>() += BtM0w;
    Mr.template leftCols<3>() += BtM0w.transpose();
    Mr.template topLeftCorner<3, 3>().noalias() += m * (B.transpose() * B);
    rr = data.rhs.template tail<kW>();
    rr.noalias() -= M0w.transpose() * He;
    rr.template head<3>().noalias() += B.transpose() * (rhs0 - m * He);
    data.llt_reduced.compute(Mr);
    data.Wdot.template tail<kW>() = data.llt_reduced.solve(rr);
    Vector3<Scalar> v1dot = He;
    v1dot.noalias() += B * data.Wdot.template segment<3>(3);
    data.Wdot.template head<3>() = v1dot;
    data.Gamma1 = m * v1dot - rhs0;
    data.Gamma1.noalias() += M0w * data.Wdot.template tail<kW>();
    return data.Wdot;
  }
  data.llt_reduced.compute(Mr);
  data.Wdot.template tail<kW>() = data.llt_reduced.solve(rr);
  Vector3<Scalar> v1dot = rhs0;
  v1dot.noalias() -= M0w * data.Wdot.template tail<kW>();
  data.Wdot.template head<3>() = v1dot / m;
  data.Gamma1.setZero();
  return data.Wdot;
}

/// dW/dt (and Gamma_1 when pinned) for the state (U, W) under link torques N_i (3 x N, body
/// frames): forward_kinematics followed by solve_dynamics. Returns data.Wdot.
template <typename Scalar, int N, typename DU, typename DW, typename DN>
const typename DataTpl<Scalar, N>::VectorW& forward_dynamics(
    const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data, const Eigen::MatrixBase<DU>& U,
    const Eigen::MatrixBase<DW>& W, const Eigen::MatrixBase<DN>& Ni, Contact contact) {
  forward_kinematics(model, data, U, W);
  return solve_dynamics(model, data, Ni, contact);
}

/// Internal joint forces Gamma_2..Gamma_N and the CoG accelerations, from the free-body
/// translational equations m_i dV_i/dt = G_i + Gamma_i - Gamma_{i+1}. Needs forward_dynamics.
template <typename Scalar, int N>
void joint_forces(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  const Vector3<Scalar> a1 = data.Wdot.template head<3>();
  Vector3<Scalar> chain = a1;  // dV_1/dt + sum_{j<i} P_j dOmega_j/dt
  data.Gamma[0] = data.Gamma1;
  for (int i = 0; i < N; ++i) {
    const auto wd = data.Wdot.template segment<3>(3 + 3 * i);
    data.accel[i] = chain + data.Hb[i];
    if (i > 0) data.accel[i].noalias() += data.Q[i] * wd;
    chain.noalias() += data.P[i] * wd;
    if (i + 1 < N)
      data.Gamma[i + 1] = data.Gamma[i] + model.bodies[i].mass * (model.gravity - data.accel[i]);
  }
}

}  // namespace saltus
