#pragma once
// The musculotendons of a jump run (control.musculotendons, saltus/control/muscle_drive.hpp):
// their states after the body's in the CVODE state, their torques in place of the controller's
// on the joints they cross, their excitations from the controller's torques or the energising's
// table, and their rows and columns of the exact Jacobian.
// Included by the translation units that instantiate JumpRun<N>. Not installed.
#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>

#include "jump_run.hpp"

namespace saltus::detail {

// ---------------------------------------------------------------------------------------------
// Excitations and torques
// ---------------------------------------------------------------------------------------------

/// Every joint's pitch angle q = E_N' Theta from U (or its rate from W): joint_pitch_angle().
template <typename Scalar, int N>
Eigen::Matrix<Scalar, N, 1> joint_pitch_angles(const Eigen::Matrix<double, N, N>& EN,
                                               const VectorU<Scalar, N>& X) {
  Eigen::Matrix<Scalar, N, 1> q;
  for (int j = 0; j < N; ++j) q(j) = joint_pitch_angle(EN, j, X);
  return q;
}

/// Every joint's pitch torque E_N^-1 N from the link torques Nt: joint_pitch_torque().
template <typename Scalar, int N>
Eigen::Matrix<Scalar, N, 1> joint_pitch_torques(const Eigen::Matrix<double, N, N>& ENinv,
                                                const LinkTorques<Scalar, N>& Nt) {
  Eigen::Matrix<Scalar, N, 1> tau;
  for (int j = 0; j < N; ++j) tau(j) = joint_pitch_torque(ENinv, j, Nt);
  return tau;
}

template <int N>
double JumpRun<N>::pattern_excitation(int m, double t) const {
  constexpr double kFeedback = std::numeric_limits<double>::quiet_NaN();
  const EnergiseSpec& e = sc_.energise;
  // The table holds from the energising over the push-off, to its last row.
  if (e.type != EnergiseType::excitation_table || !energised_ || airborne() ||
      result_.summary.touchdown)
    return kFeedback;
  const Eigen::VectorXd& time = e.excitations.time;
  const double s = t - t_pulse_start_;
  if (s < 0 || s >= time(time.size() - 1)) return kFeedback;
  const std::string& name = drive_.muscles[static_cast<std::size_t>(m)].name;
  for (const MuscleExcitationColumn& column : e.excitations.muscles) {
    if (column.muscle != name) continue;
    Eigen::Index k = 0;
    while (k + 2 < time.size() && time(k + 1) <= s) ++k;
    const double share = (s - time(k)) / (time(k + 1) - time(k));
    return column.excitation(k) + share * (column.excitation(k + 1) - column.excitation(k));
  }
  return kFeedback;
}

template <int N>
template <typename Scalar>
void JumpRun<N>::drive_muscles(double t, const double* y, const VectorU<Scalar, N>& U,
                               const VectorU<Scalar, N>& W, ControllerOutputTpl<Scalar, N>& out,
                               MuscleValuesTpl<Scalar>* values, Scalar* rates) const {
  using Joints = Eigen::Matrix<Scalar, N, 1>;
  const Joints q = joint_pitch_angles(EN_pitch_, U), dq = joint_pitch_angles(EN_pitch_, W);
  // The controller's joint torques; on the joints the muscles drive, its range limits (the
  // joints' passive structures) act beside the muscles, and the rest is the muscles' demand.
  const Joints asked = joint_pitch_torques(Ejinv_[kPitch], out.N);
  Joints passive = Joints::Constant(Scalar(0.0));
  for (int j = 0; j < N; ++j) {
    const JointLimits& limits = plan_.limits[static_cast<std::size_t>(j)];
    if (drive_.driven[static_cast<std::size_t>(j)] && limits.has_range)
      passive(j) = range_torque(limits.range, q(j), dq(j));
  }
  const Joints demand = asked - passive;
  Joints tau = asked;
  for (int j = 0; j < N; ++j)
    if (drive_.driven[static_cast<std::size_t>(j)]) tau(j) = passive(j);
  Scalar fiber_power(0.0);
  const bool given = user_ && user_excites();
  for (int m = 0; m < drive_.size(); ++m) {
    // The run's own controller's excitation; or the feedback's, raised to the energising
    // table's where that is higher.
    Scalar e;
    if (given) {
      e = user_excitation(m, U, W);
    } else {
      const double pattern = pattern_excitation(m, t);
      e = feedback_excitation<Scalar>(drive_, m, demand);
      if (!std::isnan(pattern) && e < pattern) e = Scalar(pattern);
    }
    const int s = drive_.fiber_state[static_cast<std::size_t>(m)];
    const Scalar a(y[kStates + m]), l_M(s >= 0 ? y[kStates + s] : 0.0);
    values[m] = evaluate_muscle(drive_, m, q, dq, e, a, l_M, tau);
    rates[m] = values[m].activation_rate;
    if (s >= 0) rates[s] = values[m].unit.fiber_velocity;
    fiber_power += values[m].unit.fiber_power;
  }
  // The work integrals: the fibres' and the muscles' on the joints they drive.
  Scalar joint_power(0.0);
  for (int j = 0; j < N; ++j)
    if (drive_.driven[static_cast<std::size_t>(j)]) joint_power += (tau(j) - passive(j)) * dq(j);
  rates[drive_.states()] = fiber_power;
  rates[drive_.states() + 1] = joint_power;
  // N = E_N tau in pitch.
  const Joints change = tau - asked;
  LinkTorques<Scalar, N> delta = LinkTorques<Scalar, N>::Zero();
  delta.row(kPitch) = (EN_pitch_.template cast<Scalar>() * change).transpose();
  out.N += delta;
}

template <int N>
void JumpRun<N>::apply_muscles(double t, const double* y) {
  if (!has_muscles()) return;
  drive_muscles<double>(t, y, U_, W_, ctl_, muscle_values_.data(), muscle_rates_.data());
  ctl_.external_torque = external_torque(data_, ctl_.N);
}

template <int N>
void JumpRun<N>::init_muscle_states(double* y) {
  if (!has_muscles()) return;
  Vec15 U, W;
  get_state(y, U, W);
  forward_kinematics(model_, data_, U, W);
  actuate(Phase::squat, 0.0, plan_at(Phase::squat, 0.0), U, W, ctl_);
  // At rest under the feedback's excitations at the start.
  const Eigen::Matrix<double, N, 1> demand = joint_pitch_torques(Ejinv_[kPitch], ctl_.N);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMuscles, 1> e(drive_.size());
  for (int m = 0; m < drive_.size(); ++m)
    e(m) = user_ && user_excites() ? user_out_.excitations(m)
                                   : feedback_excitation<double>(drive_, m, demand);
  Eigen::Map<Eigen::VectorXd> z(y + kStates, drive_.states());
  const Eigen::Matrix<double, N, 1> q = joint_pitch_angles(EN_pitch_, U);
  try {
    resting_muscle_states(drive_, q, e, z);
  } catch (const std::domain_error& err) {
    throw ScenarioValueError(std::string("control.musculotendons: at the squat, ") + err.what());
  }
}

// ---------------------------------------------------------------------------------------------
// The exact Jacobian: the muscles' rows along [U; W] come from the AD passes (muscle_rows_ad);
// the columns of their states from a pass per muscle over its own states, the body's rows of
// them exactly: at a fixed state the body's rates are affine in the link torques.
// ---------------------------------------------------------------------------------------------

template <int N>
template <typename Ws>
void JumpRun<N>::muscle_rows_ad(const typename Ws::AD* rates, int first, double* J) const {
  const int rows = drive_.states() + 2;
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < Ws::kChunk; ++j) {
      const int col = Layout::state_index(Ws::column(first + j));
      J[std::size_t(col) * std::size_t(states_) + std::size_t(kStates + r)] =
          rates[r].derivatives()(j);
    }
}

