// The tree algorithms on a chain, the paper's body with arms and a 12-body tree, in general 3-D
// states: kinematics against eq. 8 written independently, Ha and Hb against finite differences,
// M and the generalised forces against the dense Ha' J Ha of reference.hpp, both contact modes
// against the whole eqs. 15-18 system, the free-body equations with the joint forces, passive
// energy and momentum conservation, and the impulses' Case 1 / Case 2 inverses.
#include <gtest/gtest.h>

#include <cstdio>

#include "saltus/control/controller.hpp"
#include "saltus/core/reference.hpp"
#include "test_util.hpp"

namespace {

using Eigen::Vector3d;

template <typename T>
class Tree : public ::testing::Test {};
using Sizes = ::testing::Types<std::integral_constant<int, 4>, std::integral_constant<int, 6>,
                               std::integral_constant<int, 12>>;
TYPED_TEST_SUITE(Tree, Sizes);

template <int N>
struct Setup {
  saltus::Model model = saltus_test::test_model<N>();
  saltus_test::StateGen gen{1234u + N};
};

TYPED_TEST(Tree, ModelsAreValidAndTreesWhereTheyShouldBe) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  EXPECT_NO_THROW(saltus::validate(s.model));
  EXPECT_EQ(s.model.size(), N);
  if (N == 12) {
    EXPECT_FALSE(s.model.is_chain());
  }
  if (N == 6) {  // a chain, but the shoulder is not at the trunk's r
    EXPECT_EQ(s.model.bodies[4].parent, 3);
    EXPECT_EQ(s.model.joint_name(4), "shoulder");
  }
}

TYPED_TEST(Tree, KinematicsMatchEquation8WrittenIndependently) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  for (int trial = 0; trial < 5; ++trial) {
    const auto U = s.gen.template U<N>();
    const auto W = s.gen.template W<N>();
    saltus::forward_kinematics(s.model, data, U, W);
    const auto pose = saltus_test::ref_pose<N>(s.model, U);
    const auto V = saltus_test::ref_velocities<N>(s.model, pose, W);
    for (int i = 0; i < N; ++i) {
      EXPECT_EIGEN_NEAR(data.A[i], pose.A[i], 1e-14);
      EXPECT_EIGEN_NEAR(data.X[i], pose.X[i], 1e-14);
      EXPECT_EIGEN_NEAR(data.V[i], V[i], 1e-13);
    }
    EXPECT_EIGEN_NEAR(saltus::toe_position(s.model, data), pose.toe, 1e-14);
  }
}

TYPED_TEST(Tree, HaAndHbMatchFiniteDifferences) {
  constexpr int N = TypeParam::value;
  using Vec = saltus_test::VecU<N>;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  const Vec U = s.gen.template U<N>(), W = s.gen.template W<N>(), Wd = s.gen.template W<N>(3.0);
  saltus::forward_kinematics(s.model, data, U, W);
  const auto Ha = saltus::Ha_matrix(s.model, data);
  const auto Hb = saltus::Hb_vector(data);
  // Free-body positions along U(t) with dU/dt = B(U) W(t), W(t) = W + t Wdot.
  auto positions = [&](double t) {
    const Vec Ut = saltus_test::integrate_prescribed<N>(U, W, Wd, t, 8);
    return saltus_test::ref_pose<N>(s.model, Ut).stacked();
  };
  const auto v_fd = saltus_test::fd1(positions, 1e-3);
  const auto a_fd = saltus_test::fd2(positions, 1e-3);
  const Eigen::Matrix<double, 6 * N, 1> va = Ha * W, aa = Ha * Wd + Hb;
  EXPECT_EIGEN_NEAR(va.template head<3 * N>(), v_fd, 1e-8);
  EXPECT_EIGEN_NEAR(aa.template head<3 * N>(), a_fd, 1e-6);
  // the rotational rows are the identity on Omega
  EXPECT_EIGEN_NEAR(va.template tail<3 * N>(), W.template tail<3 * N>(), 0.0);
}

