// Contact (toe pinned) and flight dynamics: the constraint, the free-body equations with the
// recovered joint forces, a held static posture and the flight CoG acceleration.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace {

constexpr int N = 4;
using Vec = saltus_test::VecU<N>;
using Torques = saltus::LinkTorques<double, N>;
using Eigen::Vector3d;

const saltus::Model kModel = saltus::hemami_wyman_2012();

struct Case {
  std::string name;
  Vec U, W;
  Torques Ni;
};

/// General states with the toe pinned (pin_toe overwrites X_1, V_1 only).
std::vector<Case> pinned_cases() {
  std::vector<Case> out;
  saltus_test::StateGen gen(23);
  Torques t0;
  t0 << 3.1, -7.4, 12.0, -0.6, 1.9, 4.4, -2.2, 0.5, -8.8, 6.3, -1.7, 2.5;
  out.push_back({"general", saltus_test::general_U4(), saltus_test::general_W4(), t0});
  out.push_back(
      {"general-no-torque", saltus_test::general_U4(), saltus_test::general_W4(), Torques::Zero()});
  for (int k = 0; k < 8; ++k)
    out.push_back({"random" + std::to_string(k), gen.U<N>(), gen.W<N>(3.0), gen.torques<N>(40)});
  for (auto& c : out) saltus::pin_toe(kModel, c.U, c.W);
  return out;
}

TEST(ContactDynamics, ToeAccelerationIsZero) {
  saltus::Data data;
  double worst_fd = 0;
  for (const Case& c : pinned_cases()) {
    ASSERT_LT(saltus_test::ref_pose<N>(kModel, c.U).toe.norm(), 1e-15);
    ASSERT_LT(saltus_test::ref_toe_velocity<N>(kModel, c.U, c.W).norm(), 1e-15);
    const Vec Wdot =
        saltus::forward_dynamics(kModel, data, c.U, c.W, c.Ni, saltus::Contact::pinned);
    const auto Hd = saltus::Hd_matrix(kModel, data);
    EXPECT_EIGEN_NEAR(Vector3d(Hd.transpose() * Wdot), saltus::He_vector(kModel, data), 1e-11)
        << c.name;
    // finite differences of the (reference) toe velocity along U(t), W(t) = W + t Wdot
    const Vector3d fd = saltus_test::fd1(
        [&](double t) {
          const Vec Ut = saltus_test::integrate_prescribed<N>(c.U, c.W, Wdot, t);
          return Vector3d(saltus_test::ref_toe_velocity<N>(kModel, Ut, Vec(c.W + t * Wdot)));
        },
        5e-5);  // the foot's angular acceleration reaches ~1e3 rad/s^2: keep h small
    EXPECT_LT(fd.norm(), 1e-8) << c.name;
    worst_fd = std::max(worst_fd, fd.norm());
    // second differences of the toe position along the same motion
    const Vector3d fd2 = saltus_test::fd2(
        [&](double t) {
          return Vector3d(saltus_test::ref_pose<N>(
                              kModel, saltus_test::integrate_prescribed<N>(c.U, c.W, Wdot, t))
                              .toe);
        },
        4e-4);
    EXPECT_LT(fd2.norm(), 1e-7) << c.name;
  }
  std::printf("contact: max |d/dt toe velocity| by FD = %.3g m/s^2\n", worst_fd);
}

// The 18 x 18 system [M, -Hd; Hd', 0][Wdot; Gamma_1] = [rhs; He], solved densely here.
TEST(ContactDynamics, MatchesTheDenseSaddlePointSystem) {
  saltus::Data data;
  for (const Case& c : pinned_cases()) {
    const Vec Wdot =
        saltus::forward_dynamics(kModel, data, c.U, c.W, c.Ni, saltus::Contact::pinned);
    const Vector3d G1 = data.Gamma1;
    Eigen::Matrix<double, 18, 18> K = Eigen::Matrix<double, 18, 18>::Zero();
    const auto Hd = saltus::Hd_matrix(kModel, data);
    K.topLeftCorner<15, 15>() = data.M;
    K.topRightCorner<15, 3>() = -Hd;
    K.bottomLeftCorner<3, 15>() = Hd.transpose();
    Eigen::Matrix<double, 18, 1> b;
    b << data.rhs, saltus::He_vector(kModel, data);
    const Eigen::Matrix<double, 18, 1> x = K.fullPivLu().solve(b);
    EXPECT_EIGEN_NEAR(Wdot, x.head<15>(), 1e-9) << c.name;
    EXPECT_EIGEN_NEAR(G1, x.tail<3>(), 1e-8) << c.name;
  }
}

