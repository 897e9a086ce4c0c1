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
  // A point exactly on the ground (the toe) is not below it; allow for rounding.
  constexpr double kTolerance = 1e-12;
  const Model& model = sc.model;
  std::string below;
  auto add = [&](const std::string& what, double z) {
    if (z >= -kTolerance) return;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s at z = %.4f m", what.c_str(), z);
    below += (below.empty() ? "" : ", ") + std::string(buf);
  };
  with_body_count(model.size(), [&]<int N>() {
    DataTpl<double, N> data;
    const VectorU<double, N> U = pinned_posture<N>(model, sc.squat.angles());
    position_kinematics(model, data, U, VectorU<double, N>::Zero());
    for (const BodyPoint& p : body_points(model)) add(p.name, point_position(data, p).z());
    add("the whole-body CoG", center_of_mass(model, data).z());
  });
  if (below.empty()) return below;
  return "the squat puts the body below the ground (z < 0): " + below;
}

double standing_com_height(const Model& model) {
  return with_body_count(model.size(), [&]<int N>() {
    DataTpl<double, N> data;
    position_kinematics(model, data, standing_posture<N>(model), VectorU<double, N>::Zero());
    return center_of_mass(model, data).z();
  });
}

namespace {

template <int N>
SquatAnalysis analyse_squat_of(const Scenario& sc) {
  using Vec15 = VectorU<double, N>;
  const Model& model = sc.model;
  DataTpl<double, N> data;
  ControllerOutputTpl<double, N> ctl;
  const ControllerPlanTpl<N> plan(MusclesTpl<N>(sc.control.muscles),
                                  phase_command(sc, Phase::squat));
  const Vec15 U0 = pinned_posture<N>(model, sc.squat.angles());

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

  // x = [Theta (3N), Omega (3N)]; X_1 and V_1 follow from the pin.
  constexpr int kX = 6 * N;
  using State = Eigen::Matrix<double, kX, 1>;
  auto f = [&](const State& x) {
    Vec15 U = U0, W = W0;
    U.template tail<3 * N>() = x.template head<3 * N>();
    W.template tail<3 * N>() = x.template tail<3 * N>();
    pin_toe(model, U, W);
    closed_loop_dynamics(model, data, plan, U, W, Contact::pinned, ctl);
    State dx;
    dx.template head<3 * N>() = configuration_rates<double, N>(U, W).template tail<3 * N>();
    dx.template tail<3 * N>() = data.Wdot.template tail<3 * N>();
    return dx;
  };
  State x0;
  x0.template head<3 * N>() = U0.template tail<3 * N>();
  x0.template tail<3 * N>() = W0.template tail<3 * N>();
  Eigen::MatrixXd J(kX, kX);
  const double h = 1e-6;
  for (int k = 0; k < kX; ++k) {
    State xp = x0, xm = x0;
    xp(k) += h;
    xm(k) -= h;
    J.col(k) = (f(xp) - f(xm)) / (2 * h);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(J, false);
  a.eigenvalues = es.eigenvalues();
  a.max_real_part = a.eigenvalues.real().maxCoeff();
  return a;
}

}  // namespace

SquatAnalysis analyse_squat(const Scenario& sc) {
  return with_body_count(sc.model.size(), [&]<int N>() { return analyse_squat_of<N>(sc); });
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
