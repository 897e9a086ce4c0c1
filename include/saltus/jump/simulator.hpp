#pragma once
/// The jump: squat (toe pinned, held) -> energise (impulse or pulse) -> lift-off (toe pinned
/// until the vertical contact force reaches zero) -> airborne -> stop at apex or end time.
/// Integrated with SUNDIALS CVODE, with root finding for every event.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus {

class JumpController;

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
  /// Keep the sampled trajectory (every output step and event), interpolated from the
  /// integrator's steps. Without it the run returns the summary only: the steps and events are
  /// the same, bit for bit, and the summary's extrema (foot rise, CoG apex, peak contact force,
  /// friction ratio) are taken over the integrator's steps and root searches instead of the
  /// output samples.
  bool trajectory = true;
  /// The link torques from a controller of one's own (saltus/jump/jump_controller.hpp) instead
  /// of the scenario's; not owned, and called from the run's thread only. Null: the scenario's.
  JumpController* controller = nullptr;
};

/// Runs jumps one after another on one integrator workspace: the SUNDIALS context, the CVODE
/// memories, the Newton matrix and its solver are made once, at construction and at their first
/// use, and each run sets them up again with its own scenario's settings. A run's result is
/// simulate()'s for the same scenario and options, bit for bit, whatever ran before it. For
/// parameter studies and optimisation loops, which run many jumps on a thread. Not thread-safe;
/// one Simulator per thread.
class Simulator {
 public:
  Simulator();
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;

  /// As saltus::simulate(scenario, options).
  JumpResult simulate(const Scenario& scenario, const SimulateOptions& options = {});
  /// The same run into `result`, which it overwrites entirely, except that the trajectory's
  /// storage is reused: its samples are replaced and its capacity kept. A series of runs into
  /// one result then writes each trajectory into memory it already has, which the allocator
  /// could otherwise give back to the system after a run and the next run take back a page at
  /// a time. If the scenario is invalid it throws before touching `result`; if the run
  /// throws, `result` is left empty.
  void simulate(const Scenario& scenario, const SimulateOptions& options, JumpResult& result);

  struct Workspace;

 private:
  std::unique_ptr<Workspace> ws_;
};

/// Whether this build of the library compiles the jump for models of n bodies: CMake option
/// SALTUS_BODY_COUNTS, by default every n from 2 to kMaxBodies. For a model of another size,
/// simulate(), analyse_squat(), squat_posture(), standing_com_height() and estimate_impulse()
/// throw ModelError.
bool body_count_compiled(int n);

/// Runs one jump. Integration failures do not throw: they end the run with Status::error and a
/// message naming the CVODE flag, the time and the phase; the trajectory up to the last good
/// state is kept. Calls validate(scenario) first.
JumpResult simulate(const Scenario& scenario, const SimulateOptions& options = {});

}  // namespace saltus
