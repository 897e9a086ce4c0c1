#pragma once
// What the library computes per body count N, declared here and instantiated, with the jump
// run, in one translation unit per N of the build's list (jump_run_instance.cpp.in,
// SALTUS_BODY_COUNTS); the public functions choose N from the model
// (with_compiled_body_count). Not installed.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "jump/compiled_body_counts.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/jump_controller.hpp"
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

/// ScenarioController's implementation for N bodies.
template <int N>
std::unique_ptr<ScenarioController::Impl> make_scenario_controller(const Scenario& sc);

// --- The compiled body counts --------------------------------------------------------------

/// Whether this build instantiates the functions above for n bodies.
template <int... Ns>
constexpr bool holds(std::integer_sequence<int, Ns...>, int n) {
  return ((n == Ns) || ...);
}
constexpr bool compiled_body_count(int n) { return holds(CompiledBodyCounts{}, n); }
static_assert(compiled_body_count(4), "SALTUS_BODY_COUNTS must hold the paper's 4 bodies");

/// Throws ModelError for n bodies: with_body_count()'s for n outside 2..kMaxBodies, else the one
/// naming the build's body counts.
[[noreturn]] void throw_body_count_not_compiled(int n);

template <typename F, int N, int... Rest>
decltype(auto) with_compiled_body_count_from(int n, F&& f, std::integer_sequence<int, N, Rest...>) {
  if constexpr (sizeof...(Rest) > 0) {
    if (n != N)
      return with_compiled_body_count_from(n, std::forward<F>(f),
                                           std::integer_sequence<int, Rest...>{});
  }
  return std::forward<F>(f).template operator()<N>();
}

/// with_body_count() over the compiled counts alone: f.template operator()<n>() if this build
/// compiles n bodies, else throw_body_count_not_compiled(n). The public functions reach the
/// ones above through it only, so no other N is instantiated.
template <typename F>
decltype(auto) with_compiled_body_count(int n, F&& f) {
  if (!compiled_body_count(n)) throw_body_count_not_compiled(n);
  return with_compiled_body_count_from(n, std::forward<F>(f), CompiledBodyCounts{});
}

}  // namespace saltus::detail
