// Impulsive energising (section 3.2): Case 1 (torques -> velocities) and Case 2 (velocities ->
// torques) invert each other, the impulse balances momentum, and the paper's Case 2 numbers.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_util.hpp"

namespace {

constexpr int N = 4;
using Vec = saltus_test::VecU<N>;
using Torques = saltus::LinkTorques<double, N>;
using Eigen::Vector3d;

Vector3d ref_linear_momentum(const saltus::Model& model, const Vec& U, const Vec& W) {
  const auto pose = saltus_test::ref_pose<N>(model, U);
  const auto V = saltus_test::ref_velocities<N>(model, pose, W);
  Vector3d p = Vector3d::Zero();
  for (int i = 0; i < N; ++i) p += model.bodies[i].mass * V[i];
  return p;
}

/// Angular momentum about the inertial origin (the toe), from the reference kinematics.
Vector3d ref_angular_momentum_origin(const saltus::Model& model, const Vec& U, const Vec& W) {
  const auto pose = saltus_test::ref_pose<N>(model, U);
  const auto V = saltus_test::ref_velocities<N>(model, pose, W);
  Vector3d h = Vector3d::Zero();
  for (int i = 0; i < N; ++i) {
    const auto& b = model.bodies[i];
    h += b.mass * pose.X[i].cross(V[i]) +
         pose.A[i] * b.inertia.cwiseProduct(Vector3d(W.segment<3>(3 + 3 * i)));
  }
  return h;
}

Eigen::Matrix<double, 12, 1> general_omega_plus() {
  Eigen::Matrix<double, 12, 1> w;
  w << 0.31, 2.70, -0.22, -0.17, -2.70, 0.41, 0.26, 3.6, -0.13, -0.35, -2.70, 0.19;
  return w;
}

TEST(Impulse, Case2ThenCase1RecoversTheVelocitiesIn3D) {
  for (const saltus::Model& model :
       {saltus::hemami_wyman_2012(), saltus::hemami_wyman_2012_physical()}) {
    saltus::Data data;
    Vec U = saltus_test::general_U4(), W_minus = saltus_test::general_W4();
    saltus::pin_toe(model, U, W_minus);
    for (const Vec& Wm : {Vec(Vec::Zero()), W_minus}) {
      const auto c2 = saltus::impulse_from_rates(model, data, U, Wm, general_omega_plus());
      EXPECT_EIGEN_NEAR(c2.W_plus.tail<12>(), general_omega_plus(), 0.0);
      EXPECT_EIGEN_NEAR(c2.dW, Vec(c2.W_plus - Wm), 1e-15);
      const auto c1 = saltus::impulse_from_torques(model, data, U, Wm, c2.Nd);
      EXPECT_EIGEN_NEAR(c1.W_plus, c2.W_plus, 1e-10);  // all 12 Omega components and V_1
      EXPECT_EIGEN_NEAR(c1.Gamma_d, c2.Gamma_d, 1e-10);
      EXPECT_EIGEN_NEAR(c1.dW, c2.dW, 1e-10);
      // the pin holds after the impulse
      EXPECT_LT(saltus_test::ref_toe_velocity<N>(model, U, c2.W_plus).norm(), 1e-14);
      // Gamma_d is the change in total linear momentum
      EXPECT_EIGEN_NEAR(
          c2.Gamma_d,
          Vector3d(ref_linear_momentum(model, U, c2.W_plus) - ref_linear_momentum(model, U, Wm)),
          1e-10);
      // angular impulse about the toe: the link torques (rotated to inertial) change the
      // angular momentum about the origin; Gamma_d acts at the origin and adds nothing
      Vector3d torque_impulse = Vector3d::Zero();
      const auto pose = saltus_test::ref_pose<N>(model, U);
      for (int i = 0; i < N; ++i) torque_impulse += pose.A[i] * c2.Nd.col(i);
      EXPECT_EIGEN_NEAR(Vector3d(ref_angular_momentum_origin(model, U, c2.W_plus) -
                                 ref_angular_momentum_origin(model, U, Wm)),
                        torque_impulse, 1e-10);
    }
  }
}

TEST(Impulse, Case1ThenCase2RecoversTheTorques) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  saltus_test::StateGen gen(47);
  for (int k = 0; k < 6; ++k) {
    const Vec U = gen.U<N>();
    const Vec Wm = gen.W<N>(1.0);  // not pinned: Case 1 makes W_plus pinned anyway
    const Torques Nd = gen.torques<N>(60.0);
    const auto c1 = saltus::impulse_from_torques(model, data, U, Wm, Nd);
    EXPECT_LT(saltus_test::ref_toe_velocity<N>(model, U, c1.W_plus).norm(), 1e-12);
    // M dW = Nd + Hd Gamma_d, checked densely
    saltus::forward_kinematics(model, data, U, Wm);
    const auto Hd = saltus::Hd_matrix(model, data);
    Vec g = Vec::Zero();
    for (int i = 0; i < N; ++i) g.segment<3>(3 + 3 * i) = Nd.col(i);
    EXPECT_EIGEN_NEAR(Vec(saltus::mass_matrix(model, data) * c1.dW), Vec(g + Hd * c1.Gamma_d),
                      1e-10);
    const Eigen::Matrix<double, 12, 1> omega_plus = c1.W_plus.tail<12>();
    const auto c2 = saltus::impulse_from_rates(model, data, U, Wm, omega_plus);
    EXPECT_EIGEN_NEAR(c2.Nd, Nd, 1e-9);
    EXPECT_EIGEN_NEAR(c2.Gamma_d, c1.Gamma_d, 1e-9);
    EXPECT_EIGEN_NEAR(c2.W_plus, c1.W_plus, 1e-12);
  }
}

