// The controller as evaluated (ControllerPlan: per-axis matrices built once per command) against
// the pair-by-pair formula of eq. 3 written out here, on general 3-D states.
#include "saltus/control/controller.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "saltus/core.hpp"

namespace {

using saltus::ControllerCommand;
using saltus::ControllerOutput;
using saltus::ControllerPlan;
using saltus::Muscles;
using Vec15 = saltus::VectorU<double, 4>;
using Torques = saltus::LinkTorques<double, 4>;

/// Pair k's torque on axis c: u = -scale gain (E'(Theta - Theta_d) + ratio E'Omega) + ff.
double reference_pair_torque(const Muscles& m, int c, int k, const Vec15& U, const Vec15& W,
                             const ControllerCommand& cmd) {
  double stretch = 0;
  for (int i = 0; i < 4; ++i)
    stretch += m.E[c](i, k) * (U(3 + 3 * i + c) - (cmd.desired.cols() ? cmd.desired(c, i) : 0.0) +
                               cmd.velocity_gain_ratio * W(3 + 3 * i + c));
  double u = -cmd.gain_scale * m.gain[c](k) * stretch;
  if (cmd.feedforward.cols() == m.pairs()) u += cmd.feedforward(c, k);
  return u;
}

/// Link torques pair by pair: the most distal body b with a moment arm takes E(b, k) u about its
/// own axis c, every other body a it spans E(a, k) u A_a' A_b e_c; then Nc. External pairs are
/// dropped under internal_only.
Torques reference_torques(const saltus::Model& model, const saltus::Data& data, const Muscles& m,
                          const Vec15& U, const Vec15& W, const ControllerCommand& cmd) {
  Torques N = Torques::Zero();
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < m.pairs(); ++k) {
      const double u = reference_pair_torque(m, c, k, U, W, cmd);
      if (cmd.internal_only && m.is_external(c, k)) continue;
      int b = 3;
      while (b >= 0 && m.E[c](b, k) == 0.0) --b;
      for (int a = 0; a <= b; ++a) {
        if (m.E[c](a, k) == 0.0) continue;
        if (a == b) {
          N(c, a) += m.E[c](a, k) * u;
        } else {
          N.col(a) +=
              m.E[c](a, k) * u * data.A[a].transpose() * data.A[b] * Eigen::Vector3d::Unit(c);
        }
      }
    }
  if (cmd.gravity_compensation && !cmd.internal_only)
    N += saltus::gravity_compensation_torques(model, data, cmd.nc_pinned);
  return N;
}

/// Moment arms that are not unit and pairs that span three bodies, different per axis.
Muscles general_muscles() {
  Muscles m = saltus::paper_muscles();
  Muscles::MomentArms E(4, 7);
  E << 0.8, -1.1, 0, 0, 0.9, 0, 0.5,   //
      0, 1.1, -0.7, 0, 0, -1.3, -0.3,  //
      0, 0, 0.7, -1.4, -0.9, 0, -0.4,  //
      0, 0, 0, 1.4, 0, 1.3, 0.2;
  Muscles::PairVector g(7);
  g << 40, 260, 140, 170, 120, 150, 90;
  for (int a = 0; a < 3; ++a) {
    m.E[a] = E;
    if (a != saltus::kPitch) m.E[a](0, 1) = -1.2;  // the ankle pair external on roll and yaw
    m.gain[a] = (1.0 + 0.2 * a) * g;
  }
  m.names[6] = "three_joint";
  return m;
}

struct State {
  Vec15 U, W;
};

State general_state(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ang(-1.0, 1.0), rate(-3.0, 3.0);
  State s;
  for (int k = 0; k < 15; ++k) {
    s.U(k) = ang(rng);
    s.W(k) = rate(rng);
  }
  for (int i = 0; i < 4; ++i) s.U(3 + 3 * i + saltus::kRoll) *= 0.5;
  return s;
}

ControllerCommand general_command(int pairs, bool internal_only, bool gravity, bool feedforward) {
  ControllerCommand cmd;
  cmd.gain_scale = 0.7;
  cmd.velocity_gain_ratio = 0.3;
  cmd.desired.resize(3, 4);
  cmd.desired << 0.1, -0.2, 0.05, 0.0,  //
      0.4, -0.8, 0.7, -0.2,             //
      -0.1, 0.2, 0.0, 0.15;
  cmd.internal_only = internal_only;
  cmd.gravity_compensation = gravity;
  cmd.nc_pinned = !internal_only;
  if (feedforward) {
    cmd.feedforward = saltus::PairTorques::Zero(3, pairs);
    for (int k = 0; k < pairs; ++k) cmd.feedforward.col(k) << 1.5 - k, 0.5 * k, -2.0 + 0.3 * k;
  }
  return cmd;
}

