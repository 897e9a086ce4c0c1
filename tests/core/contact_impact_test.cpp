// Impacts on the rigid ground (impact.hpp) on a chain, the paper's body with arms and a 12-body
// tree: the touching point stops (or rebounds by e), the momentum no ground impulse acts on is
// conserved (the angular momentum about a single touching point), the energy lost is the
// velocity jump's and never negative, a finite friction cone gives a sliding impact along the
// post-impact slip, a flat landing is one complementary impact at both points, a rising point takes
// no impulse, and random impacts never add energy.
#include <gtest/gtest.h>

#include "saltus/core/impact.hpp"
#include "test_util.hpp"

namespace {

using Eigen::Vector3d;
using saltus::ContactMode;
using saltus::GroundPoint;
using Outcome = saltus::ContactModeChoice::Outcome;

template <typename T>
class ContactImpact : public ::testing::Test {};
using Sizes = ::testing::Types<std::integral_constant<int, 4>, std::integral_constant<int, 6>,
                               std::integral_constant<int, 12>>;
TYPED_TEST_SUITE(ContactImpact, Sizes);

template <int N>
struct Setup {
  saltus::Model model = saltus_test::test_model<N>();
  saltus_test::StateGen gen{777u + N};
  saltus::DataTpl<double, N> data;
  GroundPoint toe{0, model.bodies[0].r};
  GroundPoint heel{0, model.bodies[0].r + Vector3d(-0.15, 0.0, 0.04)};

  /// A state whose toe moves down at `vz` with horizontal velocity vh (the rates random).
  std::pair<saltus::VectorU<double, N>, saltus::VectorU<double, N>> falling(double vz,
                                                                            const Vector3d& vh) {
    const auto U = gen.template U<N>();
    auto W = gen.template W<N>(1.0);
    saltus::forward_kinematics(model, data, U, W);
    W.template head<3>() += Vector3d(vh.x(), vh.y(), vz) - velocity(toe);
    return {U, W};
  }
  Vector3d velocity(const GroundPoint& p) const {
    return saltus::point_velocity(data, p.body, p.position);
  }
};

TYPED_TEST(ContactImpact, AnInelasticImpactStopsThePointAndKeepsTheMomentAboutIt) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  for (int trial = 0; trial < 4; ++trial) {
    const auto [U, W] = s.falling(-1.5, Vector3d(0.3, -0.1, 0));
    saltus::forward_kinematics(s.model, s.data, U, W);
    const Vector3d P = saltus::point_position(s.data, 0, s.toe.position);
    const Vector3d H_minus = saltus::angular_momentum(s.model, s.data, P);
    const double ke_minus = saltus::kinetic_energy(s.model, s.data);
    const auto imp =
        saltus::contact_impact(s.model, s.data, U, W, std::span(&s.toe, 1), saltus::ImpactLaw{});
    ASSERT_EQ(imp.outcome, Outcome::unique);
    EXPECT_EQ(imp.modes[0], ContactMode::stick);
    saltus::forward_kinematics(s.model, s.data, U, imp.W_plus);
    EXPECT_EIGEN_NEAR(s.velocity(s.toe), Vector3d::Zero(), 1e-12);
    EXPECT_EIGEN_NEAR(saltus::angular_momentum(s.model, s.data, P), H_minus, 1e-10);
    // The linear momentum changes by the impulse.
    const Vector3d p_plus = saltus::linear_momentum(s.model, s.data);
    saltus::DataTpl<double, N> before;
    saltus::forward_kinematics(s.model, before, U, W);
    EXPECT_EIGEN_NEAR(Vector3d(p_plus - saltus::linear_momentum(s.model, before)), imp.impulse[0],
                      1e-10);
    // The energy lost: KE- - KE+ = dW' M dW / 2 for a sticking inelastic impact, and > 0.
    const double ke_plus = saltus::kinetic_energy(s.model, s.data);
    EXPECT_NEAR(imp.energy_lost, ke_minus - ke_plus, 1e-10);
    saltus::forward_kinematics(s.model, s.data, U, W);
    saltus::mass_matrix(s.model, s.data);
    EXPECT_NEAR(imp.energy_lost, 0.5 * imp.dW.dot(s.data.M * imp.dW), 1e-10);
    EXPECT_GT(imp.energy_lost, 0.0);
    EXPECT_GT(imp.impulse[0].z(), 0.0);
  }
}

TYPED_TEST(ContactImpact, RestitutionReversesTheVelocityByE) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const auto [U, W] = s.falling(-2.0, Vector3d(0.2, 0.1, 0));
  saltus::forward_kinematics(s.model, s.data, U, W);
  const Vector3d v_minus = s.velocity(s.toe);
  double lost_before = std::numeric_limits<double>::infinity();
  for (double e : {0.0, 0.3, 0.7, 1.0}) {
    const auto imp = saltus::contact_impact(s.model, s.data, U, W, std::span(&s.toe, 1),
                                            saltus::ImpactLaw{std::nullopt, e});
    saltus::forward_kinematics(s.model, s.data, U, imp.W_plus);
    EXPECT_EIGEN_NEAR(s.velocity(s.toe), Vector3d(-e * v_minus), 1e-12);
    EXPECT_GE(imp.energy_lost, -1e-12);
    EXPECT_LT(imp.energy_lost, lost_before);  // less is lost the more it rebounds
    lost_before = imp.energy_lost;
  }
  EXPECT_NEAR(lost_before, 0.0, 1e-10);  // e = 1 (with sticking friction) keeps the energy
}

