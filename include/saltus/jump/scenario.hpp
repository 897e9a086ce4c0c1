#pragma once
/// A jump scenario: everything one run needs, as plain data. Built in code or read from YAML
/// (saltus/io/scenario_yaml.hpp).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "saltus/control/joint_limits.hpp"
#include "saltus/control/joint_muscles.hpp"
#include "saltus/control/muscle_sets.hpp"
#include "saltus/control/muscles.hpp"
#include "saltus/core/anthropometry.hpp"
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
  pulse_table,      ///< pitch joint torques from a piecewise-linear table in time, N m
  /// the musculotendons' excitations from a piecewise-linear table in time, over the push-off
  excitation_table,
};

/// Whether the energising is an impulse at the squat's end (the rates change at once).
constexpr bool is_impulse(EnergiseType type) {
  return type == EnergiseType::impulse_rates || type == EnergiseType::impulse_torques;
}
/// Whether the energising is a pulse of torques over energise.width (constant, or with ramps).
constexpr bool is_pulse(EnergiseType type) {
  return type == EnergiseType::pulse_link || type == EnergiseType::pulse_joint ||
         type == EnergiseType::pulse_table;
}

/// Where a run stops before stop.time: at the apex of its flight, at its first touchdown, at
/// rest after its landing, where the pinned toe would start to slide (slip: the force leaves
/// the friction cone of friction.mu), or only at stop.time (end).
enum class StopAt { apex, end, rest, touchdown, slip };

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

// Every per-body list of a scenario holds one entry per body of its model, in body order (the
// defaults below are the paper's four; default_scenario() sizes them for any model).

struct SquatSpec {
  BodyValues pitch = paper_squat_pitch();  ///< rad, foot..trunk
  BodyValues roll = BodyValues::Zero(4);   ///< rad
  BodyValues yaw = BodyValues::Zero(4);    ///< rad
  /// Initial body angular velocities (body frames, rad/s), columns per body [roll,pitch,yaw].
  BodyColumns omega = BodyColumns::Zero(3, 4);
  double duration = 0.14;  ///< s, how long the squat is held before energising

  /// Theta_i of the squat, columns per body [roll, pitch, yaw] (rad).
  BodyColumns angles() const {
    BodyColumns theta(3, pitch.size());
    theta.row(kRoll) = roll.transpose();
    theta.row(kPitch) = pitch.transpose();
    theta.row(kYaw) = yaw.transpose();
    return theta;
  }
};

/// One joint's column of a TorqueTable: the name of its single-joint pair (one of the muscles'
/// first N names) and its pitch torque at each of the table's times, N m.
struct JointTorqueColumn {
  std::string joint;
  Eigen::VectorXd torque;
};

/// Joint torques against time, linear between the rows, as in a controls file: the times (s,
/// from 0 at the energising, increasing) and a column per joint; a joint without one has none.
struct TorqueTable {
  Eigen::VectorXd time;
  std::vector<JointTorqueColumn> joints;
};

/// One muscle's column of an ExcitationTable: the musculotendon's name and its excitation at
/// each of the table's times, in [0, 1].
struct MuscleExcitationColumn {
  std::string muscle;
  Eigen::VectorXd excitation;
};

/// Excitations against time, linear between the rows: the times (s, from 0 at the energising,
/// increasing) and a column per musculotendon. The table drives over the push-off, up to its
/// last time or the lift-off, whichever is first: a muscle with a column is excited by the
/// larger of the table's excitation and the feedback's (saltus/control/muscle_drive.hpp), so a
/// row of zeros leaves it to the feedback until its onset. Every other muscle, and every muscle
/// after the table, follows the feedback.
struct ExcitationTable {
  Eigen::VectorXd time;
  std::vector<MuscleExcitationColumn> muscles;
};

struct EnergiseSpec {
  EnergiseType type = EnergiseType::impulse_rates;
  /// rad/s, N m s or N m by type; unused by none and pulse_table.
  BodyValues values = Eigen::Vector4d(2.70, -2.70, 3.6, -2.70);
  double width = 0.05;  ///< s, pulse only; a table's last time for pulse_table
  /// s, pulse_link and pulse_joint only: the torques rise linearly from zero over the pulse's
  /// first `rise` seconds and fall linearly to zero over its last `fall` (rise + fall <= width);
  /// zero: a step.
  double rise = 0.0, fall = 0.0;
  TorqueTable table;            ///< pulse_table only
  ExcitationTable excitations;  ///< excitation_table only
};

