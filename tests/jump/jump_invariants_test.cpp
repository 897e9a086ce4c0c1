// Physical invariants of whole jump runs (SPEC section 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "jump_test_util.hpp"
#include "saltus/core.hpp"

namespace saltus {
namespace {

TEST(JumpInvariants, EnergyBalanceImpulse) {
  const auto r = simulate(test::flight_scenario());
  test::expect_energy_balance(r, 1e-6);
  // Something happened: the impulse added about 390 J.
  ASSERT_TRUE(r.summary.impulse);
  EXPECT_GT(r.summary.impulse->energy, 300.0);
}

TEST(JumpInvariants, EnergyBalancePulseInternalFlight) {
  auto sc = test::pulse_flight_scenario();
  sc.control.flight = FlightControl::internal;
  test::expect_energy_balance(simulate(sc), 1e-6);
}

TEST(JumpInvariants, RampedPulseFollowsItsTrapezoidAndKeepsTheEnergyBalance) {
  // Without feedback after the squat and without gravity compensation the pair torques are the
  // pulse's alone: zero to full over the rise, full, and back to zero over the fall.
  auto sc = test::pulse_flight_scenario();
  sc.energise.rise = 0.01;
  sc.energise.fall = 0.015;
  sc.control.gain_scale_after_squat = 0.0;
  sc.control.gravity_compensation = GravityCompensation::none;
  sc.stop.time = 0.25;
  const auto r = simulate(sc);
  ASSERT_TRUE(r.summary.energise_time && r.summary.pulse_end_time);
  const double t0 = *r.summary.energise_time, t1 = *r.summary.pulse_end_time;
  EXPECT_DOUBLE_EQ(t1 - t0, sc.energise.width);
  const Eigen::VectorXd full = test::sample_at(r, t0 + 0.02).u_pitch;
  ASSERT_GT(full.cwiseAbs().maxCoeff(), 100.0);
  int ramps = 0;
  for (const auto& s : r.trajectory) {
    if (s.t <= t0) continue;
    const double share = std::clamp(std::min((s.t - t0) / 0.01, (t1 - s.t) / 0.015), 0.0, 1.0);
    ASSERT_LT((s.u_pitch - share * full).cwiseAbs().maxCoeff(), 1e-9 * full.norm())
        << "t = " << s.t;
    if (share > 0.05 && share < 0.95) ++ramps;
  }
  EXPECT_GT(ramps, 15);  // samples on both ramps
  // With the feedback, the work the ramped torques do keeps energy minus work constant.
  auto fed = test::pulse_flight_scenario();
  fed.energise.rise = 0.01;
  fed.energise.fall = 0.015;
  const auto rf = simulate(fed);
  test::expect_energy_balance(rf, 1e-6);
  EXPECT_TRUE(rf.summary.liftoff_time);
}

TEST(JumpInvariants, TorqueTableIsFollowedLinearlyBetweenItsRows) {
  // Without feedback after the squat and without gravity compensation the pair torques are the
  // table's alone: at every sample the linear interpolation of each joint's column, each joint
  // with its own shape, and zero after the table's end, where the hip's torque steps off.
  auto sc = test::pulse_flight_scenario();
  sc.control.gain_scale_after_squat = 0.0;
  sc.control.gravity_compensation = GravityCompensation::none;
  sc.stop.time = 0.25;
  const Eigen::Vector4d time(0, 0.01, 0.03, 0.05);
  const Eigen::Vector4d peak(300, 800, -1200, 900);  // N m: toes, ankle, knee, hip
  const std::array<Eigen::Vector4d, 4> shape = {
      Eigen::Vector4d(0, 1, 0.6, 0.2), Eigen::Vector4d(0.5, 1, 1, 0),
      Eigen::Vector4d(0, 0.8, 1, 0.4), Eigen::Vector4d(0, 1, 1, 1)};
  const char* const joints[4] = {"toes", "ankle", "knee", "hip"};
  TorqueTable table;
  table.time = time;
  for (int j = 0; j < 4; ++j) table.joints.push_back({joints[j], peak(j) * shape[j]});
  sc.energise = torque_table_energising(table);
  const auto r = simulate(sc);
  ASSERT_TRUE(r.summary.energise_time && r.summary.pulse_end_time);
  const double t0 = *r.summary.energise_time, t1 = *r.summary.pulse_end_time;
  EXPECT_DOUBLE_EQ(t1 - t0, 0.05);
  auto interpolated = [&](double t) {
    Eigen::Vector4d u = Eigen::Vector4d::Zero();
    const double x = t - t0;
    if (x < 0 || x > time(3)) return u;
    int k = 0;
    while (k < 2 && x >= time(k + 1)) ++k;
    const double a = (x - time(k)) / (time(k + 1) - time(k));
    for (int j = 0; j < 4; ++j) u(j) = peak(j) * ((1 - a) * shape[j](k) + a * shape[j](k + 1));
    return u;
  };
  int inside = 0, after = 0;
  for (const auto& s : r.trajectory) {
    if (s.t <= t0) continue;
    const Eigen::Vector4d want = s.t > t1 ? Eigen::Vector4d::Zero() : interpolated(s.t);
    const double off = (s.u_pitch - want).cwiseAbs().maxCoeff();
    // At t1 the samples on both sides of the step: the table's last row, then zero.
    if (s.t == t1 && off > 1e-9 * peak.norm()) {
      EXPECT_LT(s.u_pitch.cwiseAbs().maxCoeff(), 1e-9 * peak.norm()) << "t = " << s.t;
      continue;
    }
    ASSERT_LT(off, 1e-9 * peak.norm()) << "t = " << s.t;
    ++(s.t < t1 ? inside : after);
  }
  EXPECT_GT(inside, 20);
  EXPECT_GT(after, 10);

  // A table of the ramped pulse's corners is that pulse: the joint torques of the link torques
  // of pulse_flight_scenario(), in the feedback's presence.
  const Eigen::Vector4d push(2000, 500, 1200, -800);
  auto ramped = test::pulse_flight_scenario();
  ramped.energise.type = EnergiseType::pulse_joint;
  ramped.energise.values = push;
  ramped.energise.rise = 0.01;
  ramped.energise.fall = 0.015;
  TorqueTable corners;
  corners.time = Eigen::Vector4d(0, 0.01, 0.035, 0.05);
  for (int j = 0; j < 4; ++j)
    corners.joints.push_back({joints[j], push(j) * Eigen::Vector4d(0, 1, 1, 0)});
  auto tabled = ramped;
  tabled.energise = torque_table_energising(corners);
  ramped.stop.time = tabled.stop.time = 0.3;
  const auto a = simulate(ramped), b = simulate(tabled);
  EXPECT_EQ(a.summary.status, b.summary.status);
  EXPECT_EQ(a.summary.final_time, b.summary.final_time);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  EXPECT_LT((a.trajectory.back().U - b.trajectory.back().U).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.trajectory.back().W - b.trajectory.back().W).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT(std::abs(a.trajectory.back().work), 10.0);  // J: the pulse acted

  // With the feedback, the work the table's torques do keeps energy minus work constant.
  TorqueTable pushing = table;
  for (int j = 0; j < 4; ++j) pushing.joints[j].torque = push(j) * shape[j];
  auto fed = test::pulse_flight_scenario();
  fed.energise = torque_table_energising(pushing);
  const auto rf = simulate(fed);
  test::expect_energy_balance(rf, 1e-6);
  EXPECT_TRUE(rf.summary.liftoff_time);
}

/// The knee's angle (thigh pitch less leg pitch) and rate at a sample.
double knee_angle(const Sample& s) { return s.U(3 + 3 * 2 + kPitch) - s.U(3 + 3 * 1 + kPitch); }
double knee_rate(const Sample& s) { return s.W(3 + 3 * 2 + kPitch) - s.W(3 + 3 * 1 + kPitch); }

TEST(JumpInvariants, JointLimitsHoldTheKneeWithinItsTorqueAndItsRange) {
  // The pulse jump's knee pushes with about 1400 N m and extends to about -0.2 rad.
  Scenario sc = test::pulse_flight_scenario();
  sc.stop.at = StopAt::apex;
  const JumpResult free = simulate(sc);
  ASSERT_EQ(free.summary.status, Status::apex);
  double top = -10, strongest = 0;
  for (const Sample& s : free.trajectory) {
    top = std::max(top, knee_angle(s));
    strongest = std::max(strongest, std::abs(s.joint_torque_pitch(2)));
  }
  ASSERT_GT(strongest, 800.0);
  EXPECT_TRUE(free.summary.joint_limits.empty());

  // A torque limit of 600 N m falling with the knee's speed: every sample's knee torque within
  // it, the limit reported, a lower jump, and the energy balance kept.
  Scenario torque = sc;
  NamedJointLimits knee{"knee", {}};
  knee.limits.has_torque = true;
  knee.limits.positive = knee.limits.negative = {600.0, 14.0, 0.25, 1.5, 0.0, 0.0};
  torque.control.joint_limits = {knee};
  const JumpResult limited = simulate(torque);
  double worst = 0;
  for (const Sample& s : limited.trajectory) {
    const double tau = s.joint_torque_pitch(2), dq = knee_rate(s);
    const double most = tau > 0 ? max_joint_torque(knee.limits.positive, knee_angle(s), dq)
                                : max_joint_torque(knee.limits.negative, knee_angle(s), -dq);
    worst = std::max(worst, std::abs(tau) - most);
  }
  EXPECT_LT(worst, 1e-6);
  ASSERT_EQ(limited.summary.joint_limits.size(), 1u);
  const JointLimitReport& rep = limited.summary.joint_limits[0];
  EXPECT_EQ(rep.joint, "knee");
  EXPECT_TRUE(rep.torque);
  EXPECT_GE(rep.first_time, sc.squat.duration);
  EXPECT_LE(rep.peak, 1.5 * 600.0);  // the eccentric ratio's bound, while the knee lengthens
  EXPECT_GT(rep.peak, 300.0);
  EXPECT_LT(limited.summary.com_apex, free.summary.com_apex);
  test::expect_energy_balance(limited, 1e-6);

  // A range ending 0.3 rad short of the free run's extension: the knee stops within 0.1 rad of
  // it, the range reported with its depth.
  Scenario range = sc;
  NamedJointLimits stop{"knee", {}};
  stop.limits.has_range = true;
  stop.limits.range = {-3.0, top - 0.3, 1e4, 1.0};
  range.control.joint_limits = {stop};
  const JumpResult held = simulate(range);
  double reached = -10;
  for (const Sample& s : held.trajectory) reached = std::max(reached, knee_angle(s));
  EXPECT_LT(reached, top - 0.2);
  EXPECT_GT(reached, top - 0.3);
  ASSERT_EQ(held.summary.joint_limits.size(), 1u);
  EXPECT_FALSE(held.summary.joint_limits[0].torque);
  EXPECT_NEAR(held.summary.joint_limits[0].peak, reached - (top - 0.3), 1e-9);
  test::expect_energy_balance(held, 1e-6);
}

TEST(JumpInvariants, ImpulseMomentumBalanceOverContact) {
  for (const auto& sc : {test::flight_scenario(), test::pulse_flight_scenario()}) {
    const auto r = simulate(sc);
    const auto& s = r.summary;
    ASSERT_TRUE(s.liftoff_time);
    // integral (Gamma_z - weight) dt (+ Gamma_d) = vertical momentum at lift-off.
    EXPECT_NEAR(s.contact_impulse_z, s.momentum_gain_z, 1e-6 * std::abs(s.momentum_gain_z));
    // ... which is the total mass times the take-off velocity.
    EXPECT_NEAR(s.momentum_gain_z, 70.0 * s.com_takeoff_velocity->z(), 1e-9);
  }
  // A contact that ends without lift-off balances up to its end.
  for (const auto& sc : {paper_impulse_scenario(), paper_pulse_scenario()}) {
    const auto r = simulate(sc);
    const auto& s = r.summary;
    ASSERT_FALSE(s.liftoff_time);
    EXPECT_GT(s.momentum_gain_z, 200.0);
    EXPECT_NEAR(s.contact_impulse_z, s.momentum_gain_z, 1e-6 * std::abs(s.momentum_gain_z));
    EXPECT_NEAR(s.momentum_gain_z, 70.0 * r.trajectory.back().com_v.z(), 1e-9);
  }
}

TEST(JumpInvariants, SquatHoldsStillForOneSecond) {
  auto sc = paper_impulse_scenario();
  sc.squat.duration = 1.0;
  sc.stop.time = 1.0;
  const auto r = simulate(sc);
  EXPECT_EQ(r.summary.status, Status::no_liftoff);
  const auto& U0 = r.trajectory.front().U;
  for (const auto& s : r.trajectory) {
    ASSERT_LT((s.U - U0).cwiseAbs().maxCoeff(), 1e-10) << "t = " << s.t;
    ASSERT_LT(s.W.cwiseAbs().maxCoeff(), 1e-9) << "t = " << s.t;
    ASSERT_NEAR(s.gamma1.z(), 686.7, 1e-8);
    ASSERT_LT(s.points.col(0).norm(), 1e-12);  // toe at the origin
  }
}

TEST(JumpInvariants, SagittalSymmetryKeepsRollAndYawZero) {
  const auto r = simulate(test::flight_scenario());
  for (const auto& s : r.trajectory) {
    for (int i = 0; i < 4; ++i) {
      ASSERT_LT(std::abs(s.U(3 + 3 * i + kRoll)), 1e-12);
      ASSERT_LT(std::abs(s.U(3 + 3 * i + kYaw)), 1e-12);
      ASSERT_LT(std::abs(s.W(3 + 3 * i + kRoll)), 1e-12);
      ASSERT_LT(std::abs(s.W(3 + 3 * i + kYaw)), 1e-12);
    }
    ASSERT_LT(std::abs(s.U(1)), 1e-12);
    ASSERT_LT(std::abs(s.gamma1.y()), 1e-9);
  }
}

TEST(JumpInvariants, PerturbedRollAndYawRecoverUnderTheFeedback) {
  auto sc = paper_impulse_scenario();
  sc.energise.type = EnergiseType::none;
  sc.squat.duration = 20.0;
  sc.stop.time = 20.0;
  sc.integrator.output_step = 0.01;
  sc.squat.omega(kRoll, 3) = 0.5;
  sc.squat.omega(kYaw, 2) = -0.4;
  sc.squat.omega(kRoll, 1) = 0.3;
  const auto r = simulate(sc);
  auto off_plane = [](const Sample& s) {
    double m = 0;
    for (int i = 0; i < 4; ++i)
      m = std::max({m, std::abs(s.U(3 + 3 * i + kRoll)), std::abs(s.U(3 + 3 * i + kYaw))});
    return m;
  };
  const double early = test::max_abs(r, 0.0, 3.0, off_plane);
  const double late = test::max_abs(r, 17.0, 20.0, off_plane);
  EXPECT_GT(early, 0.1);  // the perturbation was felt
  EXPECT_LT(late, 0.15 * early);
  EXPECT_EQ(r.summary.status, Status::no_liftoff);
}

TEST(JumpInvariants, InternalFlightTorquesConserveAngularMomentum) {
  auto sc = test::flight_scenario();
  sc.control.flight = FlightControl::internal;
  sc.squat.omega(kRoll, 3) = 0.2;  // make it 3-D
  sc.squat.omega(kYaw, 1) = -0.3;
  sc.model = hemami_wyman_2012_physical();
  const auto r = simulate(sc);
  ASSERT_TRUE(r.summary.liftoff_time);
  Data data;
  std::optional<Eigen::Vector3d> h0;
  int airborne = 0;
  for (const auto& s : r.trajectory) {
    if (s.phase != Phase::airborne) continue;
    ++airborne;
    EXPECT_LT(s.external_torque.norm(), 1e-9) << "t = " << s.t;
    forward_kinematics(sc.model, data, s.U, s.W);
    const Eigen::Vector3d h = angular_momentum(sc.model, data, center_of_mass(sc.model, data));
    if (!h0) h0 = h;
    EXPECT_LT((h - *h0).norm(), 1e-6 * std::max(1.0, h0->norm())) << "t = " << s.t;
  }
  EXPECT_GT(airborne, 100);
}

TEST(JumpInvariants, PaperFlightModeReportsTheExternalTorque) {
  const auto r = simulate(test::flight_scenario());
  double in_air = 0;
  for (const auto& s : r.trajectory)
    if (s.phase == Phase::airborne) in_air = std::max(in_air, s.external_torque.norm());
  EXPECT_GT(in_air, 1.0);  // pair 1 and Nc push on nothing in the air
}

TEST(JumpInvariants, PairTorquesComposeTheLinkTorques) {
  const auto r = simulate(paper_pulse_scenario());
  const auto E = paper_muscles().E[kPitch];
  for (const auto& s : r.trajectory) {
    const Eigen::Vector4d n = E * s.u_pitch;
    for (int i = 0; i < 4; ++i)
      ASSERT_NEAR(n(i), s.link_torque(kPitch, i), 1e-8 * (1 + std::abs(n(i)))) << "t = " << s.t;
    // Joint torques: the four single-joint pairs carrying the same link torques.
    const Eigen::Vector4d nj = E.leftCols<4>() * s.joint_torque_pitch;
    ASSERT_LT((nj - s.link_torque.row(kPitch).transpose()).norm(), 1e-8 * (1 + nj.norm()));
  }
  // During the pulse the joint torques include the paper's [100, -1100, 580, -920] N m.
  const auto& mid = test::sample_at(r, 0.141);
  EXPECT_GT(mid.joint_torque_pitch(1), -1100.0 - 400.0);
  EXPECT_LT(mid.joint_torque_pitch(1), -1100.0 + 400.0);
}

// In the air the integrator carries the whole-body CoG instead of the foot's X_1 and V_1: the
// state is the same on both sides of lift-off, and the CoG follows the parabola exactly.
TEST(JumpInvariants, FlightCoGIsAParabolaAndTheStateIsContinuousAtLiftOff) {
  const auto r = simulate(test::flight_scenario());
  ASSERT_TRUE(r.summary.liftoff_time);
  std::size_t k0 = 0;
  while (k0 < r.trajectory.size() && r.trajectory[k0].phase != Phase::airborne) ++k0;
  ASSERT_GT(k0, 0u);
  ASSERT_LT(k0 + 400, r.trajectory.size());
  const Sample &before = r.trajectory[k0 - 1], &after = r.trajectory[k0];
  ASSERT_EQ(before.t, after.t);
  EXPECT_EQ(before.t, *r.summary.liftoff_time);
  EXPECT_LE((before.U - after.U).cwiseAbs().maxCoeff(), 1e-14) << before.U - after.U;
  EXPECT_LE((before.W - after.W).cwiseAbs().maxCoeff(), 1e-13) << before.W - after.W;
  const Model model = test::flight_scenario().model;
  Data data;
  const Eigen::Vector3d g = model.gravity;
  double worst_x = 0, worst_v = 0;
  for (std::size_t k = k0; k < r.trajectory.size() && r.trajectory[k].phase == Phase::airborne;
       ++k) {
    const Sample& s = r.trajectory[k];
    const double dt = s.t - after.t;
    const Eigen::Vector3d c = after.com + dt * after.com_v + 0.5 * dt * dt * g;
    const Eigen::Vector3d v = after.com_v + dt * g;
    worst_x = std::max(worst_x, (s.com - c).norm());
    worst_v = std::max(worst_v, (s.com_v - v).norm());
    // The reported X_1 and V_1 (U and W) give the reported CoG, toe and CoG velocity.
    forward_kinematics(model, data, s.U, s.W);
    EXPECT_LE((center_of_mass(model, data) - s.com).norm(), 1e-13) << "t = " << s.t;
    EXPECT_LE((com_velocity(model, data) - s.com_v).norm(), 1e-13) << "t = " << s.t;
    EXPECT_LE((toe_position(model, data) - s.points.col(0)).norm(), 1e-13) << "t = " << s.t;
  }
  EXPECT_LE(worst_x, 1e-12);
  EXPECT_LE(worst_v, 1e-12);
}

TEST(JumpInvariants, DefaultTolerancesGive1e8RelativeAccuracy) {
  for (const auto& base : {test::flight_scenario(), test::pulse_flight_scenario()}) {
    Scenario reference = base;
    reference.integrator.rtol = 1e-13;
    reference.integrator.atol = 1e-15;
    const auto a = simulate(base), b = simulate(reference);
    const auto &sa = a.summary, &sb = b.summary;
    EXPECT_LT(std::abs(*sa.liftoff_time - *sb.liftoff_time), 1e-8 * *sb.liftoff_time);
    EXPECT_LT(std::abs(*sa.apex_time - *sb.apex_time), 1e-8 * *sb.apex_time);
    EXPECT_LT(std::abs(sa.foot_rise - sb.foot_rise), 1e-8 * sb.foot_rise);
    EXPECT_LT(std::abs(sa.com_apex - sb.com_apex), 1e-8 * sb.com_apex);
    // The states on the common output grid.
    ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
    int compared = 0;
    for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
      const auto &x = a.trajectory[k], &y = b.trajectory[k];
      if (x.t != y.t || x.phase != y.phase) continue;
      ++compared;
      ASSERT_LT((x.U - y.U).norm(), 1e-8 * y.U.norm()) << base.name << " t = " << x.t;
    }
    EXPECT_GT(compared, 700);
  }
}

}  // namespace
}  // namespace saltus