TYPED_TEST(Tree, MassMatrixAndForcesEqualTheDenseProjection) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  for (int trial = 0; trial < 5; ++trial) {
    const auto U = s.gen.template U<N>();
    const auto W = s.gen.template W<N>();
    const auto Ni = s.gen.template torques<N>();
    saltus::forward_kinematics(s.model, data, U, W);
    const auto M = saltus::mass_matrix(s.model, data);
    const auto Mref = saltus::reference::mass_matrix<N>(s.model, data);
    EXPECT_EIGEN_NEAR(M, Mref, 1e-12 * Mref.cwiseAbs().maxCoeff());
    const auto rhs = saltus::generalized_forces(s.model, data, Ni);
    const auto rref = saltus::reference::generalized_forces<N>(s.model, data, Ni);
    EXPECT_EIGEN_NEAR(rhs, rref, 1e-12 * rref.cwiseAbs().maxCoeff());
    // the Cholesky factor exists: M is positive definite
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(Mref).info(), Eigen::Success);
  }
}

TYPED_TEST(Tree, BothContactModesSolveTheWholeSystem) {
  constexpr int N = TypeParam::value;
  using Vec = saltus_test::VecU<N>;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  for (const auto contact : {saltus::Contact::pinned, saltus::Contact::flight}) {
    for (int trial = 0; trial < 4; ++trial) {
      Vec U = s.gen.template U<N>(), W = s.gen.template W<N>();
      if (contact == saltus::Contact::pinned) saltus::pin_toe(s.model, U, W);
      const auto Ni = s.gen.template torques<N>();
      const Vec Wd = saltus::forward_dynamics(s.model, data, U, W, Ni, contact);
      const auto [Wref, Gref] = saltus::reference::forward_dynamics<N>(s.model, data, Ni, contact);
      EXPECT_EIGEN_NEAR(Wd, Wref, 1e-9 * std::max(1.0, Wref.cwiseAbs().maxCoeff()));
      EXPECT_EIGEN_NEAR(data.Gamma1, Gref, 1e-9 * std::max(1.0, Gref.norm()));
      // the joint forces satisfy all 6N free-body equations
      saltus::joint_forces(s.model, data);
      const auto r = saltus_test::free_body_residuals<N>(s.model, data, Ni);
      EXPECT_LT(r[0], 1e-9) << "translation";
      EXPECT_LT(r[1], 1e-9) << "rotation";
      if (contact == saltus::Contact::pinned) {
        EXPECT_LT(saltus::toe_acceleration(s.model, data).norm(), 1e-9);
      }
    }
  }
}

TYPED_TEST(Tree, RecursiveAndDenseSolvesAgreeWithTheWholeSystem) {
  // Both of solve_dynamics' algorithms on every model, whichever one solve_dynamics picks for N:
  // dW/dt and Gamma_1 against the pivoted LU of eqs. 15-18, relative to their largest entries.
  constexpr int N = TypeParam::value;
  using Vec = saltus_test::VecU<N>;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  for (const auto contact : {saltus::Contact::pinned, saltus::Contact::flight}) {
    for (int trial = 0; trial < 4; ++trial) {
      Vec U = s.gen.template U<N>(), W = s.gen.template W<N>(3.0);
      if (contact == saltus::Contact::pinned) saltus::pin_toe(s.model, U, W);
      const auto Ni = s.gen.template torques<N>();
      saltus::forward_kinematics(s.model, data, U, W);
      const auto [Wref, Gref] = saltus::reference::forward_dynamics<N>(s.model, data, Ni, contact);
      const double w_scale = Wref.cwiseAbs().maxCoeff();
      const double g_scale = std::max(Gref.norm(), 1.0);  // Gref = 0 in flight
      ASSERT_GT(w_scale, 1.0);
      if (contact == saltus::Contact::pinned) {
        ASSERT_GT(g_scale, 10.0);
      }
      const Vec recursive = saltus::solve_dynamics_recursive(s.model, data, Ni, contact);
      const Vector3d recursive_Gamma1 = data.Gamma1;
      EXPECT_EIGEN_NEAR(recursive, Wref, 1e-12 * w_scale);
      EXPECT_EIGEN_NEAR(recursive_Gamma1, Gref, 1e-12 * g_scale);
      const Vec dense = saltus::solve_dynamics_dense(s.model, data, Ni, contact);
      const Vector3d dense_Gamma1 = data.Gamma1;
      EXPECT_EIGEN_NEAR(dense, Wref, 1e-12 * w_scale);
      EXPECT_EIGEN_NEAR(dense_Gamma1, Gref, 1e-12 * g_scale);
      // solve_dynamics is one of the two, bit for bit: the dense solve below five bodies
      const Vec picked = saltus::solve_dynamics(s.model, data, Ni, contact);
      const bool dense_picked = N < saltus::kRecursiveDynamicsFrom;
      EXPECT_EIGEN_NEAR(picked, dense_picked ? dense : recursive, 0.0);
      EXPECT_EIGEN_NEAR(data.Gamma1, dense_picked ? dense_Gamma1 : recursive_Gamma1, 0.0);
    }
  }
}

