// The controller and the closed loop's automatic-differentiation Jacobian on trees: the arms
// model and an 8-body tree (branches, joints off s) with their default muscles (one toe pair and
// one single-joint pair per joint), in contact and in flight, against central differences of the
// same right-hand side; the default muscles hold any posture with the gravity compensation.
#include <gtest/gtest.h>

#include <cstdio>

#include "../core/test_util.hpp"
#include "saltus/control/jacobian.hpp"

namespace {

using saltus::Contact;

template <typename T>
class TreeController : public ::testing::Test {};
using Sizes = ::testing::Types<std::integral_constant<int, 6>, std::integral_constant<int, 8>>;
TYPED_TEST_SUITE(TreeController, Sizes);

/// The arms model for N = 6, a tree with branches otherwise.
template <int N>
saltus::Model tree_model() {
  if constexpr (N == 6)
    return saltus::hemami_wyman_2012_arms();
  else
    return saltus_test::make_tree<N>();
}

/// The simulator's right-hand side: in contact the toe is pinned first, then
/// dy/dt = [configuration_rates; closed_loop_dynamics].
template <int N>
Eigen::Matrix<double, 2 * (3 + 3 * N), 1> rhs(const saltus::Model& model,
                                              const saltus::ControllerPlanTpl<N>& plan,
                                              const Eigen::Matrix<double, 2 * (3 + 3 * N), 1>& y,
                                              Contact contact) {
  constexpr int D = 3 + 3 * N;
  saltus::DataTpl<double, N> data;
  saltus::ControllerOutputTpl<double, N> out;
  saltus::VectorU<double, N> U = y.template head<D>(), W = y.template tail<D>();
  if (contact == Contact::pinned) saltus::pin_toe(model, U, W);
  Eigen::Matrix<double, 2 * D, 1> f;
  f.template head<D>() = saltus::configuration_rates<double, N>(U, W);
  f.template tail<D>() = saltus::closed_loop_dynamics(model, data, plan, U, W, contact, out);
  return f;
}

/// A command with every term on: gravity compensation (pinned), a posture away from the state,
/// and a feed-forward on every pair and axis.
template <int N>
saltus::ControllerCommand general_command(saltus_test::StateGen& gen) {
  saltus::ControllerCommand cmd;
  cmd.gain_scale = 0.8;
  cmd.desired.resize(3, N);
  for (int i = 0; i < N; ++i)
    for (int c = 0; c < 3; ++c) cmd.desired(c, i) = gen.uniform(-0.3, 0.3);
  cmd.feedforward.resize(3, N);
  for (int k = 0; k < N; ++k)
    for (int c = 0; c < 3; ++c) cmd.feedforward(c, k) = gen.uniform(-20, 20);
  return cmd;
}

TYPED_TEST(TreeController, DefaultMusclesHaveOnePairPerJointAndThePairsOfTheJoints) {
  constexpr int N = TypeParam::value;
  const saltus::Model model = tree_model<N>();
  const auto m = saltus::default_muscles<N>(model);
  EXPECT_EQ(m.pairs(), N);
  EXPECT_EQ(m.names[0], "toes");
  for (int c = 1; c < N; ++c) {
    EXPECT_EQ(m.names[c], model.joint_name(c));
    EXPECT_EQ(m.E[1](c, c), 1.0);
    EXPECT_EQ(m.E[1](model.bodies[c].parent, c), -1.0);
    EXPECT_EQ(m.E[1].col(c).sum(), 0.0) << "internal";
    EXPECT_GE(m.gain[1](c), 1.0);
  }
  EXPECT_TRUE(m.is_external(1, 0));
  // the single-joint block is invertible
  EXPECT_GT(std::abs(m.single_joint_block(1).determinant()), 0.5);
  EXPECT_THROW(saltus::default_muscles<N>(saltus_test::make_chain<4>()), std::invalid_argument);
}

TYPED_TEST(TreeController, GravityCompensationAndTheDefaultMusclesHoldAPosture) {
  constexpr int N = TypeParam::value;
  const saltus::Model model = tree_model<N>();
  saltus_test::StateGen gen(77u);
  saltus::VectorU<double, N> U = gen.template U<N>(), W = saltus::VectorU<double, N>::Zero();
  saltus::pin_toe(model, U, W);
  saltus::ControllerCommand cmd;
  cmd.desired.resize(3, N);
  for (int i = 0; i < N; ++i) cmd.desired.col(i) = U.template segment<3>(3 + 3 * i);
  const saltus::ControllerPlanTpl<N> plan(saltus::default_muscles<N>(model), cmd);
  saltus::DataTpl<double, N> data;
  saltus::ControllerOutputTpl<double, N> out;
  saltus::closed_loop_dynamics(model, data, plan, U, W, Contact::pinned, out);
  EXPECT_LT(data.Wdot.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(data.Gamma1.z(), model.weight(), 1e-9);
  // Away from the posture the pairs push back: the feedback torques oppose the offset.
  saltus::VectorU<double, N> Up = U;
  Up(3 + 3 * (N - 1) + saltus::kPitch) += 0.1;
  saltus::forward_kinematics(model, data, Up, W);
  saltus::controller_torques(model, data, plan, Up, W, out);
  EXPECT_LT(out.u(saltus::kPitch, N - 1), 0.0);
}

TYPED_TEST(TreeController, ClosedLoopJacobianMatchesFiniteDifferences) {
  constexpr int N = TypeParam::value;
  constexpr int D = 3 + 3 * N, S = 2 * D;
  using State = Eigen::Matrix<double, S, 1>;
  const saltus::Model model = tree_model<N>();
  saltus_test::StateGen gen(31u + N);
  const saltus::ControllerPlanTpl<N> plan(saltus::default_muscles<N>(model),
                                          general_command<N>(gen));
  auto ws = std::make_unique<saltus::ClosedLoopJacobianWorkspace<N>>(model);
  auto J = std::make_unique<saltus::ClosedLoopJacobian<N>>();
  auto Jfd = std::make_unique<saltus::ClosedLoopJacobian<N>>();
  for (const Contact contact : {Contact::pinned, Contact::flight}) {
    saltus::VectorU<double, N> U = gen.template U<N>(), W = gen.template W<N>();
    if (contact == Contact::pinned) saltus::pin_toe(model, U, W);
    State y;
    y << U, W;
    saltus::closed_loop_jacobian(*ws, plan, U, W, contact, *J);
    EXPECT_EIGEN_NEAR(ws->f, rhs<N>(model, plan, y, contact), 1e-12 * ws->f.cwiseAbs().maxCoeff());
    for (int j = 0; j < S; ++j) {
      State yp = y, ym = y;
      const double h = 1e-6 * std::max(1.0, std::abs(y(j)));
      yp(j) += h;
      ym(j) -= h;
      Jfd->col(j) = (rhs<N>(model, plan, yp, contact) - rhs<N>(model, plan, ym, contact)) / (2 * h);
    }
    const double err = (*J - *Jfd).cwiseAbs().maxCoeff() / Jfd->cwiseAbs().maxCoeff();
    std::printf("N = %d, %s: max |J_ad - J_fd| / max |J_fd| = %.2g\n", N,
                contact == Contact::pinned ? "contact" : "flight", err);
    EXPECT_LT(err, 1e-6);
  }
}

}  // namespace
