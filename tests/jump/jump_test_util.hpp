#pragma once
// Helpers shared by the jump tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "saltus/jump/simulator.hpp"

namespace saltus::test {

/// A jump that flies (impulse_flight_scenario()).
inline Scenario flight_scenario() { return impulse_flight_scenario(); }

/// The paper's pulse jump with the link torques (1500, -700, 2000, -800) N m: the body lifts off
/// after the pulse and flies.
inline Scenario pulse_flight_scenario() {
  Scenario sc = paper_pulse_scenario();
  sc.name = "pulse-flight";
  sc.energise.values = Eigen::Vector4d(1500, -700, 2000, -800);
  return sc;
}

/// As flight_scenario() with the rates (2, 2, 6, -2.7) rad/s: the toe comes down again and
/// reaches the ground at about t = 0.663 s, where the run stops (stop.at: touchdown).
inline Scenario touchdown_scenario() {
  Scenario sc = flight_scenario();
  sc.name = "touchdown";
  sc.stop.at = StopAt::touchdown;
  sc.energise.values = Eigen::Vector4d(2.0, 2.0, 6.0, -2.70);
  return sc;
}

/// The lowest height of any chain point (toe, joints, head) over the samples, m.
inline double lowest_point(const JumpResult& r) {
  double z = INFINITY;
  for (const auto& s : r.trajectory) z = std::min(z, s.points.row(2).minCoeff());
  return z;
}

/// The first sample at or after time t in the given phase.
inline const Sample& sample_at(const JumpResult& r, double t) {
  for (const auto& s : r.trajectory)
    if (s.t >= t - 1e-12) return s;
  return r.trajectory.back();
}

/// Largest |value| of f(sample) over the samples with t in [t0, t1].
template <typename F>
double max_abs(const JumpResult& r, double t0, double t1, F f) {
  double m = 0;
  for (const auto& s : r.trajectory)
    if (s.t >= t0 && s.t <= t1) m = std::max(m, std::abs(f(s)));
  return m;
}

/// Energy balance: kinetic + potential - actuator work (impulses included) - the ground's work
/// (impacts included) stays within rel of its value at the first sample.
inline void expect_energy_balance(const JumpResult& r, double rel) {
  const double e0 = r.trajectory.front().kinetic + r.trajectory.front().potential;
  for (const auto& s : r.trajectory)
    ASSERT_NEAR(s.kinetic + s.potential - s.work - s.ground_work, e0, rel * e0) << "t = " << s.t;
}

/// What the ground dissipates never decreases (beyond `tol`, J) and starts at zero.
inline void expect_dissipation_grows(const JumpResult& r, double tol) {
  double last = 0;
  for (const auto& s : r.trajectory) {
    ASSERT_GE(s.dissipated, last - tol) << "t = " << s.t;
    last = std::max(last, s.dissipated);
  }
  EXPECT_NEAR(r.trajectory.front().dissipated, 0.0, tol);
}

}  // namespace saltus::test
