#pragma once
// A look at the exact Jacobians a run gives CVODE, for the tests that check them against
// difference quotients of the right-hand side (tests/jump/muscle_jump_test.cpp). Not installed.
#include <functional>

namespace saltus::detail {

/// Shown every Jacobian of the runs on its thread while it is set (jacobian_probe).
class JacobianProbe {
 public:
  virtual ~JacobianProbe() = default;
  /// The Jacobian J (column-major, n x n) at time t and state y (n entries), and the run's
  /// right-hand side at t: rhs(x, f) puts f(t, x) into f, false if it is not finite.
  virtual void jacobian(double t, const double* y, const double* J, int n,
                        const std::function<bool(const double* x, double* f)>& rhs) = 0;
};

/// The probe the runs on this thread show their Jacobians to; null: none.
inline thread_local JacobianProbe* jacobian_probe = nullptr;

}  // namespace saltus::detail
