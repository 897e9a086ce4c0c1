#pragma once
// The scenario's numeric rules, each once: the key as the YAML spells it, the bounds (open or
// closed ends) and the unit the message names, and the per-body lists' lengths (N entries in
// body order, N the model's body count). The YAML reader (src/io/scenario_yaml.cpp) checks what
// it reads against them and saltus::validate() (validate.cpp) checks a scenario built in code
// against the same rules, so the two cannot disagree. Not installed.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "saltus/control/muscles.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus::detail {

/// An interval or half line of numbers; with `absolute` the bounds apply to |value|.
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;
  bool absolute = false;

  bool contains(double v) const;
  /// ">= 1e-14 and <= 0.01", "with |value| < 1.5"; empty without bounds.
  std::string text() const;
};

constexpr Range any() { return {}; }
constexpr Range closed(double lo, double hi) { return {lo, hi, false, false, false}; }
constexpr Range open_closed(double lo, double hi) { return {lo, hi, true, false, false}; }
constexpr Range at_least(double lo) { return {lo, std::nullopt, false, false, false}; }
constexpr Range abs_le(double hi) { return {std::nullopt, hi, false, false, true}; }
constexpr Range abs_lt(double hi) { return {std::nullopt, hi, false, true, true}; }

/// %g without the "e+0" noise: 1e8, 1e-14, 0.25, 100000.
std::string fmt(double v);

/// "a number >= 0 and <= 100 s", "a number in rad/s", "a number": what a rule's message says a
/// value must be.
std::string number_text(const Range& r, std::string_view unit);

/// One number of a scenario: finite, within `range`, and with `integer` a whole number.
struct NumberRule {
  std::string_view key;   ///< as the YAML spells it: integrator.rtol
  Range range;            ///< within it
  std::string_view unit;  ///< after the bounds in the message: "s", "s (0 = no limit)"
  bool integer = false;

  /// "a number >= 1e-14 and <= 0.01", "an integer >= 1 and <= 1e8".
  std::string text() const;
};

// The rules. rtol: CVODE cannot meet a tolerance below about 1e-14 (a hundred times the
// rounding of double), and above 1e-2 the events are not located to any use. max_steps: any
// positive count a phase may take (the run fails when a phase reaches it), up to 1e8.
inline constexpr NumberRule kNumberRules[] = {
    {"squat.duration", closed(0, 100), "s"},
    {"energise.width", open_closed(0, 10), "s"},
    {"energise.rise", closed(0, 10), "s"},
    {"energise.fall", closed(0, 10), "s"},
    {"control.gain_scale_squat", closed(0, 100), ""},
    {"control.gain_scale_after_squat", closed(0, 100), ""},
    {"control.velocity_gain_ratio", closed(0, 100), "s"},
    {"friction.mu", open_closed(0, 100), ""},
    {"ground.restitution", closed(0, 1), ""},
    {"ground.stabilization", closed(0, 1e4), "1/s"},
    {"ground.stiffness", open_closed(0, 1e12), "N/m^exponent"},
    {"ground.exponent", closed(1, 3), ""},
    {"ground.dissipation", closed(0, 100), "s/m"},
    {"ground.transition_speed", closed(1e-6, 10), "m/s"},
    {"landing.gain_scale", closed(0, 100), ""},
    {"landing.rest_speed", open_closed(0, 100), "m/s and rad/s"},
    {"landing.rest_time", open_closed(0, 100), "s"},
    {"stop.time", open_closed(0, 1000), "s"},
    {"integrator.rtol", closed(1e-14, 1e-2), ""},
    {"integrator.atol", closed(1e-16, 1), ""},
    {"integrator.output_step", open_closed(0, 1), "s"},
    {"integrator.max_steps", closed(1, 1e8), "", true},
    {"integrator.max_step", at_least(0), "s (0 = no limit)"},
};

/// The rule of `key`; std::logic_error if there is none.
const NumberRule& number_rule(std::string_view key);

/// Whether v meets the rule (finite, in range, whole if it must be).
bool satisfies(const NumberRule& rule, double v);

/// A per-body list of a scenario: N entries in body order, each a number within `range` or,
/// with `triples`, a [roll, pitch, yaw] of such numbers.
struct BodyListRule {
  std::string_view key;   ///< as the YAML spells it: squat.pitch
  Range range;            ///< each number within it
  std::string_view unit;  ///< rad, rad/s, N m s
  std::string_view what;  ///< what the numbers are, for the message; may be empty
  bool angles = false;    ///< the reader takes angle expressions (-3*pi/8)
  bool triples = false;   ///< each entry is [roll, pitch, yaw]
  /// The energising the list holds the values of (energise.values); unset for the others.
  std::optional<EnergiseType> energise = std::nullopt;

