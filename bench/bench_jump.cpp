// The whole paper jump (impulse and pulse, stop.time 0.75 s) through saltus::simulate, at three
// tolerances (atol = rtol * 1e-2) with BDF, Adams, and Adams on the ground with BDF in the air
// (adams_bdf), summary only (as a sweep runs it) and with the 1 ms trajectory, with the exact
// Jacobian and with difference quotients; and BM_JumpSimulator, the default method's runs on one
// kept saltus::Simulator into one kept saltus::JumpResult (summary only, as a sweep's worker runs
// them, and with the trajectory, whose storage is then reused). Counters: CVODE steps and rhs
// evaluations of one run. BM_JumpAndLand: a whole jump to rest, on rigid and on compliant ground.
// BM_MuscleJump: the squat jump of Hill-type muscles to its apex.
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "saltus/jump/simulator.hpp"

namespace {

void BM_Jump(benchmark::State& state, bool pulse, saltus::IntegratorMethod method, bool kept) {
  // A jump that lifts off and flies to the end time; the paper's pulse ends in contact.
  saltus::Scenario sc = pulse ? saltus::paper_pulse_scenario() : saltus::impulse_flight_scenario();
  sc.stop.time = 0.75;
  const double rtol = state.range(0) == 6 ? 1e-6 : state.range(0) == 8 ? 1e-8 : 1e-10;
  sc.integrator.rtol = rtol;
  sc.integrator.atol = rtol * 1e-2;
  sc.integrator.method = method;
  saltus::SimulateOptions opts;
  opts.trajectory = state.range(1) != 0;
  sc.integrator.jacobian =
      state.range(2) != 0 ? saltus::JacobianKind::exact : saltus::JacobianKind::difference;
  saltus::PhaseStats stats;
  saltus::Simulator simulator;
  saltus::JumpResult r;
  for (auto _ : state) {
    if (kept) {
      simulator.simulate(sc, opts, r);
    } else {
      r = saltus::JumpResult{};  // the last run's result is freed first, as a local's would be
      r = saltus::simulate(sc, opts);
    }
    if (r.summary.status == saltus::Status::error) {
      state.SkipWithError(r.summary.message.c_str());
      break;
    }
    stats = r.summary.stats;
    benchmark::DoNotOptimize(r.summary.foot_rise);
  }
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(stats.rhs_evals);
  state.counters["root_evals"] = static_cast<double>(stats.root_evals);
  state.counters["jac_evals"] = static_cast<double>(stats.jac_evals);
}

/// The benchmark's runs of sc, summary only, on one kept simulator into one kept result; the last
/// run's result. A run that ends otherwise than `expected` stops the benchmark with `error` and
/// its message.
saltus::JumpResult run_kept(benchmark::State& state, const saltus::Scenario& sc,
                            saltus::Status expected, const std::string& error) {
  saltus::SimulateOptions opts;
  opts.trajectory = false;
  saltus::Simulator simulator;
  saltus::JumpResult r;
  for (auto _ : state) {
    simulator.simulate(sc, opts, r);
    if (r.summary.status != expected) {
      state.SkipWithError((error + r.summary.message).c_str());
      break;
    }
    benchmark::DoNotOptimize(r.summary.final_time);
  }
  return r;
}

/// scenarios/jump-and-land.yaml (a whole jump to rest, friction 0.8) at rtol 1e-8 (atol 1e-10),
/// summary only, on one kept simulator: on the rigid ground (argument 0) and on the compliant
/// ground of scenarios/jump-and-land-compliant.yaml (1).
void BM_JumpAndLand(benchmark::State& state) {
  saltus::Scenario sc = saltus::impulse_flight_scenario();
  if (state.range(0) != 0) sc.ground.model = saltus::GroundModel::compliant;
  sc.energise.values = Eigen::Vector4d(2.0, -2.0, 4.0, -2.70);
  sc.friction.mu = 0.8;
  sc.stop.at = saltus::StopAt::rest;
  sc.stop.time = 4.0;
  sc.integrator.rtol = 1e-8;
  sc.integrator.atol = 1e-10;
  const saltus::JumpResult r = run_kept(state, sc, saltus::Status::rest, "not at rest: ");
  const auto& contact = r.summary.phase_stats[static_cast<int>(saltus::Phase::contact)];
  state.counters["steps"] = static_cast<double>(r.summary.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(r.summary.stats.rhs_evals);
  state.counters["contact_steps"] = static_cast<double>(contact.steps);
  state.counters["contact_rhs_evals"] = static_cast<double>(contact.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(r.summary.stats.jac_evals);
}
BENCHMARK(BM_JumpAndLand)->ArgName("compliant")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// scenarios/muscle-jump.yaml (saltus::muscle_jump_scenario()): the squat jump of seven
/// Hill-type muscles to its apex at rtol 1e-8, summary only, on one kept simulator, with the
/// exact Jacobian (argument 1) and with difference quotients (0).
void BM_MuscleJump(benchmark::State& state) {
  saltus::Scenario sc = saltus::muscle_jump_scenario();
  sc.integrator.jacobian =
      state.range(0) != 0 ? saltus::JacobianKind::exact : saltus::JacobianKind::difference;
  const saltus::JumpResult r = run_kept(state, sc, saltus::Status::apex, "no apex: ");
  state.counters["steps"] = static_cast<double>(r.summary.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(r.summary.stats.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(r.summary.stats.jac_evals);
}
BENCHMARK(BM_MuscleJump)->ArgName("exact_jacobian")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// Arguments: -log10(rtol); 1 to keep the trajectory; 1 for the exact (AD) Jacobian, 0 for
// CVODE's difference quotients. Names: BM_Jump/<scenario>_<method>/<arguments>.
const bool kRegistered = [] {
  const std::pair<const char*, saltus::IntegratorMethod> methods[] = {
      {"bdf", saltus::IntegratorMethod::bdf},
      {"adams", saltus::IntegratorMethod::adams},
      {"adams_bdf", saltus::IntegratorMethod::adams_bdf}};
  for (const bool pulse : {false, true})
    for (const auto& [name, method] : methods)
      benchmark::RegisterBenchmark(
          (std::string("BM_Jump/") + (pulse ? "pulse_" : "impulse_") + name).c_str(),
          [pulse, method = method](benchmark::State& state) {
            BM_Jump(state, pulse, method, false);
          })
          ->ArgsProduct({{6, 8, 10}, {0, 1}, {1, 0}})
          ->Unit(benchmark::kMillisecond)
          ->ArgNames({"rtol_1e-", "trajectory", "exact_jacobian"});
  for (const bool pulse : {false, true})
    benchmark::RegisterBenchmark(
        (std::string("BM_JumpSimulator/") + (pulse ? "pulse" : "impulse") + "_adams_bdf").c_str(),
        [pulse](benchmark::State& state) {
          BM_Jump(state, pulse, saltus::IntegratorMethod::adams_bdf, true);
        })
        ->ArgsProduct({{6, 8, 10}, {0, 1}, {1}})
        ->Unit(benchmark::kMillisecond)
        ->ArgNames({"rtol_1e-", "trajectory", "exact_jacobian"});
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
