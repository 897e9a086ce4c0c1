// The jump of bodies other than the paper's four: the arms preset, chains and trees of 2 to 12
// bodies, through the same simulator (one instantiation per body count; a count the build does
// not compile, SALTUS_BODY_COUNTS, skips its tests).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "../body_counts.hpp"
#include "jump_test_util.hpp"
#include "saltus/core.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus {
namespace {

/// The arms preset with the impulse-flight rates on the legs and trunk (impulse_flight_scenario)
/// and the arms given the trunk's pitch rate, as if held to it: the body lifts off and flies.
Scenario arms_flight_scenario() {
  Scenario sc = paper_arms_scenario();
  sc.name = "arms-flight";
  sc.energise.values << 4.0, 0.0, 6.0, -2.70, -2.70, -2.70;
  return sc;
}

/// A chain of n unit bodies standing upright (default_scenario: upright, at rest), no
/// energising: it must stand still.
Scenario standing_chain(int n) {
  Model m = make_chain_model(n);
  for (int i = 0; i < n; ++i) {
    auto& b = m.bodies[static_cast<std::size_t>(i)];
    b.name = "link" + std::to_string(i + 1);
    b.inertia = Eigen::Vector3d(0.02, 0.02, 0.005);
    b.r = Eigen::Vector3d(0, 0, -0.15);
    b.s = Eigen::Vector3d(0, 0, 0.15);
  }
  Scenario sc = default_scenario(m);
  sc.name = "chain";
  sc.energise.type = EnergiseType::none;
  sc.squat.duration = 0.2;
  sc.stop.time = 0.3;
  sc.fall.com_below = sc.fall.trunk_below = 0.1;  // m: the short chains stand lower than a body
  return sc;
}

/// An eight-body tree: the arms preset with a head on the trunk and a second arm on the
/// shoulder (a branch: two children of the trunk besides the first arm).
Model eight_body_tree() {
  Model m = hemami_wyman_2012_arms();
  const int trunk = m.find("trunk");
  BodyTpl<double> head;
  head.name = "head";
  head.parent = trunk;
  head.joint = "neck";
  head.mass = 4.0;
  head.inertia = Eigen::Vector3d(0.02, 0.02, 0.015);
  head.r = Eigen::Vector3d(0, 0, -0.1);
  head.s = Eigen::Vector3d(0, 0, 0.1);
  head.points = {{"crown", head.s}};
  m.bodies.push_back(head);
  BodyTpl<double> arm = m.bodies[static_cast<std::size_t>(m.find("upper_arm"))];
  arm.name = "upper_arm_2";
  arm.joint = "shoulder_2";
  arm.parent = trunk;
  arm.mass *= 0.5;
  arm.inertia *= 0.5;
  arm.points = {{"elbow_2", arm.s}};
  m.bodies.push_back(arm);
  return m;
}

TEST(TreeJump, ArmsPresetSquatIsAStableEquilibrium) {
  SALTUS_SKIP_UNLESS_COMPILED(6);
  const SquatAnalysis a = analyse_squat(paper_arms_scenario());
  EXPECT_TRUE(a.com_over_base);
  EXPECT_LT(a.residual_acceleration, 1e-9);
  EXPECT_LT(a.max_real_part, 0.0);  // check's "stable"
  EXPECT_EQ(a.eigenvalues.size(), 36);
  EXPECT_TRUE(squat_warnings(a).empty());
}

TEST(TreeJump, DefaultMusclesHoldTheSquat) {
  // default_muscles() on the paper's body, the arms preset and a branched eight-body tree, each
  // in its squat: the linearised squat is stable.
  SALTUS_SKIP_UNLESS_COMPILED(6);
  SALTUS_SKIP_UNLESS_COMPILED(8);
  Scenario paper = paper_impulse_scenario(), arms = paper_arms_scenario();
  Scenario eight = default_scenario(eight_body_tree());
  eight.squat.pitch.head<6>() = arms.squat.pitch;
  eight.squat.pitch.tail<2>().setConstant(arms.squat.pitch(3));
  for (Scenario* sc : {&paper, &arms, &eight}) {
    sc->control.muscles = default_muscles(sc->model);
    const SquatAnalysis a = analyse_squat(*sc);
    EXPECT_LT(a.max_real_part, 0.0) << sc->model.size() << " bodies";
    EXPECT_LT(a.residual_acceleration, 1e-9);
  }
}

TEST(TreeJump, ArmsPresetHasTheWholeBodyOfThePaper) {
  // The arms hang along the trunk in the squat: the body's mass and CoG are the paper's.
  SALTUS_SKIP_UNLESS_COMPILED(6);
  const Scenario arms = paper_arms_scenario(), paper = paper_impulse_scenario();
  EXPECT_NEAR(arms.model.total_mass(), paper.model.total_mass(), 1e-12);
  EXPECT_NEAR(standing_com_height(arms.model), standing_com_height(paper.model), 1e-12);
  EXPECT_TRUE(squat_below_ground(arms).empty());
  EXPECT_EQ(arms.control.muscles.pairs(), 8);
  EXPECT_EQ(arms.control.muscles.names[4], "shoulder");
  EXPECT_EQ(arms.control.muscles.names[5], "elbow");
}

TEST(TreeJump, ArmsFlightSamplesEveryBodyAndPointAndBalancesEnergy) {
  SALTUS_SKIP_UNLESS_COMPILED(6);
  const JumpResult r = simulate(arms_flight_scenario());
  ASSERT_TRUE(r.summary.liftoff_time) << r.summary.message;
  const auto points = body_points(paper_arms_scenario().model);
  for (const Sample& s : r.trajectory) {
    ASSERT_EQ(s.U.size(), 21);
    ASSERT_EQ(s.link_torque.cols(), 6);
    ASSERT_EQ(s.joint_torque_pitch.size(), 6);
    ASSERT_EQ(s.points.cols(), static_cast<Eigen::Index>(points.size()));
  }
  // The toe stays on the origin while pinned; every point stays above the ground.
  for (const Sample& s : r.trajectory) {
    if (s.phase == Phase::squat || s.phase == Phase::liftoff) {
      ASSERT_LT(s.points.col(0).norm(), 1e-12) << "t = " << s.t;
    }
  }
  EXPECT_GT(test::lowest_point(r), -1e-9);
  test::expect_energy_balance(r, 1e-7);
  // The vertical momentum gained over the contact is the contact impulse minus the weight's.
  const Summary& s = r.summary;
  EXPECT_NEAR(s.contact_impulse_z, s.momentum_gain_z, 1e-6 * std::abs(s.momentum_gain_z));
}

TEST(TreeJump, InternalFlightConservesTheTreesAngularMomentum) {
  // The arms jump made 3-D, with only internal torques in the air: no external torque, and the
  // angular momentum about the CoG constant through the flight; in the paper's flight mode the
  // pairs and Nc push on nothing.
  SALTUS_SKIP_UNLESS_COMPILED(6);
  Scenario sc = arms_flight_scenario();
  sc.control.flight = FlightControl::internal;
  sc.squat.omega(kRoll, 3) = 0.2;
  sc.squat.omega(kYaw, 5) = -0.3;
  const JumpResult r = simulate(sc);
  ASSERT_TRUE(r.summary.liftoff_time) << r.summary.message;
  DataTpl<double, 6> data;
  std::optional<Eigen::Vector3d> h0;
  int airborne = 0;
  for (const Sample& s : r.trajectory) {
    if (s.phase != Phase::airborne) continue;
    ++airborne;
    EXPECT_LT(s.external_torque.norm(), 1e-9) << "t = " << s.t;
    const VectorU<double, 6> U = s.U, W = s.W;
    forward_kinematics(sc.model, data, U, W);
    const Eigen::Vector3d h = angular_momentum(sc.model, data, center_of_mass(sc.model, data));
    if (!h0) h0 = h;
    EXPECT_LT((h - *h0).norm(), 1e-6 * std::max(1.0, h0->norm())) << "t = " << s.t;
  }
  EXPECT_GT(airborne, 100);
  double paper_mode = 0;
  for (const Sample& s : simulate(arms_flight_scenario()).trajectory)
    if (s.phase == Phase::airborne) paper_mode = std::max(paper_mode, s.external_torque.norm());
  EXPECT_GT(paper_mode, 1.0);
}

TEST(TreeJump, ExactJacobianAndDifferenceQuotientsGiveTheSameTreeJump) {
  // Six and eight bodies: the AD Jacobian runs in passes there (and the work and contact
  // impulse rows come from every pass).
  SALTUS_SKIP_UNLESS_COMPILED(6);
  SALTUS_SKIP_UNLESS_COMPILED(8);
  Scenario eight = default_scenario(eight_body_tree());
  eight.squat.pitch.head<6>() = paper_arms_scenario().squat.pitch;
  eight.squat.pitch.tail<2>().setConstant(eight.squat.pitch(3));
  eight.energise.values.setConstant(-2.7);
  eight.energise.values.head<4>() << 4.0, 0.0, 6.0, -2.70;
  eight.name = "eight";
  for (Scenario sc : {arms_flight_scenario(), eight}) {
    SCOPED_TRACE(sc.name);
    sc.integrator.rtol = 1e-10;
    sc.integrator.atol = 1e-12;
    sc.stop.time = 0.45;
    const JumpResult exact = simulate(sc);
    sc.integrator.jacobian = JacobianKind::difference;
    const JumpResult diff = simulate(sc);
    const auto &a = exact.summary, &b = diff.summary;
    ASSERT_EQ(a.status, b.status) << a.message << " / " << b.message;
    ASSERT_TRUE(a.energise_time && b.energise_time);
    if (a.liftoff_time || b.liftoff_time) {
      ASSERT_TRUE(a.liftoff_time && b.liftoff_time);
      EXPECT_NEAR(*a.liftoff_time, *b.liftoff_time, 1e-8 * *b.liftoff_time);
    }
    EXPECT_NEAR(a.final_time, b.final_time, 1e-8 * b.final_time);
    ASSERT_EQ(exact.trajectory.size(), diff.trajectory.size());
    const auto &x = exact.trajectory.back(), &y = diff.trajectory.back();
    EXPECT_LT((x.U - y.U).norm(), 1e-7 * y.U.norm());
    EXPECT_NEAR(x.work, y.work, 1e-7 * std::abs(y.work));
    EXPECT_GT(a.stats.jac_evals, 0);
  }
}

TEST(TreeJump, ChainsOfTwoToTwelveBodiesStandStill) {
  // The counts the build compiles; the test is skipped after them if it leaves any out.
  std::string skipped;
  for (int n = 2; n <= kMaxBodies; ++n) {
    SCOPED_TRACE(n);
    if (!body_count_compiled(n)) {
      skipped += (skipped.empty() ? "" : ", ") + std::to_string(n);
      continue;
    }
    const JumpResult r = simulate(standing_chain(n));
    EXPECT_EQ(r.summary.status, Status::no_liftoff) << r.summary.message;
    const auto& U0 = r.trajectory.front().U;
    ASSERT_EQ(U0.size(), 3 + 3 * n);
    for (const Sample& s : r.trajectory) {
      ASSERT_LT((s.U - U0).cwiseAbs().maxCoeff(), 1e-10) << "t = " << s.t;
      ASSERT_NEAR(s.gamma1.z(), n * 9.81, 1e-8);
    }
  }
  if (!skipped.empty())
    GTEST_SKIP() << "not run: the chains of " << skipped
                 << " bodies, which this build does not compile (SALTUS_BODY_COUNTS)";
}

TEST(TreeJump, ATouchdownNamesTheModelsPoint) {
  // The arms flight, run on past its apex: some point of the model comes down first.
  SALTUS_SKIP_UNLESS_COMPILED(6);
  Scenario sc = arms_flight_scenario();
  sc.stop.time = 1.5;
  sc.stop.at = StopAt::touchdown;
  const JumpResult r = simulate(sc);
  ASSERT_EQ(r.summary.status, Status::touchdown) << r.summary.message;
  ASSERT_TRUE(r.summary.touchdown);
  bool named = false;
  for (const BodyPoint& p : body_points(sc.model))
    named = named || p.name == r.summary.touchdown->point;
  EXPECT_TRUE(named) << r.summary.touchdown->point;
  EXPECT_NEAR(r.summary.touchdown->position.z(), 0.0, 1e-9);
  EXPECT_NE(r.summary.message.find(r.summary.touchdown->point), std::string::npos);
}

TEST(TreeJump, ListsOfAnotherLengthAreRefused) {
  Scenario sc = paper_arms_scenario();
  sc.squat.pitch = paper_squat_pitch();  // four entries for six bodies
  try {
    validate(sc);
    FAIL() << "accepted";
  } catch (const ScenarioValueError& e) {
    EXPECT_NE(std::string(e.what()).find("squat.pitch"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(N = 6)"), std::string::npos) << e.what();
  }
  sc = paper_arms_scenario();
  sc.control.muscles = paper_muscles();  // four rows
  SALTUS_SKIP_UNLESS_COMPILED(6);        // validate() reaches the squat's posture first
  EXPECT_THROW(validate(sc), ScenarioValueError);
}

TEST(TreeJump, OneSimulatorRunsBodyCountsOneAfterAnother) {
  // The workspace is resized between runs of different body counts; each run is the fresh one.
  SALTUS_SKIP_UNLESS_COMPILED(6);
  Simulator sim;
  const Scenario paper = test::flight_scenario(), arms = arms_flight_scenario();
  const JumpResult paper_fresh = simulate(paper), arms_fresh = simulate(arms);
  for (int round = 0; round < 2; ++round) {
    const JumpResult p = sim.simulate(paper), a = sim.simulate(arms);
    EXPECT_EQ(p.summary.final_time, paper_fresh.summary.final_time);
    EXPECT_EQ(a.summary.final_time, arms_fresh.summary.final_time);
    EXPECT_EQ(p.trajectory.size(), paper_fresh.trajectory.size());
    EXPECT_EQ(a.trajectory.back().U, arms_fresh.trajectory.back().U);
  }
}

}  // namespace
}  // namespace saltus
