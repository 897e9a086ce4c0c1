#pragma once
// Helpers shared by the jump tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "../../src/jump/jacobian_probe.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus::test {

/// A jump that flies (impulse_flight_scenario()).
inline Scenario flight_scenario() { return impulse_flight_scenario(); }

/// The paper's pulse jump with the link torques (1500, -700, 2000, -800) N m: the body lifts off
/// after the pulse and flies.
inline Scenario pulse_flight_scenario() {
  Scenario sc = paper_pulse_scenario();
  sc.name = "pulse-flight";
  sc.energise.values = Eigen::Vector4d(1500, -700, 2000, -800);
  return sc;
}

/// As flight_scenario() with the rates (2, 2, 6, -2.7) rad/s: the toe comes down again and
/// reaches the ground at about t = 0.663 s, where the run stops (stop.at: touchdown).
inline Scenario touchdown_scenario() {
  Scenario sc = flight_scenario();
  sc.name = "touchdown";
  sc.stop.at = StopAt::touchdown;
  sc.energise.values = Eigen::Vector4d(2.0, 2.0, 6.0, -2.70);
  return sc;
}

/// The lowest height of any chain point (toe, joints, head) over the samples, m.
inline double lowest_point(const JumpResult& r) {
  double z = INFINITY;
  for (const auto& s : r.trajectory) z = std::min(z, s.points.row(2).minCoeff());
  return z;
}

/// The first sample at or after time t in the given phase.
inline const Sample& sample_at(const JumpResult& r, double t) {
  for (const auto& s : r.trajectory)
    if (s.t >= t - 1e-12) return s;
  return r.trajectory.back();
}

/// Largest |value| of f(sample) over the samples with t in [t0, t1].
template <typename F>
double max_abs(const JumpResult& r, double t0, double t1, F f) {
  double m = 0;
  for (const auto& s : r.trajectory)
    if (s.t >= t0 && s.t <= t1) m = std::max(m, std::abs(f(s)));
  return m;
}

/// Energy balance: kinetic + potential - actuator work (impulses included) - the ground's work
/// (impacts included) stays within rel of its value at the first sample.
inline void expect_energy_balance(const JumpResult& r, double rel) {
  const double e0 = r.trajectory.front().kinetic + r.trajectory.front().potential;
  for (const auto& s : r.trajectory)
    ASSERT_NEAR(s.kinetic + s.potential - s.work - s.ground_work, e0, rel * e0) << "t = " << s.t;
}

/// What the ground dissipates never decreases (beyond `tol`, J) and starts at zero.
inline void expect_dissipation_grows(const JumpResult& r, double tol) {
  double last = 0;
  for (const auto& s : r.trajectory) {
    ASSERT_GE(s.dissipated, last - tol) << "t = " << s.t;
    last = std::max(last, s.dissipated);
  }
  EXPECT_NEAR(r.trajectory.front().dissipated, 0.0, tol);
}

/// The CVODE state's length of a run of the paper's four bodies without muscles: [U; W] less
/// X_1 and V_1, X_1, V_1, the work, the contact impulse and the ground's work.
inline constexpr int kPaperStates = 35;

/// Checks every `every`-th Jacobian a run shows it (detail::JacobianProbe) against central
/// differences of the right-hand side, column by column: each entry within 1e-5 of its row's
/// largest, against the Richardson extrapolation of the differences at steps h and h/2. A column
/// whose two differences disagree (a kink of the rates within the step: a clamp, a range
/// limit's edge) is left out and counted. `fibers_from`, `fibers`: the fibre lengths' columns,
/// whose body rows fiber_columns measures.
class JacobianCheck final : public detail::JacobianProbe {
 public:
  JacobianCheck(int every, int body_states, int fibers)
      : every_(every), body_states_(body_states), fibers_(fibers) {}

  /// Leaves out the Jacobians at times in [from, to].
  void skip(double from, double to) {
    skip_from_ = from;
    skip_to_ = to;
  }