/// The energising of a torque table: type pulse_table, its width the table's last time, no
/// values.
inline EnergiseSpec torque_table_energising(TorqueTable table) {
  EnergiseSpec e;
  e.type = EnergiseType::pulse_table;
  e.values = BodyValues();
  e.width = table.time.size() > 0 ? table.time(table.time.size() - 1) : 0.0;
  e.table = std::move(table);
  return e;
}

/// The energising of an excitation table: type excitation_table, no values.
inline EnergiseSpec excitation_energising(ExcitationTable table) {
  EnergiseSpec e;
  e.type = EnergiseType::excitation_table;
  e.values = BodyValues();
  e.width = 0.0;
  e.excitations = std::move(table);
  return e;
}

/// The limits of one joint's pitch torque, by the name of its single-joint pair (one of the
/// muscles' first N names: "toes", "ankle", "knee", "hip", ...).
struct NamedJointLimits {
  std::string joint;
  JointLimits limits;
};

struct ControlSpec {
  Muscles muscles = paper_muscles();
  double velocity_gain_ratio = 0.25;  ///< L = ratio K
  double gain_scale_squat = 1.0;
  double gain_scale_after_squat = 0.5;
  GravityCompensation gravity_compensation = GravityCompensation::pinned;
  FlightControl flight = FlightControl::paper;
  /// Desired posture after the squat (rad), columns per body [roll, pitch, yaw]; upright = 0.
  BodyColumns desired_after_squat = BodyColumns::Zero(3, 4);
  /// Torque-angle-velocity and range limits of joints, in every phase; none by default.
  std::vector<NamedJointLimits> joint_limits;
  /// Hill-type musculotendons on the joints (saltus/control/muscle_drive.hpp): a joint one of
  /// them crosses is driven by them in pitch, their excitations following the controller's
  /// torques there. Empty (the default): every pair is a torque, as in the paper.
  std::vector<JointMuscle> musculotendons;
};

struct FrictionSpec {
  std::optional<double> mu;  ///< Coulomb coefficient; unset = unbounded friction (the paper)
};

/// The rigid ground's laws beyond friction (friction.mu, which also holds in the landing).
/// The ground's model: rigid (points stick, slide or leave, with impacts) or compliant.
enum class GroundModel { rigid, compliant };

struct GroundSpec {
  GroundModel model = GroundModel::rigid;
  /// Poisson's coefficient of restitution of an impact, in [0, 1]: 0 (the default) is perfectly
  /// inelastic.
  double restitution = 0.0;
  /// Baumgarte's rate (1/s) that returns a point on the ground to where it is held, so that the
  /// integration's drift decays (RigidGround::stabilization).
  double stabilization = 200.0;
  /// The compliant ground (CompliantGround; its friction coefficient is friction.mu): Hunt and
  /// Crossley's k (N/m^n), n and c (s/m), and the regularised friction's transition speed
  /// (m/s). k = 1e6 N/m^1.5 is 1000 N at 1 cm depth, about 1.5 body weights of the paper's body
  /// per point, on the scale of a body weight per cm common in jump models; n = 1.5 is Hertz's
  /// sphere, and c = 2 s/m the dissipation of the foot's contact spheres of Falisse et al. (J. R.
  /// Soc. Interface 16, 2019).
  double stiffness = 1e6;
  double exponent = 1.5;
  double dissipation = 2.0;
  double transition_speed = 0.01;
};

/// The landing after a touchdown: the controller's landing mode and the rest it ends in.
struct LandingSpec {
  /// The posture the controller holds after a touchdown (rad), columns per body [roll, pitch,
  /// yaw]; absent: the posture at the touchdown.
  std::optional<BodyColumns> posture;
  double gain_scale = 1.0;   ///< the co-activation gains' scale in the landing
  double rest_speed = 0.01;  ///< m/s and rad/s: at rest when every velocity is below this ...
  double rest_time = 0.1;    ///< s: ... for this long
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
  GroundSpec ground;
  LandingSpec landing;
  FallSpec fall;
  StopSpec stop;
  IntegratorSpec integrator;
};

/// A scenario for `model` with Scenario{}'s settings and every per-body list sized to its
/// bodies: the squat upright and at rest, the energising values zero, the desired posture
/// upright and the muscles default_muscles(model).
inline Scenario default_scenario(const Model& model) {
  const int n = model.size();
  Scenario s;
  s.model = model;
  s.squat.pitch = s.squat.roll = s.squat.yaw = BodyValues::Zero(n);
  s.squat.omega = BodyColumns::Zero(3, n);
  s.energise.values = BodyValues::Zero(n);
  s.control.muscles = default_muscles(model);
  s.control.desired_after_squat = BodyColumns::Zero(3, n);
  return s;
}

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

