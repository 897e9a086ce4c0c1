#pragma once
/// Reading a jump Scenario (saltus/jump/scenario.hpp) from YAML.
///
/// Every key is optional; an absent key keeps the Scenario default (paper_impulse_scenario()
/// apart from the name). Every value is checked for type, unit and range, unknown and duplicated
/// keys are errors, and all problems in a file are reported at once as Diagnostics. The keys:
///
///   name: paper-impulse                # string
///   model: hemami_wyman_2012           # or hemami_wyman_2012_physical, hemami_wyman_2012_arms
///                                      # (6 bodies), custom (the bodies below are the model)
///   bodies:                            # with a preset: at most N maps, each overriding the
///     - {name: foot, mass: 2, inertia: [0.0193, 0.0154, 0.0047], r: [0, 0, -0.15],
///        s: [0, 0, 0.15]}              # preset body of its name, else the one at its index
///     - {name: arm, parent: trunk, at: [0, 0, 0.2], joint: shoulder, mass: 7,
///        inertia: [0.2, 0.2, 0.01], r: [0, 0, 0.3], s: [0, 0, -0.3],
///        points: {hand: [0, 0, -0.3]}}
///     # kg (0, 1e3], kg m^2 (0, 1e3], m |x| <= 10. With custom: 2 to 12 maps, root first, each
///     # with name, mass, inertia, r and s; `parent` (a body listed before, by name) defaults to
///     # the body before, `at` (the joint point on the parent, parent's frame) to the parent's
///     # s, `joint` to "<parent>_<name>". For the root r is the contact point; for any other
///     # body its joint point. Names are unique. `points` adds named points (or moves a preset's).
///   scale: {mass: 82, height: 1.86}    # kg, m: the model scaled to this body mass and stature
///   gravity: 9.81                      # m/s^2, (0, 100], acts along -z
///   # Every per-body list holds N entries in body order (N the model's body count): [N].
///   # Their defaults: Scenario{}'s with a four-body preset, paper_arms_scenario()'s with
///   # hemami_wyman_2012_arms, default_scenario(model)'s with custom.
///   squat: {pitch: [N], roll: [N], yaw: [N],   # rad, finite; |roll| < 1.5
///           omega: [[3] x N],                  # rad/s, body frames, one [roll, pitch, yaw]
///           duration: 0.14}                    # s, [0, 100]
///   energise: {type: impulse, pitch_rates: [N]}        # rad/s  -> EnergiseType::impulse_rates
///           | {type: impulse, torques: [N]}            # N m s  -> impulse_torques
///           | {type: pulse, torques: [N], width: 0.05,  # N m    -> pulse_link
///              rise: 0, fall: 0}
///           | {type: pulse, joint_torques: [N], width, rise, fall}  # N m -> pulse_joint
///           | {type: pulse, table: {time: [K], <joint>: [K], ...}}   # s, N m -> pulse_table
///           | {type: none}
///     # `type` is required when `energise` is given; values finite, |value| <= 1e5; width s,
///     # (0, 10], pulse only, default 0.05; rise and fall s, [0, 10], pulse only, default 0,
///     # rise + fall <= width: the torques ramp linearly up over the first `rise` seconds and
///     # down over the last `fall`. A table: K >= 2 times from 0, increasing, at most 10 s,
///     # and per joint (a single-joint pair's name) K pitch torques, linear between the times;
///     # its last time ends the pulse (no width, rise or fall).
///   control: {gravity_compensation: pinned|literal|none, flight: paper|internal,
///             gain_scale_squat: 1.0, gain_scale_after_squat: 0.5, velocity_gain_ratio: 0.25,
///             desired_after_squat: {pitch: [N], roll: [N], yaw: [N]},   # rad, finite
///             muscles: {E: [[P] x N],             # N rows, N <= P <= 16, |value| <= 100,
///                                                 # the same E on every axis
///                       gains: [P] | {roll: [P], pitch: [P], yaw: [P]},  # N m/rad, [0, 1e6]
///                       names: [P strings]}}
///     # scales and ratio in [0, 100]. Without E the default muscles are kept (the paper's six
///     # pairs on the four-body presets). With E, gains are required; names default to
///     # pair1..pairP. With energise pulse joint_torques the first N columns of E (the
///     # single-joint pairs) must be invertible.
///   friction: {mu: 0.8}                # (0, 100]; absent = unbounded friction
///   fall: {com_below: 0.35, trunk_below: 0.25}   # m, finite
///   stop: {at: end|apex, time: 0.75}   # s, (0, 1000]
///   integrator: {method: bdf|adams|adams_bdf, rtol: 3e-11, atol: 3e-13, output_step: 0.001,
///                max_steps: 100000, max_step: 0}
///     # rtol [1e-14, 1e-2], atol [1e-16, 1], output_step s (0, 1], max_steps an integer in
///     # [1, 1e8], max_step s >= 0 (0 = no limit)
///   # The bounds of the single numbers (squat.duration, energise.width, the control's scales and
///   # ratio, friction.mu, stop.time, the integrator's) and the lengths of the per-body lists and
///   # E are saltus::validate()'s too: one rule each, for a file and a scenario built in code.
///
/// Numbers must be plain YAML scalars: quoted numbers ("1.5") are strings and a type error;
/// .nan / .inf are errors ("must be finite"). Angles in rad (squat pitch, roll, yaw and
/// control.desired_after_squat) may be expressions of numbers and pi with + - * / and
/// parentheses (-3*pi/8); a bad one is an error at its line and column. Plausibility warnings
/// (saltus/jump/plausibility.hpp): an angle beyond 2 pi (degrees?), a pitch rate above 50 rad/s,
/// an impulse adding more than 5 kJ or sending the CoG ballistically above 5 m. After the Scenario
/// is built, saltus::validate() checks the model: a ModelError becomes an error and its warnings
/// become warnings, on key `bodies` (or `model` when no bodies are given; the paper's own model has
/// two warnings). While the bodies have errors that leave the body count unknown, the per-body
/// lists are not read. Also warned: output_step > stop.time / 10, squat.duration >= stop.time.
/// Warnings are given whatever the errors in other keys.
///
/// Diagnostics come in file order; at most 100 errors are listed (then one "too many errors").
/// Input limits: at most 1 MiB, UTF-8 text without NUL bytes, one YAML document whose top level is
/// a mapping, collections nested at most 16 levels deep.

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "saltus/jump/scenario.hpp"

