// A controller of one's own, plugged into saltus::simulate: the paper's controller holds the
// squat (ScenarioController, called from this one), then a PD law on the joint angles extends
// every joint towards upright and keeps the body upright in the air with torques internal to
// it. The phase logic, the contact and the integration are the library's.
#include <cstdio>

#include "saltus/jump/jump_controller.hpp"
#include "saltus/jump/simulator.hpp"

namespace {

/// After the squat, joint torques tau_c = -Kp q_c - Kd dq_c/dt on the pitch angle q_c of each
/// joint: of body c against its parent, and of the root body (the foot) against the ground.
/// tau_c acts on body c and back on its parent (on the ground for the root body), so every
/// torque but the root's is internal to the body.
class JointPD final : public saltus::JumpController {
 public:
  explicit JointPD(const saltus::Scenario& sc) : paper_(sc) {}

  void begin_segment(const saltus::ControllerInput& in) override { paper_.begin_segment(in); }

  void torques(const saltus::ControllerInput& in, saltus::ControllerTorques& out) override {
    if (in.phase == saltus::Phase::squat) return paper_.torques(in, out);
    // Towards upright (zero joint angles); in the air nothing on the ground's joint.
    const saltus::Model& model = *in.model;
    const saltus::BodyValues q = joint_angles(in.U(), model), dq = joint_angles(in.W(), model);
    const double kp = 200, kd = 20;  // N m/rad, N m s/rad
    const bool ground_torque = in.contact != saltus::GroundContact::none;
    for (int c = 0; c < in.bodies(); ++c) {
      if (c == 0 && !ground_torque) continue;
      const double tau = -kp * q(c) - kd * dq(c);
      out.N(saltus::kPitch, c) += tau;
      if (c > 0) out.N(saltus::kPitch, model.bodies[c].parent) -= tau;
    }
  }

 private:
  /// The pitch joint angles (or rates) of a state: each body's pitch less its parent's.
  template <typename Vector>
  static saltus::BodyValues joint_angles(const Vector& U, const saltus::Model& model) {
    const int n = model.size();
    saltus::BodyValues q(n);
    for (int c = 0; c < n; ++c) {
      const int p = model.bodies[c].parent;
      q(c) = U(3 + 3 * c + saltus::kPitch) - (p >= 0 ? U(3 + 3 * p + saltus::kPitch) : 0.0);
    }
    return q;
  }

  saltus::ScenarioController paper_;  ///< the scenario's own controller, for the squat
};

}  // namespace

int main() {
  saltus::Scenario sc = saltus::paper_impulse_scenario();
  sc.name = "joint-pd";
  sc.energise.type = saltus::EnergiseType::none;  // the controller energises the jump itself
  sc.stop.at = saltus::StopAt::apex;
  sc.stop.time = 1.0;

  JointPD controller(sc);
  saltus::SimulateOptions options;
  options.controller = &controller;
  const saltus::JumpResult r = saltus::simulate(sc, options);
  const saltus::Summary& s = r.summary;
  std::printf("status: %s (%s)\n", saltus::to_string(s.status), s.message.c_str());
  if (s.liftoff_time) std::printf("lift-off at %.4f s\n", *s.liftoff_time);
  if (s.apex_time) std::printf("apex at %.4f s, CoG %.4f m high\n", *s.apex_time, s.com_apex);
  std::printf("jump height %.4f m, peak vertical ground force %.2f body weights\n", s.jump_height,
              s.peak_contact_force.z() / sc.model.weight());
  return s.status == saltus::Status::apex ? 0 : 1;
}