TYPED_TEST(Tree, PassiveFlightConservesEnergyAndMomenta) {
  constexpr int N = TypeParam::value;
  using Vec = saltus_test::VecU<N>;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  Vec U = s.gen.template U<N>(), W = s.gen.template W<N>(1.5);
  const saltus::LinkTorques<double, N> zero = saltus::LinkTorques<double, N>::Zero();
  auto accel = [&](const Vec& u, const Vec& w) {
    return Vec(saltus::forward_dynamics(s.model, data, u, w, zero, saltus::Contact::flight));
  };
  auto totals = [&](const Vec& u, const Vec& w) {
    saltus::position_kinematics(s.model, data, u, w);
    const Vector3d c = saltus::center_of_mass(s.model, data);
    return std::make_tuple(
        saltus::kinetic_energy(s.model, data) + saltus::potential_energy(s.model, data),
        Vector3d(saltus::linear_momentum(s.model, data)),
        Vector3d(saltus::angular_momentum(s.model, data, c)));
  };
  const auto [E0, p0, h0] = totals(U, W);
  const double m = s.model.total_mass(), dt = 2e-4;
  double eE = 0, ep = 0, eh = 0;
  for (int k = 1; k <= 1000; ++k) {
    saltus_test::rk4_step<N>(U, W, dt, accel);
    const auto [E, p, h] = totals(U, W);
    eE = std::max(eE, std::abs(E - E0) / std::abs(E0));
    ep = std::max(ep, (p - (p0 + m * s.model.gravity * k * dt)).norm() / p0.norm());
    eh = std::max(eh, (h - h0).norm() / h0.norm());
  }
  std::printf(
      "N = %d: 0.2 s passive flight, energy rel %.2g, momentum rel %.2g, "
      "angular momentum rel %.2g\n",
      N, eE, ep, eh);
  EXPECT_GT(h0.norm(), 0.1);
  EXPECT_LT(eE, 1e-8);
  EXPECT_LT(ep, 1e-10);
  EXPECT_LT(eh, 1e-8);
}

TYPED_TEST(Tree, PassiveContactConservesEnergyAndHoldsThePin) {
  constexpr int N = TypeParam::value;
  using Vec = saltus_test::VecU<N>;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  Vec U = s.gen.template U<N>(), W = s.gen.template W<N>(1.0);
  saltus::pin_toe(s.model, U, W);
  const saltus::LinkTorques<double, N> zero = saltus::LinkTorques<double, N>::Zero();
  auto accel = [&](const Vec& u, const Vec& w) {
    return Vec(saltus::forward_dynamics(s.model, data, u, w, zero, saltus::Contact::pinned));
  };
  const double E0 = saltus_test::ref_energy<N>(s.model, U, W);
  double eE = 0, toe = 0;
  for (int k = 1; k <= 1000; ++k) {
    saltus_test::rk4_step<N>(U, W, 1e-4, accel);
    eE = std::max(eE, std::abs(saltus_test::ref_energy<N>(s.model, U, W) - E0) / std::abs(E0));
    toe = std::max(toe, saltus_test::ref_pose<N>(s.model, U).toe.norm());
  }
  std::printf("N = %d: 0.1 s passive contact, energy rel %.2g, toe drift %.2g m\n", N, eE, toe);
  EXPECT_LT(eE, 1e-8);
  EXPECT_LT(toe, 1e-9);
}

