// Squat checks: the CoG over the base and the eigenvalues of the linearised squat.
#include "saltus/jump/analysis.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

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
  } else {
    cmd.gain_scale = c.gain_scale_after_squat;
    cmd.desired = c.desired_after_squat;
  }
  return cmd;
}

std::string squat_below_ground(const Scenario& sc) {
  constexpr int kN = 4;
  // A point exactly on the ground (the toe) is not below it; allow for rounding.
  constexpr double kTolerance = 1e-12;
  const Model& model = sc.model;
  Data data;
  const VectorU<double, kN> U = pinned_posture<kN>(model, sc.squat.angles());
  position_kinematics(model, data, U, VectorU<double, kN>::Zero());
  std::string below;
  auto add = [&](const std::string& what, double z) {
    if (z >= -kTolerance) return;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s at z = %.4f m", what.c_str(), z);
    below += (below.empty() ? "" : ", ") + std::string(buf);
  };
  for (int k = 0; k <= kN; ++k) add(kPointNames[k], chain_point(model, data, k).z());
  add("the whole-body CoG", center_of_mass(model, data).z());
  if (below.empty()) return below;
  return "the squat puts the body below the ground (z < 0): " + below;
}

double standing_com_height(const Model& model) {
  constexpr int kN = 4;
  Data data;
  position_kinematics(model, data, standing_posture<kN>(model), VectorU<double, kN>::Zero());
  return center_of_mass(model, data).z();
}

SquatAnalysis analyse_squat(const Scenario& sc) {
  constexpr int kN = 4;
  using Vec15 = VectorU<double, kN>;
  const Model& model = sc.model;
  Data data;
  ControllerOutput ctl;
  const ControllerPlan plan(sc.control.muscles, phase_command(sc, Phase::squat));
  const Vec15 U0 = pinned_posture<kN>(model, sc.squat.angles());

  SquatAnalysis a;
  const Vec15 W0 = Vec15::Zero();
  closed_loop_dynamics(model, data, plan, U0, W0, Contact::pinned, ctl);
  a.contact_force = data.Gamma1;
  a.residual_acceleration = data.Wdot.cwiseAbs().maxCoeff();
  a.com = center_of_mass(model, data);
  const double toe_x = chain_point(model, data, 0).x(), ankle_x = chain_point(model, data, 1).x();
  a.base_min_x = std::min(toe_x, ankle_x);
  a.base_max_x = std::max(toe_x, ankle_x);
  a.com_over_base = a.com.x() >= a.base_min_x && a.com.x() <= a.base_max_x;

  // x = [Theta (12), Omega (12)]; X_1 and V_1 follow from the pin.
  constexpr int kX = 6 * kN;
  auto f = [&](const Eigen::Matrix<double, kX, 1>& x) {
    Vec15 U = U0, W = W0;
    U.tail<3 * kN>() = x.head<3 * kN>();
    W.tail<3 * kN>() = x.tail<3 * kN>();
    pin_toe(model, U, W);
    closed_loop_dynamics(model, data, plan, U, W, Contact::pinned, ctl);
    Eigen::Matrix<double, kX, 1> dx;
    dx.head<3 * kN>() = configuration_rates<double, kN>(U, W).tail<3 * kN>();
    dx.tail<3 * kN>() = data.Wdot.tail<3 * kN>();
    return dx;
  };
  Eigen::Matrix<double, kX, 1> x0;
  x0.head<3 * kN>() = U0.tail<3 * kN>();
  x0.tail<3 * kN>() = W0.tail<3 * kN>();
  Eigen::Matrix<double, kX, kX> J;
  const double h = 1e-6;
  for (int k = 0; k < kX; ++k) {
    Eigen::Matrix<double, kX, 1> xp = x0, xm = x0;
    xp(k) += h;
    xm(k) -= h;
    J.col(k) = (f(xp) - f(xm)) / (2 * h);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(J), false);
  a.eigenvalues = es.eigenvalues();
  a.max_real_part = a.eigenvalues.real().maxCoeff();
  return a;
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
