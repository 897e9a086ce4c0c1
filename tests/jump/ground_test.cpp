// The ground is a ground: no point of the body passes below z = 0, in contact or in the air.
// Touchdown ends a flight, a toe that would accelerate into the ground does not lift off, a
// squat below the ground is refused, and a body already below a fall bound falls at once.
#include <gtest/gtest.h>

#include "jump_test_util.hpp"
#include "saltus/core.hpp"
#include "saltus/jump/analysis.hpp"

namespace saltus {
namespace {

using test::lowest_point;

/// The toe's vertical acceleration with the toe free, at a sample's state, under the airborne
/// controller of the scenario (computed here from the core, apart from the simulator).
double free_toe_acceleration_z(const Scenario& sc, const Sample& s) {
  Data data;
  ControllerOutput out;
  const VectorU<double, 4> U = s.U, W = s.W;  // the sample's run-time size, the paper's four bodies
  closed_loop_dynamics(sc.model, data, sc.control.muscles, U, W, phase_command(sc, Phase::airborne),
                       Contact::flight, out);
  return toe_acceleration(sc.model, data).z();
}

TEST(Ground, TouchdownEndsTheFlightWhereAPointReachesTheGround) {
  const Scenario sc = test::touchdown_scenario();
  const auto r = simulate(sc);
  const auto& s = r.summary;
  ASSERT_EQ(s.status, Status::touchdown) << s.message;
  ASSERT_TRUE(s.liftoff_time);
  ASSERT_TRUE(s.touchdown);
  EXPECT_EQ(s.touchdown->point, "toe");
  EXPECT_DOUBLE_EQ(s.touchdown->time, s.final_time);
  EXPECT_NEAR(s.touchdown->position.z(), 0.0, 1e-9);
  EXPECT_LT(s.touchdown->velocity.z(), 0.0);  // from above
  EXPECT_NE(s.message.find("toe reached the ground"), std::string::npos) << s.message;
  EXPECT_GE(lowest_point(r), -1e-9);
  // The reported state is the last sample's, and the toe's velocity follows from it.
  const Sample& last = r.trajectory.back();
  EXPECT_EQ(last.phase, Phase::airborne);
  EXPECT_TRUE(s.touchdown->U.isApprox(last.U, 1e-12));
  Data data;
  forward_kinematics(sc.model, data, last.U, last.W);
  EXPECT_TRUE(toe_velocity(sc.model, data).isApprox(s.touchdown->velocity, 1e-9));
  EXPECT_NEAR(*s.flight_time, s.touchdown->time - *s.liftoff_time, 1e-12);
}

TEST(Ground, NoPointPassesBelowTheGround) {
  // The cases: a stiff velocity gain, a doubled after-squat gain, other impulses.
  std::vector<Scenario> cases;
  auto a = test::flight_scenario();
  a.control.velocity_gain_ratio = 1.0;
  cases.push_back(a);
  auto b = test::flight_scenario();
  b.control.gain_scale_after_squat = 2.0;
  cases.push_back(b);
  auto c = paper_impulse_scenario();
  c.control.velocity_gain_ratio = 1.0;
  cases.push_back(c);
  auto d = paper_pulse_scenario();
  d.squat.pitch = Eigen::Vector4d(-1.1781, 0.5, -0.7, 0.8);
  cases.push_back(d);
  cases.push_back(test::touchdown_scenario());
  for (auto& sc : cases) {
    sc.stop.time = 1.5;
    const auto r = simulate(sc);
    EXPECT_GE(lowest_point(r), -1e-9) << to_string(r.summary.status) << ": " << r.summary.message;
    EXPECT_NE(r.summary.status, Status::error) << r.summary.message;
  }
}

TEST(Ground, AToeThatWouldAccelerateIntoTheGroundDoesNotLiftOff) {
  for (const Scenario& sc : {paper_impulse_scenario(), paper_pulse_scenario()}) {
    const auto r = simulate(sc);
    const auto& s = r.summary;
    EXPECT_EQ(s.status, Status::contact_inconsistent) << s.message;
    EXPECT_FALSE(s.liftoff_time);
    EXPECT_FALSE(s.com_takeoff_velocity);
    // The run ends where Gamma_z reaches zero, the toe still on the ground, and the toe freed
    // there would accelerate downward.
    const Sample& last = r.trajectory.back();
    EXPECT_EQ(last.phase, Phase::liftoff);
    EXPECT_NEAR(last.gamma1.z(), 0.0, 1e-6);
    EXPECT_GT(std::abs(last.gamma1.x()), 50.0);
    EXPECT_LT(free_toe_acceleration_z(sc, last), -10.0);
    EXPECT_NE(s.message.find("would accelerate into the ground"), std::string::npos);
    EXPECT_GE(lowest_point(r), -1e-12);
  }
}

TEST(Ground, ALiftOffLeavesTheToeRising) {
  const Scenario sc = test::flight_scenario();
  const auto r = simulate(sc);
  ASSERT_TRUE(r.summary.liftoff_time) << r.summary.message;
  EXPECT_EQ(r.summary.status, Status::end) << r.summary.message;
  const Sample& at = test::sample_at(r, *r.summary.liftoff_time);
  EXPECT_GE(free_toe_acceleration_z(sc, at), 0.0);
  for (const auto& smp : r.trajectory) {
    if (smp.phase == Phase::airborne) {
      ASSERT_GE(smp.points(2, 0), -1e-12) << "t = " << smp.t;
    }
  }
}

TEST(Ground, ASquatBelowTheGroundIsRefused) {
  auto sc = paper_impulse_scenario();
  sc.squat.pitch = Eigen::Vector4d(-9, 5, -8, 8);
  const std::string below = squat_below_ground(sc);
  EXPECT_NE(below.find("ankle at z = -0.2733 m"), std::string::npos) << below;
  EXPECT_NE(below.find("CoG at z = -0.2128 m"), std::string::npos) << below;
  try {
    validate(sc);
    FAIL() << "validate accepted a squat below the ground";
  } catch (const ScenarioValueError& e) {
    EXPECT_NE(std::string(e.what()).find("squat: the squat puts the body below the ground"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(simulate(sc), ScenarioValueError);
  EXPECT_TRUE(squat_below_ground(paper_impulse_scenario()).empty());
}

TEST(Ground, ABodyAlreadyBelowAFallBoundFallsAtOnce) {
  auto sc = paper_impulse_scenario();
  sc.fall.com_below = 0.8;  // the squat's CoG is at 0.7174 m
  const auto r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::fall) << r.summary.message;
  EXPECT_EQ(r.summary.final_time, 0.0);
  EXPECT_EQ(r.trajectory.size(), 1u);
}

TEST(Ground, StandingPostureHasTheFootFlat) {
  const Model model = hemami_wyman_2012();
  Data data;
  const auto U = standing_posture<4>(model);
  position_kinematics(model, data, U, VectorU<double, 4>::Zero());
  EXPECT_NEAR(chain_point(model, data, 0).z(), 0.0, 1e-15);
  EXPECT_NEAR(chain_point(model, data, 1).z(), 0.0, 1e-15);
  EXPECT_LT(chain_point(model, data, 1).x(), 0.0);  // the ankle behind the toe
  // Above the ankle the bodies stand upright: leg CoG 0.27 m, thigh 0.51 + 0.25, trunk
  // 0.96 + 0.28 (Table 1).
  const double expected = (2 * 0.0 + 6 * 0.27 + 16 * 0.76 + 46 * 1.24) / 70.0;
  EXPECT_NEAR(standing_com_height(model), expected, 1e-12);
}

}  // namespace
}  // namespace saltus
