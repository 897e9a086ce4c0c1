#pragma once
// What the library computes per body count N, declared here and instantiated, with the jump
// run, in one translation unit per N (jump_run_instance.cpp.in); the public functions choose N
// from the model (with_body_count). Not installed.

#include <optional>
#include <string>
#include <vector>

#include "saltus/jump/analysis.hpp"
#include "saltus/jump/plausibility.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus::detail {

/// Runs the jump of a validated scenario whose model has N bodies into `result`, with
/// validate()'s warnings, on the workspace (sized for N on the way).
template <int N>
void run_jump(const Scenario& sc, const SimulateOptions& opts, Simulator::Workspace& ws,
              JumpResult& result, std::vector<std::string> warnings);

/// analyse_squat(), squat_posture(), standing_com_height() and estimate_impulse() for N bodies.
template <int N>
SquatAnalysis analyse_squat_at(const Scenario& sc);
template <int N>
SquatPosture squat_posture_at(const Scenario& sc);
template <int N>
double standing_com_height_at(const Model& model);
template <int N>
std::optional<ImpulseEstimate> estimate_impulse_at(const Scenario& sc);

}  // namespace saltus::detail
