// The summary tells the truth: its extrema are those of the computed solution up to the event
// that ended the run, the same with or without a trajectory and whatever the output step; an
// absent value is absent; the friction ratio's crossing of 1 is always timed; pulse edges are
// sampled on both sides; and the derived figures follow from their definitions.
#include <gtest/gtest.h>

#include "jump_test_util.hpp"
#include "saltus/core.hpp"
#include "saltus/io/output.hpp"
#include "saltus/jump/analysis.hpp"

namespace saltus {
namespace {

void expect_same_extrema(const Summary& a, const Summary& b, double rel) {
  auto near = [&](double x, double y, const char* what) {
    EXPECT_NEAR(x, y, rel * std::max(1.0, std::abs(y))) << what;
  };
  near(a.foot_rise, b.foot_rise, "foot_rise");
  near(a.com_apex, b.com_apex, "com_apex");
  near(a.jump_height, b.jump_height, "jump_height");
  for (int k = 0; k < 3; ++k)
    near(a.peak_contact_force(k), b.peak_contact_force(k), "peak_contact_force");
  near(a.max_friction_ratio, b.max_friction_ratio, "max_friction_ratio");
}

Scenario pulse_with_friction(double mu) {
  Scenario sc = paper_pulse_scenario();
  sc.friction.mu = mu;
  sc.stop.at = StopAt::slip;
  return sc;
}

TEST(Summary, ExtremaAreTheSameWithAndWithoutATrajectory) {
  for (const Scenario& sc :
       {pulse_with_friction(1.5), pulse_with_friction(2.0), test::flight_scenario(),
        test::touchdown_scenario(), paper_impulse_scenario()}) {
    const auto full = simulate(sc);
    const auto bare = simulate(sc, {.trajectory = false});
    EXPECT_EQ(full.summary.status, bare.summary.status);
    expect_same_extrema(full.summary, bare.summary, 1e-9);
  }
}

TEST(Summary, ExtremaDoNotDependOnTheOutputStep) {
  Scenario coarse = test::touchdown_scenario(), fine = coarse;
  coarse.integrator.output_step = 0.02;
  fine.integrator.output_step = 1e-4;
  expect_same_extrema(simulate(coarse).summary, simulate(fine).summary, 1e-9);
}

TEST(Summary, ExtremaStopAtTheEventThatEndsTheRun) {
  // mu 1.5 and 2 slip at different times, so their maxima differ, and each is the maximum of
  // its own trajectory up to the slip.
  const auto a = simulate(pulse_with_friction(1.5)), b = simulate(pulse_with_friction(2.0));
  ASSERT_EQ(a.summary.status, Status::slip);
  ASSERT_EQ(b.summary.status, Status::slip);
  EXPECT_LT(a.summary.final_time, b.summary.final_time);
  EXPECT_LT(a.summary.com_apex, b.summary.com_apex);
  for (const auto* r : {&a, &b}) {
    double com_max = -INFINITY;
    for (const auto& s : r->trajectory) com_max = std::max(com_max, s.com.z());
    EXPECT_NEAR(r->summary.com_apex, com_max, 1e-9);
  }
}

TEST(Summary, ExtremaAreThoseOfTheSolutionNotOfTheSamples) {
  // Sampled densely, the trajectory's maxima approach the summary's from below.
  Scenario sc = test::touchdown_scenario();
  sc.integrator.output_step = 2e-5;
  const auto r = simulate(sc);
  double com = -INFINITY, foot = -INFINITY, gz = 0;
  for (const auto& s : r.trajectory) {
    com = std::max(com, s.com.z());
    foot = std::max(foot, s.U(2) - r.trajectory.front().U(2));
    gz = std::max(gz, s.gamma1.z());
  }
  EXPECT_LE(com, r.summary.com_apex + 1e-12);
  EXPECT_NEAR(com, r.summary.com_apex, 1e-8);
  EXPECT_LE(foot, r.summary.foot_rise + 1e-12);
  EXPECT_NEAR(foot, r.summary.foot_rise, 1e-8);
  EXPECT_NEAR(gz, r.summary.peak_contact_force.z(), 1e-6 * gz);
}

TEST(Summary, CoGApexCountsTheFirstSample) {
  // With no energising and a weak hold the body only sinks: the apex is the squat's CoG.
  Scenario sc = paper_impulse_scenario();
  sc.energise.type = EnergiseType::none;
  sc.control.gravity_compensation = GravityCompensation::none;
  sc.control.desired_after_squat.row(kPitch) = sc.squat.pitch.transpose();
  sc.squat.duration = 0;
  sc.stop.time = 0.5;
  const auto r = simulate(sc);
  EXPECT_DOUBLE_EQ(r.summary.com_apex, r.trajectory.front().com.z());
}

TEST(Summary, FrictionRatioAboveOneIsAlwaysTimed) {
  Scenario sc = paper_pulse_scenario();
  sc.squat.pitch = Eigen::Vector4d(-1.1781, 0.5, -0.7, 0.8);
  for (bool trajectory : {true, false}) {
    const auto r = simulate(sc, {.trajectory = trajectory});
    const auto& s = r.summary;
    ASSERT_GT(s.max_friction_ratio, 1.0);
    ASSERT_TRUE(s.friction_ratio_above_1_time) << "max ratio " << s.max_friction_ratio;
    // It jumps over 1 where the pulse ends.
    EXPECT_DOUBLE_EQ(*s.friction_ratio_above_1_time, *s.pulse_end_time);
    if (!trajectory) continue;
    for (const auto& smp : r.trajectory) {
      const double gz = smp.gamma1.z();
      if (gz > 0.05 * sc.model.weight() && smp.gamma1.head<2>().norm() > gz) {
        EXPECT_EQ(smp.t, *s.friction_ratio_above_1_time);
        break;
      }
    }
  }
}

TEST(Summary, AbsentValuesAreNull) {
  const auto r = simulate(paper_impulse_scenario());
  ASSERT_FALSE(r.summary.liftoff_time);
  std::ostringstream os;
  write_summary_json(os, r, paper_impulse_scenario());
  const std::string j = os.str();
  for (const char* key :
       {"\"com_takeoff_velocity\": null", "\"flight_time\": null", "\"takeoff_rise\": null",
        "\"touchdown\": null", "\"liftoff_time\": null"})
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;
}

TEST(Summary, PulseEdgesAreSampledOnBothSides) {
  const Scenario sc = paper_pulse_scenario();
  const auto r = simulate(sc);
  ASSERT_TRUE(r.summary.pulse_end_time);
  EXPECT_DOUBLE_EQ(*r.summary.pulse_end_time, 0.14 + 0.05);
  std::vector<const Sample*> at_edge;
  for (const auto& s : r.trajectory)
    if (s.t == *r.summary.pulse_end_time) at_edge.push_back(&s);
  ASSERT_EQ(at_edge.size(), 2u);
  EXPECT_EQ(at_edge[0]->phase, at_edge[1]->phase);
  EXPECT_TRUE(at_edge[0]->U == at_edge[1]->U);
  // The pulse's 1200 N m on the foot is on before the edge and off after it.
  EXPECT_GT(at_edge[0]->link_torque(kPitch, 0) - at_edge[1]->link_torque(kPitch, 0), 1000.0);
}

TEST(Summary, FlightTimeTakeoffRiseAndJumpHeightFollowTheirDefinitions) {
  const Scenario sc = test::flight_scenario();
  const auto r = simulate(sc);
  const auto& s = r.summary;
  ASSERT_TRUE(s.liftoff_time);
  ASSERT_TRUE(s.flight_time && s.takeoff_rise);
  EXPECT_NEAR(*s.flight_time, s.final_time - *s.liftoff_time, 1e-12);
  const Sample& takeoff = test::sample_at(r, *s.liftoff_time);
  EXPECT_NEAR(*s.takeoff_rise, s.com_apex - takeoff.com.z(), 1e-12);
  // Standing: the foot flat, the other bodies upright (Table 1's lengths and masses).
  const double standing = (6 * 0.27 + 16 * 0.76 + 46 * 1.24) / 70.0;
  EXPECT_NEAR(s.jump_height, s.com_apex - standing, 1e-12);
  // The ballistic apex from the take-off velocity.
  const double vz = s.com_takeoff_velocity->z();
  EXPECT_NEAR(*s.takeoff_rise, vz * vz / (2 * 9.81), 1e-7);
}

}  // namespace
}  // namespace saltus
