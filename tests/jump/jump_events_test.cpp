// Every event and status of the phase machine, each triggered by a scenario made for it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "jump_test_util.hpp"
#include "saltus/core.hpp"

namespace saltus {
namespace {

TEST(JumpEvents, ApexStopsTheRun) {
  auto sc = test::flight_scenario();
  sc.stop.at = StopAt::apex;
  const auto r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::apex);
  ASSERT_TRUE(r.summary.apex_time);
  EXPECT_DOUBLE_EQ(r.summary.final_time, *r.summary.apex_time);
  EXPECT_NEAR(r.trajectory.back().com_v.z(), 0.0, 1e-7);
  EXPECT_EQ(r.trajectory.back().phase, Phase::airborne);
}

TEST(JumpEvents, LiftOffWhenTheVerticalForceReachesZero) {
  const auto r = simulate(test::flight_scenario());
  ASSERT_TRUE(r.summary.liftoff_time);
  const double t = *r.summary.liftoff_time;
  // The last contact sample is at lift-off with Gamma_z = 0, the next is airborne.
  for (std::size_t k = 0; k + 1 < r.trajectory.size(); ++k) {
    if (r.trajectory[k].phase == Phase::liftoff && r.trajectory[k + 1].phase == Phase::airborne) {
      EXPECT_DOUBLE_EQ(r.trajectory[k].t, t);
      EXPECT_NEAR(r.trajectory[k].gamma1.z(), 0.0, 1e-6);
      EXPECT_DOUBLE_EQ(r.trajectory[k + 1].t, t);
      return;
    }
  }
  FAIL() << "no lift-off transition in the trajectory";
}

TEST(JumpEvents, SlipWhenTheFrictionConeIsLeft) {
  auto sc = paper_impulse_scenario();
  sc.friction.mu = 0.3;
  sc.stop.at = StopAt::slip;
  const auto r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::slip);
  const auto& g = r.trajectory.back().gamma1;
  EXPECT_NEAR(g.head<2>().norm(), 0.3 * g.z(), 1e-6 * g.z());
  EXPECT_FALSE(r.summary.liftoff_time);
}

TEST(JumpEvents, FallWhenTheCoGDropsBelowTheBound) {
  auto sc = paper_impulse_scenario();
  sc.energise.type = EnergiseType::none;
  sc.control.gravity_compensation = GravityCompensation::none;
  sc.control.gain_scale_after_squat = 0.05;
  sc.fall.com_below = 0.6;  // reached before a point of the folding body reaches the ground
  sc.stop.time = 2.0;
  const auto r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::fall) << r.summary.message;
  const auto& last = r.trajectory.back();
  Data data;
  forward_kinematics(sc.model, data, last.U, last.W);
  const double trunk_z = data.X[3].z();
  const bool com = std::abs(last.com.z() - sc.fall.com_below) < 1e-6;
  const bool trunk = std::abs(trunk_z - sc.fall.trunk_below) < 1e-6;
  EXPECT_TRUE(com || trunk) << "CoG z " << last.com.z() << ", trunk z " << trunk_z;
}

TEST(JumpEvents, NoLiftOffWithAWeakPulse) {
  auto sc = paper_pulse_scenario();
  sc.energise.values /= 10.0;
  sc.control.desired_after_squat.row(kPitch) = sc.squat.pitch.transpose();
  sc.stop.time = 0.6;
  const auto r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::no_liftoff) << r.summary.message;
  EXPECT_FALSE(r.summary.liftoff_time);
  EXPECT_DOUBLE_EQ(r.summary.final_time, 0.6);
}

TEST(JumpEvents, PullingContactForceLiftsOffAtOnce) {
  auto sc = paper_impulse_scenario();
  sc.squat.duration = 0.0;
  sc.energise.values *= 3.0;  // the impulse leaves the toe pulling on the ground
  const auto r = simulate(sc);
  ASSERT_TRUE(r.summary.liftoff_time);
  EXPECT_EQ(*r.summary.liftoff_time, 0.0);
  // Not one step was taken in contact after the impulse.
  EXPECT_EQ(r.summary.phase_stats[static_cast<int>(Phase::liftoff)].steps, 0);
}

