// simulate() options: a summary-only run (what a sweep uses) against the full run.
#include <gtest/gtest.h>

#include "jump_test_util.hpp"

namespace saltus {
namespace {

void expect_rel(double got, double want, double rel, const char* what) {
  EXPECT_LE(std::abs(got - want), rel * std::abs(want)) << what << ": " << got << " vs " << want;
}

TEST(SimulateOptions, SummaryOnlyRunHasTheFullRunsEventsAndExtrema) {
  SimulateOptions summary_only;
  summary_only.trajectory = false;
  for (const auto& sc : {test::flight_scenario(), test::pulse_flight_scenario()}) {
    SCOPED_TRACE(sc.name);
    const JumpResult full = simulate(sc), fast = simulate(sc, summary_only);
    EXPECT_FALSE(full.trajectory.empty());
    EXPECT_TRUE(fast.trajectory.empty());
    const auto &a = fast.summary, &b = full.summary;
    EXPECT_EQ(a.status, b.status);
    EXPECT_DOUBLE_EQ(a.final_time, b.final_time);
    ASSERT_TRUE(a.liftoff_time && b.liftoff_time && a.apex_time && b.apex_time);
    // The integrator takes the same steps and finds the same events: the output grid's samples
    // come from the steps' polynomials, so they change neither the steps nor the root searches.
    EXPECT_EQ(a.stats.steps, b.stats.steps);
    EXPECT_EQ(a.stats.rhs_evals, b.stats.rhs_evals);
    EXPECT_EQ(*a.liftoff_time, *b.liftoff_time);
    EXPECT_EQ(*a.apex_time, *b.apex_time);
    EXPECT_EQ(a.contact_impulse_z, b.contact_impulse_z);
    EXPECT_EQ(a.momentum_gain_z, b.momentum_gain_z);
    EXPECT_EQ(a.com_takeoff_velocity, b.com_takeoff_velocity);
    // The extrema are the computed solution's, located on the same steps, in both runs.
    EXPECT_EQ(a.com_apex, b.com_apex);
    EXPECT_EQ(a.foot_rise, b.foot_rise);
    EXPECT_EQ(a.peak_contact_force, b.peak_contact_force);
    EXPECT_EQ(a.max_friction_ratio, b.max_friction_ratio);
    EXPECT_EQ(a.friction_ratio_above_1_time, b.friction_ratio_above_1_time);
  }
}

TEST(SimulateOptions, SummaryOnlyContactForceIsTheDynamicsOne) {
  // Held in the squat (gravity compensation, before the energising at 0.14 s) the contact force is
  // the weight throughout. A summary-only run takes its peak at the steps' ends, from CVODE's
  // polynomial rather than from the dynamics: it must be the weight all the same.
  Scenario sc = test::flight_scenario();
  sc.stop.time = 0.12;
  SimulateOptions summary_only;
  summary_only.trajectory = false;
  const auto r = simulate(sc, summary_only);
  EXPECT_EQ(r.summary.status, Status::no_liftoff) << r.summary.message;
  EXPECT_FALSE(r.summary.liftoff_time);
  const double w = sc.model.weight();
  EXPECT_NEAR(r.summary.peak_contact_force.z(), w, 1e-9 * w);
  EXPECT_LT(r.summary.peak_contact_force.head<2>().norm(), 1e-9 * w);
}

TEST(SimulateOptions, SummaryOnlyRunReportsEarlyEnds) {
  SimulateOptions summary_only;
  summary_only.trajectory = false;
  Scenario sc = test::flight_scenario();
  sc.stop.at = StopAt::apex;
  const auto a = simulate(sc, summary_only), b = simulate(sc);
  EXPECT_EQ(a.summary.status, Status::apex);
  EXPECT_NEAR(a.summary.final_time, b.summary.final_time, 1e-9);
  sc.friction.mu = 0.5;
  sc.stop.at = StopAt::slip;
  const auto c = simulate(sc, summary_only), d = simulate(sc);
  EXPECT_EQ(c.summary.status, Status::slip);
  EXPECT_EQ(d.summary.status, Status::slip);
  EXPECT_NEAR(c.summary.final_time, d.summary.final_time, 1e-9);
}

TEST(SimulateOptions, ExactJacobianAndDifferenceQuotientsGiveTheSameJump) {
  for (Scenario sc : {test::flight_scenario(), test::pulse_flight_scenario()}) {
    SCOPED_TRACE(sc.name);
    sc.integrator.rtol = 1e-10;
    sc.integrator.atol = 1e-12;
    EXPECT_EQ(sc.integrator.jacobian, JacobianKind::exact);  // the default
    const JumpResult exact = simulate(sc);
    sc.integrator.jacobian = JacobianKind::difference;
    const JumpResult diff = simulate(sc);
    const auto &a = exact.summary, &b = diff.summary;
    ASSERT_EQ(a.status, b.status);
    ASSERT_TRUE(a.liftoff_time && b.liftoff_time && a.apex_time && b.apex_time);
    // The Jacobian only steers the Newton iteration: the solutions agree to the tolerance.
    expect_rel(*a.liftoff_time, *b.liftoff_time, 1e-8, "lift-off time");
    expect_rel(*a.apex_time, *b.apex_time, 1e-8, "apex time");
    expect_rel(a.foot_rise, b.foot_rise, 1e-7, "foot rise");
    ASSERT_EQ(exact.trajectory.size(), diff.trajectory.size());
    const auto &x = exact.trajectory.back(), &y = diff.trajectory.back();
    EXPECT_LT((x.U - y.U).norm(), 1e-7 * y.U.norm());
    // The difference quotients cost one right-hand side per state and Jacobian (34); the exact
    // Jacobian none.
    EXPECT_GT(a.stats.jac_evals, 0);
    EXPECT_LT(a.stats.rhs_evals + 20 * a.stats.jac_evals, b.stats.rhs_evals);
  }
}

// adams_bdf is Adams until lift-off and BDF in the air, from the state Adams reached there.
TEST(SimulateOptions, AdamsBdfIsAdamsOnTheGroundAndBdfInTheAir) {
  SimulateOptions summary_only;
  summary_only.trajectory = false;
  Scenario sc = test::flight_scenario();
  EXPECT_EQ(sc.integrator.method, IntegratorMethod::adams_bdf);  // the default
  sc.integrator.rtol = 1e-8;
  sc.integrator.atol = 1e-10;
  const JumpResult hybrid = simulate(sc, summary_only);
  sc.integrator.method = IntegratorMethod::adams;
  const JumpResult adams = simulate(sc, summary_only);
  sc.integrator.method = IntegratorMethod::bdf;
  const JumpResult bdf = simulate(sc, summary_only);
  sc.integrator.rtol = 1e-13;
  sc.integrator.atol = 1e-15;
  const JumpResult ref = simulate(sc, summary_only);
  for (const JumpResult* r : {&hybrid, &adams, &bdf, &ref}) {
    ASSERT_EQ(r->summary.status, Status::end);
    ASSERT_TRUE(r->summary.liftoff_time && r->summary.apex_time);
  }
  const auto &h = hybrid.summary, &a = adams.summary, &b = bdf.summary;
  // On the ground the runs are one computation.
  EXPECT_EQ(*h.liftoff_time, *a.liftoff_time);
  for (Phase p : {Phase::squat, Phase::liftoff}) {
    const auto i = static_cast<std::size_t>(p);
    EXPECT_EQ(h.phase_stats[i].steps, a.phase_stats[i].steps) << to_string(p);
    EXPECT_EQ(h.phase_stats[i].rhs_evals, a.phase_stats[i].rhs_evals) << to_string(p);
  }
  // In the air BDF takes its own steps, far fewer than Adams (the light foot's feedback is stiff),
  // and about as many as the BDF run, which started the flight from a slightly different state.
  const auto air = static_cast<std::size_t>(Phase::airborne);
  EXPECT_LT(h.phase_stats[air].steps, a.phase_stats[air].steps * 3 / 4);
  EXPECT_NEAR(static_cast<double>(h.phase_stats[air].steps),
              static_cast<double>(b.phase_stats[air].steps),
              0.05 * static_cast<double>(b.phase_stats[air].steps));
  // Fewer steps than either method throughout, and no less accurate than BDF.
  EXPECT_LT(h.stats.steps, b.stats.steps);
  EXPECT_LT(h.stats.steps, a.stats.steps);
  const auto err = [&](const Summary& s) {
    return std::abs(*s.liftoff_time - *ref.summary.liftoff_time);
  };
  EXPECT_LT(err(h), err(b));
  EXPECT_NEAR(*h.apex_time, *ref.summary.apex_time, 1e-7);
  EXPECT_NEAR(h.com_apex, ref.summary.com_apex, 1e-8);
}

void expect_same_phase_stats(const PhaseStats& a, const PhaseStats& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.rhs_evals, b.rhs_evals);
  EXPECT_EQ(a.root_evals, b.root_evals);
  EXPECT_EQ(a.jac_evals, b.jac_evals);
  EXPECT_EQ(a.error_test_failures, b.error_test_failures);
  EXPECT_EQ(a.nonlinear_failures, b.nonlinear_failures);
}

/// Two results are one computation: every summary value, statistic and sample equal.
void expect_identical(const JumpResult& a, const JumpResult& b) {
  const Summary &x = a.summary, &y = b.summary;
  EXPECT_EQ(x.status, y.status);
  EXPECT_EQ(x.message, y.message);
  EXPECT_EQ(x.energise_time, y.energise_time);
  EXPECT_EQ(x.liftoff_time, y.liftoff_time);
  EXPECT_EQ(x.apex_time, y.apex_time);
  EXPECT_EQ(x.final_time, y.final_time);
  EXPECT_EQ(x.foot_rise, y.foot_rise);
  EXPECT_EQ(x.com_apex, y.com_apex);
  EXPECT_EQ(x.com_takeoff_velocity, y.com_takeoff_velocity);
  EXPECT_EQ(x.peak_contact_force, y.peak_contact_force);
  EXPECT_EQ(x.max_friction_ratio, y.max_friction_ratio);
  EXPECT_EQ(x.contact_impulse_z, y.contact_impulse_z);
  EXPECT_EQ(x.momentum_gain_z, y.momentum_gain_z);
  EXPECT_EQ(x.friction_ratio_above_1_time, y.friction_ratio_above_1_time);
  ASSERT_EQ(x.impulse.has_value(), y.impulse.has_value());
  if (x.impulse) {
    EXPECT_EQ(x.impulse->gamma_d, y.impulse->gamma_d);
    EXPECT_EQ(x.impulse->pitch_rates, y.impulse->pitch_rates);
    EXPECT_EQ(x.impulse->energy, y.impulse->energy);
  }
  EXPECT_EQ(a.warnings, b.warnings);
  for (std::size_t p = 0; p < x.phase_stats.size(); ++p)
    expect_same_phase_stats(x.phase_stats[p], y.phase_stats[p]);
  expect_same_phase_stats(x.stats, y.stats);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    const Sample &s = a.trajectory[k], &r = b.trajectory[k];
    ASSERT_TRUE(s.t == r.t && s.phase == r.phase && s.U == r.U && s.W == r.W &&
                s.gamma1 == r.gamma1 && s.work == r.work)
        << "sample " << k << " at t = " << s.t;
  }
}

