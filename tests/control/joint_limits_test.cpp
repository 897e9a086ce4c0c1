// Joint torque and range limits (saltus/control/joint_limits.hpp): Hill's hyperbola at its
// defining points, the eccentric branch's continuity and asymptote, the angle factor, the range
// limit's spring and damper, and the controller's joint torques clamped to them.
#include "saltus/control/joint_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../core/test_util.hpp"
#include "saltus/control/controller.hpp"

namespace {

using saltus::JointRangeLimit;
using saltus::JointTorqueLimit;
using saltus::max_joint_torque;
using saltus::range_torque;

const JointTorqueLimit kKnee{250.0, 12.0, 0.25, 1.5, 0.0, 0.0};

TEST(JointTorqueLimit, HillsHyperbolaAtItsDefiningPoints) {
  // Isometric: T0; at w_max: zero, and beyond; halfway: (1 - 1/2) / (1 + 1/(2k)) = 1/6 T0.
  EXPECT_DOUBLE_EQ(max_joint_torque(kKnee, 0.0, 0.0), 250.0);
  EXPECT_EQ(max_joint_torque(kKnee, 0.0, 12.0), 0.0);
  EXPECT_EQ(max_joint_torque(kKnee, 0.0, 20.0), 0.0);
  EXPECT_NEAR(max_joint_torque(kKnee, 0.0, 6.0), 250.0 / 6.0, 1e-12);
  // Power w T(w) is largest at w = w_max (sqrt(k^2 + k) - k) for Hill's hyperbola.
  const double k = kKnee.curvature, w_best = 12.0 * (std::sqrt(k * k + k) - k);
  const auto power = [&](double w) { return w * max_joint_torque(kKnee, 0.0, w); };
  EXPECT_GT(power(w_best), power(w_best - 0.01));
  EXPECT_GT(power(w_best), power(w_best + 0.01));
}

TEST(JointTorqueLimit, TheEccentricBranchJoinsSmoothlyAndTendsToItsRatio) {
  const double h = 1e-7;
  const double left = (max_joint_torque(kKnee, 0.0, 0.0) - max_joint_torque(kKnee, 0.0, -h)) / h;
  const double right = (max_joint_torque(kKnee, 0.0, h) - max_joint_torque(kKnee, 0.0, 0.0)) / h;
  EXPECT_NEAR(left, right, 1e-4 * std::abs(right));
  EXPECT_NEAR(right, -250.0 * (1 + 0.25) / (0.25 * 12.0), 1e-3);  // -T0 (1 + k) / (k w_max)
  EXPECT_NEAR(max_joint_torque(kKnee, 0.0, -1e7), 1.5 * 250.0, 1e-3);
  EXPECT_GT(max_joint_torque(kKnee, 0.0, -3.0), 250.0);
  // Without an eccentric rise the maximum stays at T0 for lengthening.
  JointTorqueLimit flat = kKnee;
  flat.eccentric_ratio = 1.0;
  EXPECT_EQ(max_joint_torque(flat, 0.0, -5.0), 250.0);
}

TEST(JointTorqueLimit, TheAngleFactorIsAGaussianAboutTheOptimum) {
  JointTorqueLimit L = kKnee;
  L.optimal_angle = -0.8;
  L.angle_width = 0.5;
  EXPECT_DOUBLE_EQ(max_joint_torque(L, -0.8, 0.0), 250.0);
  EXPECT_NEAR(max_joint_torque(L, -0.3, 0.0), 250.0 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(max_joint_torque(L, -1.3, 6.0), 250.0 / 6.0 * std::exp(-1.0), 1e-12);
}

TEST(JointRangeLimit, ASpringAndDamperBeyondTheRangeThatNeverPulls) {
  const JointRangeLimit R{-2.5, 0.0, 1e4, 1.0};
  EXPECT_EQ(range_torque(R, -1.0, 5.0), 0.0);
  EXPECT_EQ(range_torque(R, 0.0, 5.0), 0.0);
  EXPECT_DOUBLE_EQ(range_torque(R, 0.01, 0.0), -100.0);    // -k e
  EXPECT_DOUBLE_EQ(range_torque(R, 0.01, 2.0), -300.0);    // -k e (1 + d de/dt)
  EXPECT_EQ(range_torque(R, 0.01, -2.0), 0.0);             // leaving fast: no pull
  EXPECT_NEAR(range_torque(R, -2.52, -1.0), 400.0, 1e-9);  // k e (1 + d de/dt), e = 0.02
  EXPECT_TRUE(saltus::joint_range_limit_error(R).empty());
  EXPECT_FALSE(saltus::joint_range_limit_error({0.0, 0.0, 1e4, 1.0}).empty());
  EXPECT_FALSE(saltus::joint_torque_limit_error({0.0, 12.0, 0.25, 1.5, 0, 0}).empty());
}

TEST(JointLimits, TheControllersJointTorquesStayWithinTheirLimits) {
  // The squat's feedback far from its posture asks for more than a 30 N m knee can give.
  const auto model = saltus::hemami_wyman_2012();
  const saltus::Muscles muscles = saltus::paper_muscles();
  const saltus::VectorU<double, 4> U = saltus_test::general_U4(), W = saltus_test::general_W4();
  saltus::ControllerCommand cmd;
  cmd.gain_scale = 5;
  saltus::Data data;
  saltus::forward_kinematics(model, data, U, W);
  saltus::ControllerOutput free, limited;
  saltus::controller_torques(model, data, muscles, U, W, cmd, free);
  const Eigen::Matrix4d EN = muscles.single_joint_block(saltus::kPitch);
  const Eigen::Vector4d tau_free = EN.inverse() * free.N.row(saltus::kPitch).transpose();
  ASSERT_GT(std::abs(tau_free(2)), 30.0);
  saltus::JointLimits& knee = cmd.joint_limits[2];
  knee.has_torque = true;
  knee.positive = knee.negative = {30.0, 12.0, 0.25, 1.5, 0.0, 0.0};
  saltus::controller_torques(model, data, muscles, U, W, cmd, limited);
  const Eigen::Vector4d tau = EN.inverse() * limited.N.row(saltus::kPitch).transpose();
  // The knee's torque at its limit for its speed in the torque's direction, the others as they
  // were; roll and yaw untouched.
  Eigen::Vector4d pitch, rate;
  for (int i = 0; i < 4; ++i) {
    pitch(i) = U(3 + 3 * i + saltus::kPitch);
    rate(i) = W(3 + 3 * i + saltus::kPitch);
  }
  const double q = (EN.transpose() * pitch)(2), dq = (EN.transpose() * rate)(2);
  const double sign = tau_free(2) > 0 ? 1.0 : -1.0;
  EXPECT_NEAR(tau(2), sign * max_joint_torque(knee.positive, q, sign * dq), 1e-9);
  EXPECT_EQ(limited.torque_limited, 1u << 2);
  for (int j : {0, 1, 3}) EXPECT_NEAR(tau(j), tau_free(j), 1e-9 * std::abs(tau_free(j)));
  EXPECT_EQ(limited.N.row(saltus::kRoll), free.N.row(saltus::kRoll));
  EXPECT_EQ(limited.N.row(saltus::kYaw), free.N.row(saltus::kYaw));
}

}  // namespace
