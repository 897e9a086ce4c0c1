// A controller of one's own (SimulateOptions::controller): the scenario's controller written
// through the interface gives the built-in run bit for bit, in every phase and on every ground;
// what the interface passes and what it refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "../../src/dispatch.hpp"
#include "jump_test_util.hpp"
#include "saltus/jump/jump_controller.hpp"

namespace saltus {
namespace {

/// The run with the scenario's own controller and with ScenarioController through the
/// interface, both at the given Jacobian.
struct RunPair {
  JumpResult builtin, through_interface;
};
RunPair run_both(Scenario sc, JacobianKind jacobian = JacobianKind::difference) {
  sc.integrator.jacobian = jacobian;
  RunPair r;
  r.builtin = simulate(sc);
  ScenarioController controller(sc);
  SimulateOptions options;
  options.controller = &controller;
  r.through_interface = simulate(sc, options);
  return r;
}

/// Whether the 4-body run computes in the library's x86-64-v3 clones (src/dispatch.hpp), where
/// the scenario's controller is compiled into the right-hand side with fused multiply-adds that
/// a controller outside the library's hot paths does not share: the two agree to rounding
/// there, bit for bit everywhere else.
constexpr bool kFourBodiesInClones = SALTUS_DISPATCHING == 1;

/// Every sample and the summary's events and counters the same, bit for bit.
void expect_identical(const JumpResult& a, const JumpResult& b) {
  const Summary &sa = a.summary, &sb = b.summary;
  EXPECT_EQ(sa.status, sb.status);
  EXPECT_EQ(sa.message, sb.message);
  EXPECT_EQ(sa.liftoff_time, sb.liftoff_time);
  EXPECT_EQ(sa.stats.steps, sb.stats.steps);
  EXPECT_EQ(sa.stats.rhs_evals, sb.stats.rhs_evals);
  EXPECT_EQ(sa.stats.root_evals, sb.stats.root_evals);
  EXPECT_EQ(sa.com_apex, sb.com_apex);
  EXPECT_EQ(sa.peak_contact_force, sb.peak_contact_force);
  ASSERT_EQ(sa.touchdown.has_value(), sb.touchdown.has_value());
  if (sa.touchdown) {
    EXPECT_EQ(sa.touchdown->time, sb.touchdown->time);
  }
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const Sample &x = a.trajectory[i], &y = b.trajectory[i];
    SCOPED_TRACE("sample " + std::to_string(i) + " at t = " + std::to_string(x.t));
    ASSERT_EQ(x.t, y.t);
    ASSERT_EQ(x.phase, y.phase);
    ASSERT_EQ(x.U, y.U);
    ASSERT_EQ(x.W, y.W);
    ASSERT_EQ(x.gamma1, y.gamma1);
    ASSERT_EQ(x.link_torque, y.link_torque);
    ASSERT_EQ(x.u_pitch, y.u_pitch);
    ASSERT_EQ(x.joint_torque_pitch, y.joint_torque_pitch);
    ASSERT_EQ(x.external_torque, y.external_torque);
    ASSERT_EQ(x.work, y.work);
    ASSERT_EQ(x.ground_work, y.ground_work);
    ASSERT_EQ(x.contact_force, y.contact_force);
  }
}

/// The same events to `dt` (s) and the states of the samples before the first touchdown to
/// `rel` of their size.
void expect_close(const JumpResult& a, const JumpResult& b, double dt, double rel) {
  const Summary &sa = a.summary, &sb = b.summary;
  EXPECT_EQ(sa.status, sb.status);
  ASSERT_EQ(sa.liftoff_time.has_value(), sb.liftoff_time.has_value());
  if (sa.liftoff_time) {
    EXPECT_NEAR(*sa.liftoff_time, *sb.liftoff_time, dt);
  }
  ASSERT_EQ(sa.touchdown.has_value(), sb.touchdown.has_value());
  if (sa.touchdown) {
    EXPECT_NEAR(sa.touchdown->time, sb.touchdown->time, dt);
  }
  const double end = sa.touchdown ? sa.touchdown->time - dt : sa.final_time;
  const std::size_t n = std::min(a.trajectory.size(), b.trajectory.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < n && a.trajectory[i].t < end; ++i) {
    const Sample &x = a.trajectory[i], &y = b.trajectory[i];
    if (x.t != y.t) {  // an event's sample
      ASSERT_NEAR(x.t, y.t, dt);
      continue;
    }
    EXPECT_LE((x.U - y.U).norm(), rel * (1 + x.U.norm())) << "t = " << x.t;
    EXPECT_LE((x.W - y.W).norm(), rel * (1 + x.W.norm())) << "t = " << x.t;
    EXPECT_LE((x.gamma1 - y.gamma1).norm(), rel * (1 + x.gamma1.norm())) << "t = " << x.t;
    ++compared;
  }
  EXPECT_GT(compared, 100u);
}

/// Bit for bit where both compute in the same code, else to rounding (kFourBodiesInClones).
void expect_same_four_body_run(const RunPair& r) {
  if (kFourBodiesInClones)
    expect_close(r.builtin, r.through_interface, 1e-9, 1e-8);
  else
    expect_identical(r.builtin, r.through_interface);
}

/// The paper's body landing on rigid ground with unbounded friction: the toe comes down at
/// about t = 0.66 s (touchdown_scenario()) and sticks.
Scenario rigid_landing() {
  Scenario sc = test::touchdown_scenario();
  sc.stop.at = StopAt::end;
  sc.stop.time = 1.0;
  return sc;
}

TEST(UserController, ThePaperControllerThroughTheInterfaceGivesTheSameFourBodyJumps) {
  // The pulse's edges and ramps, the push-off, the lift-off's question (the air's torques at
  // the pinned toe) and the flight to the apex.
  Scenario pulse = test::pulse_flight_scenario();
  pulse.energise.rise = 0.01;
  pulse.energise.fall = 0.01;
  pulse.stop.at = StopAt::apex;
  const RunPair ramped = run_both(pulse);
  ASSERT_EQ(ramped.builtin.summary.status, Status::apex);
  expect_same_four_body_run(ramped);
  // The touchdown's posture, the impact and the choice of modes under the landing's command.
  const RunPair land = run_both(rigid_landing());
  ASSERT_TRUE(land.builtin.summary.touchdown.has_value());
  EXPECT_EQ(land.builtin.summary.status, Status::end);
  expect_same_four_body_run(land);
  // The paper's impulse, whose toe cannot lift off.
  const RunPair paper = run_both(paper_impulse_scenario());
  ASSERT_EQ(paper.builtin.summary.status, Status::contact_inconsistent);
  expect_same_four_body_run(paper);
}

TEST(UserController, ThePaperControllerThroughTheInterfaceIsBitIdenticalOnSixBodies) {
  // The body with arms: its impulse (the toe cannot lift off), a ramped pulse, and a jump that
  // lands on compliant ground; the jump of six bodies runs the plain code in every build.
  const RunPair impulse = run_both(paper_arms_scenario());
  ASSERT_EQ(impulse.builtin.summary.status, Status::contact_inconsistent);
  expect_identical(impulse.builtin, impulse.through_interface);
  Scenario pulse = paper_arms_scenario();
  pulse.energise.type = EnergiseType::pulse_link;
  pulse.energise.values << 1500, -700, 2000, -800, -300, -300;
  pulse.energise.rise = pulse.energise.fall = 0.01;
  const RunPair ramped = run_both(pulse);
  ASSERT_TRUE(ramped.builtin.summary.pulse_end_time.has_value());
  expect_identical(ramped.builtin, ramped.through_interface);
  Scenario soft = paper_arms_scenario();
  soft.energise.values << 2.0, -2.0, 4.0, -2.7, -2.7, -2.7;
  soft.friction.mu = 0.8;
  soft.ground.model = GroundModel::compliant;
  soft.stop.time = 1.0;
  const RunPair compliant = run_both(soft);
  ASSERT_TRUE(compliant.builtin.summary.touchdown.has_value());
  expect_identical(compliant.builtin, compliant.through_interface);
}

TEST(UserController, ItsExactJacobianCarriesASlidingPushOffAndALandingToRest) {
  // The paper's jump-and-land with mu = 0.8: the pinned toe slides before it lifts off, then
  // the body lands and stands. CVODE's difference quotients fail where the toe starts to slide
  // (the slip's direction turns within their perturbation); the exact Jacobian with the
  // controller's torques by differences carries it.
  Scenario sc = test::flight_scenario();
  sc.energise.values = Eigen::Vector4d(2.0, -2.0, 4.0, -2.70);
  sc.friction.mu = 0.8;
  sc.stop.at = StopAt::rest;
  sc.stop.time = 4.0;
  const RunPair r = run_both(sc, JacobianKind::exact);
  ASSERT_EQ(r.builtin.summary.status, Status::rest);
  EXPECT_EQ(r.through_interface.summary.status, Status::rest);
  expect_close(r.builtin, r.through_interface, 1e-8, 1e-7);
  // Each Jacobian's controller columns cost two torques per state variable, yet the steps stay
  // within a few percent of the built-in run's.
  EXPECT_LT(std::abs(r.through_interface.summary.stats.steps - r.builtin.summary.stats.steps),
            r.builtin.summary.stats.steps / 20);
}

/// Records what each call sees, then asks the scenario's controller.
class Recorder final : public JumpController {
 public:
  explicit Recorder(const Scenario& sc) : inner_(sc) {}
  struct Call {
    bool segment = false;
    double t = 0;
    Phase phase = Phase::squat;
    GroundContact contact = GroundContact::none;
    std::size_t modes = 0;
    double t_energise = 0;
    bool touchdown = false;
    StateValues U;
  };
  std::vector<Call> calls;

