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

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "saltus/control/joint_limits.hpp"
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
  /// Theta_desired, columns per body [roll, pitch, yaw] (rad); no columns: upright (zero).
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxBodies> desired;
  bool gravity_compensation = true;  ///< add Nc
  bool nc_pinned = true;             ///< Nc also balances the toe's support of the weight
  bool internal_only = false;        ///< drop external pairs and Nc (flight, "internal")
  /// Feed-forward pair torques (pulses), added to the feedback pair torques; may be empty.
  PairTorques feedforward;
  /// A linear ramp on top of the feed-forward: feedforward_ramp's pair torques times the share
  /// (t - ramp_start) / ramp_length, clamped to [0, 1], of ControllerPlanTpl::ramp_share(t).
  /// May be empty (no ramp).
  PairTorques feedforward_ramp;
  double ramp_start = 0.0, ramp_length = 0.0;  ///< s
  /// The limits of each joint's pitch torque (saltus/control/joint_limits.hpp), by the index of
  /// its single-joint pair (the joint of body c, c = 0 the toe pair); none by default.
  std::array<JointLimits, kMaxBodies> joint_limits{};
};

template <typename Scalar, int Bodies = 4>
struct ControllerOutputTpl {
  LinkTorques<Scalar, Bodies> N;    ///< link torques, body frames, N m
  LinkTorques<Scalar, Bodies> Nc;   ///< the gravity-compensation part of N, N m
  PairTorquesTpl<Scalar> u;         ///< pair torques (feedback + feed-forward), N m
  Vector3<Scalar> external_torque;  ///< sum_i A_i N_i: torque from outside the body, N m
  /// Bit c set where joint c's torque limit clamped its torque, or its range limit acted.
  std::uint32_t torque_limited = 0, range_limited = 0;
};
using ControllerOutput = ControllerOutputTpl<double>;

/// Nc = -(Ha'G)_rot, and with pinned also -(Hd Gamma_s)_rot with Gamma_s = -m g (the toe carries
/// the weight). With W_c the weight of the subtree rooted at c, (Ha'G)_j = sum_c P_c' W_c +
/// Q_j' G_j over the children c of j (generalized_forces without the velocity terms). Needs
/// forward_kinematics.
template <typename MScalar, typename Scalar, int N>
LinkTorques<Scalar, N> gravity_compensation_torques(const ModelTpl<MScalar>& model,
                                                    const DataTpl<Scalar, N>& data, bool pinned) {
  LinkTorques<Scalar, N> Nc;
  std::array<Vector3<MScalar>, N> weight;  // of each subtree: the model's
  for (int j = 0; j < N; ++j) weight[j] = model.bodies[j].mass * model.gravity;
  accumulate_subtrees(model, weight);
  // B' v for a state-dependent B and a constant v, coefficient by coefficient.
  const auto tmul = [](const Matrix3<Scalar>& B, const Vector3<MScalar>& v) {
    Vector3<Scalar> out;
    for (int k = 0; k < 3; ++k) out(k) = B(0, k) * v(0) + B(1, k) * v(1) + B(2, k) * v(2);
    return out;
  };
  for (int j = N - 1; j >= 0; --j) {
    Vector3<Scalar> n = Vector3<Scalar>::Zero();
    for (int c = j + 1; c < N; ++c)
      if (model.bodies[c].parent == j) n += tmul(data.P[c], weight[c]);
    if (j > 0) n += tmul(data.Q[j], Vector3<MScalar>(model.bodies[j].mass * model.gravity));
    Nc.col(j) = -n;
  }
  if (pinned) {
    // + r~_1 A_1' (weight): r_1 x (A_1' W)
    const Vector3<Scalar> a = tmul(data.A[0], weight[0]);
    const Vector3<MScalar>& r = model.bodies[0].r;
    Nc(0, 0) += r(1) * a(2) - r(2) * a(1);
    Nc(1, 0) += r(2) * a(0) - r(0) * a(2);
    Nc(2, 0) += r(0) * a(1) - r(1) * a(0);
  }
  return Nc;
}

