// Squat checks: the CoG over the base and the eigenvalues of the linearised squat.
#include "saltus/jump/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "body_count_ops.hpp"
#include "saltus/core.hpp"

namespace saltus {

ControllerCommand phase_command(const Scenario& sc, Phase phase) {
  const auto& c = sc.control;
  ControllerCommand cmd;
  cmd.velocity_gain_ratio = c.velocity_gain_ratio;
  cmd.gravity_compensation = c.gravity_compensation != GravityCompensation::none;
  cmd.nc_pinned = c.gravity_compensation == GravityCompensation::pinned;
  cmd.internal_only = phase == Phase::airborne && c.flight == FlightControl::internal;
  if (phase == Phase::squat) {
    cmd.gain_scale = c.gain_scale_squat;
    cmd.desired = sc.squat.angles();
  } else if (phase == Phase::contact) {
    cmd.gain_scale = sc.landing.gain_scale;
    // Without landing.posture the simulator holds the posture of the touchdown.
    cmd.desired = sc.landing.posture ? *sc.landing.posture : sc.squat.angles();
  } else {
    cmd.gain_scale = c.gain_scale_after_squat;
    cmd.desired = c.desired_after_squat;
  }
  for (const NamedJointLimits& l : c.joint_limits) {
    const int j = joint_limit_index(sc, l.joint);
    if (j < 0) throw std::invalid_argument("joint_limits: no single-joint pair " + l.joint);
    cmd.joint_limits[static_cast<std::size_t>(j)] = l.limits;
  }
  return cmd;
}

int joint_limit_index(const Scenario& sc, const std::string& joint) {
  const int n = std::min(sc.model.size(), sc.control.muscles.pairs());
  for (int k = 0; k < n; ++k)
    if (sc.control.muscles.names[static_cast<std::size_t>(k)] == joint) return k;
  return -1;
}

SquatPosture squat_posture(const Scenario& sc) {
  return detail::with_compiled_body_count(sc.model.size(),
                                          [&]<int N>() { return detail::squat_posture_at<N>(sc); });
}

std::string squat_below_ground(const Scenario& sc) {
  // A point exactly on the ground (the toe) is not below it; allow for rounding.
  constexpr double kTolerance = 1e-12;
  const SquatPosture posture = squat_posture(sc);
  std::string below;
  auto add = [&](const std::string& what, double z) {
    if (z >= -kTolerance) return;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s at z = %.4f m", what.c_str(), z);
    below += (below.empty() ? "" : ", ") + std::string(buf);
  };
  const std::vector<BodyPoint> points = body_points(sc.model);
  for (std::size_t k = 0; k < points.size(); ++k)
    add(points[k].name, posture.points(2, static_cast<Eigen::Index>(k)));
  add("the whole-body CoG", posture.com.z());
  if (below.empty()) return below;
  return "the squat puts the body below the ground (z < 0): " + below;
}

double standing_com_height(const Model& model) {
  return detail::with_compiled_body_count(
      model.size(), [&]<int N>() { return detail::standing_com_height_at<N>(model); });
}

SquatAnalysis analyse_squat(const Scenario& sc) {
  return detail::with_compiled_body_count(sc.model.size(),
                                          [&]<int N>() { return detail::analyse_squat_at<N>(sc); });
}

std::vector<std::string> squat_warnings(const SquatAnalysis& a) {
  std::vector<std::string> w;
  char buf[256];
  if (!a.com_over_base) {
    std::snprintf(buf, sizeof buf,
                  "the whole-body CoG (x = %.4f m) is outside the foot's base [%.4f, %.4f] m",
                  a.com.x(), a.base_min_x, a.base_max_x);
    w.emplace_back(buf);
  }
  if (a.residual_acceleration > 1e-9) {
    std::snprintf(buf, sizeof buf,
                  "the squat is not an equilibrium under this gravity compensation (max |dW/dt| "
                  "= %.3g at rest): it cannot be held still",
                  a.residual_acceleration);
    w.emplace_back(buf);
  }
  if (a.max_real_part > 1e-6) {
    std::snprintf(buf, sizeof buf,
                  "the gains cannot hold the squat: the linearised squat has an eigenvalue with "
                  "real part %.4g 1/s (> 0, unstable)",
                  a.max_real_part);
    w.emplace_back(buf);
  }
  return w;
}

}  // namespace saltus