  void begin_segment(const ControllerInput& in) override {
    record(in, true);
    inner_.begin_segment(in);
  }
  void torques(const ControllerInput& in, ControllerTorques& out) override {
    record(in, false);
    inner_.torques(in, out);
  }

 private:
  void record(const ControllerInput& in, bool segment) {
    calls.push_back({segment, in.t, in.phase, in.contact, in.modes.size(), in.t_energise,
                     in.touchdown != nullptr, in.U()});
  }
  ScenarioController inner_;
};

TEST(UserController, TheInputSaysThePhaseTheContactAndTheEnergisingTime) {
  const Scenario sc = rigid_landing();
  Recorder rec(sc);
  SimulateOptions options;
  options.controller = &rec;
  const JumpResult r = simulate(sc, options);
  ASSERT_TRUE(r.summary.touchdown.has_value());
  const double td = r.summary.touchdown->time;
  ASSERT_FALSE(rec.calls.empty());
  EXPECT_TRUE(rec.calls.front().segment);
  EXPECT_EQ(rec.calls.front().t, 0.0);
  int segments = 0, airborne_segments_checked = 0;
  for (const auto& c : rec.calls) {
    segments += c.segment;
    EXPECT_EQ(c.U.size(), 15);
    // Before the energising NaN, after it the squat's end.
    if (c.phase == Phase::squat && c.t < sc.squat.duration) {
      EXPECT_TRUE(std::isnan(c.t_energise));
    }
    if (c.phase != Phase::squat) {
      EXPECT_EQ(c.t_energise, sc.squat.duration);
    }
    if (c.touchdown) {
      EXPECT_GE(c.t, td);
    }
    if (c.phase == Phase::contact) {
      EXPECT_TRUE(c.touchdown);
    }
    switch (c.phase) {
      case Phase::squat:
      case Phase::liftoff:
        EXPECT_EQ(c.contact, GroundContact::toe_pinned);
        break;
      case Phase::airborne:
        EXPECT_EQ(c.contact, GroundContact::none);
        // In the air U holds X_1 where the foot is, as the trajectory's sample there.
        if (c.segment)
          for (const Sample& s : r.trajectory)
            if (s.t == c.t && s.phase == Phase::airborne) {
              EXPECT_LT((c.U - s.U).norm(), 1e-12);
              ++airborne_segments_checked;
            }
        break;
      case Phase::contact:
        EXPECT_EQ(c.contact, GroundContact::points);
        EXPECT_EQ(c.modes, 2u);  // the toe and the heel
        break;
    }
  }
  EXPECT_GE(segments, 4);  // squat, push-off, flight, landing
  EXPECT_GE(airborne_segments_checked, 1);
}

/// Torques that throw after a given time, or give N of the wrong size.
class Faulty final : public JumpController {
 public:
  explicit Faulty(bool wrong_size) : wrong_size_(wrong_size) {}
  void torques(const ControllerInput& in, ControllerTorques& out) override {
    if (wrong_size_) {
      out.N.setZero(3, in.bodies() + 1);
      return;
    }
    if (in.t > 0.05) throw std::runtime_error("controller gave up");
  }

