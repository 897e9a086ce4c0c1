// Plausibility warnings (see saltus/jump/plausibility.hpp).
#include "saltus/jump/plausibility.hpp"

#include <cstdio>

#include "saltus/core.hpp"

namespace saltus {

std::optional<ImpulseEstimate> estimate_impulse(const Scenario& sc) {
  const auto type = sc.energise.type;
  if (!is_impulse(type)) return std::nullopt;
  const Model& m = sc.model;
  Data data;
  const auto U = pinned_posture<4>(m, sc.squat.angles());
  const VectorU<double, 4> W = VectorU<double, 4>::Zero();

  // apply the impulse to the squat at rest
  ImpulseTpl<double, 4> imp;
  if (type == EnergiseType::impulse_rates) {
    Eigen::Matrix<double, 12, 1> omega = Eigen::Matrix<double, 12, 1>::Zero();
    for (int i = 0; i < 4; ++i) omega(3 * i + kPitch) = sc.energise.values(i);
    imp = impulse_from_rates(m, data, U, W, omega);
  } else {
    LinkTorques<double, 4> Nd = LinkTorques<double, 4>::Zero();
    Nd.row(kPitch) = sc.energise.values.transpose();
    imp = impulse_from_torques(m, data, U, W, Nd);
  }

  // energy and ballistic apex of the CoG
  forward_kinematics(m, data, U, imp.W_plus);
  ImpulseEstimate e;
  e.energy = kinetic_energy(m, data);
  e.com_z = center_of_mass(m, data).z();
  e.com_vz = com_velocity(m, data).z();
  const double g = -m.gravity.z();
  e.apex = e.com_z + (e.com_vz > 0 && g > 0 ? e.com_vz * e.com_vz / (2 * g) : 0.0);
  return e;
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