TYPED_TEST(Tree, ImpulseCase2ThenCase1RecoversTheVelocities) {
  constexpr int N = TypeParam::value;
  using Vec = saltus_test::VecU<N>;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  Vec U = s.gen.template U<N>(), Wm = s.gen.template W<N>(1.0);
  saltus::pin_toe(s.model, U, Wm);
  const Eigen::Matrix<double, 3 * N, 1> omega_plus =
      s.gen.template W<N>(3.0).template tail<3 * N>();
  const auto c2 = saltus::impulse_from_rates(s.model, data, U, Wm, omega_plus);
  const auto c1 = saltus::impulse_from_torques(s.model, data, U, Wm, c2.Nd);
  EXPECT_EIGEN_NEAR(c1.W_plus, c2.W_plus, 1e-10);
  EXPECT_EIGEN_NEAR(c1.Gamma_d, c2.Gamma_d, 1e-9);
  EXPECT_LT(saltus_test::ref_toe_velocity<N>(s.model, U, c2.W_plus).norm(), 1e-13);
  // Gamma_d is the change in linear momentum
  auto momentum = [&](const Vec& w) {
    const auto pose = saltus_test::ref_pose<N>(s.model, U);
    const auto V = saltus_test::ref_velocities<N>(s.model, pose, w);
    Vector3d p = Vector3d::Zero();
    for (int i = 0; i < N; ++i) p += s.model.bodies[i].mass * V[i];
    return p;
  };
  EXPECT_EIGEN_NEAR(Vector3d(momentum(c2.W_plus) - momentum(Wm)), c2.Gamma_d, 1e-10);
}