 private:
  bool wrong_size_;
};

TEST(UserController, AControllersExceptionLeavesSimulateWithNoResult) {
  const Scenario sc = paper_impulse_scenario();
  Faulty gives_up(false), wrong(true);
  SimulateOptions options;
  options.controller = &gives_up;
  EXPECT_THROW(
      {
        try {
          simulate(sc, options);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "controller gave up");
          throw;
        }
      },
      std::runtime_error);
  // Into a result of the Simulator: left empty.
  Simulator sim;
  JumpResult r = simulate(paper_pulse_scenario());
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_THROW(sim.simulate(sc, options, r), std::runtime_error);
  EXPECT_TRUE(r.trajectory.empty());
  options.controller = &wrong;
  EXPECT_THROW(simulate(sc, options), std::invalid_argument);
}

/// The muscle jump's torques by the scenario's controller, and from the energising on its own
/// excitations: the extensors' full, less as the trunk pitches forward (a function of the state,
/// so that its derivatives reach the Jacobian), the flexors' none. A fault on request: too few
/// excitations, or one that is not a number.
class Exciting final : public JumpController {
 public:
  enum class Fault { none, too_few, not_a_number };
  explicit Exciting(const Scenario& sc, Fault fault = Fault::none)
      : inner_(sc), muscles_(sc.control.musculotendons), fault_(fault) {}

