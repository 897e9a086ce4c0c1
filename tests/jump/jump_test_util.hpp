#pragma once
// Helpers shared by the jump tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "saltus/jump/simulator.hpp"

namespace saltus::test {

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

/// Energy balance: kinetic + potential - actuator work (impulses included) stays within rel of
/// its value at the first sample.
inline void expect_energy_balance(const JumpResult& r, double rel) {
  const double e0 = r.trajectory.front().kinetic + r.trajectory.front().potential;
  for (const auto& s : r.trajectory)
    ASSERT_NEAR(s.kinetic + s.potential - s.work, e0, rel * e0) << "t = " << s.t;
}

}  // namespace saltus::test
