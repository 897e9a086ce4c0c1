// A jump built in code: the paper's impulse run with a stronger trunk, run as a library call,
// with the trajectory and summary used as data (no files).
#include <cstdio>

#include "saltus/jump/simulator.hpp"

int main() {
  saltus::Scenario sc = saltus::paper_impulse_scenario();
  sc.name = "stronger-trunk";
  sc.energise.values(3) = -3.0;                         // trunk pitch rate after the impulse, rad/s
  sc.control.flight = saltus::FlightControl::internal;  // no torque from outside in the air
  sc.stop.at = saltus::StopAt::apex;

  const saltus::JumpResult r = saltus::simulate(sc);
  const saltus::Summary& s = r.summary;
  std::printf("status: %s (%s)\n", saltus::to_string(s.status), s.message.c_str());
  if (s.liftoff_time) std::printf("lift-off at %.4f s\n", *s.liftoff_time);
  if (s.apex_time) std::printf("apex at %.4f s, CoG %.4f m high\n", *s.apex_time, s.com_apex);
  std::printf("foot rise %.4f m\n", s.foot_rise);

  // The trajectory is plain data: find the largest vertical contact force and when it acted.
  double peak = 0, when = 0;
  for (const saltus::Sample& smp : r.trajectory)
    if (smp.gamma1.z() > peak) {
      peak = smp.gamma1.z();
      when = smp.t;
    }
  std::printf("peak vertical contact force %.1f N at t = %.4f s\n", peak, when);
  std::printf("%zu samples, %ld CVODE steps\n", r.trajectory.size(), s.stats.steps);
  return s.status == saltus::Status::apex ? 0 : 1;
}
