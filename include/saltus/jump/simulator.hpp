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

struct SimulateOptions {
  /// Keep the sampled trajectory (every output step and event). Without it the run returns the
  /// summary only and CVODE is not stopped on the output grid: the events are the same, and the
  /// summary's extrema (foot rise, CoG apex, peak contact force, friction ratio) are taken over
  /// the integrator's steps and root searches instead of the output samples.
  bool trajectory = true;
};

/// Runs one jump. Integration failures do not throw: they end the run with Status::error and a
/// message naming the CVODE flag, the time and the phase; the trajectory up to the last good
/// state is kept. Calls validate(scenario) first.
JumpResult simulate(const Scenario& scenario, const SimulateOptions& options = {});

}  // namespace saltus