// A Simulator keeps its CVODE memories, Newton matrix and AD workspace between runs and sets them
// up again for each: whatever ran before, a run is the fresh simulate() of its scenario, and so is
// a run into a kept JumpResult, whatever it held. The sequence changes everything a run sets:
// method, Jacobian, tolerances, step bounds, model (with the paper's warning and without),
// energising, trajectory or not, a run without a squat, and a run that fails in CVODE.
TEST(Simulator, EachRunIsTheFreshRunBitForBit) {
  SimulateOptions summary_only;
  summary_only.trajectory = false;
  auto loose = [](Scenario sc) {
    sc.integrator.rtol = 1e-8;
    sc.integrator.atol = 1e-10;
    return sc;
  };
  std::vector<std::pair<Scenario, SimulateOptions>> runs;
  runs.emplace_back(loose(test::flight_scenario()), summary_only);
  {
    Scenario sc = loose(test::pulse_flight_scenario());
    sc.integrator.method = IntegratorMethod::bdf;
    runs.emplace_back(sc, summary_only);
  }
  {
    Scenario sc = loose(test::flight_scenario());
    sc.integrator.method = IntegratorMethod::adams;
    sc.integrator.jacobian = JacobianKind::difference;
    sc.integrator.max_step = 2e-3;
    runs.emplace_back(sc, summary_only);
  }
  {
    Scenario sc = loose(test::flight_scenario());
    sc.integrator.max_steps = 40;  // CVODE gives up in the push-off
    runs.emplace_back(sc, summary_only);
  }
  {
    Scenario sc = loose(test::flight_scenario());
    sc.model.bodies[3].mass *= 1.1;
    sc.energise.values(2) = 3.3;
    runs.emplace_back(sc, SimulateOptions{});
  }
  runs.emplace_back(test::flight_scenario(), summary_only);
  {
    Scenario sc = loose(test::pulse_flight_scenario());
    sc.model = hemami_wyman_2012_physical();  // no model warning, where the paper's has one
    runs.emplace_back(sc, SimulateOptions{});
  }
  {
    // No squat: the impulse at t = 0, so the squat phase takes no step on the memory the
    // previous run's push-off used
    Scenario sc = loose(test::flight_scenario());
    sc.squat.duration = 0.0;
    runs.emplace_back(sc, summary_only);
  }

  Simulator simulator;
  JumpResult into;
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t k = 0; k < runs.size(); ++k) {
      SCOPED_TRACE("pass " + std::to_string(pass) + ", run " + std::to_string(k));
      const auto& [sc, opts] = runs[k];
      const JumpResult reused = simulator.simulate(sc, opts);
      const JumpResult fresh = simulate(sc, opts);
      expect_identical(reused, fresh);
      simulator.simulate(sc, opts, into);
      expect_identical(into, fresh);
    }
  // The sequence is what it says: the failing run fails, the others jump.
  EXPECT_EQ(simulate(runs[3].first, summary_only).summary.status, Status::error);
  for (std::size_t k : {0, 1, 2, 4, 5, 6, 7})
    EXPECT_TRUE(simulate(runs[k].first, summary_only).summary.liftoff_time) << k;
  EXPECT_FALSE(simulate(runs[5].first).warnings.empty());
  EXPECT_TRUE(simulate(runs[6].first).warnings.empty());
}

