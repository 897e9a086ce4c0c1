// The jump on compliant ground (ground.model: compliant): the feet's points pushed by a
// Hunt-Crossley ground with regularised Coulomb friction, with no contact events. Each check is on
// the run's own samples, against the ground's law evaluated here from the core; and the landing
// converges to the rigid ground's as the stiffness grows.
#include "saltus/core/compliant.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "jump_test_util.hpp"
#include "saltus/core.hpp"

namespace saltus {
namespace {

/// scenarios/jump-and-land.yaml on the ground `model`.
Scenario jump_and_land(GroundModel model) {
  Scenario sc = test::flight_scenario();
  sc.name = "jump-and-land";
  sc.energise.values = Eigen::Vector4d(2.0, -2.0, 4.0, -2.70);
  sc.friction.mu = 0.8;
  sc.ground.model = model;
  sc.stop.at = StopAt::rest;
  sc.stop.time = 4.0;
  return sc;
}

/// The compliant ground of a scenario, as the simulator builds it.
CompliantGround ground_of(const Scenario& sc) {
  return {sc.ground.stiffness, sc.ground.exponent, sc.ground.dissipation, *sc.friction.mu,
          sc.ground.transition_speed};
}

/// The ground's force on the feet's points (the foot's named points and its contact point) at
/// a sample's state, from the core.
Eigen::Vector3d feet_force(const Scenario& sc, const Sample& smp) {
  Data data;
  const VectorU<double, 4> U = smp.U, W = smp.W;
  forward_kinematics(sc.model, data, U, W);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const BodyPoint& p : body_points(sc.model)) {
    if (p.body != 0 || p.kind == BodyPoint::Kind::joint) continue;
    total += hunt_crossley_force<double>(point_position(data, p.body, p.position),
                                         point_velocity(data, p.body, p.position), ground_of(sc));
  }
  return total;
}

/// The run of jump_and_land(compliant), simulated once for the tests that only read it.
const JumpResult& compliant_landing() {
  static const JumpResult run = simulate(jump_and_land(GroundModel::compliant));
  return run;
}

TEST(CompliantGround, TheJumpLandsAndComesToRest) {
  const Scenario sc = jump_and_land(GroundModel::compliant);
  const JumpResult& r = compliant_landing();
  const Summary& s = r.summary;
  ASSERT_EQ(s.status, Status::rest) << s.message;
  ASSERT_TRUE(s.liftoff_time && s.touchdown && s.landing);
  EXPECT_GT(s.touchdown->time, *s.liftoff_time);
  EXPECT_EQ(s.landing->impacts, 0);  // the ground's force takes the landing, no impulse
  // At rest the ground carries the weight.
  const Sample& last = r.trajectory.back();
  EXPECT_NEAR(last.gamma1.z(), sc.model.weight(), 1e-3 * sc.model.weight());
  EXPECT_LT(last.W.cwiseAbs().maxCoeff(), sc.landing.rest_speed);
  // The landing sinks less than the depth whose elastic energy k d^(n+1) / (n+1) would take the
  // whole kinetic energy of the touchdown (the damping and the body take some of it).
  const double n = sc.ground.exponent;
  const double arrival = test::sample_at(r, s.touchdown->time).kinetic;
  const double deepest = std::pow(arrival * (n + 1) / sc.ground.stiffness, 1 / (n + 1));
  EXPECT_LT(-test::lowest_point(r), deepest);
  EXPECT_GT(-test::lowest_point(r), 0.0);
  EXPECT_GT(s.landing->peak_gamma_z_bw, 1.0);
}

/// validate()'s message for sc, or "" if it passes.
std::string error_of(const Scenario& sc) {
  try {
    validate(sc);
  } catch (const ScenarioValueError& e) {
    return e.what();
  }
  return "";
}

TEST(CompliantGround, AGroundThatCannotCarryTheBodyOrHasNoFrictionIsAnError) {
  Scenario sc = jump_and_land(GroundModel::compliant);
  EXPECT_EQ(error_of(sc), "");
  sc.friction.mu.reset();
  EXPECT_NE(error_of(sc).find("ground.model: compliant needs friction.mu"), std::string::npos);
  EXPECT_THROW(simulate(sc), ScenarioValueError);
  sc.friction.mu = 0.8;
  // 1000 N/m^1.5 would carry the weight 0.78 m deep.
  sc.ground.stiffness = 1e3;
  EXPECT_NE(error_of(sc).find("ground.stiffness: the compliant ground carries the body's weight"),
            std::string::npos)
      << error_of(sc);
  sc.ground.stiffness = 1e6;
  sc.ground.transition_speed = 1e-300;
  EXPECT_NE(error_of(sc).find("ground.transition_speed"), std::string::npos);
}

TEST(CompliantGround, TheForceIsTheGroundsLawAtEverySample) {
  const Scenario sc = jump_and_land(GroundModel::compliant);
  const JumpResult& r = compliant_landing();
  ASSERT_EQ(r.summary.status, Status::rest) << r.summary.message;
  const double weight = sc.model.weight();
  int in_contact = 0;
  for (const Sample& smp : r.trajectory) {
    const Eigen::Vector3d f = feet_force(sc, smp);
    if (smp.phase == Phase::airborne) {
      EXPECT_EQ(smp.gamma1.norm(), 0.0) << "t = " << smp.t;
      continue;
    }
    ++in_contact;
    EXPECT_LT((smp.gamma1 - f).norm(), 1e-9 * weight) << "t = " << smp.t;
    // The ground pushes, inside the friction cone (strictly: the friction is regularised).
    EXPECT_GE(f.z(), 0.0) << "t = " << smp.t;
    EXPECT_LE(f.head<2>().norm(), *sc.friction.mu * f.z() * (1 + 1e-12)) << "t = " << smp.t;
  }
  EXPECT_GT(in_contact, 100);
}

TEST(CompliantGround, EnergyMinusWorkMinusTheGroundsWorkIsConstant) {
  const JumpResult& r = compliant_landing();
  ASSERT_EQ(r.summary.status, Status::rest) << r.summary.message;
  test::expect_energy_balance(r, 1e-7);
  // The ground stores energy elastically and dissipates the rest; at rest it has dissipated the
  // landing's kinetic energy.
  test::expect_dissipation_grows(r, 1e-6);
  EXPECT_GT(r.trajectory.back().dissipated, 100.0);
  EXPECT_GT(r.trajectory.back().ground_energy, 0.0);
}

TEST(CompliantGround, TheExactJacobianAndDifferenceQuotientsAgree) {
  Scenario sc = jump_and_land(GroundModel::compliant);
  sc.integrator.rtol = 1e-10;
  sc.integrator.atol = 1e-12;
  const JumpResult exact = simulate(sc);
  sc.integrator.jacobian = JacobianKind::difference;
  const JumpResult dq = simulate(sc);
  ASSERT_EQ(exact.summary.status, Status::rest) << exact.summary.message;
  ASSERT_EQ(dq.summary.status, Status::rest) << dq.summary.message;
  EXPECT_NEAR(*exact.summary.liftoff_time, *dq.summary.liftoff_time, 1e-7);
  EXPECT_NEAR(exact.summary.touchdown->time, dq.summary.touchdown->time, 1e-7);
  EXPECT_NEAR(exact.summary.landing->peak_gamma_z, dq.summary.landing->peak_gamma_z,
              1e-5 * exact.summary.landing->peak_gamma_z);
  // The exact Jacobian is evaluated, and needs fewer steps' worth of work than the quotients.
  EXPECT_GT(exact.summary.stats.jac_evals, 0);
  EXPECT_LT(exact.summary.stats.rhs_evals, dq.summary.stats.rhs_evals);
}

/// The CoG's position and velocity at time t (the first sample at or after it).
Eigen::Matrix<double, 6, 1> com_state(const JumpResult& r, double t) {
  const Sample& smp = test::sample_at(r, t);
  Eigen::Matrix<double, 6, 1> x;
  x << smp.com, smp.com_v;
  return x;
}

/// The largest vertical ground force from t0 on.
double peak_force_after(const JumpResult& r, double t0) {
  double peak = 0;
  for (const Sample& smp : r.trajectory)
    if (smp.t >= t0) peak = std::max(peak, smp.gamma1.z());
  return peak;
}

// As the ground stiffens the compliant landing converges to the rigid, perfectly inelastic one:
// the CoG's state after the impact, the lowest CoG and the peak force after the impact's spike.
// Hunt and Crossley's point leaves the ground once it rises at 1/(1.5 c), so the dissipation
// grows with the stiffness (c ~ sqrt(k)) for the impact's restitution to go to zero, and the
// friction's transition speed falls.
TEST(CompliantGround, TheLandingConvergesToTheRigidOneAsTheStiffnessGrows) {
  Scenario rigid_sc = jump_and_land(GroundModel::rigid);
  rigid_sc.stop.at = StopAt::end;
  rigid_sc.stop.time = 1.1;
  const JumpResult rigid = simulate(rigid_sc);
  ASSERT_TRUE(rigid.summary.touchdown && rigid.summary.landing) << rigid.summary.message;
  const double t_td = rigid.summary.touchdown->time;
  const double after_spike = t_td + 0.02;
  const std::array<double, 3> after{0.05, 0.15, 0.3};  // s after the rigid touchdown
  std::vector<double> errors;
  for (const double k : {1e6, 1e7, 1e8, 1e9}) {
    Scenario sc = rigid_sc;
    sc.ground.model = GroundModel::compliant;
    sc.ground.stiffness = k;
    sc.ground.dissipation = 2.0 * std::sqrt(k / 1e6);
    sc.ground.transition_speed = 1e-2 * std::sqrt(1e6 / k);
    const JumpResult r = simulate(sc);
    ASSERT_TRUE(r.summary.touchdown && r.summary.landing) << r.summary.message;
    double e = 0;
    for (const double dt : after)
      e = std::max(e, (com_state(r, t_td + dt) - com_state(rigid, t_td + dt)).norm());
    const double low = *r.summary.landing->lowest_com_z - *rigid.summary.landing->lowest_com_z;
    const double peak = peak_force_after(r, after_spike) / peak_force_after(rigid, after_spike) - 1;
    std::printf("k = %.0e N/m^1.5, c = %.1f s/m: CoG state %.3e, lowest CoG %+.3e m, peak %+.3e\n",
                k, sc.ground.dissipation, e, low, peak);
    errors.push_back(std::max({e, std::abs(low), std::abs(peak)}));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) EXPECT_LT(errors[i], 0.5 * errors[i - 1]);
  EXPECT_LT(errors.back(), 2e-3);
}

}  // namespace
}  // namespace saltus
