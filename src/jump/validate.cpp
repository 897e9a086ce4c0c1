// saltus::validate(Scenario): what simulate() needs of a scenario built in code.
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "jump_events.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus {
namespace {

template <typename Derived>
void require_finite(const Eigen::MatrixBase<Derived>& v, const char* key) {
  if (!v.allFinite()) throw ScenarioValueError(std::string(key) + ": must be finite");
}

void require(bool ok, const char* key, const char* rule) {
  if (!ok) throw ScenarioValueError(std::string(key) + ": " + rule);
}

}  // namespace

std::vector<std::string> validate(const Scenario& sc) {
  std::vector<std::string> warnings = validate(sc.model);
  require_finite(sc.squat.pitch, "squat.pitch");
  require_finite(sc.squat.roll, "squat.roll");
  require_finite(sc.squat.yaw, "squat.yaw");
  require_finite(sc.squat.omega, "squat.omega");
  require((sc.squat.roll.array().cos().abs() > detail::kMinRegularity).all(), "squat.roll",
          "must keep |roll| away from pi/2 (the angle convention's singularity)");
  require(sc.squat.duration >= 0 && std::isfinite(sc.squat.duration), "squat.duration",
          "must be finite and >= 0 s");
  const std::string below = squat_below_ground(sc);
  require(below.empty(), "squat", below.c_str());
  require_finite(sc.energise.values, "energise.values");
  require(
      !is_pulse(sc.energise.type) || (sc.energise.width > 0 && std::isfinite(sc.energise.width)),
      "energise.width", "must be finite and > 0 s for a pulse");
  const auto& c = sc.control;
  for (double v : {c.velocity_gain_ratio, c.gain_scale_squat, c.gain_scale_after_squat})
    require(v >= 0 && std::isfinite(v), "control",
            "gain scales and velocity_gain_ratio must be finite and >= 0");
  require_finite(c.desired_after_squat, "control.desired_after_squat");
  const auto& ms = c.muscles;
  for (int a = 0; a < 3; ++a) {
    require(ms.E[a].cols() == ms.gain[a].size(), "control.muscles",
            "E and gains must have the same number of pairs");
    require(ms.E[a].cols() >= 4, "control.muscles.E",
            "needs at least 4 pairs (the single-joint ones first)");
    require_finite(ms.E[a], "control.muscles.E");
    require(ms.gain[a].allFinite() && (ms.gain[a].array() >= 0).all(), "control.muscles.gains",
            "must be finite and >= 0 N m/rad");
    require(Eigen::FullPivLU<Eigen::Matrix4d>(ms.single_joint_block(a)).isInvertible(),
            "control.muscles.E", "its first four columns (single-joint pairs) must be invertible");
  }
  require(!sc.friction.mu || (*sc.friction.mu > 0 && std::isfinite(*sc.friction.mu)), "friction.mu",
          "must be finite and > 0");
  require(std::isfinite(sc.fall.com_below) && std::isfinite(sc.fall.trunk_below), "fall",
          "bounds must be finite");
  require(sc.stop.time > 0 && std::isfinite(sc.stop.time), "stop.time", "must be finite and > 0 s");
  const auto& in = sc.integrator;
  require(in.rtol > 0 && in.rtol <= 1e-2, "integrator.rtol", "must be in (0, 1e-2]");
  require(in.atol > 0 && in.atol <= 1, "integrator.atol", "must be in (0, 1]");
  require(in.output_step > 0 && in.output_step <= 1, "integrator.output_step",
          "must be in (0, 1] s");
  require(sc.stop.time / in.output_step <= 1e6, "integrator.output_step",
          "must give at most 1e6 output samples (stop.time / output_step)");
  require(in.max_steps > 0, "integrator.max_steps", "must be > 0");
  require(in.max_step >= 0 && std::isfinite(in.max_step), "integrator.max_step",
          "must be finite and >= 0 s");
  return warnings;
}

}  // namespace saltus
