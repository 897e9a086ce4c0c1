// Inputs the library refuses with a message, and numerical trouble that ends a run with a
// defined status and message.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <limits>

#include "../jump/jump_test_util.hpp"
#include "saltus/core.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus {
namespace {

template <typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Preconditions, CoreRejectsWrongSizesWithAMessage) {
  const Model model = hemami_wyman_2012();
  Data data;
  const Eigen::VectorXd U = Eigen::VectorXd::Zero(14), W = Eigen::VectorXd::Zero(15);
  const LinkTorques<double, 4> N = LinkTorques<double, 4>::Zero();
  const std::string m =
      message_of([&] { forward_dynamics(model, data, U, W, N, Contact::pinned); });
  EXPECT_NE(m.find("forward_kinematics: U must be 15 x 1 (got 14 x 1)"), std::string::npos) << m;
  const Eigen::VectorXd U15 = Eigen::VectorXd::Zero(15);
  const Eigen::MatrixXd N35 = Eigen::MatrixXd::Zero(3, 5);
  EXPECT_NE(message_of([&] {
              forward_dynamics(model, data, U15, W, N35, Contact::flight);
            }).find("generalized_forces"),
            std::string::npos);
  const Eigen::VectorXd omega11 = Eigen::VectorXd::Zero(11);
  EXPECT_NE(message_of([&] {
              impulse_from_rates(model, data, U15, W, omega11);
            }).find("impulse_from_rates: Omega_plus must be 12 x 1"),
            std::string::npos);
}

TEST(Preconditions, SimulateRejectsNonFiniteAndOutOfRangeScenarios) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* key;
    void (*edit)(Scenario&);
  };
  const Case cases[] = {
      {"squat.pitch",
       [](Scenario& s) { s.squat.pitch(2) = std::numeric_limits<double>::infinity(); }},
      {"squat.duration", [](Scenario& s) { s.squat.duration = -0.1; }},
      {"energise.values", [](Scenario& s) { s.energise.values(0) = std::nan(""); }},
      {"energise.width",
       [](Scenario& s) {
         s.energise.type = EnergiseType::pulse_link;
         s.energise.width = 0;
       }},
      {"control.muscles.gains", [](Scenario& s) { s.control.muscles.gain[1](2) = -5; }},
      {"stop.time", [](Scenario& s) { s.stop.time = 0; }},
      {"integrator.rtol", [](Scenario& s) { s.integrator.rtol = 0.5; }},
      {"integrator.output_step", [](Scenario& s) { s.integrator.output_step = 1e-9; }},
      {"friction.mu", [](Scenario& s) { s.friction.mu = -1.0; }},
  };
  for (const auto& c : cases) {
    Scenario sc = paper_impulse_scenario();
    c.edit(sc);
    const std::string m = message_of([&] { simulate(sc); });
    EXPECT_NE(m.find(c.key), std::string::npos) << c.key << ": got '" << m << "'";
  }
  Scenario bad_mass = paper_impulse_scenario();
  bad_mass.model.bodies[2].mass = nan;
  EXPECT_THROW(simulate(bad_mass), ModelError);
}

TEST(NumericalTrouble, RollReachingTheSingularityEndsTheRunWithAMessage) {
  Scenario sc = paper_impulse_scenario();
  sc.energise.type = EnergiseType::none;
  sc.squat.duration = 2.0;
  sc.stop.time = 2.0;
  sc.control.gain_scale_squat = 0.0;  // nothing holds the roll
  sc.squat.omega(kRoll, 1) = 100.0;   // the leg spins about its x axis
  sc.fall.com_below = -100;
  sc.fall.trunk_below = -100;
  const JumpResult r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::error);
  EXPECT_NE(r.summary.message.find("singularity"), std::string::npos) << r.summary.message;
  ASSERT_FALSE(r.trajectory.empty());
  for (const auto& s : r.trajectory) ASSERT_TRUE(s.U.allFinite() && s.W.allFinite());
}

TEST(NumericalTrouble, VeryStiffGainsStillGiveADefinedOutcome) {
  Scenario sc = paper_impulse_scenario();
  sc.control.gain_scale_squat = 100.0;  // 100 x the paper's co-activation
  sc.control.gain_scale_after_squat = 50.0;
  const JumpResult r = simulate(sc);
  EXPECT_NE(r.summary.status, Status::error) << r.summary.message;
  EXPECT_FALSE(r.summary.message.empty());
  test::expect_energy_balance(r, 1e-6);
}

TEST(NumericalTrouble, ASquatThatCannotBeHeldFalls) {
  Scenario sc = paper_impulse_scenario();
  sc.control.gravity_compensation = GravityCompensation::none;
  sc.control.gain_scale_squat = 0.1;
  sc.fall.com_below = 0.6;  // reached before a point of the folding body reaches the ground
  sc.squat.duration = 2.0;
  sc.stop.time = 2.0;
  const JumpResult r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::fall) << r.summary.message;
  EXPECT_LT(r.summary.final_time, 2.0);
}

TEST(NumericalTrouble, APulseThatPullsTheToeUpLeavesTheGroundAtOnce) {
  Scenario sc = paper_pulse_scenario();
  sc.stop.at = StopAt::touchdown;
  sc.energise.values *= -5.0;  // reversed and five times stronger: the toe would have to pull
  const JumpResult r = simulate(sc);
  ASSERT_TRUE(r.summary.liftoff_time);
  EXPECT_EQ(*r.summary.liftoff_time, *r.summary.energise_time);
  EXPECT_EQ(r.summary.phase_stats[static_cast<int>(Phase::liftoff)].steps, 0);
  EXPECT_FALSE(r.summary.message.empty());
  // In the air the body only falls, until it reaches the ground.
  EXPECT_EQ(r.summary.status, Status::touchdown) << r.summary.message;
}

}  // namespace
}  // namespace saltus