double max_rel_diff(const Torques& a, const Torques& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(ControllerPlan, MatchesThePairByPairFormula) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  for (const Muscles& muscles : {saltus::paper_muscles(), general_muscles()})
    for (int variant = 0; variant < 8; ++variant) {
      const ControllerCommand cmd =
          general_command(muscles.pairs(), variant & 1, variant & 2, variant & 4);
      const ControllerPlan plan(muscles, cmd);  // built once, used for every state
      for (unsigned seed = 1; seed <= 5; ++seed) {
        const State s = general_state(seed);
        saltus::forward_kinematics(model, data, s.U, s.W);
        ControllerOutput out;
        saltus::controller_torques(model, data, plan, s.U, s.W, out);
        const Torques ref = reference_torques(model, data, muscles, s.U, s.W, cmd);
        EXPECT_LE(max_rel_diff(out.N, ref), 1e-13)
            << "pairs " << muscles.pairs() << " variant " << variant << " seed " << seed << "\n"
            << out.N << "\nreference\n"
            << ref;
        // The pair torques too, and the external torque is sum_i A_i N_i.
        for (int c = 0; c < 3; ++c)
          for (int k = 0; k < muscles.pairs(); ++k) {
            const double u = reference_pair_torque(muscles, c, k, s.U, s.W, cmd);
            EXPECT_NEAR(out.u(c, k), u, 1e-12 * std::max(1.0, std::abs(u)));
          }
        Eigen::Vector3d ext = Eigen::Vector3d::Zero();
        for (int i = 0; i < 4; ++i) ext += data.A[i] * out.N.col(i);
        EXPECT_LE((out.external_torque - ext).norm(), 1e-12 * std::max(1.0, ext.norm()));
        // Internal pairs alone push on nothing outside the body.
        if (cmd.internal_only) {
          EXPECT_LE(out.external_torque.norm(), 1e-12);
        }
        // The call that builds the plan itself gives the same.
        ControllerOutput once;
        saltus::controller_torques(model, data, muscles, s.U, s.W, cmd, once);
        EXPECT_EQ(once.N, out.N);
      }
    }
}

TEST(ControllerPlan, FeedForwardRampAddsItsShareOfTheRamp) {
  // A plan whose feed-forward ramps from F to F + R over [t0, t0 + T] gives at t the torques of
  // the command whose feed-forward is F + s R, s = (t - t0) / T within [0, 1] (internal-only
  // pairs included); before the ramp bit for bit those of the command without it.
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  for (const Muscles& muscles : {saltus::paper_muscles(), general_muscles()})
    for (const bool internal_only : {false, true}) {
      const ControllerCommand cmd = general_command(muscles.pairs(), internal_only, true, true);
      ControllerCommand ramped = cmd;
      ramped.feedforward_ramp = saltus::PairTorques::Zero(3, muscles.pairs());
      for (int k = 0; k < muscles.pairs(); ++k)
        ramped.feedforward_ramp.col(k) << 30.0 - 4 * k, -12.0 + k, 8.5;
      ramped.ramp_start = 0.2;
      ramped.ramp_length = 0.05;
      const State st = general_state(7);
      saltus::forward_kinematics(model, data, st.U, st.W);
      ControllerPlan plan(muscles, ramped);
      EXPECT_EQ(plan.ramp_share(0.1), 0.0);
      EXPECT_NEAR(plan.ramp_share(0.215), 0.3, 1e-12);
      EXPECT_EQ(plan.ramp_share(0.3), 1.0);
      ControllerOutput before, plain, part, ref;
      plan.feedforward_scale = plan.ramp_share(0.1);
      saltus::controller_torques(model, data, plan, st.U, st.W, before);
      saltus::controller_torques(model, data, ControllerPlan(muscles, cmd), st.U, st.W, plain);
      EXPECT_EQ(before.N, plain.N);
      EXPECT_EQ(before.u, plain.u);
      plan.feedforward_scale = plan.ramp_share(0.215);
      saltus::controller_torques(model, data, plan, st.U, st.W, part);
      ControllerCommand scaled = cmd;
      scaled.feedforward += 0.3 * ramped.feedforward_ramp;
      saltus::controller_torques(model, data, ControllerPlan(muscles, scaled), st.U, st.W, ref);
      EXPECT_LE(max_rel_diff(part.N, ref.N), 1e-13);
      EXPECT_LE((part.u - ref.u).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_GT((part.N - plain.N).cwiseAbs().maxCoeff(), 0.1);  // the share matters
    }
}

TEST(ControllerPlan, RejectsAFeedForwardOfTheWrongWidth) {
  const Muscles muscles = saltus::paper_muscles();
  ControllerCommand cmd;
  cmd.feedforward = saltus::PairTorques::Zero(3, 4);
  EXPECT_THROW(ControllerPlan(muscles, cmd), std::invalid_argument);
  cmd.feedforward = saltus::PairTorques::Zero(3, 6);
  EXPECT_NO_THROW(ControllerPlan(muscles, cmd));
  cmd.feedforward_ramp = saltus::PairTorques::Zero(3, 5);
  cmd.ramp_length = 0.1;
  EXPECT_THROW(ControllerPlan(muscles, cmd), std::invalid_argument);
  cmd.feedforward_ramp = saltus::PairTorques::Zero(3, 6);
  EXPECT_NO_THROW(ControllerPlan(muscles, cmd));
  cmd.ramp_length = 0.0;  // a ramp over no time
  EXPECT_THROW(ControllerPlan(muscles, cmd), std::invalid_argument);
}

}  // namespace
