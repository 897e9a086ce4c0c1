// The same invariants for chains of N = 2, 3, 6 and 8 bodies with distinct parameters:
// M = Ha' J Ha, the free-body equations (contact and flight) and energy conservation in contact.
#include <gtest/gtest.h>

#include <cstdio>
#include <type_traits>

#include "test_util.hpp"

namespace {

template <typename T>
class Chain : public ::testing::Test {};

using Sizes = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>,
                               std::integral_constant<int, 6>, std::integral_constant<int, 8>>;
TYPED_TEST_SUITE(Chain, Sizes);

TYPED_TEST(Chain, ModelIsValidAndDistinct) {
  constexpr int N = TypeParam::value;
  const auto model = saltus_test::make_chain<N>(100 + N);
  EXPECT_TRUE(saltus::validate(model).empty());
  for (int i = 1; i < N; ++i) {
    EXPECT_NE(model.bodies[i].mass, model.bodies[0].mass);
    EXPECT_NE(model.bodies[i].inertia, model.bodies[0].inertia);
    EXPECT_NE(model.bodies[i].s, model.bodies[0].s);
  }
}

TYPED_TEST(Chain, MassMatrixEqualsDenseHaTransposeJHa) {
  constexpr int N = TypeParam::value;
  const auto model = saltus_test::make_chain<N>(100 + N);
  saltus::DataTpl<double, N> data;
  Eigen::Matrix<double, 6 * N, 1> jd;
  for (int i = 0; i < N; ++i) {
    jd.template segment<3>(3 * i).setConstant(model.bodies[i].mass);
    jd.template segment<3>(3 * N + 3 * i) = model.bodies[i].inertia;
  }
  const Eigen::Matrix<double, 6 * N, 6 * N> J = jd.asDiagonal();
  saltus_test::StateGen gen(200 + N);
  for (int k = 0; k < 5; ++k) {
    const auto U = gen.template U<N>();
    const auto W = gen.template W<N>();
    saltus::forward_kinematics(model, data, U, W);
    const auto Ha = saltus::Ha_matrix(model, data);
    const Eigen::Matrix<double, 3 + 3 * N, 3 + 3 * N> dense = Ha.transpose() * J * Ha;
    const auto& M = saltus::mass_matrix(model, data);
    EXPECT_EIGEN_NEAR(M, dense, 1e-12);
    EXPECT_NEAR(0.5 * W.dot(M * W), saltus::kinetic_energy(model, data),
                1e-12 * saltus::kinetic_energy(model, data));
    // Ha W against FD of eq. 8 positions (translational part)
    const auto dU = saltus::configuration_rates<double, N>(U, W);
    const Eigen::Matrix<double, 3 * N, 1> fd = saltus_test::fd1(
        [&](double t) {
          return Eigen::Matrix<double, 3 * N, 1>(
              saltus_test::ref_pose<N>(model, saltus_test::VecU<N>(U + t * dU)).stacked());
        },
        1e-3);
    const Eigen::Matrix<double, 3 * N, 1> an = (Ha * W).template head<3 * N>();
    EXPECT_EIGEN_NEAR(an, fd, 1e-9);
  }
}

TYPED_TEST(Chain, FreeBodyEquationsHold) {
  constexpr int N = TypeParam::value;
  const auto model = saltus_test::make_chain<N>(100 + N);
  saltus::DataTpl<double, N> data;
  saltus_test::StateGen gen(300 + N);
  std::array<double, 2> worst{0, 0};
  for (saltus::Contact contact : {saltus::Contact::pinned, saltus::Contact::flight}) {
    for (int k = 0; k < 5; ++k) {
      auto U = gen.template U<N>();
      auto W = gen.template W<N>();
      if (contact == saltus::Contact::pinned) saltus::pin_toe(model, U, W);
      const auto Ni = gen.template torques<N>(10.0);
      saltus::forward_dynamics(model, data, U, W, Ni, contact);
      if (contact == saltus::Contact::pinned) {
        EXPECT_EIGEN_NEAR(Eigen::Vector3d(saltus::Hd_matrix(model, data).transpose() * data.Wdot),
                          saltus::He_vector(model, data), 1e-10);
      } else {
        EXPECT_EIGEN_NEAR(data.Gamma1, Eigen::Vector3d::Zero(), 0.0);
      }
      saltus::joint_forces(model, data);
      const auto r = saltus_test::free_body_residuals<N>(model, data, Ni);
      EXPECT_LT(r[0], 1e-9);
      EXPECT_LT(r[1], 1e-9);
      worst = {std::max(worst[0], r[0]), std::max(worst[1], r[1])};
    }
  }
  std::printf("N = %d: max free-body residual %.3g N, %.3g N m\n", N, worst[0], worst[1]);
}

TYPED_TEST(Chain, EnergyIsConservedInContact) {
  constexpr int N = TypeParam::value;
  using Vec = saltus_test::VecU<N>;
  const auto model = saltus_test::make_chain<N>(100 + N);
  saltus::DataTpl<double, N> data;
  saltus_test::StateGen gen(400 + N);
  Vec U = gen.template U<N>();
  Vec W = gen.template W<N>(1.0);
  saltus::pin_toe(model, U, W);
  auto accel = [&](const Vec& u, const Vec& w) {
    return Vec(saltus::forward_dynamics(model, data, u, w, saltus::LinkTorques<double, N>::Zero(),
                                        saltus::Contact::pinned));
  };
  const double E0 = saltus_test::ref_energy<N>(model, U, W);
  const Vec U0 = U;
  double drift = 0, toe = 0, reg = 1;
  for (int k = 0; k < 3000; ++k) {  // 0.3 s
    saltus_test::rk4_step<N>(U, W, 1e-4, accel);
    drift = std::max(drift, std::abs(saltus_test::ref_energy<N>(model, U, W) - E0) / std::abs(E0));
    toe = std::max(toe, saltus_test::ref_pose<N>(model, U).toe.norm());
    for (int i = 0; i < N; ++i)
      reg = std::min(reg, saltus::attitude_regularity(U.template segment<3>(3 + 3 * i)));
  }
  std::printf(
      "N = %d: E0 = %.4g J, rel energy drift %.3g, toe drift %.3g m, |q - q0| = %.3g, "
      "min |cos roll| %.3f\n",
      N, E0, drift, toe, (U - U0).norm(), reg);
  EXPECT_GT((U - U0).norm(), 0.1);
  EXPECT_GT(reg, 0.05);
  EXPECT_LT(drift, 1e-8);
  EXPECT_LT(toe, 1e-8);
}

}  // namespace