/// The controller of one command in the form it is evaluated in. Per axis c the pair torques
/// and what they put on the bodies are linear in x_c = Theta_c + ratio Omega_c:
///   u_c = Gu_c x_c + u0_c,   [direct_c; reaction_c] = Y_c x_c + y0_c,
/// where direct_c(a) is the torque about body a's own axis c from the pairs whose most distal
/// body is a, and reaction_c(s) the torque that the pairs of span s = (a, b), a < b, put on body
/// a while acting about the axes of b (applied as A_a' A_b reaction(s) once all axes are summed).
/// Gu = -scale diag(gain) E', Y = R Gu with R routing each pair's torque E(a, k) u_k to its row,
/// and the offsets hold the feed-forward and -Theta_desired. External pairs are routed nowhere
/// under internal_only (their u is still reported). Build once per command; constant after.
template <int N>
struct ControllerPlanTpl {
  static constexpr int kMaxSpans = N * (N - 1) / 2;
  static constexpr int kRows = N + kMaxSpans;

  ControllerPlanTpl() = default;
  ControllerPlanTpl(const MusclesTpl<N>& muscles, const ControllerCommand& cmd) {
    build(muscles, cmd);
  }

  void build(const MusclesTpl<N>& muscles, const ControllerCommand& command) {
    pairs = muscles.pairs();
    const bool ff = command.feedforward.cols() == pairs;
    const bool ramped = command.feedforward_ramp.cols() == pairs;
    if (command.feedforward.cols() != 0 && !ff)
      throw std::invalid_argument("ControllerPlan: the feed-forward has " +
                                  std::to_string(command.feedforward.cols()) + " columns for " +
                                  std::to_string(pairs) + " pairs");
    if (command.feedforward_ramp.cols() != 0 && !ramped)
      throw std::invalid_argument("ControllerPlan: the feed-forward's ramp has " +
                                  std::to_string(command.feedforward_ramp.cols()) +
                                  " columns for " + std::to_string(pairs) + " pairs");
    if (ramped && !(command.ramp_length > 0))
      throw std::invalid_argument("ControllerPlan: a feed-forward ramp needs ramp_length > 0");
    ratio = command.velocity_gain_ratio;
    gravity_compensation = command.gravity_compensation && !command.internal_only;
    nc_pinned = command.nc_pinned;
    // The spans (a, b), numbered as met: b the most distal body with a moment arm, a every other.
    if (command.desired.cols() != 0 && command.desired.cols() != N)
      throw std::invalid_argument("ControllerPlan: Theta_desired has " +
                                  std::to_string(command.desired.cols()) + " columns for " +
                                  std::to_string(N) + " bodies");
    spans = 0;
    std::array<std::array<int, N>, N> span_of;
    for (auto& row : span_of) row.fill(-1);
    for (int c = 0; c < 3; ++c) {
      const auto& E = muscles.E[c];
      Eigen::Matrix<double, kMaxPairs, N> G = Eigen::Matrix<double, kMaxPairs, N>::Zero();
      Eigen::Matrix<double, kMaxPairs, 1> u0 = Eigen::Matrix<double, kMaxPairs, 1>::Zero();
      Eigen::Matrix<double, kMaxPairs, 1> uff = Eigen::Matrix<double, kMaxPairs, 1>::Zero();
      Eigen::Matrix<double, kRows, kMaxPairs> R = Eigen::Matrix<double, kRows, kMaxPairs>::Zero();
      const Eigen::Matrix<double, N, 1> desired =
          command.desired.cols() == 0
              ? Eigen::Matrix<double, N, 1>::Zero()
              : Eigen::Matrix<double, N, 1>(command.desired.row(c).transpose());
      for (int k = 0; k < pairs; ++k) {
        const double g = -command.gain_scale * muscles.gain[c](k);
        G.row(k) = g * E.col(k).transpose();
        u0(k) = -G.row(k).dot(desired) + (ff ? command.feedforward(c, k) : 0.0);
        uff(k) = ramped ? command.feedforward_ramp(c, k) : 0.0;
        if (command.internal_only && muscles.is_external(c, k)) continue;
        int b = -1;
        for (int a = N - 1; a >= 0; --a) {
          const double e = E(a, k);
          if (e == 0.0) continue;
          if (b < 0) {
            b = a;
            R(a, k) = e;
            continue;
          }
          if (span_of[a][b] < 0) {
            span_of[a][b] = spans;
            span[spans] = {a, b};
            ++spans;
          }
          R(N + span_of[a][b], k) = e;
        }
      }
      Gu[c] = G;
      this->u0[c] = u0;
      Y[c] = R * G;
      y0[c] = R * u0;
      this->uff[c] = uff;
      yff[c] = R * uff;
    }
    has_ramp = ramped && !command.feedforward_ramp.isZero(0.0);
    ramp_start = command.ramp_start;
    ramp_length = command.ramp_length;
    feedforward_scale = 0.0;
    // The joint limits, on the single-joint pairs' pitch torques.
    joint_stage = false;
    for (int j = 0; j < N; ++j) {
      limits[j] = command.joint_limits[j];
      joint_stage = joint_stage || limits[j].has_torque || limits[j].has_range;
    }
    if (joint_stage) {
      EN = muscles.single_joint_block(kPitch);
      ENinv = EN.inverse();
    }
  }

