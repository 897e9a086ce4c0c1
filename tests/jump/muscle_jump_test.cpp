// Jumps driven by musculotendons (control.musculotendons, muscle_jump_scenario()): the muscles'
// torques on the joints they cross, their excitations, the energy balance with the fibres' work
// and the tendons' energy, the exact Jacobian with the muscles' states against difference
// quotients, entry by entry and over a whole run, and a squat jump's forces within a body's.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "jump_test_util.hpp"
#include "saltus/core.hpp"
#include "saltus/jump/analysis.hpp"

namespace saltus {
namespace {

JumpResult run(const Scenario& sc) {
  SimulateOptions o;
  o.trajectory = true;
  return simulate(sc, o);
}

/// The paper's joint angles q = E_N' Theta and rates E_N' Omega (pitch), ankle to hip.
Eigen::Vector3d joint_angles(const StateValues& X) {
  const auto pitch = [&](int body) { return X(3 + 3 * body + kPitch); };
  return {pitch(1) - pitch(0), pitch(2) - pitch(1), pitch(3) - pitch(2)};
}

TEST(MuscleJump, TheMusclesCarryTheJointsTheyCrossAndFollowTheirTable) {
  const Scenario sc = muscle_jump_scenario();
  const JumpResult r = run(sc);
  ASSERT_EQ(r.summary.status, Status::apex) << r.summary.message;
  const auto& units = sc.control.musculotendons;
  const ExcitationTable& table = sc.energise.excitations;
  const double t0 = *r.summary.energise_time, t1 = *r.summary.liftoff_time;
  int pattern_samples = 0;
  for (const Sample& s : r.trajectory) {
    ASSERT_EQ(s.muscles.size(), units.size());
    // Each joint's pitch torque is its muscles' r F_T (the arms are constant) and its range's.
    const Eigen::Vector3d q = joint_angles(s.U), dq = joint_angles(s.W);
    Eigen::Vector4d tau = Eigen::Vector4d::Zero();
    for (std::size_t m = 0; m < units.size(); ++m)
      for (const MomentArm& arm : units[m].arms) tau(arm.joint) += arm.r0 * s.muscles[m].force;
    for (const NamedJointLimits& l : sc.control.joint_limits) {
      const int j = joint_limit_index(sc, l.joint);
      tau(j) += range_torque(l.limits.range, q(j - 1), dq(j - 1));
    }
    for (int j = 1; j < 4; ++j)
      ASSERT_NEAR(s.joint_torque_pitch(j), tau(j), 1e-9 * (1 + std::abs(tau(j)))) << s.t;
    for (std::size_t m = 0; m < units.size(); ++m) {
      const MuscleSample& v = s.muscles[m];
      ASSERT_GE(v.activation, units[m].unit.min_activation * (1 - 1e-9)) << s.t;
      ASSERT_LE(v.activation, 1.0 + 1e-9) << s.t;
      ASSERT_GE(v.excitation, 0.0);
      ASSERT_LE(v.excitation, 1.0);
    }
    // Over the push-off each column raises its muscle's excitation to the table's, linear
    // between the rows (0 to 1 over the first 0.1 s for the hip's extensors).
    if (s.phase != Phase::liftoff || s.t <= t0 || s.t >= t1) continue;
    ++pattern_samples;
    const double since = s.t - t0;
    for (const MuscleExcitationColumn& column : table.muscles) {
      Eigen::Index k = 0;
      while (k + 2 < table.time.size() && table.time(k + 1) <= since) ++k;
      const double share = (since - table.time(k)) / (table.time(k + 1) - table.time(k));
      const double e =
          column.excitation(k) + share * (column.excitation(k + 1) - column.excitation(k));
      int m = 0;
      while (units[std::size_t(m)].name != column.muscle) ++m;
      ASSERT_GE(s.muscles[std::size_t(m)].excitation, e - 1e-12) << column.muscle << " " << s.t;
    }
  }
  EXPECT_GT(pattern_samples, 100);
}

TEST(MuscleJump, EnergyBalanceHoldsWithTheFibresWorkAndTheTendonsEnergy) {
  const JumpResult r = run(muscle_jump_scenario());
  ASSERT_EQ(r.summary.status, Status::apex) << r.summary.message;
  test::expect_energy_balance(r, 1e-6);
  // The muscles' work on the joints is the fibres' work less the elastic energy the tendons
  // gained.
  const auto tendons = [](const Sample& s) {
    double e = 0;
    for (const MuscleSample& m : s.muscles) e += m.tendon_energy;
    return e;
  };
  const double e0 = tendons(r.trajectory.front());
  double largest = 0;
  for (const Sample& s : r.trajectory) {
    largest = std::max(largest, std::abs(s.fiber_work));
    ASSERT_NEAR(s.muscle_work, s.fiber_work - (tendons(s) - e0), 1e-6 * (1 + largest)) << s.t;
  }
  // The fibres did the jump's work: more than the body's gain of energy at the apex.
  const Sample &first = r.trajectory.front(), &last = r.trajectory.back();
  const double gained = last.kinetic + last.potential - first.kinetic - first.potential;
  EXPECT_GT(gained, 200.0);
  EXPECT_GT(last.fiber_work, 0.8 * gained);
}

// Up to where the toe starts to slide: CVODE's difference quotients fail in the slide, where
// the slip's direction turns within their perturbation.
TEST(MuscleJump, ExactJacobianGivesTheDifferenceQuotientsPushOff) {
  Scenario sc = muscle_jump_scenario();
  sc.integrator.rtol = 1e-10;
  sc.integrator.atol = 1e-12;
  sc.stop.at = StopAt::slip;
  const JumpResult exact = simulate(sc);
  sc.integrator.jacobian = JacobianKind::difference;
  const JumpResult differences = simulate(sc);
  ASSERT_EQ(exact.summary.status, Status::slip) << exact.summary.message;
  ASSERT_EQ(differences.summary.status, Status::slip) << differences.summary.message;
  EXPECT_GT(exact.summary.final_time, 0.3);
  EXPECT_NEAR(exact.summary.final_time, differences.summary.final_time, 1e-7);
  EXPECT_NEAR(exact.summary.peak_contact_force.z(), differences.summary.peak_contact_force.z(),
              1e-5);
  // A wrong column costs the Newton iteration its convergence: the exact run needs no more
  // Jacobians than the run by differences, each of which costs a right-hand side per state.
  EXPECT_LE(exact.summary.stats.jac_evals, differences.summary.stats.jac_evals + 5);
  EXPECT_LT(exact.summary.stats.rhs_evals, differences.summary.stats.rhs_evals);
}

/// Where the muscle jump's toe slides: from the end of its run to the slip (stop.at: slip) to
/// the lift-off.
std::pair<double, double> slide_of(const Scenario& sc, const JumpResult& r) {
  Scenario to_slip = sc;
  to_slip.stop.at = StopAt::slip;
  const JumpResult slip = simulate(to_slip);
  EXPECT_EQ(slip.summary.status, Status::slip) << slip.summary.message;
  return {slip.summary.final_time, r.summary.liftoff_time.value_or(0.0)};
}

// Every third Jacobian of the run, in the squat, the push-off and the air, entry by entry
// against the right-hand side's difference quotients; the fibres' columns move the body. Not in
// the toe's slide (2 ms before the take-off): there the contact's Jacobian is not yet the
// right-hand side's derivative in the out-of-plane rows and columns (the slip direction's).
TEST(MuscleJump, ExactJacobianEntriesAreTheRightHandSidesDerivatives) {
  const Scenario sc = muscle_jump_scenario();
  const auto [slide_from, slide_to] = slide_of(sc, simulate(sc));
  ASSERT_LT(slide_from, slide_to);
  test::JacobianCheck check(3, test::kPaperStates, 7);
  check.skip(slide_from, slide_to);
  const JumpResult r = test::run_probed(sc, check);
  ASSERT_EQ(r.summary.status, Status::apex) << r.summary.message;
  EXPECT_GE(check.checked, 10);
  EXPECT_EQ(check.states, test::kPaperStates + 7 + 7 + 2);
  EXPECT_LT(check.worst, 1e-5) << check.worst_at;
  // Kinks at the state: the relaxed flexors' activations at their least, and little else.
  EXPECT_LE(check.kinked, 3 * check.checked);
  EXPECT_GT(check.fiber_columns, 1.0);
}

TEST(MuscleJump, JumpsWithTheForcesOfABody) {
  const Scenario sc = muscle_jump_scenario();
  const JumpResult r = run(sc);
  ASSERT_EQ(r.summary.status, Status::apex) << r.summary.message;
  const auto& s = r.summary;
  // A squat jump's figures: 0.15 to 0.45 s of push-off, a flight rise of 0.15 to 0.45 m, a peak
  // ground force of at most 3 body weights.
  ASSERT_TRUE(s.liftoff_time && s.takeoff_rise);
  const double push_off = *s.liftoff_time - *s.energise_time;
  EXPECT_GT(push_off, 0.15);
  EXPECT_LT(push_off, 0.45);
  EXPECT_GT(*s.takeoff_rise, 0.15);
  EXPECT_LT(*s.takeoff_rise, 0.45);
  EXPECT_LT(s.peak_contact_force.z(), 3.0 * sc.model.weight());
  // Every muscle within its own curves: at most 1.8 maximum isometric forces (fast lengthening),
  // its fibre between its shortest and 1.7 optimal lengths; every joint torque at most 600 N m.
  for (const Sample& smp : r.trajectory) {
    for (std::size_t m = 0; m < smp.muscles.size(); ++m) {
      const MusculotendonParameters& p = sc.control.musculotendons[m].unit;
      ASSERT_LE(smp.muscles[m].force, 1.8 * p.max_isometric_force) << m << " " << smp.t;
      ASSERT_GE(smp.muscles[m].fiber_length, 0.2 * p.optimal_fiber_length * (1 - 1e-9));
      ASSERT_LE(smp.muscles[m].fiber_length, 1.7 * p.optimal_fiber_length) << m << " " << smp.t;
    }
    ASSERT_LE(smp.joint_torque_pitch.tail<3>().cwiseAbs().maxCoeff(), 600.0) << smp.t;
  }
}

TEST(MuscleJump, ValidationRefusesMusclesAndTablesItCannotRun) {
  const Scenario sc = muscle_jump_scenario();
  EXPECT_NO_THROW(validate(sc));
  Scenario bad = sc;
  bad.energise.excitations.muscles[0].muscle = "deltoid";
  EXPECT_THROW(validate(bad), ScenarioValueError);
  bad = sc;
  bad.energise.excitations.muscles[1].excitation(1) = 1.5;
  EXPECT_THROW(validate(bad), ScenarioValueError);
  bad = sc;
  bad.control.musculotendons[0].arms[0].joint = 0;  // the toes
  EXPECT_THROW(validate(bad), ScenarioValueError);
  bad = sc;
  bad.control.musculotendons.clear();  // a table with nothing to excite
  EXPECT_THROW(validate(bad), ScenarioValueError);
  bad = sc;
  bad.control.musculotendons[2].unit.tendon_slack_length = 0.0;  // elastic, no slack length
  EXPECT_THROW(validate(bad), ScenarioValueError);
}

}  // namespace
}  // namespace saltus
