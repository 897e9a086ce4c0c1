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
/// The 6N columns of the angles Theta_i and rates Omega_i come from forward-mode passes with
/// Eigen::AutoDiffScalar carrying a fixed-size gradient, so nothing is allocated per call: one
/// pass of all 6N for N <= 5, and for larger trees as many passes as keep the AD buffers within
/// Eigen's fixed-size limit.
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

namespace detail {
/// The AD gradient's width for N bodies: all 6N variables in one pass where the AD mass matrix
/// fits Eigen's fixed-size limit (N <= 5), else the widest even split of the 6N variables into
/// passes that fits it.
template <int N>
constexpr int jacobian_chunk() {
  constexpr int entries = (3 + 3 * N) * (3 + 3 * N);
  for (int passes = 1; passes <= 6 * N; ++passes) {
    if ((6 * N) % passes != 0) continue;
    const int width = 6 * N / passes;
    const int bytes = ((8 * (width + 1) + 15) / 16) * 16;  // sizeof(AutoDiffScalar), aligned
    if (entries * bytes <= EIGEN_STACK_ALLOCATION_LIMIT) return width;
  }
  return 1;
}
}  // namespace detail

/// What closed_loop_jacobian needs besides its arguments: the model and the kinematics and
/// dynamics buffers in the AD scalar. Build once per model and thread, then reuse.
template <int N>
struct ClosedLoopJacobianWorkspace {
  static constexpr int kDof = 3 + 3 * N;    ///< size of U and W
  static constexpr int kStates = 2 * kDof;  ///< size of y = [U; W]
  static constexpr int kVars = 6 * N;       ///< AD variables: Theta_1..Theta_N, Omega_1..Omega_N
  /// Variables per forward pass (kVars for N <= 5: one pass).
  static constexpr int kChunk = detail::jacobian_chunk<N>();
  static constexpr int kPasses = kVars / kChunk;
  using Gradient = Eigen::Matrix<double, kChunk, 1>;
  using AD = Eigen::AutoDiffScalar<Gradient>;
  using StateVector = Eigen::Matrix<double, kStates, 1>;

  explicit ClosedLoopJacobianWorkspace(const ModelTpl<double>& m) : model(m) {}

  /// Replaces the model (the parameters are constants of the pass, kept in double).
  void set_model(const ModelTpl<double>& m) { model = m; }

  ModelTpl<double> model;
  /// After a call, data and out hold the AD evaluation at the (pinned) state of the last pass,
  /// values and gradients along that pass's variables (all of (Theta, Omega) when kPasses = 1):
  /// e.g. data.Gamma1 for dGamma_1, out.N for the link torques'.
  DataTpl<AD, N> data;
  ControllerOutputTpl<AD, N> out;
  VectorU<AD, N> U, W;  ///< the seeded state, X_1 and V_1 pinned in contact
  /// f(y) at the last closed_loop_jacobian call: [dU/dt; dW/dt] as the simulator computes it.
  StateVector f;
};

namespace detail {
struct NoPassHook {
  void operator()(int) const {}
};
}  // namespace detail

/// J = df/dy at y = [U; W] (see the top of this file) for the toe pinned or free, with the model
/// held by ws. The command (gains, Theta_desired, feed-forward) is constant. Also stores f(y) in
/// ws.f. After each forward pass, on_pass(first) may read the gradients of anything else the
/// pass evaluated (ws.data, ws.out) along its variables first..first+kChunk-1 (the angles U(3..)
/// then the rates W(3..)). No heap allocation.
template <int N, typename OnPass = detail::NoPassHook>
void closed_loop_jacobian(ClosedLoopJacobianWorkspace<N>& ws, const ControllerPlanTpl<N>& plan,
                          const VectorU<double, N>& U, const VectorU<double, N>& W, Contact contact,
                          ClosedLoopJacobian<N>& J, OnPass&& on_pass = {}) {
  using Ws = ClosedLoopJacobianWorkspace<N>;
  using AD = typename Ws::AD;
  constexpr int D = Ws::kDof, V = 3 * N, K = Ws::kChunk;
  J.setZero();
  // Variables 0..3N-1: the angles U(3..), 3N..6N-1: the rates W(3..). X_1, V_1 are constants.
  // Pass p seeds variables pK..pK+K-1; the others are constants in it.
  for (int pass = 0; pass < Ws::kPasses; ++pass) {
    const int first = pass * K;
    const auto seed = [&](double value, int var) {
      return var >= first && var < first + K ? AD(value, K, var - first) : AD(value);
    };
    for (int k = 0; k < 3; ++k) {
      ws.U(k) = AD(U(k));
      ws.W(k) = AD(W(k));
    }
    for (int k = 0; k < V; ++k) {
      ws.U(3 + k) = seed(U(3 + k), k);
      ws.W(3 + k) = seed(W(3 + k), V + k);
    }
    if (contact == Contact::pinned) pin_toe(ws.model, ws.U, ws.W);
    const VectorU<AD, N> dU = configuration_rates<AD, N>(ws.U, ws.W);
    const auto& dW = closed_loop_dynamics(ws.model, ws.data, plan, ws.U, ws.W, contact, ws.out);
    // Variable v is column 3 + v of U's block (v < 3N) or D + 3 + (v - 3N) of W's.
    const auto column = [&](int var) { return var < V ? 3 + var : D + 3 + (var - V); };
    for (int r = 0; r < D; ++r) {
      if (pass == 0) {
        ws.f(r) = dU(r).value();
        ws.f(D + r) = dW(r).value();
      }
      const auto& gu = dU(r).derivatives();
      const auto& gw = dW(r).derivatives();
      for (int j = 0; j < K; ++j) {
        J(r, column(first + j)) = gu(j);
        J(D + r, column(first + j)) = gw(j);
      }
    }
    on_pass(first);
  }
  if (contact == Contact::flight) J.template block<3, 3>(0, D).setIdentity();  // dX_1/dt = V_1
}

/// The same for the command's plan, built for this call.
template <int N, int M>
void closed_loop_jacobian(ClosedLoopJacobianWorkspace<N>& ws, const MusclesTpl<M>& muscles,
                          const VectorU<double, N>& U, const VectorU<double, N>& W,
                          const ControllerCommand& cmd, Contact contact, ClosedLoopJacobian<N>& J) {
  closed_loop_jacobian(ws, ControllerPlanTpl<N>(MusclesTpl<N>(muscles), cmd), U, W, contact, J);
}

/// The same with a workspace made for this call (one heap allocation); callers that evaluate
/// often keep a ClosedLoopJacobianWorkspace instead. The muscles' size gives N.
template <int N>
void closed_loop_jacobian(const ModelTpl<double>& model, const MusclesTpl<N>& muscles,
                          const VectorU<double, N>& U, const VectorU<double, N>& W,
                          const ControllerCommand& cmd, Contact contact, ClosedLoopJacobian<N>& J) {
  const auto ws = std::make_unique<ClosedLoopJacobianWorkspace<N>>(model);
  closed_loop_jacobian(*ws, muscles, U, W, cmd, contact, J);
}

}  // namespace saltus