  int pairs = 0;
  double ratio = 0.25;
  bool gravity_compensation = true, nc_pinned = true;
  int spans = 0;
  std::array<std::array<int, 2>, kMaxSpans> span{};       ///< (a, b) of each span
  std::array<Eigen::Matrix<double, kMaxPairs, N>, 3> Gu;  ///< rows past pairs are zero
  std::array<Eigen::Matrix<double, kMaxPairs, 1>, 3> u0;
  std::array<Eigen::Matrix<double, kRows, N>, 3> Y;  ///< rows past N + spans are zero
  std::array<Eigen::Matrix<double, kRows, 1>, 3> y0;
  /// The command's feed-forward ramp (where a pair acts), added times feedforward_scale.
  std::array<Eigen::Matrix<double, kMaxPairs, 1>, 3> uff;
  std::array<Eigen::Matrix<double, kRows, 1>, 3> yff;
  bool has_ramp = false;
  double ramp_start = 0.0, ramp_length = 0.0;  ///< s
  /// The share of the ramp that acts now; 0 after build(). Set it to ramp_share(t).
  double feedforward_scale = 0.0;

  /// The ramp's share at time t: (t - ramp_start) / ramp_length within [0, 1]; 0 without one.
  double ramp_share(double t) const {
    if (!has_ramp) return 0.0;
    return std::clamp((t - ramp_start) / ramp_length, 0.0, 1.0);
  }
  /// Whether any joint has a limit; then each joint's, and the pitch block E_N of the
  /// single-joint pairs with its inverse (joint torques tau = E_N^-1 N, angles q = E_N' Theta).
  bool joint_stage = false;
  std::array<JointLimits, N> limits{};
  Eigen::Matrix<double, N, N> EN, ENinv;
};
using ControllerPlan = ControllerPlanTpl<4>;

/// Joint j's pitch angle q_j = E_N(:, j)' Theta from U, or its rate from W (E_N the single-joint
/// pairs' pitch block of E).
template <typename Scalar, int N>
Scalar joint_pitch_angle(const Eigen::Matrix<double, N, N>& EN, int j,
                         const VectorU<Scalar, N>& X) {
  Scalar q = EN(0, j) * X(3 + kPitch);
  for (int i = 1; i < N; ++i) q += EN(i, j) * X(3 + 3 * i + kPitch);
  return q;
}

