// The arm swing's share of a jump: the same leg energising with the arms held and with a
// shoulder pulse (scenarios/arm-swing.yaml), split as Lees, Vanrenterghem and De Clercq (2004)
// split theirs: the CoG apex is its height at take-off plus v_z^2 / 2g, so the gain in apex is a
// gain in take-off height plus a gain in take-off velocity.
//
//   build/examples/arm_swing [scenarios/arm-swing.yaml]
#include <cstdio>
#include <exception>
#include <string>

#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/simulator.hpp"

namespace {

struct TakeOff {
  bool flew = false;
  double height = 0;    ///< CoG height at lift-off, m
  double velocity = 0;  ///< CoG vertical velocity at lift-off, m/s
  double rise = 0;      ///< v^2 / 2g, m
  double apex = 0;      ///< CoG apex, m
  double jump = 0;      ///< apex minus the standing CoG height, m
};

TakeOff take_off(const saltus::Scenario& sc) {
  const saltus::JumpResult r = saltus::simulate(sc, {.trajectory = false});
  const saltus::Summary& s = r.summary;
  TakeOff t;
  t.flew = s.liftoff_time && s.com_takeoff_velocity && s.takeoff_rise;
  if (!t.flew) {
    std::printf("  %s: no flight (%s)\n", sc.name.c_str(), s.message.c_str());
    return t;
  }
  const double g = -sc.model.gravity.z();
  t.velocity = s.com_takeoff_velocity->z();
  t.rise = t.velocity * t.velocity / (2 * g);
  t.apex = s.com_apex;
  t.height = s.com_apex - *s.takeoff_rise;
  t.jump = s.jump_height;
  return t;
}

}  // namespace

int main(int argc, char** argv) try {
  const std::string file = argc > 1 ? argv[1] : "scenarios/arm-swing.yaml";
  saltus::Scenario swing = saltus::load_scenario(file);
  // The same jump with the arms held: no pulse at the joints past the trunk's (shoulder, elbow).
  saltus::Scenario held = swing;
  held.name = swing.name + " (arms held)";
  held.energise.values.tail(held.energise.values.size() - 4).setZero();

  const TakeOff h = take_off(held), w = take_off(swing);
  if (!h.flew || !w.flew) return 1;
  std::printf("%-28s %12s %12s %12s %12s\n", "", "CoG at", "take-off", "v^2/2g", "jump");
  std::printf("%-28s %12s %12s %12s %12s\n", "", "take-off m", "v_z m/s", "m", "height m");
  std::printf("%-28s %12.4f %12.4f %12.4f %12.4f\n", "arms held", h.height, h.velocity, h.rise,
              h.jump);
  std::printf("%-28s %12.4f %12.4f %12.4f %12.4f\n", "arm swing", w.height, w.velocity, w.rise,
              w.jump);
  const double gain = w.jump - h.jump, from_height = w.height - h.height,
               from_velocity = w.rise - h.rise;
  std::printf(
      "\njump height gain %+.4f m: %+.4f m (%.0f%%) from the take-off height, %+.4f m "
      "(%.0f%%) from the take-off velocity\n",
      gain, from_height, 100 * from_height / gain, from_velocity, 100 * from_velocity / gain);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "arm_swing: %s\n", e.what());
  return 2;
}