/// scenarios/muscle-jump.yaml: a squat jump driven by the seven leg muscles of
/// hemami_wyman_2012_musculotendons(), from a 90-degree squat held for 0.1 s by the feedback
/// through the muscles; then the vasti fully excited at once, the gluteus maximus and hamstrings
/// rising to full over 0.1 s, the soleus and gastrocnemius from 0.1 s to full at 0.15 s; the
/// joints' ranges stop the ankle at 40 degrees, the knee straight and the hip at -15 degrees; the
/// ground's friction coefficient 0.8 (the toe slides the push-off's last 2 ms, where the ground
/// force turns from the vertical); to the apex, at rtol 1e-8.
inline Scenario muscle_jump_scenario() {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  Scenario s;
  s.name = "muscle-jump";
  s.squat.pitch = Eigen::Vector4d(-67.5 * deg, 40 * deg, -50 * deg, 40 * deg);
  s.squat.duration = 0.1;
  s.control.musculotendons = hemami_wyman_2012_musculotendons();
  ExcitationTable table;
  table.time = Eigen::Vector4d(0, 0.10, 0.15, 1.0);
  const Eigen::Vector4d at_once(1, 1, 1, 1), rising(0, 1, 1, 1), late(0, 0, 1, 1);
  table.muscles = {{"vasti", at_once},
                   {"gluteus_maximus", rising},
                   {"hamstrings", rising},
                   {"soleus", late},
                   {"gastrocnemius", late}};
  s.energise = excitation_energising(table);
  const auto range = [](const char* joint, double lower, double upper) {
    NamedJointLimits l{joint, {}};
    l.limits.has_range = true;
    l.limits.range.lower = lower;
    l.limits.range.upper = upper;
    return l;
  };
  s.control.joint_limits = {range("ankle", 0.6981, 2.6), range("knee", -2.6, 0.0),
                            range("hip", -0.2618, 2.6)};
  s.friction.mu = 0.8;
  s.stop.at = StopAt::apex;
  s.stop.time = 1.5;
  s.integrator.rtol = 1e-8;
  s.integrator.atol = 1e-10;
  return s;
}

/// The paper's muscles on the body with arms (hemami_wyman_2012_arms): per axis the single-joint
/// pairs toes, ankle, knee, hip, shoulder and elbow, then the paper's two two-joint pairs, with
/// the paper's gains and default_muscles()'s for the shoulder and the elbow.
inline Muscles paper_arms_muscles(const Model& arms) {
  const Muscles paper = paper_muscles(), arm_pairs = default_muscles(arms);
  Muscles m;
  Muscles::MomentArms E = Muscles::MomentArms::Zero(6, 8);
  E.topLeftCorner<4, 4>() = paper.E[kPitch].leftCols<4>();
  E.block<4, 2>(0, 6) = paper.E[kPitch].rightCols<2>();
  E.block<6, 2>(0, 4) = arm_pairs.E[kPitch].middleCols<2>(4);
  Muscles::PairVector gain(8);
  gain << paper.gain[kPitch].head<4>(), arm_pairs.gain[kPitch].segment<2>(4),
      paper.gain[kPitch].tail<2>();
  for (int a = 0; a < 3; ++a) {
    m.E[a] = E;
    m.gain[a] = gain;
  }
  const int order[8] = {0, 1, 2, 3, -1, -2, 4, 5};  // paper pair, or -1 - arm pair
  for (int k = 0; k < 8; ++k)
    m.names[k] = order[k] >= 0 ? paper.names[order[k]] : arm_pairs.names[4 - 1 - order[k]];
  return m;
}

/// The paper's section 4.1 run on the body with arms: its squat with the arms hanging
/// (paper_arms_squat_pitch), its muscles with shoulder and elbow pairs (paper_arms_muscles), and
/// the impulse giving the arms the trunk's pitch rate, as if held to it.
inline Scenario paper_arms_scenario() {
  Scenario s = default_scenario(hemami_wyman_2012_arms());
  s.name = "paper-arms";
  s.squat.pitch = paper_arms_squat_pitch();
  s.control.muscles = paper_arms_muscles(s.model);
  s.energise.values.head<4>() = paper_impulse_scenario().energise.values;
  s.energise.values.tail<2>().setConstant(s.energise.values(3));
  return s;
}

}  // namespace saltus
