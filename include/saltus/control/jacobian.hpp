#pragma once
/// The Jacobian of the closed loop that the simulator integrates. With y = [U; W],
///   dy/dt = f(y) = [B W; Wdot(U, W)],   B W = [V_1; B(Theta_i) Omega_i],
/// where Wdot is the controlled dynamics (closed_loop_dynamics: eq. 3 torques into eq. 15). In
/// contact the toe is pinned first (eq. 1 and its derivative):
///   X_1 = -A_1 r_1,   V_1 = -A_1 (Omega_1 x r_1),
/// so f depends on X_1 and V_1 only through the pin, which replaces them: their columns of
/// df/dy are zero, and the columns of Theta_1 and Omega_1 carry the pin's chain rule. In flight
/// f does not depend on X_1 at all and on V_1 only through dX_1/dt = V_1 (the dynamics are
/// invariant under translations and Galilean boosts), so those columns are [0 I; 0 0].
/// The 6N columns of the angles Theta_i and rates Omega_i come from one forward-mode pass with
/// Eigen::AutoDiffScalar carrying a fixed-size 6N gradient, so nothing is allocated per call.
/// The model stays in double: products with masses, lengths and inertias scale a gradient
/// instead of combining two.

#include <Eigen/Core>
#include <memory>
#include <unsupported/Eigen/AutoDiff>

#include "saltus/control/controller.hpp"

namespace saltus {

/// df/dy for y = [U; W]: 2(3+3N) square.
template <int N>
using ClosedLoopJacobian = Eigen::Matrix<double, 2 * (3 + 3 * N), 2 * (3 + 3 * N)>;

/// What closed_loop_jacobian needs besides its arguments: the model and the kinematics and
/// dynamics buffers in the AD scalar. Build once per model and thread, then reuse.
template <int N>
struct ClosedLoopJacobianWorkspace {
  static constexpr int kDof = 3 + 3 * N;    ///< size of U and W
  static constexpr int kStates = 2 * kDof;  ///< size of y = [U; W]
  static constexpr int kVars = 6 * N;       ///< AD variables: Theta_1..Theta_N, Omega_1..Omega_N
  using Gradient = Eigen::Matrix<double, kVars, 1>;
  using AD = Eigen::AutoDiffScalar<Gradient>;
  using StateVector = Eigen::Matrix<double, kStates, 1>;

  explicit ClosedLoopJacobianWorkspace(const ModelTpl<double>& m) : model(m) {}

  /// Replaces the model (the parameters are constants of the pass, kept in double).
  void set_model(const ModelTpl<double>& m) { model = m; }

  ModelTpl<double> model;
  /// After a call, data and out hold the AD evaluation at the (pinned) state, values and
  /// gradients along (Theta, Omega): e.g. data.Gamma1 for dGamma_1, out.N for the link torques'.
  DataTpl<AD, N> data;
  ControllerOutputTpl<AD> out;
  VectorU<AD, N> U, W;  ///< the seeded state, X_1 and V_1 pinned in contact
  /// f(y) at the last closed_loop_jacobian call: [dU/dt; dW/dt] as the simulator computes it.
  StateVector f;
};

/// J = df/dy at y = [U; W] (see the top of this file) for the toe pinned or free, with the model
/// held by ws. The command (gains, Theta_desired, feed-forward) is constant. Also stores f(y) in
/// ws.f. No heap allocation.
template <int N>
void closed_loop_jacobian(ClosedLoopJacobianWorkspace<N>& ws, const ControllerPlanTpl<N>& plan,
                          const VectorU<double, N>& U, const VectorU<double, N>& W, Contact contact,
                          ClosedLoopJacobian<N>& J) {
  using Ws = ClosedLoopJacobianWorkspace<N>;
  using AD = typename Ws::AD;
  constexpr int D = Ws::kDof, V = 3 * N;
  // Variables 0..3N-1: the angles U(3..), 3N..6N-1: the rates W(3..). X_1, V_1 are constants.
  for (int k = 0; k < 3; ++k) {
    ws.U(k) = AD(U(k));
    ws.W(k) = AD(W(k));
  }
  for (int k = 0; k < V; ++k) {
    ws.U(3 + k) = AD(U(3 + k), Ws::kVars, k);
    ws.W(3 + k) = AD(W(3 + k), Ws::kVars, V + k);
  }
  if (contact == Contact::pinned) pin_toe(ws.model, ws.U, ws.W);
  const VectorU<AD, N> dU = configuration_rates<AD, N>(ws.U, ws.W);
  const auto& dW = closed_loop_dynamics(ws.model, ws.data, plan, ws.U, ws.W, contact, ws.out);
  J.setZero();
  for (int r = 0; r < D; ++r) {
    ws.f(r) = dU(r).value();
    ws.f(D + r) = dW(r).value();
    const auto& gu = dU(r).derivatives();
    const auto& gw = dW(r).derivatives();
    J.template block<1, V>(r, 3) = gu.template head<V>().transpose();
    J.template block<1, V>(r, D + 3) = gu.template tail<V>().transpose();
    J.template block<1, V>(D + r, 3) = gw.template head<V>().transpose();
    J.template block<1, V>(D + r, D + 3) = gw.template tail<V>().transpose();
  }
  if (contact == Contact::flight) J.template block<3, 3>(0, D).setIdentity();  // dX_1/dt = V_1
}

/// The same for the command's plan, built for this call.
template <int N>
void closed_loop_jacobian(ClosedLoopJacobianWorkspace<N>& ws, const MusclesTpl<N>& muscles,
                          const VectorU<double, N>& U, const VectorU<double, N>& W,
                          const ControllerCommand& cmd, Contact contact, ClosedLoopJacobian<N>& J) {
  closed_loop_jacobian(ws, ControllerPlanTpl<N>(muscles, cmd), U, W, contact, J);
}

/// The same with a workspace made for this call (one heap allocation); callers that evaluate
/// often keep a ClosedLoopJacobianWorkspace instead.
template <int N>
void closed_loop_jacobian(const ModelTpl<double>& model, const MusclesTpl<N>& muscles,
                          const VectorU<double, N>& U, const VectorU<double, N>& W,
                          const ControllerCommand& cmd, Contact contact, ClosedLoopJacobian<N>& J) {
  const auto ws = std::make_unique<ClosedLoopJacobianWorkspace<N>>(model);
  closed_loop_jacobian(*ws, muscles, U, W, cmd, contact, J);
}

}  // namespace saltus
