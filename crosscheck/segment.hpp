#pragma once
/// The jump segment that simbody_bench and simbody_worker time: the paper impulse jump
/// (physical inertias) from the post-impulse state through lift-off and the flight to 0.75 s
/// (0.61 s after the impulse), and what both measure of a run: the CoG of every body and of the
/// whole body on the output grid, and its largest difference from a reference.

#include <algorithm>
#include <array>
#include <ctime>
#include <vector>

#include "saltus/jump/scenario.hpp"

namespace saltus::crosscheck {

constexpr double kSegmentEnd = 0.61;  ///< s after the impulse (0.75 s on the paper's time axis)

/// The segment in saltus at rtol (atol rtol / 100), with output step `output_step`:
/// impulse_flight_scenario() (the paper's impulse with pitch rates that lift off) with
/// squat.duration = 0 (the impulse at t = 0; the squat is an exact equilibrium, so nothing else
/// changes) and stop.time = kSegmentEnd.
inline Scenario segment_scenario(double rtol, double output_step) {
  Scenario sc = impulse_flight_scenario();
  sc.model = hemami_wyman_2012_physical();
  sc.squat.duration = 0.0;
  sc.stop.time = kSegmentEnd;
  sc.integrator.rtol = rtol;
  sc.integrator.atol = rtol * 1e-2;
  sc.integrator.output_step = output_step;
  return sc;
}

/// CoG of every body and of the whole body, at one time.
using Cogs = std::array<Eigen::Vector3d, 5>;

/// The largest CoG difference over the grid's times and the five CoGs.
inline double max_error(const std::vector<Cogs>& a, const std::vector<Cogs>& ref) {
  double e = 0;
  for (std::size_t k = 0; k < ref.size(); ++k)
    for (int i = 0; i < 5; ++i) e = std::max(e, (a[k][i] - ref[k][i]).norm());
  return e;
}

/// Process CPU time, ms (the machine may be shared: CPU time is steadier than wall time).
inline double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

}  // namespace saltus::crosscheck