TEST(JumpEvents, IntegratorFailureIsReportedWithFlagTimeAndPhase) {
  auto sc = paper_impulse_scenario();
  sc.integrator.max_steps = 10;
  const auto r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::error);
  EXPECT_NE(r.summary.message.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.summary.message;
  // The squat is at rest and takes long steps; the impulse starts the hard part.
  EXPECT_NE(r.summary.message.find("in phase liftoff"), std::string::npos) << r.summary.message;
  EXPECT_NE(r.summary.message.find("t = "), std::string::npos) << r.summary.message;
  EXPECT_FALSE(r.trajectory.empty());  // the last good state is kept
  // The step limit is per phase with or without a trajectory.
  SimulateOptions summary_only;
  summary_only.trajectory = false;
  const auto q = simulate(sc, summary_only);
  EXPECT_EQ(q.summary.status, Status::error);
  EXPECT_NE(q.summary.message.find("CV_TOO_MUCH_WORK"), std::string::npos) << q.summary.message;
  EXPECT_NE(q.summary.message.find("in phase liftoff"), std::string::npos) << q.summary.message;
  // The same flag, time and phase: "CVODE <flag> at t = ... s in phase ... (<CVODE's words>)".
  const auto head = [](const std::string& m) { return m.substr(0, m.find(" (")); };
  EXPECT_EQ(head(q.summary.message), head(r.summary.message));
}

TEST(JumpEvents, ImpulseGivenAsTorquesMatchesImpulseGivenAsRates) {
  const auto by_rates = simulate(test::flight_scenario());
  auto sc = test::flight_scenario();
  sc.energise.type = EnergiseType::impulse_torques;
  sc.energise.values = by_rates.summary.impulse->nd_pitch;
  const auto by_torques = simulate(sc);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(by_torques.summary.impulse->pitch_rates(i),
                by_rates.summary.impulse->pitch_rates(i), 1e-9);
  EXPECT_NEAR(*by_torques.summary.liftoff_time, *by_rates.summary.liftoff_time, 1e-9);
}

TEST(JumpEvents, PulseAsJointTorquesEqualsPulseAsLinkTorques) {
  auto joint = paper_pulse_scenario();
  joint.energise.type = EnergiseType::pulse_joint;
  joint.energise.values = Eigen::Vector4d(100, -1100, 580, -920);
  const auto a = simulate(paper_pulse_scenario()).summary, b = simulate(joint).summary;
  EXPECT_EQ(a.status, b.status);
  EXPECT_NEAR(a.final_time, b.final_time, 1e-9);
  EXPECT_NEAR(a.foot_rise, b.foot_rise, 1e-9);
}

TEST(JumpEvents, ARampedPulseLiftsOffFromTheDynamicsNotAtItsEnd) {
  // Strong enough that the vertical force falls below zero the instant a step pulse stops: over
  // a band of widths the step's lift-off is its end, t0 + width. With 10 ms ramps the force
  // reaches zero during the fall, by the dynamics, and the lift-off time is smooth in the width.
  auto step = test::pulse_flight_scenario();
  step.stop.at = StopAt::apex;
  step.stop.time = 2.0;
  auto ramped = step;
  ramped.energise.rise = ramped.energise.fall = 0.01;
  std::array<double, 3> liftoff{};
  for (int k = 0; k < 3; ++k) {
    const double width = 0.095 + 0.001 * k;
    step.energise.width = ramped.energise.width = width;
    const auto s = simulate(step).summary;
    ASSERT_TRUE(s.liftoff_time && s.pulse_end_time) << s.message;
    EXPECT_EQ(*s.liftoff_time, *s.pulse_end_time) << width;
    const auto r = simulate(ramped).summary;
    ASSERT_TRUE(r.liftoff_time && r.pulse_end_time) << r.message;
    EXPECT_LT(*r.liftoff_time, *r.pulse_end_time - 1e-4) << width;
    EXPECT_EQ(r.status, Status::apex);
    liftoff[static_cast<std::size_t>(k)] = *r.liftoff_time;
  }
  EXPECT_LT(std::abs(liftoff[2] - 2 * liftoff[1] + liftoff[0]), 1e-5);
}

TEST(JumpEvents, SingularSingleJointBlockIsRejected) {
  auto sc = paper_impulse_scenario();
  sc.control.muscles.E[kPitch].col(0).setZero();
  EXPECT_THROW(simulate(sc), ScenarioValueError);
}

}  // namespace
}  // namespace saltus
