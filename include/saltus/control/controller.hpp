#pragma once
/// The paper's controller (eq. 3): link torques
///   N = -K (Theta - Theta_desired) - L Omega + Nc + feed-forward,
/// produced by muscle pairs. Pair k's torque per axis c is
///   u_ck = -scale gain_ck [E_c' (Theta_c - Theta_desired_c) + ratio E_c' Omega_c]_k + ff_ck,
/// so that in a pure pitch motion N_c = E_c u_c = -K (Theta - Theta_desired) - L Omega exactly.
/// A pair acts about the axes of its most distal body b and pulls back on every other body a it
/// spans with the same torque in the inertial frame (E_c(a,k) A_a' A_b e_c): internal pairs
/// (columns of E summing to zero) never push on the body as a whole, in 3-D too.
/// Nc holds a posture against gravity; it and the external pairs (the toe pair) act from
/// outside the body, which is reported as the external torque.

#include "saltus/control/muscles.hpp"
#include "saltus/core/dynamics.hpp"

namespace saltus {

/// Pair torques per axis: rows [roll, pitch, yaw], one column per pair, N m.
using PairTorques = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxPairs>;

struct ControllerCommand {
  double gain_scale = 1.0;            ///< multiplies every co-activation gain
  double velocity_gain_ratio = 0.25;  ///< L = ratio K
  Eigen::Matrix<double, 3, 4> desired = Eigen::Matrix<double, 3, 4>::Zero();  ///< Theta_desired
  bool gravity_compensation = true;                                           ///< add Nc
  bool nc_pinned = true;       ///< Nc also balances the toe's support of the weight
  bool internal_only = false;  ///< drop external pairs and Nc (flight, "internal")
  /// Feed-forward pair torques (pulses), added to the feedback pair torques; may be empty.
  PairTorques feedforward;
};

struct ControllerOutput {
  LinkTorques<double, 4> N;         ///< link torques, body frames, N m
  LinkTorques<double, 4> Nc;        ///< the gravity-compensation part of N, N m
  PairTorques u;                    ///< pair torques (feedback + feed-forward), N m
  Eigen::Vector3d external_torque;  ///< sum_i A_i N_i: torque from outside the body, N m
};

/// Nc = -(Ha'G)_rot, and with pinned also -(Hd Gamma_s)_rot with Gamma_s = -m g (the toe carries
/// the weight). Needs forward_kinematics.
template <int N>
LinkTorques<double, N> gravity_compensation_torques(const ModelTpl<double, N>& model,
                                                    const DataTpl<double, N>& data, bool pinned) {
  LinkTorques<double, N> Nc;
  Vector3<double> above = Vector3<double>::Zero();
  for (int j = N - 1; j >= 0; --j) {
    const Vector3<double> Gj = model.bodies[j].mass * model.gravity;
    Vector3<double> n = data.P[j].transpose() * above;
    if (j > 0) n += data.Q[j].transpose() * Gj;
    Nc.col(j) = -n;
    above += Gj;
  }
  if (pinned) Nc.col(0) += skew(model.bodies[0].r) * data.A[0].transpose() * above;
  return Nc;
}

/// Evaluates the controller at (U, W), whose kinematics data holds.
template <int N>
void controller_torques(const ModelTpl<double, N>& model, const DataTpl<double, N>& data,
                        const MusclesTpl<N>& muscles, const VectorU<double, N>& U,
                        const VectorU<double, N>& W, const ControllerCommand& cmd,
                        ControllerOutput& out) {
  static_assert(N == 4, "ControllerOutput is laid out for the four-body chain");
  const int P = muscles.pairs();
  out.u.resize(3, P);
  out.N.setZero();
  for (int c = 0; c < 3; ++c) {
    Eigen::Matrix<double, N, 1> dtheta, omega;
    for (int i = 0; i < N; ++i) {
      dtheta(i) = U(3 + 3 * i + c) - cmd.desired(c, i);
      omega(i) = W(3 + 3 * i + c);
    }
    const auto& E = muscles.E[c];
    for (int k = 0; k < P; ++k) {
      const double stretch = E.col(k).dot(dtheta) + cmd.velocity_gain_ratio * E.col(k).dot(omega);
      double u = -cmd.gain_scale * muscles.gain[c](k) * stretch;
      if (cmd.feedforward.cols() == P) u += cmd.feedforward(c, k);
      out.u(c, k) = u;
      if (u == 0.0 || (cmd.internal_only && muscles.is_external(c, k))) continue;
      int b = N - 1;
      while (b >= 0 && E(b, k) == 0.0) --b;
      if (b < 0) continue;
      const Vector3<double> axis_W = data.A[b].col(c);  // pair axis, inertial
      for (int a = 0; a <= b; ++a) {
        if (E(a, k) == 0.0) continue;
        if (a == b)
          out.N(c, a) += E(a, k) * u;
        else
          out.N.col(a) += E(a, k) * u * (data.A[a].transpose() * axis_W);
      }
    }
  }
  if (cmd.gravity_compensation && !cmd.internal_only)
    out.Nc = gravity_compensation_torques(model, data, cmd.nc_pinned);
  else
    out.Nc.setZero();
  out.N += out.Nc;
  out.external_torque.setZero();
  for (int i = 0; i < N; ++i) out.external_torque += data.A[i] * out.N.col(i);
}

/// The closed loop at (U, W): kinematics, controller torques and dynamics in one call (the toe
/// pinned or free). Returns data.Wdot; Gamma_1 is in data.Gamma1, the torques in out.
template <int N>
const typename DataTpl<double, N>::VectorW& closed_loop_dynamics(
    const ModelTpl<double, N>& model, DataTpl<double, N>& data, const MusclesTpl<N>& muscles,
    const VectorU<double, N>& U, const VectorU<double, N>& W, const ControllerCommand& cmd,
    Contact contact, ControllerOutput& out) {
  forward_kinematics(model, data, U, W);
  controller_torques(model, data, muscles, U, W, cmd, out);
  return solve_dynamics(model, data, out.N, contact);
}

}  // namespace saltus
