// saltus::Simulator and saltus::simulate(): a run of the phase machine (jump_run.hpp) of the
// scenario's body count on the simulator's CVODE session (cvode_session.hpp).
#include "saltus/jump/simulator.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "cvode_session.hpp"
#include "jump_run.hpp"
#include "saltus/core/body_count.hpp"

namespace saltus {

namespace detail {

void clear_keeping_storage(JumpResult& r) {
  std::vector<Sample> trajectory = std::move(r.trajectory);
  trajectory.clear();
  r = JumpResult{};
  r.trajectory = std::move(trajectory);
}

void throw_body_count_not_compiled(int n) {
  with_body_count(n, []<int>() {});  // throws its ModelError for n outside 2..kMaxBodies
  const std::string bodies = std::to_string(n);
  throw ModelError(std::string("this saltus was built for body counts ") + kCompiledBodyCountsText +
                   " (SALTUS_BODY_COUNTS); a model of " + bodies +
                   " bodies needs a build that includes " + bodies);
}

}  // namespace detail

bool body_count_compiled(int n) { return detail::compiled_body_count(n); }

Simulator::Simulator() : ws_(std::make_unique<Workspace>()) {}
Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

JumpResult Simulator::simulate(const Scenario& scenario, const SimulateOptions& options) {
  JumpResult result;
  simulate(scenario, options, result);
  return result;
}

void Simulator::simulate(const Scenario& scenario, const SimulateOptions& options,
                         JumpResult& result) {
  if (!ws_) throw std::logic_error("saltus::Simulator used after a move");
  std::vector<std::string> warnings = validate(scenario);
  detail::with_compiled_body_count(scenario.model.size(), [&]<int N>() {
    detail::run_jump<N>(scenario, options, *ws_, result, std::move(warnings));
  });
}

JumpResult simulate(const Scenario& scenario, const SimulateOptions& options) {
  Simulator simulator;
  return simulator.simulate(scenario, options);
}

}  // namespace saltus
