#pragma once
// The scenario controller's command in each phase and its energising pulse's profile in time,
// for the jump run and for ScenarioController alike. Not installed.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "saltus/control/controller.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus::detail {

/// An energising pulse as pair torques (pitch, pairs 1..N) at its break times, linear between
/// them: a step is [0, width] at its torques, ramps add the rise's and the fall's ends, a table
/// has its rows. Time in s from the pulse's start; empty without a pulse.
template <int N>
struct PulseProfile {
  std::vector<double> time;
  std::vector<Eigen::Matrix<double, N, 1>> torque;

  bool empty() const { return time.empty(); }
  /// The absolute time of break k of a pulse started at t_start: the integration's stop times.
  double edge(double t_start, std::size_t k) const { return t_start + time[k]; }
  /// Whether the torques jump to zero at the pulse's end (its last torques are not zero).
  bool ends_in_step() const { return !empty() && !torque.back().isZero(0.0); }
};

/// The pulse of scenario sc, whose single-joint pairs' pitch block of E has the inverse
/// Ejinv_pitch (the link torques of pulse_link as pair torques).
template <int N>
PulseProfile<N> pulse_profile(const Scenario& sc, const Eigen::Matrix<double, N, N>& Ejinv_pitch) {
  using Torques = Eigen::Matrix<double, N, 1>;
  const EnergiseSpec& e = sc.energise;
  PulseProfile<N> profile;
  if (!is_pulse(e.type)) return profile;
  auto add = [&](double t, const Torques& u) {
    if (!profile.time.empty() && t <= profile.time.back()) return;  // a ramp of no time
    profile.time.push_back(t);
    profile.torque.push_back(u);
  };
  if (e.type == EnergiseType::pulse_table) {
    for (Eigen::Index k = 0; k < e.table.time.size(); ++k) {
      Torques u = Torques::Zero();
      for (const JointTorqueColumn& column : e.table.joints)
        u(joint_limit_index(sc, column.joint)) = column.torque(k);
      add(e.table.time(k), u);
    }
    return profile;
  }
  const Torques values = e.values;
  const Torques u = e.type == EnergiseType::pulse_joint ? values : Torques(Ejinv_pitch * values);
  add(0.0, e.rise > 0 ? Torques::Zero() : u);
  add(e.rise, u);
  add(e.width - e.fall, u);
  add(e.width, e.fall > 0 ? Torques::Zero() : u);
  return profile;
}

/// The command of phase p for the segment starting at t: phase_command()'s, after a touchdown
/// the landing's in every phase (holding landing.posture, or else the touchdown's), and the
/// energising pulse's feed-forward from t_energise (NaN before) to the pulse's end: the torques
/// of the profile's break at or before t, with the ramp to its next.
template <int N>
ControllerCommand segment_command(const Scenario& sc, const PulseProfile<N>& pulse, Phase p,
                                  double t, const TouchdownReport* touchdown, double t_energise) {
  const auto& c = sc.control;
  // After a touchdown every phase (a bounce in the air too) has the landing's command, holding
  // landing.posture or else the posture of the touchdown. Before one, contact is a push-off
  // whose toe slides: the push-off's command.
  ControllerCommand cmd = phase_command(sc, touchdown             ? Phase::contact
                                            : p == Phase::contact ? Phase::liftoff
                                                                  : p);
  if (touchdown) {
    cmd.internal_only = p == Phase::airborne && c.flight == FlightControl::internal;
    if (!sc.landing.posture)
      for (int i = 0; i < N; ++i) cmd.desired.col(i) = touchdown->U.template segment<3>(3 + 3 * i);
  }
  if (!pulse.empty() && !std::isnan(t_energise) &&
      t < pulse.edge(t_energise, pulse.time.size() - 1)) {
    std::size_t k = 0;
    while (k + 2 < pulse.time.size() && pulse.edge(t_energise, k + 1) <= t) ++k;
    const int P = c.muscles.pairs();
    cmd.feedforward = PairTorques::Zero(3, P);
    cmd.feedforward.row(kPitch).template head<N>() = pulse.torque[k].transpose();
    const Eigen::Matrix<double, N, 1> ramp = pulse.torque[k + 1] - pulse.torque[k];
    if (!ramp.isZero(0.0)) {
      cmd.feedforward_ramp = PairTorques::Zero(3, P);
      cmd.feedforward_ramp.row(kPitch).template head<N>() = ramp.transpose();
      cmd.ramp_start = pulse.edge(t_energise, k);
      cmd.ramp_length = pulse.time[k + 1] - pulse.time[k];
    }
  }
  return cmd;
}

}  // namespace saltus::detail