namespace saltus {

/// One problem found in a scenario file.
struct Diagnostic {
  enum class Severity { error, warning };
  Severity severity = Severity::error;
  std::string file;
  int line = 0;    ///< 1-based; 0 = the file as a whole (no position)
  int column = 0;  ///< 1-based; 0 = no position
  /// Dotted path of the offending key, list indices 0-based: "energise.width",
  /// "control.muscles.gains.pitch.2", "bodies.0.mass". Empty for file-level problems.
  std::string key;
  /// The rule broken, with unit and allowed range, e.g. "must be a number > 0 and <= 10 s (got
  /// -0.1)".
  std::string message;
  /// For errors: the key itself is wrong, whatever number it held: unknown, duplicated, missing
  /// or not allowed with the other keys, or its value of the wrong type or shape (a list, a
  /// mapping, a string or a name where something else is due). False for a value out of range.
  bool structural = false;
};

/// "file:line:column: error: key: message" (warning for warnings). Without a position the
/// ":line:column" part is left out, without a key the "key: " part.
std::string to_string(const Diagnostic& d);

/// Thrown by load_scenario / parse_scenario when a file has at least one error. what() lists
/// every error, one to_string() per line; diagnostics() holds errors and warnings.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const noexcept { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// Checks a scenario given as YAML text; `filename` is only used in the diagnostics. Never
/// throws for bad input: returns every error and warning found (empty = clean). If there is no
/// error and `out` is not null, stores the Scenario in *out (otherwise *out is left untouched).
std::vector<Diagnostic> check_scenario(const std::string& text, const std::string& filename,
                                       Scenario* out = nullptr);

/// The unit of every number the scenario text gives, by the dotted key of check_scenario()'s
/// diagnostics ("squat.duration" -> "s", "energise.pitch_rates.0" -> "rad/s"); "" for a number
/// without a unit (a gain scale, a tolerance). Keys the text does not give are absent.
std::map<std::string, std::string> scenario_units(const std::string& text);

/// check_scenario() for a file: a missing or unreadable file is an error "cannot open", a file
/// larger than 1 MiB an error without being read. If `as_read` is not null and the file's keys
/// were read, *as_read gets the scenario as read even with errors (keys with errors keep their
/// defaults), for analyses of the keys that are good.
std::vector<Diagnostic> check_scenario_file(const std::filesystem::path& file,
                                            Scenario* out = nullptr, Scenario* as_read = nullptr);

/// Parses YAML text. Throws ScenarioError on any error; the warnings go to *warnings if given.
Scenario parse_scenario(const std::string& text, const std::string& filename,
                        std::vector<Diagnostic>* warnings = nullptr);

/// Reads a scenario file. Throws ScenarioError on any error (including a missing file); the
/// warnings go to *warnings if given.
Scenario load_scenario(const std::filesystem::path& file,
                       std::vector<Diagnostic>* warnings = nullptr);

/// The resolved scenario as YAML: every key above with the value in effect (defaults included,
/// in the order listed), numbers in the shortest form that reads back exactly, so that
/// check_scenario() of the text gives back `s` field by field. Keys that do not apply are left
/// out (the other energise types' values, energise.width without a pulse, friction.mu for
/// unbounded friction). What a file cannot say is not written: gravity is its z component, and
/// control.muscles.E is the pitch axis's (a file gives one E for all axes). A four-body preset
/// unchanged is written by its name and its bodies; any other model as `model: custom` with
/// every body in full (parent by name, at, joint and points where given). The model's stature
/// is not written: a custom model read back scales from the height of its highest point.
std::string resolved_scenario_yaml(const Scenario& s);

}  // namespace saltus
