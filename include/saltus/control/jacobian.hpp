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
/// With points on the ground (state_jacobian() with kTranslations) f depends on X_1 and V_1
/// through the points' heights and velocities: all 6 + 6N columns are AD variables.
/// The model stays in double: products with masses, lengths and inertias scale a gradient
/// instead of combining two.

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <unsupported/Eigen/AutoDiff>
#include <utility>

#include "saltus/control/controller.hpp"
#include "saltus/core/contact.hpp"  // kMaxContacts

namespace saltus {

/// df/dy for y = [U; W]: 2(3+3N) square.
template <int N>
using ClosedLoopJacobian = Eigen::Matrix<double, 2 * (3 + 3 * N), 2 * (3 + 3 * N)>;

namespace detail {
/// The AD gradient's width for `vars` variables where the largest fixed-size AD matrix has
/// `entries` entries: all of them in one pass where it fits Eigen's fixed-size limit, else the
/// widest even split of them into passes that fits it.
template <int vars, int entries>
constexpr int jacobian_chunk() {
  for (int passes = 1; passes <= vars; ++passes) {
    if (vars % passes != 0) continue;
    const int width = vars / passes;
    const int bytes = ((8 * (width + 1) + 15) / 16) * 16;  // sizeof(AutoDiffScalar), aligned
    if (entries * bytes <= EIGEN_STACK_ALLOCATION_LIMIT) return width;
  }
  return 1;
}
}  // namespace detail

/// What closed_loop_jacobian needs besides its arguments: the model and the kinematics and
/// dynamics buffers in the AD scalar. Build once per model and thread, then reuse. With
/// `kTranslations` the AD variables are all of U and W, X_1 and V_1 too (for dynamics that
/// depend on where the body is, such as points on the ground); without, the angles and rates.
template <int N, bool kTranslations = false>
struct ClosedLoopJacobianWorkspace {
  static constexpr int kDof = 3 + 3 * N;    ///< size of U and W
  static constexpr int kStates = 2 * kDof;  ///< size of y = [U; W]
  /// The first coordinate of U (and of W) that is an AD variable.
  static constexpr int kFirstVaried = kTranslations ? 0 : 3;
  /// AD variables: U(kFirstVaried..), then W(kFirstVaried..).
  static constexpr int kVars = 2 * (kDof - kFirstVaried);
  /// The largest fixed-size AD matrix: the mass matrix, and with points on the ground the
  /// contact problem's (3 kMaxContacts square).
  static constexpr int kLargestMatrix =
      kTranslations ? std::max(kDof * kDof, 9 * kMaxContacts * kMaxContacts) : kDof * kDof;
  /// Variables per forward pass (all of them for N <= 5 without kTranslations: one pass).
  static constexpr int kChunk = detail::jacobian_chunk<kVars, kLargestMatrix>();
  static constexpr int kPasses = kVars / kChunk;
  using Gradient = Eigen::Matrix<double, kChunk, 1>;
  using AD = Eigen::AutoDiffScalar<Gradient>;
  using StateVector = Eigen::Matrix<double, kStates, 1>;

  explicit ClosedLoopJacobianWorkspace(const ModelTpl<double>& m) : model(m) {}

  /// Replaces the model (the parameters are constants of the pass, kept in double).
  void set_model(const ModelTpl<double>& m) { model = m; }

  /// The column of y = [U; W] that AD variable `var` is.
  static constexpr int column(int var) {
    constexpr int half = kVars / 2;
    return var < half ? kFirstVaried + var : kDof + kFirstVaried + (var - half);
  }

