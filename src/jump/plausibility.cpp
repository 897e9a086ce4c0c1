// Plausibility warnings (see saltus/jump/plausibility.hpp).
#include "saltus/jump/plausibility.hpp"

#include <cstdio>

#include "../jump/body_count_ops.hpp"
#include "saltus/core.hpp"

namespace saltus {

std::optional<ImpulseEstimate> estimate_impulse(const Scenario& sc) {
  const auto type = sc.energise.type;
  if (!is_impulse(type)) return std::nullopt;
  return detail::with_compiled_body_count(
      sc.model.size(), [&]<int N>() { return detail::estimate_impulse_at<N>(sc); });
}

std::vector<std::string> run_plausibility_warnings(const Scenario& sc, const Summary& s) {
  std::vector<std::string> w;
  char buf[256];
  const bool pulse = is_pulse(sc.energise.type);
  std::optional<double> pulse_end = s.pulse_end_time;
  if (pulse && !pulse_end && s.energise_time) pulse_end = *s.energise_time + sc.energise.width;
  // The push-off ends at lift-off, or where Gamma_z reaches zero without one.
  std::optional<double> contact_end = s.liftoff_time;
  if (s.status == Status::contact_inconsistent) contact_end = s.final_time;
  if (pulse_end && contact_end && *pulse_end > *contact_end) {
    std::snprintf(buf, sizeof buf,
                  "energise.width: the pulse (%g s) is still on at %s (t = %.4f s; it ends "
                  "at %.4f s): it is longer than the push-off",
                  sc.energise.width, s.liftoff_time ? "lift-off" : "the end of the contact",
                  *contact_end, *pulse_end);
    w.emplace_back(buf);
  }
  if (s.com_apex > kPlausibleComApexMax) {
    std::snprintf(buf, sizeof buf,
                  "the CoG apex %.3f m is above %g m: far beyond a human jump; check the "
                  "energising values and their units",
                  s.com_apex, kPlausibleComApexMax);
    w.emplace_back(buf);
  }
  return w;
}

}  // namespace saltus
