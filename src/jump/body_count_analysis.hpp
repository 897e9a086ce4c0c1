#pragma once
// The per-body-count analyses of a scenario (body_count_ops.hpp): the squat's posture and its
// linearisation, the standing CoG height and the impulse estimate. Included by the translation
// units that instantiate them (jump_run_instance.cpp.in). Not installed.

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "body_count_ops.hpp"
#include "saltus/core.hpp"

namespace saltus::detail {

template <int N>
SquatPosture squat_posture_at(const Scenario& sc) {
  const Model& model = sc.model;
  DataTpl<double, N> data;
  const VectorU<double, N> U = pinned_posture<N>(model, sc.squat.angles());
  position_kinematics(model, data, U, VectorU<double, N>::Zero());
  SquatPosture p;
  p.body_com.resize(3, N);
  for (int i = 0; i < N; ++i) p.body_com.col(i) = data.X[i];
  const std::vector<BodyPoint> points = body_points(model);
  p.points.resize(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k)
    p.points.col(static_cast<Eigen::Index>(k)) = point_position(data, points[k]);
  p.com = center_of_mass(model, data);
  return p;
}

template <int N>
double standing_com_height_at(const Model& model) {
  DataTpl<double, N> data;
  position_kinematics(model, data, standing_posture<N>(model), VectorU<double, N>::Zero());
  return center_of_mass(model, data).z();
}

template <int N>
SquatAnalysis analyse_squat_at(const Scenario& sc) {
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

template <int N>
std::optional<ImpulseEstimate> estimate_impulse_at(const Scenario& sc) {
  const auto type = sc.energise.type;
  if (!is_impulse(type)) return std::nullopt;
  const Model& m = sc.model;
  DataTpl<double, N> data;
  const auto U = pinned_posture<N>(m, sc.squat.angles());
  const VectorU<double, N> W = VectorU<double, N>::Zero();

  // apply the impulse to the squat at rest
  ImpulseTpl<double, N> imp;
  if (type == EnergiseType::impulse_rates) {
    Eigen::Matrix<double, 3 * N, 1> omega = Eigen::Matrix<double, 3 * N, 1>::Zero();
    for (int i = 0; i < N; ++i) omega(3 * i + kPitch) = sc.energise.values(i);
    imp = impulse_from_rates(m, data, U, W, omega);
  } else {
    LinkTorques<double, N> Nd = LinkTorques<double, N>::Zero();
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

}  // namespace saltus::detail
