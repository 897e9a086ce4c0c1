#pragma once
/// Run outputs: the sampled trajectory as CSV, the summary as JSON, and both written atomically
/// into an output directory.

#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "saltus/control/muscles.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus {

/// Writing a run's outputs failed (I/O error, bad output directory, or a non-finite number that
/// would have been written). The message names the path or the column and time.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// File names write_run_outputs() creates inside its directory.
inline constexpr const char* kTrajectoryFileName = "trajectory.csv";
inline constexpr const char* kSummaryFileName = "summary.json";
inline constexpr const char* kScenarioFileName = "scenario.yaml";

/// The CSV header of write_trajectory_csv() for a run of `model` with `pairs` pitch pairs: the
/// names of trajectory_layout(model_shape(model, pairs)) (saltus/io/columns.hpp). For the paper's
/// body (hemami_wyman_2012(), 68 + pairs columns): t, phase, foot_x..z, com_x..z, com_vx..vz,
/// pitch_1..4, pitch_rate_1..4, roll_1..4, yaw_1..4, roll_rate_1..4, yaw_rate_1..4, gamma_x..z,
/// kinetic, potential, energy, work, u_pitch_1..u_pitch_<pairs>, joint_torque_toes,
/// joint_torque_ankle, joint_torque_knee, joint_torque_hip, n_pitch_1..4, external_torque_x..z,
/// toe_x..z, ankle_x..z, knee_x..z, hip_x..z, head_x..z. std::invalid_argument unless pairs is in
/// [0, kMaxPairs].
std::vector<std::string> trajectory_columns(const Model& model, int pairs);
/// The header for the paper's body: trajectory_columns(hemami_wyman_2012(), pairs).
std::vector<std::string> trajectory_columns(int pairs);
/// The header of a run of the scenario: its model's, its pairs' and, after those, its
/// musculotendons' columns (fiber_work, muscle_work, then <muscle>_excitation, _activation,
/// _force, _fiber_length, _fiber_velocity, _fiber_power and _tendon_energy, each for every
/// musculotendon; saltus/io/columns.hpp).
std::vector<std::string> trajectory_columns(const Scenario& scenario);

/// One header row, then one row per Sample of a run of `model`. Numbers with 10 significant
/// digits (0, never -0; classic locale, default float format; the stream's formatting state is
/// restored afterwards); the phase as its name. Every sample must be sized for the model (3 + 3N
/// coordinates, N bodies, the points of body_points(model)) and carry muscles.pairs() pitch pair
/// torques, and every number must be finite: otherwise OutputError (naming the column or the
/// size, and the time) is thrown before anything is written. This one is for a run without
/// musculotendons (a sample that has some is refused); the next writes any run of a scenario.
void write_trajectory_csv(std::ostream& os, const JumpResult& result, const Model& model,
                          const Muscles& muscles);
/// write_trajectory_csv() of a run of the scenario, with its musculotendons' columns
/// (trajectory_columns(scenario)); every sample must carry one MuscleSample a musculotendon.
void write_trajectory_csv(std::ostream& os, const JumpResult& result, const Scenario& scenario);

/// The summary as a pretty-printed JSON object, numbers with 12 significant digits; absent
/// optionals are null. It records the saltus version (`saltus_version`), the musculotendons'
/// names where there are any (`musculotendons`), for a model other than
/// the paper's body (whose trajectory shape differs from chain_shape()) the shape the figures
/// need (`model`: `bodies`, `joints` and `points` by name, and the stick figure's `segments`, each
/// [body, from point, to point]) and, last, the resolved scenario as an object
/// (`resolved_scenario`, the keys of scenario.yaml, numbers exact). A non-finite number is
/// written as null and the object then carries "nonfinite": true (write_run_outputs() refuses
/// such a result instead).
void write_summary_json(std::ostream& os, const JumpResult& result, const Scenario& scenario);

/// Writes `dir`/trajectory.csv, `dir`/summary.json and `dir`/scenario.yaml (the resolved
/// scenario, resolved_scenario_yaml(): `saltus run` of it reproduces the run), creating `dir`
/// (and its parents) if needed. All or nothing: every number is checked to be finite first; each
/// file is written to a temporary in `dir`, flushed and synced, and only when all are complete
/// are they renamed over the targets (trajectory first). An older `dir`/figures/ is removed: it
/// described another run. On failure OutputError is thrown and the temporaries are removed;
/// outputs from an earlier call then stay untouched, except if the failure comes after the first
/// rename: then all targets (and the older figures) are removed, so no mismatched set remains.
void write_run_outputs(const std::filesystem::path& dir, const JumpResult& result,
                       const Scenario& scenario);

}  // namespace saltus
