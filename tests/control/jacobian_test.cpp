// closed_loop_jacobian (forward-mode AD) against central finite differences of the map
// y = [U; W] -> dy/dt that the simulator integrates, and the generic controller in double
// against a reference written from eq. 3 and the Ha, Hd operators.
#include "saltus/control/jacobian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>

#include "../core/test_util.hpp"
#include "saltus/core/compliant.hpp"

namespace {

using saltus::Contact;
constexpr int N = 4;
constexpr int D = 3 + 3 * N;  // 15
constexpr int S = 2 * D;      // 30
using Vec = saltus::VectorU<double, N>;
using State = Eigen::Matrix<double, S, 1>;
using Jac = saltus::ClosedLoopJacobian<N>;
using Workspace = saltus::ClosedLoopJacobianWorkspace<N>;
using AD = Workspace::AD;

constexpr double kJacTol = 1e-6;     // max |J - J_fd| / max |J_fd|
constexpr double kValueTol = 1e-12;  // relative to the largest entry

/// The simulator's right-hand side (JumpRun::evaluate and rhs_cb): in contact the toe is pinned
/// first, then dy/dt = [configuration_rates; closed_loop_dynamics].
State rhs(const saltus::Model& model, const saltus::Muscles& muscles, const State& y,
          const saltus::ControllerCommand& cmd, Contact contact) {
  saltus::Data data;
  saltus::ControllerOutput out;
  Vec U = y.head<D>(), W = y.tail<D>();
  if (contact == Contact::pinned) saltus::pin_toe(model, U, W);
  State f;
  f.head<D>() = saltus::configuration_rates<double, N>(U, W);
  f.tail<D>() = saltus::closed_loop_dynamics(model, data, muscles, U, W, cmd, contact, out);
  return f;
}

/// Central differences with step 1e-6 max(1, |y_j|).
Jac fd_jacobian(const saltus::Model& model, const saltus::Muscles& muscles, const State& y,
                const saltus::ControllerCommand& cmd, Contact contact) {
  Jac J;
  for (int j = 0; j < S; ++j) {
    State yp = y, ym = y;
    const double h = 1e-6 * std::max(1.0, std::abs(y(j)));
    yp(j) += h;
    ym(j) -= h;
    J.col(j) = (rhs(model, muscles, yp, cmd, contact) - rhs(model, muscles, ym, cmd, contact)) /
               (yp(j) - ym(j));
  }
  return J;
}

double scaled_err(const Jac& a, const Jac& ref) {
  return (a - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

/// Worst column error relative to the column's own size, over the columns that are not ~0.
double column_err(const Jac& a, const Jac& ref) {
  const double big = ref.cwiseAbs().maxCoeff();
  double e = 0;
  for (int k = 0; k < S; ++k) {
    const double s = ref.col(k).cwiseAbs().maxCoeff();
    if (s > 1e-6 * big) e = std::max(e, (a.col(k) - ref.col(k)).cwiseAbs().maxCoeff() / s);
  }
  return e;
}

/// Worst of the four D x D blocks (dUdot/dU, dUdot/dW, dWdot/dU, dWdot/dW), each relative to
/// its own size: the kinematic rows are small next to the accelerations.
double block_err(const Jac& a, const Jac& ref) {
  double e = 0;
  for (int r = 0; r < S; r += D)
    for (int c = 0; c < S; c += D) {
      const auto rb = ref.block<D, D>(r, c);
      e = std::max(e, (a.block<D, D>(r, c) - rb).cwiseAbs().maxCoeff() / rb.cwiseAbs().maxCoeff());
    }
  return e;
}

State stack(const Vec& U, const Vec& W) {
  State y;
  y << U, W;
  return y;
}

/// Gravity compensation pinned, half gains, a posture away from the state's in all 12 angles.
saltus::ControllerCommand feedback_command() {
  saltus::ControllerCommand cmd;
  cmd.gain_scale = 0.5;
  cmd.gravity_compensation = true;
  cmd.nc_pinned = true;
  cmd.desired.resize(3, 4);
  cmd.desired << 0.05, -0.12, 0.08, 0.02,  //
      -0.9, 1.3, -0.7, 0.25,               //
      0.11, -0.04, 0.09, -0.13;
  return cmd;
}

/// The same with a pulse on every pair and axis, internal pairs only.
saltus::ControllerCommand pulse_command() {
  saltus::ControllerCommand cmd = feedback_command();
  cmd.internal_only = true;
  cmd.feedforward.resize(3, 6);
  cmd.feedforward << 12.0, -30.5, 7.25, 41.0, -18.0, 9.5,  //
      -55.0, 100.0, -60.0, 90.0, 35.0, -25.0,              //
      4.0, -9.0, 15.5, -6.5, 3.0, 11.0;
  return cmd;
}

struct Errors {
  double value, jac, col, block;
};

Errors check(const saltus::Model& model, const Vec& U, const Vec& W,
             const saltus::ControllerCommand& cmd, Contact contact, const char* label) {
  const saltus::Muscles muscles = saltus::paper_muscles();
  Workspace ws(model);
  Jac J;
  saltus::closed_loop_jacobian(ws, muscles, U, W, cmd, contact, J);
  const State y = stack(U, W);
  const State f = rhs(model, muscles, y, cmd, contact);
  const Jac fd = fd_jacobian(model, muscles, y, cmd, contact);

  Errors e;
  e.value = (ws.f - f).cwiseAbs().maxCoeff() / f.cwiseAbs().maxCoeff();
  e.jac = scaled_err(J, fd);
  e.col = column_err(J, fd);
  e.block = block_err(J, fd);
  EXPECT_LT(e.value, kValueTol) << label;
  EXPECT_LT(e.jac, kJacTol) << label;
  EXPECT_LT(e.col, kJacTol) << label;
  EXPECT_LT(e.block, kJacTol) << label;
  EXPECT_TRUE(J.allFinite()) << label;

  // The trivial columns of X_1 and V_1, from the finite differences.
  const double big = fd.cwiseAbs().maxCoeff();
  const Eigen::Matrix<double, S, 3> fx = fd.middleCols<3>(0), fv = fd.middleCols<3>(D);
  Eigen::Matrix<double, S, 3> v_expected = Eigen::Matrix<double, S, 3>::Zero();
  if (contact == Contact::flight) v_expected.topRows<3>().setIdentity();
  EXPECT_LT(fx.cwiseAbs().maxCoeff(), kJacTol * big) << label;
  EXPECT_LT((fv - v_expected).cwiseAbs().maxCoeff(), kJacTol * big) << label;
  EXPECT_EQ(J.middleCols<3>(0).cwiseAbs().maxCoeff(), 0.0) << label;
  EXPECT_EQ((J.middleCols<3>(D) - v_expected).cwiseAbs().maxCoeff(), 0.0) << label;
  // Both the angles and the rates matter.
  EXPECT_GT(fd.middleCols<3 * N>(3).cwiseAbs().maxCoeff(), 1.0) << label;
  EXPECT_GT(fd.middleCols<3 * N>(D + 3).cwiseAbs().maxCoeff(), 1.0) << label;

  // The overload that builds its own workspace gives the same matrix.
  Jac J2;
  saltus::closed_loop_jacobian(model, saltus::MusclesTpl<N>(muscles), U, W, cmd, contact, J2);
  EXPECT_EQ((J2 - J).cwiseAbs().maxCoeff(), 0.0) << label;

  std::printf(
      "%-24s max|J| %.3g: value err %.2g, rel err J %.2g, per column %.2g, per block %.2g\n", label,
      big, e.value, e.jac, e.col, e.block);
  return e;
}

TEST(ClosedLoopJacobian, ContactMatchesFiniteDifferences) {
  const auto model = saltus::hemami_wyman_2012();
  check(model, saltus_test::general_U4(), saltus_test::general_W4(), feedback_command(),
        Contact::pinned, "contact feedback");
  check(model, saltus_test::general_U4(), saltus_test::general_W4(), pulse_command(),
        Contact::pinned, "contact pulse internal");
}

TEST(ClosedLoopJacobian, FlightMatchesFiniteDifferences) {
  const auto model = saltus::hemami_wyman_2012();
  check(model, saltus_test::general_U4(), saltus_test::general_W4(), feedback_command(),
        Contact::flight, "flight feedback");
  check(model, saltus_test::general_U4(), saltus_test::general_W4(), pulse_command(),
        Contact::flight, "flight pulse internal");
}

TEST(ClosedLoopJacobian, RandomStatesMatchFiniteDifferences) {
  const auto model = saltus::hemami_wyman_2012_physical();
  saltus_test::StateGen gen(71);
  for (int k = 0; k < 3; ++k) {
    const Vec U = gen.U<N>(), W = gen.W<N>();
    check(model, U, W, feedback_command(), Contact::pinned, "contact random");
    check(model, U, W, pulse_command(), Contact::flight, "flight random");
  }
}

// ---------------------------------------------------------------------------------------------
// Points on the ground: state_jacobian over all of [U; W], X_1 and V_1 too
// ---------------------------------------------------------------------------------------------

/// dy/dt with the feet's points on the ground, rigid (each point in its mode) or compliant.
template <typename Dynamics>
State ground_rhs(const State& y, Dynamics&& dynamics) {
  saltus::Data data;
  const Vec U = y.head<D>(), W = y.tail<D>();
  State f;
  f.head<D>() = saltus::configuration_rates<double, N>(U, W);
  f.tail<D>() = dynamics(data, U, W);
  return f;
}

/// The toe and the heel of the paper's foot, near the ground at a general state: the state's X_1
/// puts the lower of the two `depth` below the ground.
struct FootOnGround {
  saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Muscles muscles = saltus::paper_muscles();
  std::array<saltus::GroundPoint, 2> points;
  Vec U = saltus_test::general_U4(), W = saltus_test::general_W4();
  explicit FootOnGround(double depth) {
    saltus::Data data;
    saltus::forward_kinematics(model, data, U, W);
    const Eigen::Vector3d toe = model.bodies[0].r, heel(-0.06, 0, 0.17);
    points[0] = {0, toe};
    points[1] = {0, heel};
    const double low = std::min(saltus::point_position(data, 0, toe).z(),
                                saltus::point_position(data, 0, heel).z());
    U(2) -= low + depth;
    saltus::forward_kinematics(model, data, U, W);
    for (auto& p : points) {
      p.anchor = saltus::point_position(data, p.body, p.position) + Eigen::Vector3d(1e-3, 0, 2e-3);
      p.anchor.z() = 0;
    }
  }
};

/// The AD Jacobian of `dynamics` (in any scalar) against central differences of it in double.
template <typename Dynamics>
void check_ground_jacobian(const FootOnGround& foot, Dynamics&& dynamics, const char* label) {
  using Ws = saltus::ClosedLoopJacobianWorkspace<N, true>;
  Ws ws(foot.model);
  Jac J;
  saltus::state_jacobian(
      ws, foot.U, foot.W, [&](Ws & w) -> const auto& { return dynamics(w.data, w.U, w.W); }, J);
  const auto in_double = [&](saltus::Data& data, const Vec& U, const Vec& W) {
    return typename saltus::Data::VectorW(dynamics(data, U, W));
  };
  const State y = stack(foot.U, foot.W);
  Jac fd;
  for (int j = 0; j < S; ++j) {
    State yp = y, ym = y;
    const double h = 1e-6 * std::max(1.0, std::abs(y(j)));
    yp(j) += h;
    ym(j) -= h;
    fd.col(j) = (ground_rhs(yp, in_double) - ground_rhs(ym, in_double)) / (yp(j) - ym(j));
  }
  const State f = ground_rhs(y, in_double);
  EXPECT_LT((ws.f - f).cwiseAbs().maxCoeff(), kValueTol * f.cwiseAbs().maxCoeff()) << label;
  EXPECT_LT(scaled_err(J, fd), kJacTol) << label;
  EXPECT_LT(block_err(J, fd), kJacTol) << label;
  // The points make X_1 and V_1 matter.
  EXPECT_GT(fd.middleCols<3>(0).cwiseAbs().maxCoeff(), 1.0) << label;
  EXPECT_GT(fd.middleCols<3>(D).cwiseAbs().maxCoeff(), 1.0) << label;
  std::printf("%-24s max|J| %.3g: rel err J %.2g, per block %.2g\n", label,
              fd.cwiseAbs().maxCoeff(), scaled_err(J, fd), block_err(J, fd));
}

TEST(StateJacobian, RigidGroundPointsMatchFiniteDifferences) {
  FootOnGround foot(0.0);
  const saltus::RigidGround ground{0.8, 50.0};
  const saltus::ControllerCommand cmd = feedback_command();
  const saltus::ControllerPlanTpl<N> plan(saltus::MusclesTpl<N>(foot.muscles), cmd);
  // Toe and heel sticking; the toe sticking and the heel sliding along its velocity; the toe
  // sticking and the heel free (the pinned solve).
  struct Case {
    saltus::ContactMode heel;
    std::size_t points;
    const char* label;
  };
  for (const Case& c : {Case{saltus::ContactMode::stick, 2, "toe, heel stick"},
                        Case{saltus::ContactMode::slide, 2, "heel slides"},
                        Case{saltus::ContactMode::free, 2, "toe sticks, heel free"}}) {
    foot.points[0].mode = saltus::ContactMode::stick;
    foot.points[1].mode = c.heel;
    const std::span<const saltus::GroundPoint> points(foot.points.data(), c.points);
    const auto dynamics = [&](auto& data, const auto& U, const auto& W) -> const auto& {
      using Scalar = typename std::decay_t<decltype(U)>::Scalar;
      saltus::ControllerOutputTpl<Scalar, N> out;
      saltus::ContactForcesTpl<Scalar> forces;
      saltus::forward_kinematics(foot.model, data, U, W);
      saltus::controller_torques(foot.model, data, plan, U, W, out);
      return saltus::contact_dynamics(foot.model, data, out.N, points, ground, forces);
    };
    check_ground_jacobian(foot, dynamics, c.label);
  }
}

TEST(StateJacobian, CompliantGroundPointsMatchFiniteDifferences) {
  const FootOnGround foot(0.004);
  saltus::CompliantGround ground;
  ground.stiffness = 2e6;
  ground.dissipation = 1.0;
  const saltus::ControllerCommand cmd = feedback_command();
  const saltus::ControllerPlanTpl<N> plan(saltus::MusclesTpl<N>(foot.muscles), cmd);
  const auto dynamics = [&](auto& data, const auto& U, const auto& W) -> const auto& {
    using Scalar = typename std::decay_t<decltype(U)>::Scalar;
    saltus::ControllerOutputTpl<Scalar, N> out;
    saltus::ContactForcesTpl<Scalar> forces;
    saltus::forward_kinematics(foot.model, data, U, W);
    saltus::controller_torques(foot.model, data, plan, U, W, out);
    return saltus::compliant_dynamics(foot.model, data, out.N, std::span(foot.points), ground,
                                      forces);
  };
  check_ground_jacobian(foot, dynamics, "compliant toe and heel");
}

// A pair whose torque is zero at the state still has a non-zero derivative: the foot's pitch at
// its desired value and at rest makes the toe pair's pitch torque exactly 0.
TEST(ClosedLoopJacobian, ZeroPairTorqueKeepsItsDerivative) {
  const auto model = saltus::hemami_wyman_2012();
  const saltus::Muscles muscles = saltus::paper_muscles();
  Vec U = saltus_test::general_U4(), W = saltus_test::general_W4();
  saltus::ControllerCommand cmd = feedback_command();
  cmd.desired(saltus::kPitch, 0) = U(3 + saltus::kPitch);
  W(3 + saltus::kPitch) = 0.0;
  saltus::Data data;
  saltus::ControllerOutput out;
  Vec Up = U, Wp = W;
  saltus::pin_toe(model, Up, Wp);
  saltus::closed_loop_dynamics(model, data, muscles, Up, Wp, cmd, Contact::pinned, out);
  ASSERT_EQ(out.u(saltus::kPitch, 0), 0.0);
  check(model, U, W, cmd, Contact::pinned, "contact zero toe torque");
  check(model, U, W, cmd, Contact::flight, "flight zero toe torque");
}

// The comparison catches a wrong derivative: dropping the pin's chain rule (X_1 and V_1 taken
// as independent of Theta_1 and Omega_1) or a small error in one entry.
TEST(ClosedLoopJacobian, WrongDerivativesAreCaught) {
  const auto model = saltus::hemami_wyman_2012();
  const saltus::Muscles muscles = saltus::paper_muscles();
  const saltus::ControllerCommand cmd = feedback_command();
  Vec U = saltus_test::general_U4(), W = saltus_test::general_W4();
  saltus::pin_toe(model, U, W);
  const Jac fd = fd_jacobian(model, muscles, stack(U, W), cmd, Contact::pinned);

  Workspace ws(model);
  saltus::VectorU<AD, N> Ua, Wa;
  for (int k = 0; k < D; ++k) {
    Ua(k) = AD(U(k));
    Wa(k) = AD(W(k));
  }
  for (int k = 0; k < 3 * N; ++k) {
    Ua(3 + k) = AD(U(3 + k), 6 * N, k);
    Wa(3 + k) = AD(W(3 + k), 6 * N, 3 * N + k);
  }
  const saltus::VectorU<AD, N> dU = saltus::configuration_rates<AD, N>(Ua, Wa);
  const auto& dW = saltus::closed_loop_dynamics(ws.model, ws.data, muscles, Ua, Wa, cmd,
                                                Contact::pinned, ws.out);
  Jac no_pin = Jac::Zero();
  for (int r = 0; r < D; ++r)
    for (int k = 0; k < 3 * N; ++k) {
      no_pin(r, 3 + k) = dU(r).derivatives()(k);
      no_pin(r, D + 3 + k) = dU(r).derivatives()(3 * N + k);
      no_pin(D + r, 3 + k) = dW(r).derivatives()(k);
      no_pin(D + r, D + 3 + k) = dW(r).derivatives()(3 * N + k);
    }
  const double e_no_pin = block_err(no_pin, fd);
  EXPECT_GT(e_no_pin, 1e3 * kJacTol);

  Jac J;
  saltus::closed_loop_jacobian(ws, muscles, U, W, cmd, Contact::pinned, J);
  ASSERT_LT(scaled_err(J, fd), kJacTol);
  ASSERT_LT(block_err(J, fd), kJacTol);
  Jac bumped = J;
  bumped(D + 7, D + 9) += 10 * kJacTol * fd.cwiseAbs().maxCoeff();
  EXPECT_GT(scaled_err(bumped, fd), kJacTol);
  std::printf("without the pin's chain rule: per block rel err %.3g\n", e_no_pin);
}

// ------------------------------------------------------------------------------------------------
// The controller in double against a reference: the pair torques of eq. 3 with each pair acting
// about its most distal body's axis, and Nc = -(Ha'G)_rot - (Hd Gamma_s)_rot with
// Gamma_s = -m g, built from the dense Ha and Hd.
// ------------------------------------------------------------------------------------------------

struct Reference {
  saltus::LinkTorques<double, N> torques, Nc;
  Eigen::Matrix<double, 3, Eigen::Dynamic> u;
  Eigen::Vector3d external;
};

Reference reference_controller(const saltus::Model& model, const saltus::Data& data,
                               const saltus::Muscles& muscles, const Vec& U, const Vec& W,
                               const saltus::ControllerCommand& cmd) {
  const int P = muscles.pairs();
  Reference ref;
  ref.u.resize(3, P);
  ref.torques.setZero();
  for (int c = 0; c < 3; ++c) {
    const auto& E = muscles.E[c];
    for (int k = 0; k < P; ++k) {
      double stretch = 0;
      for (int i = 0; i < N; ++i)
        stretch += E(i, k) * (U(3 + 3 * i + c) - (cmd.desired.cols() ? cmd.desired(c, i) : 0.0)) +
                   cmd.velocity_gain_ratio * E(i, k) * W(3 + 3 * i + c);
      double u = -cmd.gain_scale * muscles.gain[c](k) * stretch;
      if (cmd.feedforward.cols() == P) u += cmd.feedforward(c, k);
      ref.u(c, k) = u;
      if (cmd.internal_only && std::abs(E.col(k).sum()) > 1e-12) continue;
      int b = -1;
      for (int i = 0; i < N; ++i)
        if (E(i, k) != 0.0) b = i;
      for (int a = 0; a <= b; ++a)
        ref.torques.col(a) += E(a, k) * u * (data.A[a].transpose() * data.A[b].col(c));
    }
  }
  ref.Nc.setZero();
  if (cmd.gravity_compensation && !cmd.internal_only) {
    Eigen::Matrix<double, 6 * N, 1> G = Eigen::Matrix<double, 6 * N, 1>::Zero();
    for (int i = 0; i < N; ++i) G.segment<3>(3 * i) = model.bodies[i].mass * model.gravity;
    Vec t = -saltus::Ha_matrix(model, data).transpose() * G;
    if (cmd.nc_pinned) t -= saltus::Hd_matrix(model, data) * (-model.total_mass() * model.gravity);
    for (int j = 0; j < N; ++j) ref.Nc.col(j) = t.segment<3>(3 + 3 * j);
  }
  ref.torques += ref.Nc;
  ref.external.setZero();
  for (int i = 0; i < N; ++i) ref.external += data.A[i] * ref.torques.col(i);
  return ref;
}

void check_double(const Vec& U0, const Vec& W0, const saltus::ControllerCommand& cmd,
                  Contact contact, const char* label) {
  const auto model = saltus::hemami_wyman_2012();
  const saltus::Muscles muscles = saltus::paper_muscles();
  Vec U = U0, W = W0;
  if (contact == Contact::pinned) saltus::pin_toe(model, U, W);
  saltus::Data data;
  saltus::ControllerOutput out;
  const Vec Wdot = saltus::closed_loop_dynamics(model, data, muscles, U, W, cmd, contact, out);
  const Eigen::Vector3d G1 = data.Gamma1;

  saltus::Data rd;
  saltus::forward_kinematics(model, rd, U, W);
  const Reference ref = reference_controller(model, rd, muscles, U, W, cmd);
  const Vec Wref = saltus::forward_dynamics(model, rd, U, W, ref.torques, contact);

  auto tol = [](const auto& m) { return kValueTol * std::max(1.0, m.cwiseAbs().maxCoeff()); };
  EXPECT_EIGEN_NEAR(out.u, ref.u, tol(ref.u)) << label;
  EXPECT_EIGEN_NEAR(out.Nc, ref.Nc, tol(ref.Nc)) << label;
  EXPECT_EIGEN_NEAR(out.N, ref.torques, tol(ref.torques)) << label;
  EXPECT_EIGEN_NEAR(out.external_torque, ref.external, tol(ref.torques)) << label;
  EXPECT_EIGEN_NEAR(Wdot, Wref, tol(Wref)) << label;
  EXPECT_EIGEN_NEAR(G1, rd.Gamma1, tol(rd.Gamma1)) << label;
  EXPECT_GT(ref.torques.cwiseAbs().maxCoeff(), 1.0) << label;
  std::printf("%-26s rel diff Wdot %.2g, N %.2g\n", label,
              (Wdot - Wref).cwiseAbs().maxCoeff() / Wref.cwiseAbs().maxCoeff(),
              (out.N - ref.torques).cwiseAbs().maxCoeff() / ref.torques.cwiseAbs().maxCoeff());
}

TEST(ClosedLoopJacobian, DoubleControllerMatchesTheReference) {
  const Vec U = saltus_test::general_U4(), W = saltus_test::general_W4();
  check_double(U, W, feedback_command(), Contact::pinned, "double contact feedback");
  check_double(U, W, pulse_command(), Contact::pinned, "double contact pulse");
  check_double(U, W, feedback_command(), Contact::flight, "double flight feedback");
  check_double(U, W, pulse_command(), Contact::flight, "double flight pulse");
  saltus::ControllerCommand unpinned = feedback_command();
  unpinned.nc_pinned = false;
  check_double(U, W, unpinned, Contact::flight, "double flight Nc unpinned");
}

}  // namespace

namespace {

/// The feedback command with the ankle's torque limited (to 20 N m, at a speed and angle that
/// both lower it), the knee's range ending 0.05 rad short of the state's angle, and the hip
/// limited as well; at the general state the limits all act.
saltus::ControllerCommand limited_command(const Vec& U, const Vec& W) {
  saltus::ControllerCommand cmd = feedback_command();
  const saltus::Muscles muscles = saltus::paper_muscles();
  const Eigen::Matrix4d EN = muscles.single_joint_block(saltus::kPitch);
  Eigen::Vector4d pitch, rate;
  for (int i = 0; i < N; ++i) {
    pitch(i) = U(3 + 3 * i + saltus::kPitch);
    rate(i) = W(3 + 3 * i + saltus::kPitch);
  }
  const Eigen::Vector4d q = EN.transpose() * pitch, dq = EN.transpose() * rate;
  // Damping that keeps the ranges' torques pushing back at the state's joint rates.
  const double damping = 0.3 / std::max(1.0, dq.cwiseAbs().maxCoeff());
  saltus::JointLimits& ankle = cmd.joint_limits[1];
  ankle.has_torque = true;
  ankle.positive = {20.0, 8.0, 0.3, 1.4, q(1) + 0.3, 1.0};
  ankle.negative = ankle.positive;
  saltus::JointLimits& knee = cmd.joint_limits[2];
  knee.has_range = true;
  knee.range = {q(2) - 2.0, q(2) - 0.05, 3000.0, damping};
  saltus::JointLimits& hip = cmd.joint_limits[3];
  hip.has_torque = hip.has_range = true;
  hip.positive = {15.0, 10.0, 0.25, 1.5, 0.0, 0.0};
  hip.negative = hip.positive;
  hip.range = {q(3) + 0.04, q(3) + 2.0, 5000.0, damping};
  return cmd;
}

}  // namespace

TEST(ClosedLoopJacobian, LimitedJointsMatchFiniteDifferences) {
  const auto model = saltus::hemami_wyman_2012();
  const Vec U = saltus_test::general_U4(), W = saltus_test::general_W4();
  const saltus::ControllerCommand cmd = limited_command(U, W);
  // Every limit acts at this state: the ankle's and the hip's torques clamped, both ranges.
  saltus::Data data;
  saltus::ControllerOutput out;
  saltus::forward_kinematics(model, data, U, W);
  saltus::controller_torques(model, data, saltus::paper_muscles(), U, W, cmd, out);
  EXPECT_EQ(out.torque_limited, (1u << 1) | (1u << 3));
  EXPECT_EQ(out.range_limited, (1u << 2) | (1u << 3));
  check(model, U, W, cmd, Contact::pinned, "contact, joints limited");
  check(model, U, W, cmd, Contact::flight, "flight, joints limited");
}