TYPED_TEST(ContactImpact, BeyondTheConeTheImpactSlides) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const double mu = 0.3;
  int checked = 0;
  for (int trial = 0; trial < 20 && checked < 4; ++trial) {
    const auto [U, W] = s.falling(-1.0, Vector3d(2.5, 0.8, 0));
    // States where sticking would take an impulse outside the cone (with unbounded friction a
    // state can also have no sticking impact, when stopping the slip would need a pull).
    const auto stuck =
        saltus::contact_impact(s.model, s.data, U, W, std::span(&s.toe, 1), saltus::ImpactLaw{});
    if (stuck.outcome != Outcome::unique || stuck.modes[0] != ContactMode::stick) continue;
    if (stuck.impulse[0].template head<2>().norm() <= mu * stuck.impulse[0].z()) continue;
    ++checked;
    const auto imp = saltus::contact_impact(s.model, s.data, U, W, std::span(&s.toe, 1),
                                            saltus::ImpactLaw{mu, 0.0});
    ASSERT_EQ(imp.outcome, Outcome::unique) << "trial " << trial;
    EXPECT_EQ(imp.modes[0], ContactMode::slide);
    saltus::forward_kinematics(s.model, s.data, U, imp.W_plus);
    const Vector3d v = s.velocity(s.toe);
    const Vector3d L = imp.impulse[0];
    EXPECT_NEAR(v.z(), 0.0, 1e-12);
    EXPECT_GT(L.z(), 0.0);
    EXPECT_NEAR(L.template head<2>().norm(), mu * L.z(), 1e-10);
    // The friction impulse opposes the slip that remains.
    EXPECT_NEAR(L.template head<2>().normalized().dot(v.template head<2>().normalized()), -1.0,
                1e-9);
    EXPECT_GT(imp.energy_lost, 0.0);
    EXPECT_LT(imp.energy_lost, stuck.energy_lost);
  }
  EXPECT_GE(checked, 2);
}

TYPED_TEST(ContactImpact, AFlatLandingIsOneImpactAtBothPoints) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const auto U = s.gen.template U<N>();
  saltus::forward_kinematics(s.model, s.data, U, saltus::VectorU<double, N>::Zero());
  // A heel 0.15 m behind the toe at its height, and the body falling without turning.
  GroundPoint heel = s.toe;
  heel.position += s.data.A[0].transpose() * Vector3d(-0.15, 0, 0);
  const std::array<GroundPoint, 2> feet{s.toe, heel};
  saltus::VectorU<double, N> W = saltus::VectorU<double, N>::Zero();
  W.template head<3>() = Vector3d(0, 0, -1.2);
  const auto imp = saltus::contact_impact(s.model, s.data, U, W, feet, saltus::ImpactLaw{0.8});
  ASSERT_EQ(imp.outcome, Outcome::unique);
  saltus::forward_kinematics(s.model, s.data, U, imp.W_plus);
  // Complementary at each point: v_z+ >= 0, Lambda_z >= 0, v_z+ Lambda_z = 0; and one impact
  // for both (which point leaves depends on the body above the foot).
  int pressed = 0;
  for (int c = 0; c < 2; ++c) {
    const double vz = s.velocity(feet[c]).z(), Lz = imp.impulse[c].z();
    EXPECT_GE(vz, -1e-12);
    EXPECT_GE(Lz, -1e-12);
    EXPECT_NEAR(vz * Lz, 0.0, 1e-12);
    EXPECT_EQ(imp.modes[c] == ContactMode::free, Lz == 0.0);
    pressed += Lz > 0;
  }
  EXPECT_GE(pressed, 1);
  EXPECT_NEAR(
      (imp.impulse[0] + imp.impulse[1]).z(),
      s.model.total_mass() * saltus::com_velocity(s.model, s.data).z() + s.model.total_mass() * 1.2,
      1e-10);
  EXPECT_GT(imp.energy_lost, 0.0);
}

TYPED_TEST(ContactImpact, ARisingPointTakesNoImpulse) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const auto [U, W] = s.falling(0.5, Vector3d(0.1, 0, 0));
  const auto imp =
      saltus::contact_impact(s.model, s.data, U, W, std::span(&s.toe, 1), saltus::ImpactLaw{0.8});
  ASSERT_EQ(imp.outcome, Outcome::unique);
  EXPECT_EQ(imp.modes[0], ContactMode::free);
  EXPECT_EIGEN_NEAR(imp.W_plus, W, 0.0);
  EXPECT_EQ(imp.energy_lost, 0.0);
}

TYPED_TEST(ContactImpact, RandomImpactsNeverAddEnergy) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const std::array<GroundPoint, 2> feet{s.toe, s.heel};
  int unique = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto U = s.gen.template U<N>();
    const auto W = s.gen.template W<N>(3.0);
    const double mu = s.gen.uniform(0.05, 1.5), e = s.gen.uniform(0.0, 1.0);
    const auto imp = saltus::contact_impact(s.model, s.data, U, W, feet, saltus::ImpactLaw{mu, e});
    if (imp.outcome != Outcome::unique) continue;
    ++unique;
    EXPECT_GE(imp.energy_lost, -1e-10) << "trial " << trial;
    for (int c = 0; c < 2; ++c) {
      EXPECT_GE(imp.impulse[c].z(), -1e-9);
      EXPECT_LE(imp.impulse[c].template head<2>().norm(), mu * imp.impulse[c].z() + 1e-9);
    }
  }
  EXPECT_GE(unique, 30);
}

TEST(ContactImpactLaw, RestitutionOutsideZeroToOneIsAnError) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::DataTpl<double, 4> data;
  const GroundPoint toe{0, model.bodies[0].r};
  const saltus::VectorU<double, 4> U = saltus::VectorU<double, 4>::Zero(), W = U;
  EXPECT_THROW(saltus::contact_impact(model, data, U, W, std::span(&toe, 1),
                                      saltus::ImpactLaw{std::nullopt, 1.5}),
               std::invalid_argument);
}

}  // namespace
