// The paper's runs (sections 4.1 and 4.2) against what the paper reports (SPEC section 4).
#include <gtest/gtest.h>

#include "jump_test_util.hpp"

namespace saltus {
namespace {

class PaperImpulse : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { result_ = new JumpResult(simulate(paper_impulse_scenario())); }
  static void TearDownTestSuite() { delete result_; }
  static JumpResult* result_;
};
JumpResult* PaperImpulse::result_ = nullptr;

TEST_F(PaperImpulse, EndsInTheAir) {
  const auto& s = result_->summary;
  EXPECT_EQ(s.status, Status::end) << s.message;
  EXPECT_DOUBLE_EQ(s.final_time, 0.75);
  ASSERT_TRUE(s.energise_time.has_value());
  EXPECT_DOUBLE_EQ(*s.energise_time, 0.14);
}

TEST_F(PaperImpulse, LiftOffAbout120msAfterTheImpulse) {
  const auto& s = result_->summary;
  ASSERT_TRUE(s.liftoff_time.has_value());
  const double after = *s.liftoff_time - *s.energise_time;
  EXPECT_GT(after, 0.100);
  EXPECT_LT(after, 0.140);
}

TEST_F(PaperImpulse, ApexNear056s) {
  const auto& s = result_->summary;
  ASSERT_TRUE(s.apex_time.has_value());
  EXPECT_NEAR(*s.apex_time, 0.56, 0.04);
  // At the apex the CoG's vertical velocity is zero.
  const auto& at = test::sample_at(*result_, *s.apex_time);
  EXPECT_NEAR(at.t, *s.apex_time, 1e-12);
  EXPECT_NEAR(at.com_v.z(), 0.0, 1e-6);
}

TEST_F(PaperImpulse, FootRiseNear030m) { EXPECT_NEAR(result_->summary.foot_rise, 0.30, 0.04); }

TEST_F(PaperImpulse, ImpulseNumbersWithin1p5PercentOfThePaper) {
  ASSERT_TRUE(result_->summary.impulse.has_value());
  const auto& i = *result_->summary.impulse;
  auto within = [](double got, double paper) { EXPECT_NEAR(got, paper, 0.015 * std::abs(paper)); };
  within(i.v1.x(), 0.1560);
  within(i.v1.z(), 0.3737);
  within(i.gamma_d.x(), -14.8850);
  within(i.gamma_d.z(), 222.5888);
  const double nd[4] = {59.6840, -84.1700, 74.9272, -45.9776};
  for (int k = 0; k < 4; ++k) within(i.nd_pitch(k), nd[k]);
  EXPECT_NEAR(i.v1.y(), 0.0, 1e-12);
  EXPECT_NEAR(i.gamma_d.y(), 0.0, 1e-12);
  const double rates[4] = {2.70, -2.70, 3.6, -2.70};
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(i.pitch_rates(k), rates[k]);
}

TEST_F(PaperImpulse, PeakContactForcesInThePapersRanges) {
  const auto& p = result_->summary.peak_contact_force;
  // Fig. 3: vertical up to about 1100-1200 N, fore-aft up to about 100-140 N.
  EXPECT_GT(p.z(), 950.0);
  EXPECT_LT(p.z(), 1250.0);
  EXPECT_GT(p.x(), 90.0);
  EXPECT_LT(p.x(), 150.0);
  EXPECT_LT(p.y(), 1e-9);
}

TEST_F(PaperImpulse, LegThighTrunkNearUprightAtHalfASecond) {
  const auto& s = test::sample_at(*result_, 0.5);
  for (int i = 1; i < 4; ++i) EXPECT_LT(std::abs(s.U(3 + 3 * i + kPitch)), 0.15) << "body " << i;
}

TEST_F(PaperImpulse, PinnedToeNeedsUnboundedFrictionBeforeLiftOff) {
  const auto& s = result_->summary;
  EXPECT_GT(s.max_friction_ratio, 1.0);
  ASSERT_TRUE(s.friction_ratio_above_1_time.has_value());
  EXPECT_GT(*s.friction_ratio_above_1_time, *s.energise_time);
  EXPECT_LT(*s.friction_ratio_above_1_time, *s.liftoff_time);
}

TEST_F(PaperImpulse, StatisticsAddUpOverPhases) {
  const auto& s = result_->summary;
  PhaseStats sum;
  for (const auto& p : s.phase_stats) sum += p;
  EXPECT_EQ(sum.steps, s.stats.steps);
  EXPECT_EQ(sum.rhs_evals, s.stats.rhs_evals);
  EXPECT_EQ(sum.root_evals, s.stats.root_evals);
  for (const auto& p : s.phase_stats) EXPECT_GT(p.steps, 0);
}

TEST_F(PaperImpulse, OutputEveryMillisecondPlusEvents) {
  const auto& tr = result_->trajectory;
  int on_grid = 0;
  for (const auto& s : tr) {
    const double k = s.t / 1e-3;
    if (std::abs(k - std::round(k)) < 1e-6) ++on_grid;
  }
  EXPECT_GE(on_grid, 751);
  for (std::size_t k = 1; k < tr.size(); ++k) EXPECT_GE(tr[k].t, tr[k - 1].t);
  // The impulse appears twice: before (squat) and after (liftoff), at the same time.
  bool before = false, after = false;
  for (const auto& s : tr)
    if (s.t == 0.14) (s.phase == Phase::squat ? before : after) = true;
  EXPECT_TRUE(before && after);
}

TEST(PaperPulse, LiftsOffAndReportsTheForceTheBalanceImplies) {
  const JumpResult r = simulate(paper_pulse_scenario());
  const auto& s = r.summary;
  EXPECT_EQ(s.status, Status::end) << s.message;
  ASSERT_TRUE(s.liftoff_time.has_value());
  ASSERT_TRUE(s.apex_time.has_value());
  EXPECT_GT(*s.liftoff_time, 0.19);  // after the pulse has ended
  EXPECT_NEAR(*s.apex_time, 0.6, 0.05);
  EXPECT_FALSE(s.impulse.has_value());
  // About 222 N s gained in 50 ms: the mean force over the pulse is several times the weight.
  double impulse = 0;
  const auto& tr = r.trajectory;
  for (std::size_t k = 1; k < tr.size(); ++k)
    if (tr[k].t <= 0.19 + 1e-12 && tr[k - 1].t >= 0.14 - 1e-12)
      impulse += 0.5 * (tr[k].gamma1.z() + tr[k - 1].gamma1.z()) * (tr[k].t - tr[k - 1].t);
  EXPECT_GT(impulse / 0.05, 4.0 * 686.7);
  // The pulse edges are output samples: integration stopped exactly there.
  bool edge = false;
  for (const auto& smp : tr) edge = edge || smp.t == 0.14 + 0.05;
  EXPECT_TRUE(edge);
}

}  // namespace
}  // namespace saltus
