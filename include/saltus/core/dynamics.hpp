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
/// (forward_kinematics), under link torques N_i (3 x N, body frames). In contact the 18 x 18
/// system [M, -Hd; Hd', 0][dW/dt; Gamma_1] = [rhs; He] is solved through the Schur complement
/// S = Hd' M^-1 Hd. Returns data.Wdot.
template <typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& solve_dynamics(const ModelTpl<Scalar, N>& model,
                                                           DataTpl<Scalar, N>& data,
                                                           const Eigen::MatrixBase<DN>& Ni,
                                                           Contact contact) {
  mass_matrix(model, data);
  generalized_forces(model, data, Ni);
  data.llt.compute(data.M);
  data.Wdot = data.llt.solve(data.rhs);
  if (contact == Contact::flight) {
    data.Gamma1.setZero();
    return data.Wdot;
  }
  const Matrix3<Scalar> r1A1t = skew(model.bodies[0].r) * data.A[0].transpose();  // Hd rows 3..5
  Eigen::Matrix<Scalar, 3 + 3 * N, 3> Hd;
  Hd.setZero();
  Hd.template topRows<3>().setIdentity();
  Hd.template middleRows<3>(3) = r1A1t;
  data.MinvHd = data.llt.solve(Hd);
  data.S = data.MinvHd.template topRows<3>();
  data.S.noalias() += r1A1t.transpose() * data.MinvHd.template middleRows<3>(3);
  Vector3<Scalar> resid = He_vector(model, data) - data.Wdot.template head<3>();
  resid.noalias() -= r1A1t.transpose() * data.Wdot.template segment<3>(3);
  data.Gamma1 = data.S.llt().solve(resid);
  data.Wdot.noalias() += data.MinvHd * data.Gamma1;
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
