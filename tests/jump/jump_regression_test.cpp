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

TEST_F(PaperImpulse, ContactEndsInconsistentlyWhereThePaperLiftsOff) {
  // Gamma_z reaches zero about 120 ms after the impulse, as the paper's lift-off, but the freed
  // toe would accelerate into the ground: the run ends there, the toe on the ground.
  const auto& s = result_->summary;
  EXPECT_EQ(s.status, Status::contact_inconsistent) << s.message;
  ASSERT_TRUE(s.energise_time.has_value());
  EXPECT_DOUBLE_EQ(*s.energise_time, 0.14);
  EXPECT_FALSE(s.liftoff_time.has_value());
  const double after = s.final_time - *s.energise_time;
  EXPECT_GT(after, 0.100);
  EXPECT_LT(after, 0.140);
  EXPECT_NEAR(result_->trajectory.back().gamma1.z(), 0.0, 1e-6);
}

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

TEST_F(PaperImpulse, PinnedToeNeedsUnboundedFrictionBeforeLiftOff) {
  const auto& s = result_->summary;
  EXPECT_GT(s.max_friction_ratio, 1.0);
  ASSERT_TRUE(s.friction_ratio_above_1_time.has_value());
  EXPECT_GT(*s.friction_ratio_above_1_time, *s.energise_time);
  EXPECT_LT(*s.friction_ratio_above_1_time, s.final_time);
}

TEST_F(PaperImpulse, StatisticsAddUpOverPhases) {
  const auto& s = result_->summary;
  PhaseStats sum;
  for (const auto& p : s.phase_stats) sum += p;
  EXPECT_EQ(sum.steps, s.stats.steps);
  EXPECT_EQ(sum.rhs_evals, s.stats.rhs_evals);
  EXPECT_EQ(sum.root_evals, s.stats.root_evals);
  for (Phase p : {Phase::squat, Phase::liftoff})
    EXPECT_GT(s.phase_stats[static_cast<int>(p)].steps, 0) << to_string(p);
  EXPECT_EQ(s.phase_stats[static_cast<int>(Phase::airborne)].steps, 0);
}

TEST_F(PaperImpulse, OutputEveryMillisecondPlusEvents) {
  const auto& tr = result_->trajectory;
  int on_grid = 0;
  for (const auto& s : tr) {
    const double k = s.t / 1e-3;
    if (std::abs(k - std::round(k)) < 1e-6) ++on_grid;
  }
  EXPECT_GE(on_grid, static_cast<int>(std::floor(result_->summary.final_time / 1e-3)) + 1);
  for (std::size_t k = 1; k < tr.size(); ++k) EXPECT_GE(tr[k].t, tr[k - 1].t);
  // The impulse appears twice: before (squat) and after (liftoff), at the same time.
  bool before = false, after = false;
  for (const auto& s : tr)
    if (s.t == 0.14) (s.phase == Phase::squat ? before : after) = true;
  EXPECT_TRUE(before && after);
}

TEST(PaperPulse, ReportsTheForceTheBalanceImplies) {
  const JumpResult r = simulate(paper_pulse_scenario());
  const auto& s = r.summary;
  // As the impulse run, the contact ends where Gamma_z reaches zero, after the pulse.
  EXPECT_EQ(s.status, Status::contact_inconsistent) << s.message;
  EXPECT_GT(s.final_time, 0.19);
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
