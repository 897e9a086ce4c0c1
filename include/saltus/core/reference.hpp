#pragma once
/// The plain versions of the dynamics, written from the definition with dense matrices: the 6N
/// free-body equations projected through Ha (eq. 14) and Hb to the 3 + 3N coordinates,
///   M = Ha' J Ha,   rhs = Ha'(f + N + G) - Ha' J Hb,
/// and the contact solved as the (3 + 3N + 3)-square system of eqs. 15-18. dynamics.hpp computes
/// the same with the tree's blocks and no dense product; the tests hold one against the other.
/// Slow and allocation-free only by accident: for tests and for reading, not for simulation.

#include <Eigen/Dense>

#include "saltus/core/dynamics.hpp"

namespace saltus::reference {

/// J: the 6N x 6N free-body inertia, diag(m_1 I, ..., m_N I, J_1, ..., J_N) (body frames).
template <int N>
Eigen::Matrix<double, 6 * N, 6 * N> free_body_inertia(const Model& model) {
  Eigen::Matrix<double, 6 * N, 6 * N> J = Eigen::Matrix<double, 6 * N, 6 * N>::Zero();
  for (int i = 0; i < N; ++i) {
    J.template block<3, 3>(3 * i, 3 * i) = model.bodies[i].mass * Eigen::Matrix3d::Identity();
    J.template block<3, 3>(3 * N + 3 * i, 3 * N + 3 * i) = model.bodies[i].inertia.asDiagonal();
  }
  return J;
}

/// The free-body forces f + N + G: [m_i g; -Omega_i x J_i Omega_i + N_i] (needs
/// forward_kinematics).
template <int N>
Eigen::Matrix<double, 6 * N, 1> free_body_forces(const Model& model, const DataTpl<double, N>& data,
                                                 const LinkTorques<double, N>& Ni) {
  Eigen::Matrix<double, 6 * N, 1> F;
  for (int i = 0; i < N; ++i) {
    const auto& b = model.bodies[i];
    const Eigen::Vector3d& w = data.omega[i];
    F.template segment<3>(3 * i) = b.mass * model.gravity;
    F.template segment<3>(3 * N + 3 * i) = -w.cross(b.inertia.cwiseProduct(w)) + Ni.col(i);
  }
  return F;
}

/// M = Ha' J Ha (needs forward_kinematics).
template <int N>
Eigen::Matrix<double, 3 + 3 * N, 3 + 3 * N> mass_matrix(const Model& model,
                                                        const DataTpl<double, N>& data) {
  const auto Ha = Ha_matrix(model, data);
  return Ha.transpose() * free_body_inertia<N>(model) * Ha;
}

/// rhs = Ha'(f + N + G) - Ha' J Hb (needs forward_kinematics).
template <int N>
Eigen::Matrix<double, 3 + 3 * N, 1> generalized_forces(const Model& model,
                                                       const DataTpl<double, N>& data,
                                                       const LinkTorques<double, N>& Ni) {
  const auto Ha = Ha_matrix(model, data);
  return Ha.transpose() *
         (free_body_forces<N>(model, data, Ni) - free_body_inertia<N>(model) * Hb_vector(data));
}

/// dW/dt and Gamma_1 from eqs. 15-18, [M, -Hd; Hd', 0] [dW/dt; Gamma_1] = [rhs; He] (pinned), or
/// M dW/dt = rhs (flight), by a pivoted LU of the whole system (needs forward_kinematics).
template <int N>
std::pair<VectorU<double, N>, Eigen::Vector3d> forward_dynamics(const Model& model,
                                                                const DataTpl<double, N>& data,
                                                                const LinkTorques<double, N>& Ni,
                                                                Contact contact) {
  constexpr int D = 3 + 3 * N;
  const auto M = mass_matrix<N>(model, data);
  const auto rhs = generalized_forces<N>(model, data, Ni);
  if (contact == Contact::flight) return {M.partialPivLu().solve(rhs), Eigen::Vector3d::Zero()};
  const auto Hd = Hd_matrix(model, data);
  Eigen::Matrix<double, D + 3, D + 3> K = Eigen::Matrix<double, D + 3, D + 3>::Zero();
  K.template topLeftCorner<D, D>() = M;
  K.template topRightCorner<D, 3>() = -Hd;
  K.template bottomLeftCorner<3, D>() = Hd.transpose();
  Eigen::Matrix<double, D + 3, 1> b;
  b.template head<D>() = rhs;
  b.template tail<3>() = He_vector(model, data);
  const Eigen::Matrix<double, D + 3, 1> x = K.partialPivLu().solve(b);
  return {x.template head<D>(), x.template tail<3>()};
}

}  // namespace saltus::reference
