#pragma once
// The scenario controller's command in each phase and its energising pulse's share over time,
// for the jump run and for ScenarioController alike. Not installed.

#include <algorithm>
#include <array>
#include <cmath>

#include "saltus/control/controller.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus::detail {

/// The share of the pulse's torques at t for a pulse started at t_start: its ramps up from the
/// start and down to its end (energise.rise, energise.fall), 1 between them and for a step.
inline double pulse_share(const EnergiseSpec& e, double t_start, double t) {
  const double t_end = t_start + e.width;
  double share = 1.0;
  if (e.rise > 0) share = std::min(share, (t - t_start) / e.rise);
  if (e.fall > 0) share = std::min(share, (t_end - t) / e.fall);
  return std::clamp(share, 0.0, 1.0);
}

/// The command of phase p for the segment starting at t: phase_command()'s, after a touchdown
/// the landing's in every phase (holding landing.posture, or else the touchdown's), and the
/// energising pulse's feed-forward from t_energise (NaN before) to the pulse's end. Ejinv holds
/// per axis the inverse of the single-joint pairs' block of E.
template <int N>
ControllerCommand segment_command(const Scenario& sc,
                                  const std::array<Eigen::Matrix<double, N, N>, 3>& Ejinv, Phase p,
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
  const auto type = sc.energise.type;
  if (is_pulse(type) && !std::isnan(t_energise) && t < t_energise + sc.energise.width) {
    const int P = c.muscles.pairs();
    cmd.feedforward = PairTorques::Zero(3, P);
    const Eigen::Matrix<double, N, 1> values = sc.energise.values;
    const Eigen::Matrix<double, N, 1> u = type == EnergiseType::pulse_joint
                                              ? values
                                              : Eigen::Matrix<double, N, 1>(Ejinv[kPitch] * values);
    cmd.feedforward.row(kPitch).template head<N>() = u.transpose();
  }
  return cmd;
}

}  // namespace saltus::detail
