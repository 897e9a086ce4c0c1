// The squat checks behind `saltus check`.
#include "saltus/jump/analysis.hpp"

#include <gtest/gtest.h>

namespace saltus {
namespace {

TEST(SquatAnalysis, ThePapersSquatIsAStableEquilibriumOverTheFoot) {
  const SquatAnalysis a = analyse_squat(paper_impulse_scenario());
  EXPECT_TRUE(a.com_over_base);
  EXPECT_NEAR(a.com.x(), -0.0837, 1e-4);
  EXPECT_LT(a.residual_acceleration, 1e-9);
  EXPECT_NEAR(a.contact_force.z(), 686.7, 1e-9);
  EXPECT_EQ(a.eigenvalues.size(), 24);
  EXPECT_LT(a.max_real_part, 0.0);
  EXPECT_TRUE(squat_warnings(a).empty());
}

TEST(SquatAnalysis, NoGravityCompensationAndNoGainsIsUnstableAndNotAnEquilibrium) {
  auto sc = paper_impulse_scenario();
  sc.control.gravity_compensation = GravityCompensation::none;
  sc.control.gain_scale_squat = 0.0;
  const SquatAnalysis a = analyse_squat(sc);
  EXPECT_GT(a.residual_acceleration, 1.0);
  EXPECT_GT(a.max_real_part, 0.1);
  const auto w = squat_warnings(a);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("not an equilibrium"), std::string::npos);
  EXPECT_NE(w[1].find("unstable"), std::string::npos);
}

TEST(SquatAnalysis, TrunkLeaningBackPutsTheCoGBehindTheHeel) {
  auto sc = paper_impulse_scenario();
  sc.squat.pitch(3) = -0.5;
  const SquatAnalysis a = analyse_squat(sc);
  EXPECT_FALSE(a.com_over_base);
  EXPECT_LT(a.com.x(), a.base_min_x);
  const auto w = squat_warnings(a);
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].find("outside the foot's base"), std::string::npos);
}

TEST(SquatAnalysis, PhaseCommands) {
  auto sc = paper_impulse_scenario();
  sc.control.flight = FlightControl::internal;
  const auto squat = phase_command(sc, Phase::squat), air = phase_command(sc, Phase::airborne);
  EXPECT_EQ(squat.gain_scale, 1.0);
  EXPECT_EQ(air.gain_scale, 0.5);
  EXPECT_EQ(squat.desired(kPitch, 3), sc.squat.pitch(3));
  EXPECT_EQ(air.desired.norm(), 0.0);
  EXPECT_FALSE(squat.internal_only);
  EXPECT_TRUE(air.internal_only);
}

}  // namespace
}  // namespace saltus