/// Joint j's pitch torque tau_j = (E_N^-1 N)_j of the link torques Nt.
template <typename Scalar, int N>
Scalar joint_pitch_torque(const Eigen::Matrix<double, N, N>& ENinv, int j,
                          const LinkTorques<Scalar, N>& Nt) {
  Scalar tau = ENinv(j, 0) * Nt(kPitch, 0);
  for (int i = 1; i < N; ++i) tau += ENinv(j, i) * Nt(kPitch, i);
  return tau;
}

/// sum_i A_i N_i: the torque that the link torques Nt put on the body from outside it, inertial
/// axes (zero for pairs internal to the body).
template <typename Scalar, int N>
Vector3<Scalar> external_torque(const DataTpl<Scalar, N>& data, const LinkTorques<Scalar, N>& Nt) {
  Vector3<Scalar> sum = data.A[0] * Nt.col(0);
  for (int i = 1; i < N; ++i) sum += data.A[i] * Nt.col(i);
  return sum;
}

/// The joint limits of plan on out.N at (U, W): the joint torques tau = E_N^-1 N (pitch) clamped
/// to each joint's torque limit at its angle q = E_N' Theta and rate E_N' Omega (pitch), plus
/// its range limit's torque; then N = E_N tau. Marks the joints in out's bits.
template <typename Scalar, int N>
void limit_joint_torques(const ControllerPlanTpl<N>& plan, const VectorU<Scalar, N>& U,
                         const VectorU<Scalar, N>& W, ControllerOutputTpl<Scalar, N>& out) {
  Scalar tau[N], q[N], dq[N];
  for (int j = 0; j < N; ++j) {
    tau[j] = joint_pitch_torque(plan.ENinv, j, out.N);
    q[j] = joint_pitch_angle(plan.EN, j, U);
    dq[j] = joint_pitch_angle(plan.EN, j, W);
  }
  for (int j = 0; j < N; ++j) {
    const JointLimits& L = plan.limits[j];
    const std::uint32_t bit = std::uint32_t(1) << j;
    if (L.has_torque) {
      // Each direction's limit at the speed in that direction.
      if (tau[j] > 0) {
        const Scalar most = max_joint_torque(L.positive, q[j], dq[j]);
        if (tau[j] > most) {
          tau[j] = most;
          out.torque_limited |= bit;
        }
      } else {
        const Scalar most = max_joint_torque(L.negative, q[j], Scalar(-dq[j]));
        if (-tau[j] > most) {
          tau[j] = -most;
          out.torque_limited |= bit;
        }
      }
    }
    if (L.has_range) {
      const Scalar passive = range_torque(L.range, q[j], dq[j]);
      if (passive != 0.0) out.range_limited |= bit;
      tau[j] += passive;
    }
  }
  for (int i = 0; i < N; ++i) {
    Scalar n = plan.EN(i, 0) * tau[0];
    for (int j = 1; j < N; ++j) n += plan.EN(i, j) * tau[j];
    out.N(kPitch, i) = n;
  }
}

