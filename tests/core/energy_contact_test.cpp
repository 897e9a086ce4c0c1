// With the toe pinned, no torques and no damping the pin does no work: total energy is conserved
// and the toe stays at the origin. Fixed-step RK4 on all 30 states (U, W), dt = 1e-4, 0.5 s.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_util.hpp"

namespace {

constexpr int N = 4;
using Vec = saltus_test::VecU<N>;
using Torques = saltus::LinkTorques<double, N>;

struct RunStats {
  double max_rel_energy_drift = 0;  // max |E(t) - E(0)| / |E(0)|
  double max_toe_drift = 0;         // max |toe(t)| (m)
  double max_toe_speed = 0;         // max |toe velocity| (m/s)
  double min_regularity = 1;        // min |cos roll| over bodies and time
  double max_pitch_change = 0;      // how far the motion went (rad)
  double energy_scale = 0;          // |E(0)|
  double api_energy_mismatch = 0;   // |kinetic+potential (saltus) - reference energy|
};

RunStats integrate(const saltus::Model& model, Vec U, Vec W, bool repin, double T = 0.5,
                   double dt = 1e-4) {
  saltus::Data data;
  saltus::pin_toe(model, U, W);
  const Vec U0 = U;
  auto accel = [&](const Vec& u, const Vec& w) {
    return Vec(
        saltus::forward_dynamics(model, data, u, w, Torques::Zero(), saltus::Contact::pinned));
  };
  RunStats run;
  const double E0 = saltus_test::ref_energy<N>(model, U, W);
  run.energy_scale = std::abs(E0);
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < steps; ++k) {
    saltus_test::rk4_step<N>(U, W, dt, accel);
    if (repin) saltus::pin_toe(model, U, W);
    const double E = saltus_test::ref_energy<N>(model, U, W);
    run.max_rel_energy_drift = std::max(run.max_rel_energy_drift, std::abs(E - E0) / std::abs(E0));
    run.max_toe_drift = std::max(run.max_toe_drift, saltus_test::ref_pose<N>(model, U).toe.norm());
    run.max_toe_speed =
        std::max(run.max_toe_speed, saltus_test::ref_toe_velocity<N>(model, U, W).norm());
    for (int i = 0; i < N; ++i) {
      run.min_regularity =
          std::min(run.min_regularity, saltus::attitude_regularity(U.segment<3>(3 + 3 * i)));
      run.max_pitch_change =
          std::max(run.max_pitch_change, std::abs(U(3 + 3 * i + 1) - U0(3 + 3 * i + 1)));
    }
    if (k % 500 == 0) {
      saltus::forward_kinematics(model, data, U, W);
      run.api_energy_mismatch =
          std::max(run.api_energy_mismatch, std::abs(saltus::kinetic_energy(model, data) +
                                                     saltus::potential_energy(model, data) - E));
    }
  }
  return run;
}

void report(const char* what, const RunStats& r) {
  std::printf(
      "%s: E0 = %.6g J, max rel energy drift = %.3g, max toe drift = %.3g m, max toe speed = "
      "%.3g m/s, min |cos roll| = %.3f, max pitch change = %.3f rad\n",
      what, r.energy_scale, r.max_rel_energy_drift, r.max_toe_drift, r.max_toe_speed,
      r.min_regularity, r.max_pitch_change);
}

// Un-re-pinned, from the general 3-D state (measured, g++ 12 -O2, dt = 1e-4, 0.5 s): paper model
// rel. energy drift 5.7e-10, toe drift 6.7e-12 m, toe speed 5.7e-10 m/s; physical model 2.9e-9,
// 5.9e-11 m, 3.3e-9 m/s. The unactuated squat collapses violently (pitch travels ~3.9 rad and the
// paper model's foot rolls to |cos roll| ~ 0.1), which is what makes these the largest drifts.
TEST(EnergyContact, GeneralStateWithoutRepinning) {
  for (const saltus::Model& model :
       {saltus::hemami_wyman_2012(), saltus::hemami_wyman_2012_physical()}) {
    const RunStats r =
        integrate(model, saltus_test::general_U4(), saltus_test::general_W4(), false);
    report("no re-pin", r);
    EXPECT_GT(r.max_pitch_change, 0.3);  // the motion is not trivial
    EXPECT_GT(r.min_regularity, 0.05);   // never crossed the roll singularity
    EXPECT_LT(r.max_rel_energy_drift, 1e-8);
    EXPECT_LT(r.max_toe_drift, 1e-8);
    EXPECT_LT(r.max_toe_speed, 1e-8);
    EXPECT_LT(r.api_energy_mismatch, 1e-10 * r.energy_scale);
  }
}

TEST(EnergyContact, GeneralStateWithRepinning) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  const RunStats r = integrate(model, saltus_test::general_U4(), saltus_test::general_W4(), true);
  report("re-pin", r);
  EXPECT_LT(r.max_rel_energy_drift, 1e-8);
  EXPECT_LT(r.max_toe_drift, 1e-15);
}

TEST(EnergyContact, RandomStates) {
  const saltus::Model model = saltus::hemami_wyman_2012_physical();
  saltus_test::StateGen gen(41);
  for (int k = 0; k < 3; ++k) {
    Vec U = gen.U<N>();
    const Vec W = gen.W<N>(1.5);
    const RunStats r = integrate(model, U, W, false, 0.3);
    report("random", r);
    if (r.min_regularity < 0.2) continue;  // wandered near roll = pi/2: not a fair test of RK4
    EXPECT_LT(r.max_rel_energy_drift, 1e-8);
    EXPECT_LT(r.max_toe_drift, 1e-8);
  }
}

}  // namespace