  void begin_segment(const ControllerInput& in) override { inner_.begin_segment(in); }
  void torques(const ControllerInput& in, ControllerTorques& out) override {
    inner_.torques(in, out);
    if (std::isnan(in.t_energise)) return;  // the squat: the run's feedback
    out.excitations.resize(static_cast<Eigen::Index>(muscles_.size()));
    for (std::size_t m = 0; m < muscles_.size(); ++m)
      out.excitations(static_cast<Eigen::Index>(m)) = excitation(muscles_[m].name, in);
    if (fault_ == Fault::too_few) out.excitations.conservativeResize(2);
    if (fault_ == Fault::not_a_number) out.excitations(1) = std::nan("");
  }

  /// What it gives muscle `name` at `in`, after the energising.
  static double excitation(const std::string& name, const ControllerInput& in) {
    if (name == "tibialis_anterior" || name == "iliopsoas") return 0.0;
    const double trunk_rate = in.W()(3 + 3 * 3 + kPitch);
    return 0.8 + 0.2 * std::tanh(0.5 * trunk_rate);
  }

 private:
  ScenarioController inner_;
  std::vector<JointMuscle> muscles_;
  Fault fault_;
};

TEST(UserController, ItsExcitationsDriveTheMuscles) {
  Scenario sc = muscle_jump_scenario();
  Exciting exciting(sc);
  SimulateOptions options;
  options.controller = &exciting;
  options.trajectory = true;
  const JumpResult r = simulate(sc, options);
  ASSERT_EQ(r.summary.status, Status::apex) << r.summary.message;
  const double t0 = *r.summary.energise_time;
  int given = 0;
  for (const Sample& s : r.trajectory) {
    if (s.t <= t0 || s.phase == Phase::squat) continue;
    ControllerInput in;
    in.u = s.U.data();
    in.w = s.W.data();
    in.dofs = static_cast<int>(s.U.size());
    for (std::size_t m = 0; m < s.muscles.size(); ++m)
      ASSERT_NEAR(s.muscles[m].excitation,
                  Exciting::excitation(sc.control.musculotendons[m].name, in), 1e-12)
          << sc.control.musculotendons[m].name << " at " << s.t;
    ++given;
  }
  EXPECT_GT(given, 100);
  test::expect_energy_balance(r, 1e-6);
  ASSERT_TRUE(r.summary.takeoff_rise);
  EXPECT_GT(*r.summary.takeoff_rise, 0.1);  // the extensors jump

  // The exact Jacobian carries the excitations' derivatives: entry by entry, every third
  // Jacobian against the right-hand side's difference quotients.
  options.trajectory = false;
  test::JacobianCheck check(3, test::kPaperStates, 7);
  {
    // Not in the toe's slide before the take-off (muscle_jump_test.cpp says why).
    Scenario to_slip = sc;
    to_slip.stop.at = StopAt::slip;
    const JumpResult slip = simulate(to_slip, options);
    ASSERT_EQ(slip.summary.status, Status::slip) << slip.summary.message;
    check.skip(slip.summary.final_time, *r.summary.liftoff_time);
  }
  const JumpResult probed = test::run_probed(sc, check, options);
  ASSERT_EQ(probed.summary.status, Status::apex) << probed.summary.message;
  EXPECT_GE(check.checked, 10);
  EXPECT_LT(check.worst, 1e-5) << check.worst_at;
  // Kinks at the state: the relaxed flexors' activations at their least, and little else.
  EXPECT_LE(check.kinked, 3 * check.checked);
  // And up to the slide (where CVODE's difference quotients fail) it gives their push-off.
  sc.integrator.rtol = 1e-10;
  sc.integrator.atol = 1e-12;
  sc.stop.at = StopAt::slip;
  const JumpResult exact = simulate(sc, options);
  sc.integrator.jacobian = JacobianKind::difference;
  const JumpResult differences = simulate(sc, options);
  ASSERT_EQ(exact.summary.status, Status::slip) << exact.summary.message;
  ASSERT_EQ(differences.summary.status, Status::slip) << differences.summary.message;
  EXPECT_NEAR(exact.summary.final_time, differences.summary.final_time, 1e-7);
  EXPECT_LE(exact.summary.stats.jac_evals, differences.summary.stats.jac_evals + 5);
}

