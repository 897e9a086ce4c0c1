// Long runs in contact: the pinned toe does not drift and the joint constraints hold over 10 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "saltus/core.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus {
namespace {

struct DriftReport {
  double toe = 0, points = 0, joints = 0, energy = 0;
};

/// Checks every sample: toe at the origin, chain points recomputed from U equal the recorded
/// ones, X_{i+1} = X_i + A_i s_i - A_{i+1} r_{i+1}. Returns the largest deviations.
DriftReport check_chain(const Scenario& sc, const JumpResult& r) {
  DriftReport d;
  Data data;
  const auto& b = sc.model.bodies;
  for (const auto& s : r.trajectory) {
    d.toe = std::max(d.toe, s.points.col(0).norm());
    EXPECT_LT(s.points.col(0).norm(), 1e-8) << "toe drifted, t = " << s.t;
    forward_kinematics(sc.model, data, s.U, s.W);
    EXPECT_LT(toe_position(sc.model, data).norm(), 1e-8) << "toe from U, t = " << s.t;
    // The chain's points toe, ankle, knee, hip and head; the samples hold the heel before the
    // head (kPointNames).
    for (int k = 0; k <= 4; ++k) {
      const double e = (chain_point(sc.model, data, k) - s.points.col(k < 4 ? k : 5)).norm();
      d.points = std::max(d.points, e);
      EXPECT_LT(e, 1e-12) << "point " << k << ", t = " << s.t;
    }
    for (int i = 0; i + 1 < 4; ++i) {
      const Eigen::Vector3d joint_below = data.X[i] + data.A[i] * b[i].s;
      const Eigen::Vector3d joint_above = data.X[i + 1] + data.A[i + 1] * b[i + 1].r;
      const double e = (joint_below - joint_above).norm();
      d.joints = std::max(d.joints, e);
      EXPECT_LT(e, 1e-12) << "joint " << i + 1 << ", t = " << s.t;
    }
  }
  return d;
}

TEST(Drift, TenSecondSquatKeepsToeAndJoints) {
  auto sc = paper_impulse_scenario();
  sc.energise.type = EnergiseType::none;
  sc.squat.duration = 10.0;
  sc.stop.time = 10.0;
  const auto r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::no_liftoff) << r.summary.message;
  ASSERT_GT(r.trajectory.size(), 9000u);
  EXPECT_DOUBLE_EQ(r.trajectory.back().t, 10.0);
  const auto d = check_chain(sc, r);
  std::printf("squat 10 s: %zu samples, max toe %.3g m, points %.3g m, joints %.3g m\n",
              r.trajectory.size(), d.toe, d.points, d.joints);
}

/// No feedback (gains 0, no damping), only the pinned gravity compensation Nc, desired posture
/// the squat, a small trunk pitch rate to start: the body sways about the squat on the toe.
Scenario swaying_scenario(double trunk_pitch_rate) {
  auto sc = paper_impulse_scenario();
  sc.energise.type = EnergiseType::none;
  sc.squat.duration = 0.0;
  sc.squat.omega(kPitch, 3) = trunk_pitch_rate;
  sc.control.gain_scale_after_squat = 0.0;
  sc.control.velocity_gain_ratio = 0.0;
  sc.control.gravity_compensation = GravityCompensation::pinned;
  sc.control.desired_after_squat.row(kPitch) = sc.squat.pitch.transpose();
  sc.fall.com_below = -100;
  sc.fall.trunk_below = -100;
  sc.stop.time = 10.0;
  return sc;
}

TEST(Drift, TenSecondsOfPassiveSwaying) {
  const auto sc = swaying_scenario(SALTUS_SWAY_RATE);
  const auto r = simulate(sc);
  const auto& last = r.trajectory.back();
  double max_dev = 0;
  for (const auto& s : r.trajectory)
    max_dev = std::max(max_dev,
                       (s.U.tail<12>() - r.trajectory.front().U.tail<12>()).cwiseAbs().maxCoeff());
  std::printf(
      "sway (trunk pitch rate %g rad/s): status %s (%s), %zu samples to t = %g s, "
      "max angle deviation %.3g rad, min Gamma_z %.1f N\n",
      SALTUS_SWAY_RATE, to_string(r.summary.status), r.summary.message.c_str(), r.trajectory.size(),
      last.t, max_dev,
      std::min_element(r.trajectory.begin(), r.trajectory.end(),
                       [](const Sample& a, const Sample& b) { return a.gamma1.z() < b.gamma1.z(); })
          ->gamma1.z());
  EXPECT_EQ(r.summary.status, Status::no_liftoff) << r.summary.message;
  EXPECT_FALSE(r.summary.liftoff_time);
  EXPECT_DOUBLE_EQ(last.t, 10.0);
  EXPECT_GT(max_dev, 1e-3);  // it does move
  const auto d = check_chain(sc, r);
  // Energy balance: kinetic + potential - work constant.
  const auto& f = r.trajectory.front();
  const double e0 = f.kinetic + f.potential - f.work;
  double worst = 0;
  for (const auto& s : r.trajectory) {
    const double e = s.kinetic + s.potential - s.work;
    worst = std::max(worst, std::abs(e - e0) / std::abs(e0));
    ASSERT_NEAR(e, e0, 1e-6 * std::abs(e0)) << "t = " << s.t;
  }
  std::printf("sway: max toe %.3g m, points %.3g m, joints %.3g m, energy drift %.3g (relative)\n",
              d.toe, d.points, d.joints, worst);
}

}  // namespace
}  // namespace saltus