template <int N>
void JumpRun<N>::muscle_columns(double t, const double* y, double* J) {
  using AD2 = Eigen::AutoDiffScalar<Eigen::Vector2d>;
  using Joints2 = Eigen::Matrix<AD2, N, 1>;
  const auto at = [&](int row, int col) -> double& {
    return J[std::size_t(col) * std::size_t(states_) + std::size_t(row)];
  };
  // The rates at the state, as rhs_cb gives them.
  if (!evaluate(t, y)) return;
  std::array<double, StateLayout<N>::kStates> f0{}, f1{};
  body_rates(y, f0.data());
  const LinkTorques<double, N> N0 = ctl_.N;
  const Eigen::Matrix<double, N, 1> q_d = joint_pitch_angles(EN_pitch_, U_);
  const Eigen::Matrix<double, N, 1> dq_d = joint_pitch_angles(EN_pitch_, W_);
  const Joints2 q = q_d.template cast<AD2>(), dq = dq_d.template cast<AD2>();
  for (int m = 0; m < drive_.size(); ++m) {
    // Muscle m over its activation (0) and fibre length (1).
    const int s = drive_.fiber_state[static_cast<std::size_t>(m)];
    const AD2 e(muscle_values_[static_cast<std::size_t>(m)].excitation);
    const AD2 a(y[kStates + m], 2, 0);
    const AD2 l_M(s >= 0 ? y[kStates + s] : 0.0, 2, 1);
    Joints2 tau = Joints2::Constant(AD2(0.0, Eigen::Vector2d::Zero()));
    const MuscleValuesTpl<AD2> v = evaluate_muscle(drive_, m, q, dq, e, a, l_M, tau);
    for (int k = 0; k < (s >= 0 ? 2 : 1); ++k) {
      const int col = kStates + (k == 0 ? m : s);
      Eigen::Matrix<double, N, 1> dtau;
      for (int j = 0; j < N; ++j) dtau(j) = tau(j).derivatives()(k);
      // The body's rows: its rates with the torques moved by the derivative, less those at N0.
      ctl_.N = N0;
      ctl_.N.row(kPitch) += (EN_pitch_ * dtau).transpose();
      dynamics_with(ctl_.N);
      body_rates(y, f1.data());
      for (int r = 0; r < kStates; ++r) at(r, col) = f1[static_cast<std::size_t>(r)] - f0[r];
      // The muscles' own rows.
      at(kStates + m, col) = v.activation_rate.derivatives()(k);
      if (s >= 0) at(kStates + s, col) = v.unit.fiber_velocity.derivatives()(k);
      at(kStates + drive_.states(), col) = v.unit.fiber_power.derivatives()(k);
      at(kStates + drive_.states() + 1, col) = dtau.dot(dq_d);
    }
  }
  // Leave the evaluation at the state.
  ctl_.N = N0;
  dynamics_with(ctl_.N);
}

}  // namespace saltus::detail
