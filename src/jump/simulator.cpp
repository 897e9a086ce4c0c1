// saltus::Simulator and saltus::simulate(): a run of the phase machine (jump_run.hpp) on the
// simulator's CVODE session (cvode_session.hpp).
#include "saltus/jump/simulator.hpp"

#include <memory>
#include <stdexcept>

#include "cvode_session.hpp"
#include "jump_run.hpp"

namespace saltus {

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
  detail::JumpRun run(scenario, options, *ws_, result);
  try {
    run.run();
  } catch (...) {
    detail::JumpRun::clear_keeping_storage(result);  // no partial result
    throw;
  }
}

JumpResult simulate(const Scenario& scenario, const SimulateOptions& options) {
  Simulator simulator;
  return simulator.simulate(scenario, options);
}

}  // namespace saltus
