#pragma once
// The scenario's controller of N bodies through the JumpController interface
// (ScenarioController): the same command per segment, pulse profile and torques as the jump run's
// own evaluation. Included by the translation units that instantiate the jump. Not installed.

#include <limits>
#include <memory>
#include <optional>

#include "jump_command.hpp"
#include "saltus/control/controller.hpp"
#include "saltus/jump/jump_controller.hpp"

namespace saltus::detail {

template <int N>
class ScenarioControllerOf final : public ScenarioController::Impl {
 public:
  explicit ScenarioControllerOf(const Scenario& sc) : sc_(sc), muscles_(sc.control.muscles) {
    pulse_ = pulse_profile<N>(sc_, muscles_.single_joint_block(kPitch).inverse());
  }

  void begin_segment(const ControllerInput& in) override {
    segment_phase_ = in.phase;
    plan_.build(muscles_, command(in.phase, in.t, in));
  }

  void torques(const ControllerInput& in, ControllerTorques& out) override {
    if (in.dofs != 3 + 3 * N)
      throw std::invalid_argument("ScenarioController: a state of " + std::to_string(in.dofs) +
                                  " entries for " + std::to_string(N) + " bodies");
    const VectorU<double, N> U = in.U(), W = in.W();
    forward_kinematics(sc_.model, data_, U, W);
    // The segment's plan in its phase, another phase's (a transition's question, or any before
    // the first segment) built here.
    ControllerPlanTpl<N> asked;
    ControllerPlanTpl<N>& plan = in.phase == segment_phase_ ? plan_ : asked;
    if (&plan == &asked) asked.build(muscles_, command(in.phase, in.t, in));
    plan.feedforward_scale = plan.ramp_share(in.t);
    controller_torques(sc_.model, data_, plan, U, W, out_);
    out.N = out_.N;
    out.gravity_compensation = out_.Nc;
    out.pairs = out_.u;
  }

 private:
  ControllerCommand command(Phase p, double t, const ControllerInput& in) const {
    return segment_command<N>(sc_, pulse_, p, t, in.touchdown, in.t_energise);
  }

  Scenario sc_;
  MusclesTpl<N> muscles_;
  PulseProfile<N> pulse_;
  std::optional<Phase> segment_phase_;  ///< the phase of the segment begun last, if one has
  ControllerPlanTpl<N> plan_;
  DataTpl<double, N> data_;
  ControllerOutputTpl<double, N> out_;
};

template <int N>
std::unique_ptr<ScenarioController::Impl> make_scenario_controller(const Scenario& sc) {
  return std::make_unique<ScenarioControllerOf<N>>(sc);
}

}  // namespace saltus::detail
