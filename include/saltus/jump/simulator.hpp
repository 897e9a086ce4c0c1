#pragma once
/// The jump: squat (toe pinned, held) -> energise (impulse or pulse) -> lift-off (toe pinned
/// until the vertical contact force reaches zero) -> airborne -> stop at apex or end time.
/// Integrated with SUNDIALS CVODE, with root finding for every event.

#include <stdexcept>

#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus {

/// A scenario the simulator cannot run (for example a singular single-joint block of E).
class ScenarioValueError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Runs one jump. Integration failures do not throw: they end the run with Status::error and a
/// message naming the CVODE flag, the time and the phase; the trajectory up to the last good
/// state is kept. Throws ScenarioValueError (or ModelError) for inputs that cannot be simulated.
JumpResult simulate(const Scenario& scenario);

}  // namespace saltus