  ModelTpl<double> model;
  /// After a call, data and out hold the AD evaluation at the (pinned) state of the last pass,
  /// values and gradients along that pass's variables (all of them when kPasses = 1): e.g.
  /// data.Gamma1 for dGamma_1, out.N for the link torques'.
  DataTpl<AD, N> data;
  ControllerOutputTpl<AD, N> out;
  VectorU<AD, N> U, W;  ///< the seeded state, X_1 and V_1 pinned in contact
  /// f(y) at the last call: [dU/dt; dW/dt] as the simulator computes it.
  StateVector f;
};

namespace detail {
struct NoPassHook {
  void operator()(int) const {}
};
}  // namespace detail

/// J = df/dy at y = [U; W] for f = [dU/dt; dW/dt], with dW/dt = dynamics(ws) evaluated in the AD
/// scalar on the seeded ws.U and ws.W (which it may change first, as a pin does; it fills ws.data
/// and ws.out). The columns of the variables come from forward-mode passes; the others (X_1 and
/// V_1 without kTranslations) are left zero. Also stores f(y) in ws.f. After each forward pass,
/// on_pass(first) may read the gradients of anything else the pass evaluated along its variables
/// first..first+kChunk-1 (ClosedLoopJacobianWorkspace::column gives their columns of y). No heap
/// allocation.
template <int N, bool kTranslations, typename Dynamics, typename OnPass = detail::NoPassHook>
void state_jacobian(ClosedLoopJacobianWorkspace<N, kTranslations>& ws, const VectorU<double, N>& U,
                    const VectorU<double, N>& W, Dynamics&& dynamics, ClosedLoopJacobian<N>& J,
                    OnPass&& on_pass = {}) {
  using Ws = ClosedLoopJacobianWorkspace<N, kTranslations>;
  using AD = typename Ws::AD;
  constexpr int D = Ws::kDof, F = Ws::kFirstVaried, H = Ws::kVars / 2, K = Ws::kChunk;
  J.setZero();
  // Pass p seeds variables pK..pK+K-1; the others are constants in it.
  for (int pass = 0; pass < Ws::kPasses; ++pass) {
    const int first = pass * K;
    const auto seed = [&](double value, int var) {
      return var >= first && var < first + K ? AD(value, K, var - first) : AD(value);
    };
    for (int k = 0; k < F; ++k) {
      ws.U(k) = AD(U(k));
      ws.W(k) = AD(W(k));
    }
    for (int k = 0; k < H; ++k) {
      ws.U(F + k) = seed(U(F + k), k);
      ws.W(F + k) = seed(W(F + k), H + k);
    }
    const auto& dW = dynamics(ws);
    const VectorU<AD, N> dU = configuration_rates<AD, N>(ws.U, ws.W);
    for (int r = 0; r < D; ++r) {
      if (pass == 0) {
        ws.f(r) = dU(r).value();
        ws.f(D + r) = dW(r).value();
      }
      const auto& gu = dU(r).derivatives();
      const auto& gw = dW(r).derivatives();
      for (int j = 0; j < K; ++j) {
        J(r, Ws::column(first + j)) = gu(j);
        J(D + r, Ws::column(first + j)) = gw(j);
      }
    }
    on_pass(first);
  }
}

/// The Jacobian of the closed loop that the simulator integrates with the toe pinned or free
/// (see the top of this file), with the model held by ws. The command (gains, Theta_desired,
/// feed-forward) is constant. on_pass as for state_jacobian().
template <int N, typename OnPass = detail::NoPassHook>
void closed_loop_jacobian(ClosedLoopJacobianWorkspace<N>& ws, const ControllerPlanTpl<N>& plan,
                          const VectorU<double, N>& U, const VectorU<double, N>& W, Contact contact,
                          ClosedLoopJacobian<N>& J, OnPass&& on_pass = {}) {
  using Ws = ClosedLoopJacobianWorkspace<N>;
  const auto dynamics = [&](Ws & w) -> const auto& {
    if (contact == Contact::pinned) pin_toe(w.model, w.U, w.W);
    return closed_loop_dynamics(w.model, w.data, plan, w.U, w.W, contact, w.out);
  };
  state_jacobian(ws, U, W, dynamics, J, std::forward<OnPass>(on_pass));
  if (contact == Contact::flight) J.template block<3, 3>(0, Ws::kDof).setIdentity();  // V_1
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
