#pragma once
/// The jump: squat (toe pinned, held) -> energise (impulse or pulse) -> lift-off (toe pinned
/// until the vertical contact force reaches zero) -> airborne -> stop at apex or end time.
/// Integrated with SUNDIALS CVODE, with root finding for every event.

#include <stdexcept>
#include <string>
#include <vector>

#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus {

/// A scenario the simulator cannot run (for example a singular single-joint block of E).
class ScenarioValueError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Checks what simulate() needs of a scenario built in code: every number finite, times,
/// tolerances and gains in range, muscles consistent (E and gains of one size, at least 4 pairs,
/// an invertible single-joint block). Throws ScenarioValueError naming the key and the rule, or
/// ModelError for the model; returns the model's warnings.
std::vector<std::string> validate(const Scenario& scenario);

/// Runs one jump. Integration failures do not throw: they end the run with Status::error and a
/// message naming the CVODE flag, the time and the phase; the trajectory up to the last good
/// state is kept. Calls validate(scenario) first.
JumpResult simulate(const Scenario& scenario);

}  // namespace saltus