TYPED_TEST(Tree, GravityCompensationHoldsAnyPostureAtRest) {
  constexpr int N = TypeParam::value;
  using Vec = saltus_test::VecU<N>;
  Setup<N> s;
  saltus::DataTpl<double, N> data;
  Vec U = s.gen.template U<N>(), W = Vec::Zero();
  saltus::pin_toe(s.model, U, W);
  saltus::forward_kinematics(s.model, data, U, W);
  const auto Nc = saltus::gravity_compensation_torques(s.model, data, true);
  saltus::forward_dynamics(s.model, data, U, W, Nc, saltus::Contact::pinned);
  EXPECT_LT(data.Wdot.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EIGEN_NEAR(data.Gamma1, Vector3d(-s.model.total_mass() * s.model.gravity), 1e-9);
}

TEST(TreeAlgorithms, ChainInTreeFormEqualsTheChain) {
  // The same bodies as a chain and as a tree whose joints sit where the chain's do (at = the
  // parent's s given explicitly): the same numbers.
  saltus::Model chain = saltus_test::make_chain<5>(3u), explicit_at = chain;
  for (int i = 1; i < 5; ++i) explicit_at.bodies[i].at = chain.bodies[i - 1].s;
  saltus_test::StateGen gen(99u);
  const auto U = gen.U<5>();
  const auto W = gen.W<5>();
  const auto Ni = gen.torques<5>();
  saltus::DataTpl<double, 5> a, b;
  saltus::forward_dynamics(chain, a, U, W, Ni, saltus::Contact::flight);
  saltus::forward_dynamics(explicit_at, b, U, W, Ni, saltus::Contact::flight);
  EXPECT_EIGEN_NEAR(a.Wdot, b.Wdot, 0.0);
}

TEST(TreeAlgorithms, DataOfOneSizeServesTreesOfDifferentShapes) {
  // M's blocks between bodies on different branches are zero, and stay zero in a Data that held
  // a chain before.
  const saltus::Model chain = saltus_test::make_chain<12>(), tree = saltus_test::make_tree<12>();
  saltus_test::StateGen gen(5u);
  const auto U = gen.U<12>();
  const auto W = gen.W<12>();
  saltus::DataTpl<double, 12> data;
  saltus::forward_kinematics(chain, data, U, W);
  saltus::mass_matrix(chain, data);
  saltus::forward_kinematics(tree, data, U, W);
  const auto M = saltus::mass_matrix(tree, data);
  const auto Mref = saltus::reference::mass_matrix<12>(tree, data);
  EXPECT_EIGEN_NEAR(M, Mref, 1e-12 * Mref.cwiseAbs().maxCoeff());
  int zero_blocks = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      if (!saltus::is_ancestor(tree, i, j) && !saltus::is_ancestor(tree, j, i)) {
        ++zero_blocks;
        EXPECT_EQ((M.block<3, 3>(3 + 3 * i, 3 + 3 * j).cwiseAbs().maxCoeff()), 0.0);
      }
  EXPECT_GT(zero_blocks, 0);
}

TEST(TreeModel, BadTopologiesAreRejected) {
  saltus::Model m = saltus_test::make_chain<4>();
  m.bodies[2].parent = 3;
  EXPECT_THROW(saltus::validate(m), saltus::ModelError);
  m = saltus_test::make_chain<4>();
  m.bodies[3].name = m.bodies[1].name;
  EXPECT_THROW(saltus::validate(m), saltus::ModelError);
  m = saltus_test::make_chain<4>();
  m.bodies[0].parent = 0;
  EXPECT_THROW(saltus::validate(m), saltus::ModelError);
  EXPECT_THROW(saltus::validate(saltus::make_chain_model(1)), saltus::ModelError);
  EXPECT_THROW(saltus::validate(saltus::make_chain_model(13)), saltus::ModelError);
  saltus::DataTpl<double, 5> data;
  EXPECT_THROW(
      saltus::forward_kinematics(saltus_test::make_chain<4>(), data, saltus_test::VecU<5>::Zero(),
                                 saltus_test::VecU<5>::Zero()),
      std::invalid_argument);
}

TEST(TreeModel, PointsAreNamedFromTheModel) {
  auto names = [](const saltus::Model& m) {
    std::vector<std::string> out;
    for (const auto& p : saltus::body_points(m)) out.push_back(p.name);
    return out;
  };
  EXPECT_EQ(names(saltus::hemami_wyman_2012()),
            (std::vector<std::string>{"toe", "ankle", "knee", "hip", "heel", "head"}));
  EXPECT_EQ(names(saltus::hemami_wyman_2012_arms()),
            (std::vector<std::string>{"toe", "ankle", "knee", "hip", "shoulder", "elbow", "heel",
                                      "head", "hand"}));
  // chain_point k and the body points agree on the paper's body
  const saltus::Model m = saltus::hemami_wyman_2012();
  saltus::Data data;
  saltus_test::StateGen gen;
  saltus::position_kinematics(m, data, gen.U<4>(), gen.W<4>());
  const auto pts = saltus::body_points(m);
  for (int k = 0; k <= 4; ++k) {
    const auto& p = pts[static_cast<std::size_t>(k < 4 ? k : 5)];  // the heel is before the head
    EXPECT_EIGEN_NEAR(saltus::point_position(data, p), saltus::chain_point(m, data, k), 0.0);
    EXPECT_EIGEN_NEAR(saltus::point_velocity(data, p), saltus::chain_point_velocity(m, data, k),
                      1e-15);
  }
}

TEST(Anthropometry, ArmsKeepTheBodysMassCogAndInertiaInTheSquat) {
  const saltus::Model paper = saltus::hemami_wyman_2012(), arms = saltus::hemami_wyman_2012_arms();
  EXPECT_DOUBLE_EQ(arms.total_mass(), paper.total_mass());
  EXPECT_NEAR(arms.bodies[3].mass, 39.0, 1e-12);  // 46 kg less Winter's 2 x (2.8 + 2.2) % of 70 kg
  EXPECT_NEAR(arms.bodies[4].mass, 3.92, 1e-12);
  EXPECT_NEAR(arms.bodies[5].mass, 3.08, 1e-12);
  for (const auto& b : arms.bodies) EXPECT_GT(b.inertia.minCoeff(), 0.0) << b.name;
  const auto U4 = saltus::pinned_pitch_posture<4>(paper, saltus::paper_squat_pitch());
  const auto U6 = saltus::pinned_pitch_posture<6>(arms, saltus::paper_arms_squat_pitch());
  saltus::DataTpl<double, 4> d4;
  saltus::DataTpl<double, 6> d6;
  saltus::position_kinematics(paper, d4, U4, saltus::VectorU<double, 4>::Zero());
  saltus::position_kinematics(arms, d6, U6, saltus::VectorU<double, 6>::Zero());
  const Vector3d c4 = saltus::center_of_mass(paper, d4), c6 = saltus::center_of_mass(arms, d6);
  EXPECT_EIGEN_NEAR(c6, c4, 1e-14);
  // the whole body's inertia about its CoG, inertial frame
  auto inertia = [](const saltus::Model& m, const auto& d, const Vector3d& c) {
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (int i = 0; i < m.size(); ++i) {
      const Vector3d x = d.X[i] - c;
      I += d.A[i] * m.bodies[i].inertia.asDiagonal() * d.A[i].transpose() +
           m.bodies[i].mass * (x.squaredNorm() * Eigen::Matrix3d::Identity() - x * x.transpose());
    }
    return I;
  };
  EXPECT_EIGEN_NEAR(inertia(arms, d6, c6), inertia(paper, d4, c4), 1e-12);
  // the points stay where they were on the trunk
  const auto p4 = saltus::body_points(paper);
  const auto p6 = saltus::body_points(arms);
  EXPECT_EIGEN_NEAR(saltus::point_position(d6, p6[6]), saltus::point_position(d4, p4[4]), 1e-14);
}

TEST(Anthropometry, ScalingScalesMassLengthsAndInertias) {
  const saltus::Model m = saltus::hemami_wyman_2012();
  const saltus::Model s = saltus::scaled<4>(m, 82, 1.86);
  const double km = 82.0 / 70.0, kl = 1.86 / 1.955;
  EXPECT_NEAR(s.total_mass(), 82.0, 1e-12);
  EXPECT_DOUBLE_EQ(saltus::stature<4>(s), 1.86);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.bodies[i].mass, km * m.bodies[i].mass, 1e-12);
    EXPECT_EIGEN_NEAR(s.bodies[i].inertia, Vector3d(km * kl * kl * m.bodies[i].inertia), 1e-14);
    EXPECT_EIGEN_NEAR(s.bodies[i].r, Vector3d(kl * m.bodies[i].r), 1e-15);
    EXPECT_EIGEN_NEAR(s.bodies[i].s, Vector3d(kl * m.bodies[i].s), 1e-15);
  }
  // A scaled body standing: every point at kl times its height.
  saltus::Data a, b;
  saltus::position_kinematics(m, a, saltus::standing_posture<4>(m),
                              saltus::VectorU<double, 4>::Zero());
  saltus::position_kinematics(s, b, saltus::standing_posture<4>(s),
                              saltus::VectorU<double, 4>::Zero());
  EXPECT_NEAR(saltus::center_of_mass(s, b).z(), kl * saltus::center_of_mass(m, a).z(), 1e-14);
  EXPECT_THROW(saltus::scaled<4>(m, -1, 1.8), saltus::ModelError);
  EXPECT_THROW(saltus::scaled<4>(m, 80, 0), saltus::ModelError);
  // Without a stature the model's is its highest point standing: the paper's trunk top, 1.52 m.
  saltus::Model bare = m;
  bare.stature = 0;
  EXPECT_NEAR(saltus::stature<4>(bare), 0.96 + 0.56, 1e-12);
}

}  // namespace