/// Evaluates the controller of plan at (U, W), whose kinematics data holds.
template <typename MScalar, typename Scalar, int N>
void controller_torques(const ModelTpl<MScalar>& model, const DataTpl<Scalar, N>& data,
                        const ControllerPlanTpl<N>& plan, const VectorU<Scalar, N>& U,
                        const VectorU<Scalar, N>& W, ControllerOutputTpl<Scalar, N>& out) {
  using Plan = ControllerPlanTpl<N>;
  const int P = plan.pairs, S = plan.spans;
  out.u.resize(3, P);
  std::array<Vector3<Scalar>, Plan::kMaxSpans> reaction;
  const double ramp = plan.has_ramp ? plan.feedforward_scale : 0.0;
  for (int c = 0; c < 3; ++c) {
    // The constant parts, with the feed-forward's ramp where it acts.
    const double* u0 = plan.u0[c].data();
    const double* y0 = plan.y0[c].data();
    Eigen::Matrix<double, kMaxPairs, 1> u0_ramped;
    Eigen::Matrix<double, Plan::kRows, 1> y0_ramped;
    if (ramp != 0.0) {
      u0_ramped = plan.u0[c] + ramp * plan.uff[c];
      y0_ramped = plan.y0[c] + ramp * plan.yff[c];
      u0 = u0_ramped.data();
      y0 = y0_ramped.data();
    }
    Scalar x[N];
    for (int i = 0; i < N; ++i) x[i] = U(3 + 3 * i + c) + plan.ratio * W(3 + 3 * i + c);
    const auto& G = plan.Gu[c];
    for (int k = 0; k < P; ++k) {
      Scalar u = u0[k] + G(k, 0) * x[0];
      for (int i = 1; i < N; ++i) u += G(k, i) * x[i];
      out.u(c, k) = u;
    }
    const auto& Y = plan.Y[c];
    const auto row = [&](int r) {
      Scalar v = y0[r] + Y(r, 0) * x[0];
      for (int i = 1; i < N; ++i) v += Y(r, i) * x[i];
      return v;
    };
    for (int a = 0; a < N; ++a) out.N(c, a) = row(a);
    for (int s = 0; s < S; ++s) reaction[s](c) = row(N + s);
  }
  for (int s = 0; s < S; ++s) {
    const int a = plan.span[s][0], b = plan.span[s][1];
    const Vector3<Scalar> t = data.A[b] * reaction[s];  // inertial
    out.N.col(a) += data.A[a].transpose() * t;
  }
  if (plan.gravity_compensation)
    out.Nc = gravity_compensation_torques(model, data, plan.nc_pinned);
  else
    out.Nc.setZero();
  out.N += out.Nc;
  out.torque_limited = out.range_limited = 0;
  if (plan.joint_stage) limit_joint_torques(plan, U, W, out);
  out.external_torque = external_torque(data, out.N);
}

/// Evaluates the controller at (U, W), whose kinematics data holds, building the command's
/// plan for this call; callers that evaluate one command often keep a ControllerPlanTpl. The
/// muscles may be sized at run time (Muscles) or for N.
template <typename MScalar, typename Scalar, int N, int M>
void controller_torques(const ModelTpl<MScalar>& model, const DataTpl<Scalar, N>& data,
                        const MusclesTpl<M>& muscles, const VectorU<Scalar, N>& U,
                        const VectorU<Scalar, N>& W, const ControllerCommand& cmd,
                        ControllerOutputTpl<Scalar, N>& out) {
  controller_torques(model, data, ControllerPlanTpl<N>(muscles, cmd), U, W, out);
}

/// The closed loop at (U, W): kinematics, controller torques and dynamics in one call (the toe
/// pinned or free). Returns data.Wdot; Gamma_1 is in data.Gamma1, the torques in out.
template <typename MScalar, typename Scalar, int N>
const typename DataTpl<Scalar, N>::VectorW& closed_loop_dynamics(
    const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data, const ControllerPlanTpl<N>& plan,
    const VectorU<Scalar, N>& U, const VectorU<Scalar, N>& W, Contact contact,
    ControllerOutputTpl<Scalar, N>& out) {
  forward_kinematics(model, data, U, W);
  controller_torques(model, data, plan, U, W, out);
  return solve_dynamics(model, data, out.N, contact);
}

/// The same, building the command's plan for this call (the muscles sized at run time or for N).
template <typename MScalar, typename Scalar, int N, int M>
const typename DataTpl<Scalar, N>::VectorW& closed_loop_dynamics(
    const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data, const MusclesTpl<M>& muscles,
    const VectorU<Scalar, N>& U, const VectorU<Scalar, N>& W, const ControllerCommand& cmd,
    Contact contact, ControllerOutputTpl<Scalar, N>& out) {
  return closed_loop_dynamics(model, data, ControllerPlanTpl<N>(muscles, cmd), U, W, contact, out);
}

}  // namespace saltus