  /// "a list of 6 numbers in rad/s (pitch rates after the impulse), one per body (N = 6) in
  /// body order".
  std::string text(int n) const;
};

// The per-body lists. energise.values is one list under the key of its type; with type none
// it is not read, and only its length is checked.
inline constexpr BodyListRule kBodyListRules[] = {
    {"squat.pitch", abs_le(10), "rad", "", true},
    {"squat.roll", abs_lt(1.5), "rad", "", true},
    {"squat.yaw", abs_le(10), "rad", "", true},
    {"squat.omega", abs_le(1e3), "rad/s", "body frames", false, true},
    {"energise.pitch_rates", abs_le(1e5), "rad/s", "pitch rates after the impulse", false, false,
     EnergiseType::impulse_rates},
    {"energise.torques", abs_le(1e5), "N m s", "impulsive pitch link torques", false, false,
     EnergiseType::impulse_torques},
    {"energise.torques", abs_le(1e5), "N m", "pitch link torques", false, false,
     EnergiseType::pulse_link},
    {"energise.joint_torques", abs_le(1e5), "N m", "pitch torques of pairs 1..N", false, false,
     EnergiseType::pulse_joint},
    {"energise.values", any(), "", "unused with type none", false, false, EnergiseType::none},
    {"energise.values", any(), "", "unused with a table", false, false, EnergiseType::pulse_table},
    {"control.desired_after_squat.roll", abs_le(10), "rad", "", true},
    {"control.desired_after_squat.pitch", abs_le(10), "rad", "", true},
    {"control.desired_after_squat.yaw", abs_le(10), "rad", "", true},
    {"landing.posture.roll", abs_le(10), "rad", "", true},
    {"landing.posture.pitch", abs_le(10), "rad", "", true},
    {"landing.posture.yaw", abs_le(10), "rad", "", true},
};

/// The per-body list rule of `key` (the first, for energise.torques); std::logic_error if none.
const BodyListRule& body_list_rule(std::string_view key);
/// The rule of energise.values for an energising type.
const BodyListRule& energise_rule(EnergiseType type);

/// control.muscles.E: a row per body (N rows, in body order) and a column per pair,
/// N <= P <= kMaxPairs (the single-joint pairs first), each moment arm within `range`.
struct MomentArmsRule {
  std::string_view key = "control.muscles.E";
  Range range = abs_le(100);
  int max_pairs = kMaxPairs;

  /// Whether rows x cols is the shape of E for n bodies.
  bool shape_ok(int n, int rows, int cols) const {
    return rows == n && cols >= n && cols <= max_pairs;
  }
  /// "a list of 6 rows, one per body (N = 6) in body order, of P numbers, one per pair,
  /// 6 <= P <= 16".
  std::string text(int n) const;
};
inline constexpr MomentArmsRule kMomentArmsRule{};

/// A pulse's ramps within its width (energise.rise + energise.fall <= energise.width): empty,
/// or the message that says they are not.
std::string pulse_ramps_error(const EnergiseSpec& e);

/// energise.table's rules: its times (at least two, from 0, increasing, at most 10 s), its
/// column j (a single-joint pair's name not taken by an earlier column, one torque per time,
/// |torque| <= 1e5 N m), and the whole (at least one column, no rise or fall, energise.width its
/// last time). "" or why not.
std::string torque_table_time_error(const Eigen::VectorXd& time);
std::string torque_table_column_error(const Scenario& sc, const TorqueTable& table, std::size_t j);
std::string torque_table_error(const Scenario& sc);
/// Why a name cannot head output columns (a musculotendon's: "<name>_force"), or empty: it must
/// be letters, digits, '_', '-' and '.', at least one.
std::string column_name_error(std::string_view name);
/// Why sc.control.musculotendons cannot drive the model (make_muscle_drive()) or name columns
/// (column_name_error()), or empty.
std::string musculotendons_error(const Scenario& sc);
/// Why sc.energise.excitations is not a table of excitations of the scenario's musculotendons
/// (its times as a torque table's, each column a muscle's once, as long as the times, values in
/// [0, 1]; no rise or fall), or empty.
std::string excitation_table_error(const Scenario& sc);
/// Column j of an excitation table: a musculotendon's name not taken by an earlier column, one
/// excitation per time, each in [0, 1]. "" or why not.
std::string excitation_column_error(const Scenario& sc, const ExcitationTable& table,
                                    std::size_t j);

/// "" if the limits `l` of control.joint_limits can act in scenario sc, else why not: the joint
/// names one of the single-joint pairs (the muscles' first N), and each limit is usable
/// (joint_torque_limit_error(), joint_range_limit_error()).
std::string joint_limits_error(const Scenario& sc, const NamedJointLimits& l);

}  // namespace saltus::detail
