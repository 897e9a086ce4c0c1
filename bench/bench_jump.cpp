// The whole paper jump (impulse and pulse, stop.time 0.75 s) through saltus::simulate, at three
// tolerances (atol = rtol * 1e-2) with BDF and Adams. Counters: CVODE steps and rhs evaluations
// of one run.
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "saltus/jump/simulator.hpp"

namespace {

void BM_Jump(benchmark::State& state, bool pulse, saltus::IntegratorMethod method) {
  saltus::Scenario sc = pulse ? saltus::paper_pulse_scenario() : saltus::paper_impulse_scenario();
  sc.stop.time = 0.75;
  const double rtol = state.range(0) == 6 ? 1e-6 : state.range(0) == 8 ? 1e-8 : 1e-10;
  sc.integrator.rtol = rtol;
  sc.integrator.atol = rtol * 1e-2;
  sc.integrator.method = method;
  saltus::PhaseStats stats;
  for (auto _ : state) {
    saltus::JumpResult r = saltus::simulate(sc);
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

// Argument: -log10(rtol).
BENCHMARK_CAPTURE(BM_Jump, impulse_bdf, false, saltus::IntegratorMethod::bdf)
    ->Arg(6)
    ->Arg(8)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->ArgName("rtol_1e-");
BENCHMARK_CAPTURE(BM_Jump, impulse_adams, false, saltus::IntegratorMethod::adams)
    ->Arg(6)
    ->Arg(8)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->ArgName("rtol_1e-");
BENCHMARK_CAPTURE(BM_Jump, pulse_bdf, true, saltus::IntegratorMethod::bdf)
    ->Arg(6)
    ->Arg(8)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->ArgName("rtol_1e-");
BENCHMARK_CAPTURE(BM_Jump, pulse_adams, true, saltus::IntegratorMethod::adams)
    ->Arg(6)
    ->Arg(8)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->ArgName("rtol_1e-");

}  // namespace

BENCHMARK_MAIN();