TEST(UserController, ExcitationsOfTheWrongSizeOrNotNumbersAreRefused) {
  const Scenario sc = muscle_jump_scenario();
  for (const auto fault : {Exciting::Fault::too_few, Exciting::Fault::not_a_number}) {
    Exciting faulty(sc, fault);
    SimulateOptions options;
    options.controller = &faulty;
    EXPECT_THROW(simulate(sc, options), std::invalid_argument);
  }
  // Without musculotendons there is nothing to excite.
  const Scenario paper = paper_pulse_scenario();
  Exciting excites(sc);
  SimulateOptions options;
  options.controller = &excites;
  EXPECT_THROW(simulate(paper, options), std::invalid_argument);
}

TEST(UserController, TheScenariosControllerRefusesAScenarioValidateRefuses) {
  Scenario sc = paper_pulse_scenario();
  TorqueTable table;
  table.time = Eigen::Vector2d(0, 0.1);
  table.joints = {{"elbow", Eigen::Vector2d(100, 0)}};  // no such joint
  sc.energise = torque_table_energising(table);
  EXPECT_THROW(ScenarioController{sc}, ScenarioValueError);
  table.joints[0].joint = "knee";
  sc.energise = torque_table_energising(table);
  EXPECT_NO_THROW(ScenarioController{sc});
}

}  // namespace
}  // namespace saltus