  void jacobian(double t, const double* y, const double* J, int n,
                const std::function<bool(const double*, double*)>& rhs) override {
    if (t >= skip_from_ && t <= skip_to_) return;
    if (seen_++ % every_ != 0) return;
    ++checked;
    states = n;
    const Eigen::Map<const Eigen::MatrixXd> exact(J, n, n);
    Eigen::MatrixXd coarse(n, n), fine(n, n);
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(y, n), fp(n), fm(n);
    const auto central = [&](int c, double h) -> Eigen::VectorXd {
      x(c) = y[c] + h;
      const bool up = rhs(x.data(), fp.data());
      x(c) = y[c] - h;
      const bool down = rhs(x.data(), fm.data());
      x(c) = y[c];
      EXPECT_TRUE(up && down) << "t = " << t << ", column " << c;
      return (fp - fm) / (2 * h);
    };
    for (int c = 0; c < n; ++c) {
      const double h = 1e-6 * std::max(1e-2, std::abs(y[c]));
      coarse.col(c) = central(c, h);
      fine.col(c) = central(c, h / 2);
    }
    const Eigen::MatrixXd extrapolated = (4 * fine - coarse) / 3;
    // One-sided differences at h/2: a kink at the state itself (an activation at its least)
    // makes them differ where the central ones agree.
    Eigen::MatrixXd forward(n, n), backward(n, n);
    Eigen::VectorXd f0(n);
    EXPECT_TRUE(rhs(x.data(), f0.data())) << "t = " << t;
    for (int c = 0; c < n; ++c) {
      const double h = 0.5e-6 * std::max(1e-2, std::abs(y[c]));
      central(c, h);  // f(y + h) into fp, f(y - h) into fm
      forward.col(c) = (fp - f0) / h;
      backward.col(c) = (f0 - fm) / h;
    }
    const Eigen::VectorXd scale = extrapolated.cwiseAbs().rowwise().maxCoeff().array() + 1e-9;
    for (int c = 0; c < n; ++c) {
      const bool kink =
          ((coarse.col(c) - fine.col(c)).cwiseAbs().array() > 1e-4 * scale.array()).any() ||
          ((forward.col(c) - backward.col(c)).cwiseAbs().array() >
           1e-3 * (forward.col(c).cwiseAbs() + backward.col(c).cwiseAbs()).array() +
               1e-6 * scale.array())
              .any();
      if (kink) {
        ++kinked;
        continue;
      }
      for (int r = 0; r < n; ++r) {
        const double error = std::abs(exact(r, c) - extrapolated(r, c)) / scale(r);
        if (error <= worst) continue;
        worst = error;
        worst_at = "t = " + std::to_string(t) + ", row " + std::to_string(r) + ", column " +
                   std::to_string(c) + ": exact " + std::to_string(exact(r, c)) + ", differences " +
                   std::to_string(extrapolated(r, c));
      }
    }
    if (n >= body_states_ + 2 * fibers_)
      fiber_columns = std::max(
          fiber_columns,
          exact.block(0, body_states_ + fibers_, body_states_, fibers_).cwiseAbs().maxCoeff());
  }

  int checked = 0, kinked = 0, states = 0;
  double worst = 0;          ///< the largest error, relative to its row's largest entry
  double fiber_columns = 0;  ///< the largest body-row entry of the fibre lengths' columns
  std::string worst_at;

 private:
  int every_, body_states_, fibers_;
  int seen_ = 0;
  double skip_from_ = 1, skip_to_ = 0;
};

/// sc's run with the probe shown its Jacobians.
inline JumpResult run_probed(const Scenario& sc, detail::JacobianProbe& probe,
                             const SimulateOptions& options = {}) {
  struct Shown {  // while the run lasts, also if it throws
    explicit Shown(detail::JacobianProbe* p) { detail::jacobian_probe = p; }
    ~Shown() { detail::jacobian_probe = nullptr; }
  } shown(&probe);
  return simulate(sc, options);
}

}  // namespace saltus::test