TEST(ContactDynamics, FreeBodyEquationsHoldWithTheJointForces) {
  saltus::Data data;
  std::array<double, 2> worst{0, 0};
  for (const Case& c : pinned_cases()) {
    saltus::forward_dynamics(kModel, data, c.U, c.W, c.Ni, saltus::Contact::pinned);
    saltus::joint_forces(kModel, data);
    EXPECT_EIGEN_NEAR(data.Gamma[0], data.Gamma1, 0.0);
    EXPECT_GT(data.Gamma1.norm(), 10.0) << c.name;  // a real contact force
    const auto r = saltus_test::free_body_residuals<N>(kModel, data, c.Ni);
    EXPECT_LT(r[0], 1e-9) << c.name;
    EXPECT_LT(r[1], 1e-9) << c.name;
    worst = {std::max(worst[0], r[0]), std::max(worst[1], r[1])};
    // data.accel holds the CoG accelerations
    const Eigen::Matrix<double, 6 * N, 1> acc =
        saltus::Ha_matrix(kModel, data) * data.Wdot + saltus::Hb_vector(data);
    for (int i = 0; i < N; ++i) EXPECT_EIGEN_NEAR(data.accel[i], acc.segment<3>(3 * i), 1e-12);
  }
  std::printf("contact: max free-body residual %.3g N (translation), %.3g N m (rotation)\n",
              worst[0], worst[1]);
}

// Hold a general 3-D posture at rest with the statics torques computed here from the free-body
// equations (Gamma_1 = weight up, Gamma_{i+1} = Gamma_i + m_i g): nothing moves and the contact
// force is the weight.
TEST(ContactDynamics, HeldPostureCarriesTheWeight) {
  saltus::Data data;
  saltus_test::StateGen gen(29);
  std::vector<Vec> postures = {saltus_test::general_U4(), saltus::pinned_pitch_posture<4>(
                                                              kModel, saltus::paper_squat_pitch())};
  for (int k = 0; k < 4; ++k) postures.push_back(gen.U<N>());
  for (Vec U : postures) {
    Vec W = Vec::Zero();
    saltus::pin_toe(kModel, U, W);
    const auto p = saltus_test::ref_pose<N>(kModel, U);
    std::array<Vector3d, N + 1> G;
    G[0] = Vector3d(0, 0, 70.0 * 9.81);
    for (int i = 0; i < N; ++i) G[i + 1] = G[i] + kModel.bodies[i].mass * Vector3d(0, 0, -9.81);
    G[N] = Vector3d::Zero();  // (already ~0 by the weight balance)
    Torques Nc;
    for (int i = 0; i < N; ++i)
      Nc.col(i) = -kModel.bodies[i].r.cross(p.A[i].transpose() * G[i]) +
                  kModel.bodies[i].s.cross(p.A[i].transpose() * G[i + 1]);
    const Vec Wdot = saltus::forward_dynamics(kModel, data, U, W, Nc, saltus::Contact::pinned);
    EXPECT_LT(Wdot.cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_EIGEN_NEAR(data.Gamma1, Vector3d(0, 0, 686.7), 1e-9);
    EXPECT_NEAR(data.Gamma1.z(), kModel.weight(), 1e-9);
    saltus::joint_forces(kModel, data);
    for (int i = 0; i < N; ++i) EXPECT_EIGEN_NEAR(data.Gamma[i], G[i], 1e-9) << "Gamma_" << i + 1;
    // without the torques the posture falls
    saltus::forward_dynamics(kModel, data, U, W, Torques::Zero(), saltus::Contact::pinned);
    EXPECT_GT(data.Wdot.cwiseAbs().maxCoeff(), 0.5);
  }
}

TEST(FlightDynamics, NoContactForceAndTheCoGFalls) {
  saltus::Data data;
  saltus_test::StateGen gen(31);
  std::vector<Case> cs = pinned_cases();
  for (int k = 0; k < 4; ++k)
    cs.push_back({"free" + std::to_string(k), gen.U<N>(), gen.W<N>(3.0), gen.torques<N>(40)});
  std::array<double, 2> worst{0, 0};
  for (const Case& c : cs) {
    saltus::forward_dynamics(kModel, data, c.U, c.W, c.Ni, saltus::Contact::flight);
    EXPECT_EIGEN_NEAR(data.Gamma1, Vector3d::Zero(), 0.0);
    const Eigen::Matrix<double, 6 * N, 1> acc =
        saltus::Ha_matrix(kModel, data) * data.Wdot + saltus::Hb_vector(data);
    Vector3d com_acc = Vector3d::Zero();
    for (int i = 0; i < N; ++i) com_acc += kModel.bodies[i].mass * acc.segment<3>(3 * i);
    com_acc /= 70.0;
    EXPECT_EIGEN_NEAR(com_acc, Vector3d(0, 0, -9.81), 1e-12) << c.name;
    saltus::joint_forces(kModel, data);
    const auto r = saltus_test::free_body_residuals<N>(kModel, data, c.Ni);
    EXPECT_LT(r[0], 1e-9) << c.name;
    EXPECT_LT(r[1], 1e-9) << c.name;
    worst = {std::max(worst[0], r[0]), std::max(worst[1], r[1])};
  }
  std::printf("flight: max free-body residual %.3g N, %.3g N m\n", worst[0], worst[1]);
}

}  // namespace
