#pragma once
/// A jump scenario: everything one run needs, as plain data. Built in code or read from YAML
/// (saltus/io/scenario_yaml.hpp).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "saltus/control/muscles.hpp"
#include "saltus/core/attitude.hpp"
#include "saltus/core/model.hpp"
#include "saltus/core/squat.hpp"

namespace saltus {

/// How the torques Nc that hold the posture against gravity are computed.
enum class GravityCompensation {
  pinned,   ///< Nc = -(Ha'G)_rot - (Hd Gamma_s)_rot, Gamma_s = weight upward: a held squat is exact
  literal,  ///< Nc = -(Ha'G)_rot, the paper's Nc = -Gr
  none,
};

/// What the controller does in the air.
enum class FlightControl {
  paper,     ///< the same controller as in contact (pair 1 and Nc act on nothing physical)
  internal,  ///< only torques internal to the body: external pairs and Nc off
};

enum class EnergiseType {
  none,             ///< no energising: the squat continues under the after-squat gains
  impulse_rates,    ///< Case 2: pitch rates after the impulse given
  impulse_torques,  ///< Case 1: impulsive pitch link torques given, N m s
  pulse_link,       ///< constant pitch link torques over a width, N m
  pulse_joint,      ///< constant pitch joint torques (pairs 1..N) over a width, N m
};

/// Whether the energising is an impulse at the squat's end (the rates change at once).
constexpr bool is_impulse(EnergiseType type) {
  return type == EnergiseType::impulse_rates || type == EnergiseType::impulse_torques;
}
/// Whether the energising is a pulse of constant torques over energise.width.
constexpr bool is_pulse(EnergiseType type) {
  return type == EnergiseType::pulse_link || type == EnergiseType::pulse_joint;
}

enum class StopAt { apex, end };

/// CVODE's linear multistep method.
enum class IntegratorMethod {
  bdf,        ///< backward differentiation formulas throughout
  adams,      ///< Adams-Moulton throughout
  adams_bdf,  ///< Adams-Moulton on the ground (squat and push-off), BDF in the air
};

/// The Jacobian CVODE's Newton iteration uses.
enum class JacobianKind {
  exact,       ///< the closed loop differentiated by forward-mode automatic differentiation
  difference,  ///< CVODE's difference quotients (one right-hand side per state)
};

struct SquatSpec {
  Eigen::Vector4d pitch = paper_squat_pitch();     ///< rad, foot..trunk
  Eigen::Vector4d roll = Eigen::Vector4d::Zero();  ///< rad
  Eigen::Vector4d yaw = Eigen::Vector4d::Zero();   ///< rad
  /// Initial body angular velocities (body frames, rad/s), columns per body [roll,pitch,yaw].
  Eigen::Matrix<double, 3, 4> omega = Eigen::Matrix<double, 3, 4>::Zero();
  double duration = 0.14;  ///< s, how long the squat is held before energising

  /// Theta_i of the squat, columns per body [roll, pitch, yaw] (rad).
  Eigen::Matrix<double, 3, 4> angles() const {
    Eigen::Matrix<double, 3, 4> theta;
    theta.row(kRoll) = roll.transpose();
    theta.row(kPitch) = pitch.transpose();
    theta.row(kYaw) = yaw.transpose();
    return theta;
  }
};

struct EnergiseSpec {
  EnergiseType type = EnergiseType::impulse_rates;
  Eigen::Vector4d values{2.70, -2.70, 3.6, -2.70};  ///< rad/s, N m s or N m by type
  double width = 0.05;                              ///< s, pulse only
};

struct ControlSpec {
  MusclesTpl<4> muscles = paper_muscles();
  double velocity_gain_ratio = 0.25;  ///< L = ratio K
  double gain_scale_squat = 1.0;
  double gain_scale_after_squat = 0.5;
  GravityCompensation gravity_compensation = GravityCompensation::pinned;
  FlightControl flight = FlightControl::paper;
  /// Desired posture after the squat (rad), columns per body [roll, pitch, yaw]; upright = 0.
  Eigen::Matrix<double, 3, 4> desired_after_squat = Eigen::Matrix<double, 3, 4>::Zero();
};

struct FrictionSpec {
  std::optional<double> mu;  ///< Coulomb coefficient; unset = unbounded friction (the paper)
};

struct FallSpec {
  double com_below = 0.35;    ///< m: the run ends with status "fall" if the CoG drops below
  double trunk_below = 0.25;  ///< m: ... or the trunk's CoG does
};

struct StopSpec {
  StopAt at = StopAt::end;
  double time = 0.75;  ///< s, end time (also the limit when stopping at apex)
};

struct IntegratorSpec {
  IntegratorMethod method = IntegratorMethod::adams_bdf;
  JacobianKind jacobian = JacobianKind::exact;
  double rtol = 3e-11;  ///< gives 1e-8 relative accuracy on the paper runs (states and events)
  double atol = 3e-13;
  double output_step = 1e-3;  ///< s
  long max_steps = 100000;    ///< per phase
  double max_step = 0.0;      ///< s, 0 = no limit
};

struct Scenario {
  std::string name;
  Model model = hemami_wyman_2012();
  SquatSpec squat;
  EnergiseSpec energise;
  ControlSpec control;
  FrictionSpec friction;
  FallSpec fall;
  StopSpec stop;
  IntegratorSpec integrator;
};

/// The paper's section 4.1 run: 0.14 s squat, Case 2 impulse, to 0.75 s.
inline Scenario paper_impulse_scenario() {
  Scenario s;
  s.name = "paper-impulse";
  return s;
}

/// The paper's impulse run with the pitch rates (4, 0, 6, -2.7) rad/s after the impulse
/// (scenarios/impulse-flight.yaml): where Gamma_z reaches zero the freed toe accelerates upward,
/// so the body lifts off and flies. (With the paper's own rates the toe, freed, would accelerate
/// into the ground: that run ends in contact, Status::contact_inconsistent.)
inline Scenario impulse_flight_scenario() {
  Scenario s;
  s.name = "impulse-flight";
  s.energise.values = Eigen::Vector4d(4.0, 0.0, 6.0, -2.70);
  return s;
}

/// The paper's section 4.2 run: the impulse spread as constant link torques over 50 ms.
inline Scenario paper_pulse_scenario() {
  Scenario s;
  s.name = "paper-pulse";
  s.energise.type = EnergiseType::pulse_link;
  s.energise.values = Eigen::Vector4d(1200, -1680, 1500, -920);
  s.energise.width = 0.05;
  return s;
}

}  // namespace saltus
