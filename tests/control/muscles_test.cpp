// The paper's muscle pairs: their names and what the sign of each pair torque does to the joints
// (README, Conventions), from E and the pinned dynamics.
#include "saltus/control/muscles.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <numbers>
#include <string>
#include <vector>

#include "saltus/core.hpp"

namespace {

using saltus::kPitch;
using Torques = saltus::LinkTorques<double, 4>;
using Vec15 = saltus::VectorU<double, 4>;

constexpr double kPi = std::numbers::pi;

/// Relative pitch angles (or their rates): toes = foot, ankle = leg - foot, knee = thigh - leg,
/// hip = trunk - thigh.
Eigen::Vector4d joint_angles(const Eigen::Vector4d& pitch) {
  return {pitch(0), pitch(1) - pitch(0), pitch(2) - pitch(1), pitch(3) - pitch(2)};
}

/// The pitch accelerations that one unit of pair k's torque adds to a body at rest with the toe
/// pinned (the difference of two forward dynamics: the response is linear in the torques).
Eigen::Vector4d pitch_response(const saltus::Model& model, const Eigen::Vector4d& pitch, int k) {
  const saltus::Muscles m = saltus::paper_muscles();
  const Vec15 U = saltus::pinned_pitch_posture<4>(model, pitch);
  const Vec15 W = Vec15::Zero();
  Torques N = Torques::Zero();
  N.row(kPitch) = m.E[kPitch].col(k).transpose();
  saltus::Data data;
  const Vec15 with = saltus::forward_dynamics(model, data, U, W, N, saltus::Contact::pinned);
  const Vec15 without =
      saltus::forward_dynamics(model, data, U, W, Torques::Zero(), saltus::Contact::pinned);
  Eigen::Vector4d a;
  for (int i = 0; i < 4; ++i) a(i) = with(3 + 3 * i + kPitch) - without(3 + 3 * i + kPitch);
  return a;
}

TEST(Muscles, PaperPairNames) {
  const saltus::Muscles m = saltus::paper_muscles();
  const std::vector<std::string> expected = {"toes", "ankle",         "knee",
                                             "hip",  "gastrocnemius", "rectus_femoris_hamstrings"};
  ASSERT_EQ(m.pairs(), 6);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(m.names[static_cast<std::size_t>(k)], expected[k]) << k;
}

// The squat's joints in the README's words: ankle dorsiflexed beyond the standing right angle,
// knee flexed (negative), hip flexed (positive).
TEST(Muscles, SquatJointAnglesAreFlexed) {
  const Eigen::Vector4d q = joint_angles(saltus::paper_squat_pitch());
  EXPECT_NEAR(q(1), 5 * kPi / 8, 1e-12);
  EXPECT_NEAR(q(2), -7 * kPi / 12, 1e-12);
  EXPECT_NEAR(q(3), 2 * kPi / 3, 1e-12);
}

// A positive single-joint pair torque accelerates its own joint's angle up: it raises the heel
// about the toe, dorsiflexes the ankle, extends the knee (toward 0 from the squat's negative
// angle) and flexes the hip; on a flat-footed standing body and in the squat.
TEST(Muscles, PositiveSingleJointTorqueSigns) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  const Eigen::Vector4d standing(-kPi / 2, 0, 0, 0);
  for (const Eigen::Vector4d& pitch : {standing, Eigen::Vector4d(saltus::paper_squat_pitch())}) {
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector4d qdd = joint_angles(pitch_response(model, pitch, k));
      EXPECT_GT(qdd(k), 0) << "pair " << k + 1 << " at pitch " << pitch.transpose();
    }
  }
}

// The two-joint pairs as single-joint torques (E_4^-1 E): the gastrocnemius pair is -ankle -
// knee (u > 0 plantar-flexes the ankle and flexes the knee), the rectus femoris / hamstrings pair
// knee + hip (u > 0 extends the knee and flexes the hip).
TEST(Muscles, TwoJointPairsInSingleJointTorques) {
  const saltus::Muscles m = saltus::paper_muscles();
  const Eigen::Matrix4d E4 = m.single_joint_block(kPitch);
  const Eigen::Vector4d gastrocnemius = E4.inverse() * m.E[kPitch].col(4);
  const Eigen::Vector4d rectus_hamstrings = E4.inverse() * m.E[kPitch].col(5);
  EXPECT_TRUE(gastrocnemius.isApprox(Eigen::Vector4d(0, -1, -1, 0))) << gastrocnemius.transpose();
  EXPECT_TRUE(rectus_hamstrings.isApprox(Eigen::Vector4d(0, 0, 1, 1)))
      << rectus_hamstrings.transpose();
  // The single-joint block is D' for the joint angles q = D pitch: u is conjugate to q.
  Eigen::Matrix4d D;
  for (int i = 0; i < 4; ++i) D.col(i) = joint_angles(Eigen::Vector4d::Unit(i));
  EXPECT_TRUE(E4.isApprox(D.transpose()));
}

}  // namespace