// The paper's Case 2 from the exact squat: pitch rates [2.70, -2.70, 3.6, -2.70] rad/s.
TEST(Impulse, PaperCase2Numbers) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  const Vec U = saltus::pinned_pitch_posture<4>(model, saltus::paper_squat_pitch());
  Eigen::Matrix<double, 12, 1> omega = Eigen::Matrix<double, 12, 1>::Zero();
  const double rates[4] = {2.70, -2.70, 3.6, -2.70};
  for (int i = 0; i < N; ++i) omega(3 * i + 1) = rates[i];
  const auto c2 = saltus::impulse_from_rates(model, data, U, Vec::Zero(), omega);

  const Vector3d v1(0.1560, 0, 0.3737), gd(-14.8850, 0, 222.5888);
  const double nd[4] = {59.6840, -84.1700, 74.9272, -45.9776};
  std::printf("foot CoG velocity  %9.4f %9.4f %9.4f   (paper %9.4f %9.4f %9.4f)\n", c2.W_plus(0),
              c2.W_plus(1), c2.W_plus(2), v1(0), v1(1), v1(2));
  std::printf("Gamma_d            %9.4f %9.4f %9.4f   (paper %9.4f %9.4f %9.4f)\n", c2.Gamma_d(0),
              c2.Gamma_d(1), c2.Gamma_d(2), gd(0), gd(1), gd(2));
  std::printf("Nd pitch           %9.4f %9.4f %9.4f %9.4f (paper %9.4f %9.4f %9.4f %9.4f)\n",
              c2.Nd(1, 0), c2.Nd(1, 1), c2.Nd(1, 2), c2.Nd(1, 3), nd[0], nd[1], nd[2], nd[3]);
  for (int k : {0, 2}) {
    EXPECT_LT(saltus_test::rel_err(c2.W_plus(k), v1(k)), 0.015) << "V_1 " << k;
    EXPECT_LT(saltus_test::rel_err(c2.Gamma_d(k), gd(k)), 0.015) << "Gamma_d " << k;
  }
  EXPECT_NEAR(c2.W_plus(1), 0.0, 1e-9);
  EXPECT_NEAR(c2.Gamma_d(1), 0.0, 1e-9);
  for (int i = 0; i < N; ++i) {
    EXPECT_LT(saltus_test::rel_err(c2.Nd(1, i), nd[i]), 0.015) << "Nd " << i + 1;
    EXPECT_NEAR(c2.Nd(0, i), 0.0, 1e-9);
    EXPECT_NEAR(c2.Nd(2, i), 0.0, 1e-9);
  }
  // foot CoG velocity by hand: V_1 = -A_1 (Omega_1 x r_1) = 0.405 (cos p, 0, -sin p)
  const double p = saltus::paper_squat_pitch()(0);
  EXPECT_EIGEN_NEAR(c2.W_plus.head<3>(), Vector3d(0.405 * std::cos(p), 0, -0.405 * std::sin(p)),
                    1e-14);
  // the pin, and Gamma_d = total linear momentum after the impulse (from rest)
  EXPECT_LT(saltus_test::ref_toe_velocity<N>(model, U, c2.W_plus).norm(), 1e-15);
  EXPECT_EIGEN_NEAR(c2.Gamma_d, ref_linear_momentum(model, U, c2.W_plus), 1e-10);
  saltus::forward_kinematics(model, data, U, c2.W_plus);
  EXPECT_EIGEN_NEAR(c2.Gamma_d, saltus::linear_momentum(model, data), 1e-10);
  // Hd' W_plus = 0
  EXPECT_EIGEN_NEAR(Vector3d(saltus::Hd_matrix(model, data).transpose() * c2.W_plus),
                    Vector3d::Zero(), 1e-15);
  // and Case 1 from the paper's Nd (pitch only) comes back to the same rates
  const auto c1 = saltus::impulse_from_torques(model, data, U, Vec::Zero(), c2.Nd);
  EXPECT_EIGEN_NEAR(c1.W_plus, c2.W_plus, 1e-10);
}

}  // namespace