// A run into a kept result writes its trajectory into the storage the result has; an invalid
// scenario throws before touching the result.
TEST(Simulator, RunIntoAKeptResultReusesItsTrajectoryStorage) {
  Simulator simulator;
  JumpResult result;
  result.trajectory.reserve(4096);  // more than a run reserves (stop.time / output_step + 16)
  const Sample* storage = result.trajectory.data();
  const std::size_t capacity = result.trajectory.capacity();
  const Scenario sc = test::flight_scenario();
  simulator.simulate(sc, {}, result);
  ASSERT_GT(result.trajectory.size(), 100u);
  EXPECT_EQ(result.trajectory.data(), storage);
  SimulateOptions summary_only;
  summary_only.trajectory = false;
  simulator.simulate(sc, summary_only, result);
  EXPECT_TRUE(result.trajectory.empty());
  EXPECT_EQ(result.trajectory.capacity(), capacity);
  simulator.simulate(sc, {}, result);
  EXPECT_EQ(result.trajectory.data(), storage);
  EXPECT_EQ(result.trajectory.capacity(), capacity);
  expect_identical(result, simulate(sc));

  Scenario bad = sc;
  bad.integrator.rtol = -1;
  const JumpResult before = result;
  EXPECT_THROW(simulator.simulate(bad, {}, result), ScenarioValueError);
  expect_identical(result, before);
}

}  // namespace
}  // namespace saltus
