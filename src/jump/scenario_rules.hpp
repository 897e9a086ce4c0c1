#pragma once
// The scenario's numeric rules, each once: the key as the YAML spells it, the bounds (open or
// closed ends) and the unit the message names. The YAML reader (src/io/scenario_yaml.cpp)
// checks what it reads against them and saltus::validate() (validate.cpp) checks a scenario
// built in code against the same rules, so the two cannot disagree. Not installed.

#include <optional>
#include <span>
#include <string>
#include <string_view>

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
    {"control.gain_scale_squat", closed(0, 100), ""},
    {"control.gain_scale_after_squat", closed(0, 100), ""},
    {"control.velocity_gain_ratio", closed(0, 100), "s"},
    {"friction.mu", open_closed(0, 100), ""},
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

}  // namespace saltus::detail
