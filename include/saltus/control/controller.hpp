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
///
/// Everything is templated on the scalar (double, Eigen::AutoDiffScalar, ...); the command and
/// the muscles (gains, E, Theta_desired, feed-forward) are constants in double. Which terms are
/// evaluated depends only on E and the command's flags, never on the state, so the torques are
/// a smooth function of (U, W).

#include <array>

#include "saltus/control/muscles.hpp"
#include "saltus/core/dynamics.hpp"

namespace saltus {

/// Pair torques per axis: rows [roll, pitch, yaw], one column per pair, N m.
template <typename Scalar>
using PairTorquesTpl = Eigen::Matrix<Scalar, 3, Eigen::Dynamic, 0, 3, kMaxPairs>;
using PairTorques = PairTorquesTpl<double>;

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

template <typename Scalar>
struct ControllerOutputTpl {
  LinkTorques<Scalar, 4> N;         ///< link torques, body frames, N m
  LinkTorques<Scalar, 4> Nc;        ///< the gravity-compensation part of N, N m
  PairTorquesTpl<Scalar> u;         ///< pair torques (feedback + feed-forward), N m
  Vector3<Scalar> external_torque;  ///< sum_i A_i N_i: torque from outside the body, N m
};
using ControllerOutput = ControllerOutputTpl<double>;

/// Nc = -(Ha'G)_rot, and with pinned also -(Hd Gamma_s)_rot with Gamma_s = -m g (the toe carries
/// the weight). Needs forward_kinematics.
template <typename MScalar, typename Scalar, int N>
LinkTorques<Scalar, N> gravity_compensation_torques(const ModelTpl<MScalar, N>& model,
                                                    const DataTpl<Scalar, N>& data, bool pinned) {
  LinkTorques<Scalar, N> Nc;
  Vector3<MScalar> above = Vector3<MScalar>::Zero();  // the weight above body j: the model's
  // B' v for a state-dependent B and a constant v, coefficient by coefficient.
  const auto tmul = [](const Matrix3<Scalar>& B, const Vector3<MScalar>& v) {
    Vector3<Scalar> out;
    for (int k = 0; k < 3; ++k) out(k) = B(0, k) * v(0) + B(1, k) * v(1) + B(2, k) * v(2);
    return out;
  };
  for (int j = N - 1; j >= 0; --j) {
    const Vector3<MScalar> Gj = model.bodies[j].mass * model.gravity;
    Vector3<Scalar> n = tmul(data.P[j], above);
    if (j > 0) n += tmul(data.Q[j], Gj);
    Nc.col(j) = -n;
    above += Gj;
  }
  if (pinned) {
    // + r~_1 A_1' (weight): r_1 x (A_1' above)
    const Vector3<Scalar> a = tmul(data.A[0], above);
    const Vector3<MScalar>& r = model.bodies[0].r;
    Nc(0, 0) += r(1) * a(2) - r(2) * a(1);
    Nc(1, 0) += r(2) * a(0) - r(0) * a(2);
    Nc(2, 0) += r(0) * a(1) - r(1) * a(0);
  }
  return Nc;
}

/// Evaluates the controller at (U, W), whose kinematics data holds.
template <typename MScalar, typename Scalar, int N>
void controller_torques(const ModelTpl<MScalar, N>& model, const DataTpl<Scalar, N>& data,
                        const MusclesTpl<N>& muscles, const VectorU<Scalar, N>& U,
                        const VectorU<Scalar, N>& W, const ControllerCommand& cmd,
                        ControllerOutputTpl<Scalar>& out) {
  static_assert(N == 4, "ControllerCommand and ControllerOutput are laid out for four bodies");
  const int P = muscles.pairs();
  const bool feedforward = cmd.feedforward.cols() == P;
  out.u.resize(3, P);
  out.N.setZero();
  // reaction[a][b]: the torques, axis by axis, that pairs acting about the axes of body b put on
  // body a (E(a,k) u summed over the pairs), applied as A_a' A_b reaction[a][b] once all axes
  // are summed.
  std::array<std::array<Vector3<Scalar>, N>, N> reaction;
  std::array<std::array<bool, N>, N> spans{};
  for (int c = 0; c < 3; ++c) {
    Eigen::Matrix<Scalar, N, 1> dtheta, omega;
    for (int i = 0; i < N; ++i) {
      dtheta(i) = U(3 + 3 * i + c) - cmd.desired(c, i);
      omega(i) = W(3 + 3 * i + c);
    }
    const auto& E = muscles.E[c];
    for (int k = 0; k < P; ++k) {
      const Scalar stretch = E.col(k).dot(dtheta) + cmd.velocity_gain_ratio * E.col(k).dot(omega);
      Scalar u = -cmd.gain_scale * muscles.gain[c](k) * stretch;
      if (feedforward) u += cmd.feedforward(c, k);
      out.u(c, k) = u;
      if (cmd.internal_only && muscles.is_external(c, k)) continue;
      // One pass from the distal end: the first body with a moment arm is b, whose axis c the
      // pair acts about; the others get E(a,k) u A_a' A_b e_c.
      int b = -1;
      for (int a = N - 1; a >= 0; --a) {
        const double e = E(a, k);
        if (e == 0.0) continue;
        const Scalar f = e * u;
        if (b < 0) {
          b = a;
          out.N(c, a) += f;
        } else {
          if (!spans[a][b]) {
            spans[a][b] = true;
            reaction[a][b].setZero();
          }
          reaction[a][b](c) += f;
        }
      }
    }
  }
  for (int a = 0; a < N; ++a)
    for (int b = 0; b < N; ++b) {
      if (!spans[a][b]) continue;
      const Vector3<Scalar> t = data.A[b] * reaction[a][b];  // inertial
      out.N.col(a) += data.A[a].transpose() * t;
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
template <typename MScalar, typename Scalar, int N>
const typename DataTpl<Scalar, N>::VectorW& closed_loop_dynamics(
    const ModelTpl<MScalar, N>& model, DataTpl<Scalar, N>& data, const MusclesTpl<N>& muscles,
    const VectorU<Scalar, N>& U, const VectorU<Scalar, N>& W, const ControllerCommand& cmd,
    Contact contact, ControllerOutputTpl<Scalar>& out) {
  forward_kinematics(model, data, U, W);
  controller_torques(model, data, muscles, U, W, cmd, out);
  return solve_dynamics(model, data, out.N, contact);
}

}  // namespace saltus
