// Points on the rigid ground (contact.hpp) on a chain, the paper's body with arms and a 12-body
// tree: the point Jacobian and bias acceleration against finite differences of independently
// computed positions; sticking points against the whole KKT system solved by LU and, for the
// toe alone, against the pinned dynamics; two points of one body (redundant constraints);
// sliding against Coulomb's law; the stabilisation's targets; the choice of modes, Painleve's
// inconsistent and ambiguous problems included; and the derivatives with automatic
// differentiation against finite differences.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "saltus/core/contact.hpp"
#include "saltus/core/reference.hpp"
#include "test_util.hpp"

namespace {

using Eigen::Vector3d;
using saltus::ContactMode;
using saltus::GroundPoint;

template <typename T>
class RigidContact : public ::testing::Test {};
using Sizes = ::testing::Types<std::integral_constant<int, 4>, std::integral_constant<int, 6>,
                               std::integral_constant<int, 12>>;
TYPED_TEST_SUITE(RigidContact, Sizes);

template <int N>
struct Setup {
  saltus::Model model = saltus_test::test_model<N>();
  saltus_test::StateGen gen{4321u + N};
  saltus::DataTpl<double, N> data;
  /// The root's toe, a heel 0.15 m from it on the root, and a point on the last body.
  std::vector<GroundPoint> points() const {
    const Vector3d toe = model.bodies[0].r;
    return {{0, toe}, {0, toe + Vector3d(-0.15, 0.02, 0.03)}, {N - 1, model.bodies[N - 1].s}};
  }
};

/// The position of point p of body b from the reference kinematics of test_util.hpp.
template <int N>
Vector3d ref_point(const saltus::Model& model, const saltus_test::VecU<N>& U, int b,
                   const Vector3d& p) {
  const auto pose = saltus_test::ref_pose<N>(model, U);
  return pose.X[b] + pose.A[b] * p;
}

TYPED_TEST(RigidContact, PointJacobianAndBiasMatchFiniteDifferences) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  for (int trial = 0; trial < 3; ++trial) {
    const auto U = s.gen.template U<N>();
    const auto W = s.gen.template W<N>();
    const auto Wd = s.gen.template W<N>(5.0);
    saltus::forward_kinematics(s.model, s.data, U, W);
    for (const GroundPoint& gp : s.points()) {
      const auto J = saltus::point_jacobian(s.model, s.data, gp.body, gp.position);
      // Along U(t) with W(t) = W + t Wd: dp/dt = J W and d2p/dt2 = J Wd + b.
      const auto p_at = [&](double t) {
        return ref_point<N>(s.model, saltus_test::integrate_prescribed<N>(U, W, Wd, t, 40), gp.body,
                            gp.position);
      };
      EXPECT_EIGEN_NEAR(Vector3d(J * W), saltus_test::fd1(p_at, 1e-3), 1e-9);
      const Vector3d a = J * Wd + saltus::point_bias_acceleration(s.data, gp.body, gp.position);
      EXPECT_EIGEN_NEAR(a, saltus_test::fd2(p_at, 1e-3), 1e-6);
      EXPECT_EIGEN_NEAR(saltus::point_velocity(s.data, gp.body, gp.position), Vector3d(J * W),
                        1e-13);
    }
  }
}

/// [M, -J'; J, 0] [dW/dt; f] = [rhs; target - b] for sticking points, by LU.
template <int N>
std::pair<saltus::VectorU<double, N>, Eigen::VectorXd> reference_stick(
    const saltus::Model& model, const saltus::DataTpl<double, N>& data,
    const saltus::LinkTorques<double, N>& Ni, std::span<const GroundPoint> points, double lambda) {
  constexpr int D = 3 + 3 * N;
  const int k = static_cast<int>(points.size());
  const auto M = saltus::reference::mass_matrix<N>(model, data);
  const auto rhs = saltus::reference::generalized_forces<N>(model, data, Ni);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(D + 3 * k, D + 3 * k);
  Eigen::VectorXd r(D + 3 * k);
  K.topLeftCorner(D, D) = M;
  r.head(D) = rhs;
  for (int c = 0; c < k; ++c) {
    const auto& gp = points[c];
    const auto J = saltus::point_jacobian(model, data, gp.body, gp.position);
    K.block(0, D + 3 * c, D, 3) = -J.transpose();
    K.block(D + 3 * c, 0, 3, D) = J;
    const Vector3d v = saltus::point_velocity(data, gp.body, gp.position);
    const Vector3d e = saltus::point_position(data, gp.body, gp.position) - gp.anchor;
    r.segment<3>(D + 3 * c) = -2 * lambda * v - lambda * lambda * e -
                              saltus::point_bias_acceleration(data, gp.body, gp.position);
  }
  const Eigen::VectorXd x = K.partialPivLu().solve(r);
  return {x.head(D), x.tail(3 * k)};
}

TYPED_TEST(RigidContact, StickingPointsSolveTheWholeSystem) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const auto all = s.points();
  for (double lambda : {0.0, 40.0}) {
    for (int trial = 0; trial < 3; ++trial) {
      const auto U = s.gen.template U<N>();
      const auto W = s.gen.template W<N>();
      const auto Ni = s.gen.template torques<N>();
      saltus::forward_kinematics(s.model, s.data, U, W);
      // The toe and the last body's point (independent constraints), then the toe alone (the
      // pinned solve), off their anchors.
      for (const std::vector<GroundPoint>& chosen :
           {std::vector<GroundPoint>{all[0], all[2]}, std::vector<GroundPoint>{all[0]}}) {
        std::vector<GroundPoint> points = chosen;
        for (auto& gp : points)
          gp.anchor =
              saltus::point_position(s.data, gp.body, gp.position) + Vector3d(0.01, 0, -0.02);
        saltus::ContactForcesTpl<double> forces;
        const saltus::RigidGround ground{std::nullopt, lambda};
        const auto Wd = saltus::contact_dynamics(s.model, s.data, Ni, points, ground, forces);
        const auto [Wd_ref, f_ref] = reference_stick<N>(s.model, s.data, Ni, points, lambda);
        EXPECT_EIGEN_NEAR(Wd, Wd_ref, 1e-9);
        for (std::size_t c = 0; c < points.size(); ++c)
          EXPECT_EIGEN_NEAR(forces.force[c], f_ref.template segment<3>(3 * int(c)), 1e-8);
      }
    }
  }
}

TYPED_TEST(RigidContact, TheStandingToeTakesThePinnedSolveOfTheGeneralProblem) {
  // contact_dynamics() with the toe sticking and a heel free (solve_dynamics pinned, the toe
  // given its stabilised acceleration) against contact_dynamics_general() (the contact
  // problem), in double and in the derivatives of automatic differentiation.
  constexpr int N = TypeParam::value;
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  Setup<N> s;
  std::array<GroundPoint, 2> feet = {s.points()[0], s.points()[1]};
  GroundPoint& toe = feet[0];
  feet[1].mode = ContactMode::free;
  const std::span<const GroundPoint> points(feet);
  for (int trial = 0; trial < 3; ++trial) {
    const auto U = s.gen.template U<N>();
    const auto W = s.gen.template W<N>();
    const auto Ni = s.gen.template torques<N>();
    saltus::forward_kinematics(s.model, s.data, U, W);
    toe.anchor = saltus::point_position(s.data, 0, toe.position) + Vector3d(-0.01, 0.02, 0.005);
    const saltus::RigidGround ground{0.8, 30.0};
    saltus::ContactForcesTpl<double> fast, general;
    const saltus::VectorU<double, N> Wd_fast =
        saltus::contact_dynamics(s.model, s.data, Ni, points, ground, fast);
    const saltus::VectorU<double, N> Wd_general =
        saltus::contact_dynamics_general(s.model, s.data, Ni, points, ground, general);
    const double scale = Wd_general.cwiseAbs().maxCoeff();
    EXPECT_EIGEN_NEAR(Wd_fast, Wd_general, 1e-11 * scale);
    EXPECT_EIGEN_NEAR(fast.force[0], general.force[0], 1e-11 * general.force[0].norm());
    EXPECT_EQ(fast.count, 2);
    EXPECT_EQ(fast.force[1], Vector3d::Zero());
    // The derivatives with respect to the state.
    constexpr int D = 3 + 3 * N;
    saltus::VectorU<AD, N> Ua, Wa;
    for (int j = 0; j < D; ++j) {
      Ua(j) = AD(U(j), Eigen::VectorXd::Unit(2 * D, j));
      Wa(j) = AD(W(j), Eigen::VectorXd::Unit(2 * D, D + j));
    }
    const saltus::LinkTorques<AD, N> Na = Ni.template cast<AD>();
    saltus::DataTpl<AD, N> da;
    saltus::ContactForcesTpl<AD> fa, ga;
    const auto jacobian = [&](const saltus::VectorU<AD, N>& Wd) {
      Eigen::MatrixXd J(D, 2 * D);
      for (int r = 0; r < D; ++r) J.row(r) = Wd(r).derivatives().transpose();
      return J;
    };
    saltus::forward_kinematics(s.model, da, Ua, Wa);
    const Eigen::MatrixXd J_fast =
        jacobian(saltus::contact_dynamics(s.model, da, Na, points, ground, fa));
    saltus::forward_kinematics(s.model, da, Ua, Wa);
    const Eigen::MatrixXd J_general =
        jacobian(saltus::contact_dynamics_general(s.model, da, Na, points, ground, ga));
    EXPECT_EIGEN_NEAR(J_fast, J_general, 1e-10 * J_general.cwiseAbs().maxCoeff());
  }
}

TEST(RigidContactToe, TheStickingToeIsThePinnedDynamics) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus_test::StateGen gen(99u);
  saltus::DataTpl<double, 4> data;
  for (int trial = 0; trial < 5; ++trial) {
    auto U = gen.U<4>();
    auto W = gen.W<4>();
    saltus::pin_toe(model, U, W);
    const auto Ni = gen.torques<4>();
    saltus::forward_dynamics(model, data, U, W, Ni, saltus::Contact::pinned);
    const saltus::VectorU<double, 4> Wd_pinned = data.Wdot;
    const Vector3d gamma1 = data.Gamma1;
    const GroundPoint toe{0, model.bodies[0].r, ContactMode::stick};
    saltus::ContactForcesTpl<double> forces;
    saltus::forward_kinematics(model, data, U, W);
    saltus::contact_dynamics_general(model, data, Ni, std::span(&toe, 1), saltus::RigidGround{},
                                     forces);
    EXPECT_EIGEN_NEAR(data.Wdot, Wd_pinned, 1e-9);
    EXPECT_EIGEN_NEAR(forces.force[0], gamma1, 1e-8);
  }
}

TYPED_TEST(RigidContact, TwoStickingPointsOfOneBodyShareTheForceAlongTheirLine) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const auto all = s.points();
  const std::vector<GroundPoint> points = {all[0], all[1]};  // toe and heel: 5 constraints
  for (int trial = 0; trial < 3; ++trial) {
    const auto U = s.gen.template U<N>();
    auto W = s.gen.template W<N>();
    const auto Ni = s.gen.template torques<N>();
    // Velocities that keep both points at rest (the foot turning about their line at most):
    // otherwise no acceleration holds both.
    saltus::forward_kinematics(s.model, s.data, U, W);
    Eigen::Matrix<double, 6, 3 + 3 * N> J;
    for (int c = 0; c < 2; ++c)
      J.template middleRows<3>(3 * c) =
          saltus::point_jacobian(s.model, s.data, points[c].body, points[c].position);
    W -= Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(J).solve(Eigen::VectorXd(J * W));
    saltus::forward_kinematics(s.model, s.data, U, W);
    saltus::ContactForcesTpl<double> forces;
    const auto Wd = saltus::contact_dynamics(s.model, s.data, Ni, points, {}, forces);
    // Both points held, and the equations of motion with their forces.
    for (int c = 0; c < 2; ++c) {
      const auto& gp = points[c];
      const Vector3d a = saltus::point_jacobian(s.model, s.data, gp.body, gp.position) * Wd +
                         saltus::point_bias_acceleration(s.data, gp.body, gp.position);
      EXPECT_EIGEN_NEAR(a, Vector3d::Zero(), 1e-9);
    }
    saltus::VectorU<double, N> residual = s.data.M * Wd - s.data.rhs;
    for (int c = 0; c < 2; ++c)
      residual -=
          saltus::point_jacobian(s.model, s.data, points[c].body, points[c].position).transpose() *
          forces.force[c];
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9);
    // The split of the force along the toe-heel line keeps the smaller Gamma_z largest: a shift
    // of the split either way lowers it (or, where the line is level, changes nothing).
    const Vector3d line = (saltus::point_position(s.data, 0, points[1].position) -
                           saltus::point_position(s.data, 0, points[0].position))
                              .normalized();
    const auto smaller_z = [&](double shift) {
      return std::min(forces.force[0].z() + shift * line.z(),
                      forces.force[1].z() - shift * line.z());
    };
    for (const double shift : {-1.0, -1e-3, 1e-3, 1.0})
      EXPECT_LE(smaller_z(shift), smaller_z(0) + 1e-9) << "shift " << shift;
    // The same motion as the toe held with the heel held across the line only (5 independent
    // rows), by LU.
    constexpr int D = 3 + 3 * N;
    const auto J0 = saltus::point_jacobian(s.model, s.data, 0, points[0].position);
    const auto J1 = saltus::point_jacobian(s.model, s.data, 0, points[1].position);
    Eigen::Matrix<double, 3, 2> across;
    across.col(0) = line.unitOrthogonal();
    across.col(1) = line.cross(across.col(0));
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(D + 5, D + 5);
    Eigen::VectorXd r(D + 5);
    K.topLeftCorner(D, D) = s.data.M;
    r.head(D) = s.data.rhs;
    K.block(0, D, D, 3) = -J0.transpose();
    K.block(D, 0, 3, D) = J0;
    K.block(0, D + 3, D, 2) = -(across.transpose() * J1).transpose();
    K.block(D + 3, 0, 2, D) = across.transpose() * J1;
    r.segment<3>(D) = -saltus::point_bias_acceleration(s.data, 0, points[0].position);
    r.segment<2>(D + 3) =
        -across.transpose() * saltus::point_bias_acceleration(s.data, 0, points[1].position);
    const Eigen::VectorXd x = K.partialPivLu().solve(r);
    EXPECT_EIGEN_NEAR(Wd, x.head(D), 1e-9);
  }
}

// A flat foot on toe and heel with bounded friction: the equal split of the force along their
// line would leave a cone, but another split holds both, so the foot sticks.
TEST(RigidContactFlatFoot, SticksWhereSomeSplitOfTheForceLiesInsideBothCones) {
  const saltus::Model model = saltus::hemami_wyman_2012_physical();
  const Vector3d toe = model.bodies[0].r, heel(-0.06, 0, 0.17), along = heel - toe;
  const double pitch = std::atan2(-along.z(), -along.x());  // both on the ground
  const Eigen::Matrix3d A0 = saltus::attitude_matrix(Vector3d(0, pitch, 0));
  const Vector3d cog = -A0 * toe, axis = along.normalized();
  const Vector3d line = A0 * axis;  // horizontal
  saltus_test::StateGen gen(2468u);
  saltus::Data data;
  int tested = 0;
  for (int trial = 0; trial < 8; ++trial) {
    saltus::VectorU<double, 4> U = gen.U<4>(), W = gen.W<4>(2.0);
    U.head<3>() = cog;
    U.segment<3>(3) << 0, pitch, 0;
    const Vector3d omega = gen.uniform(-2, 2) * axis;  // the foot rolls about the line at most
    W.head<3>() = -A0 * omega.cross(toe);
    W.segment<3>(3) = omega;
    const auto Ni = gen.torques<4>(5.0);
    const std::array<GroundPoint, 2> points{{{0, toe, ContactMode::stick, cog + A0 * toe},
                                             {0, heel, ContactMode::stick, cog + A0 * heel}}};
    // The forces of the equal split, from unbounded friction along the level line.
    saltus::ContactForcesTpl<double> forces;
    saltus::forward_kinematics(model, data, U, W);
    saltus::contact_dynamics(model, data, Ni, std::span(points), saltus::RigidGround{}, forces);
    const Vector3d f0 = forces.force[0], f1 = forces.force[1];
    if (!(f0.z() > 0 && f1.z() > 0)) continue;
    // The friction each split needs, and the least over the splits (a fine scan).
    const double total = f0.dot(line) + f1.dot(line);
    const auto needed = [&](double toe_share) {
      const Vector3d t = f0 + (toe_share * total - f0.dot(line)) * line;
      const Vector3d h = f1 + ((1 - toe_share) * total - f1.dot(line)) * line;
      return std::max(t.head<2>().norm() / t.z(), h.head<2>().norm() / h.z());
    };
    double least = needed(0.5);
    for (int i = -4000; i <= 4000; ++i) least = std::min(least, needed(0.5 + i * 1e-3));
    if (!(least < 0.95 * needed(0.5))) continue;
    ++tested;
    // Between the two, sticking is the one consistent choice, and both forces are inside.
    saltus::RigidGround ground;
    ground.mu = 0.5 * (least + needed(0.5));
    saltus::forward_kinematics(model, data, U, W);
    saltus::mass_matrix(model, data);
    saltus::generalized_forces(model, data, Ni);
    data.llt.compute(data.M);
    const saltus::VectorU<double, 4> Minv_rhs = data.llt.solve(data.rhs);
    Eigen::Matrix<double, 15, Eigen::Dynamic, 0, 15, 3 * saltus::kMaxContacts> JT, LinvJT;
    const auto pb =
        saltus::acceleration_problem(model, data, std::span(points), ground, Minv_rhs, JT, LinvJT);
    const saltus::ContactModeChoice choice = saltus::choose_contact_modes(pb);
    ASSERT_EQ(choice.outcome, saltus::ContactModeChoice::Outcome::unique) << "trial " << trial;
    EXPECT_EQ(choice.modes[0], ContactMode::stick) << "trial " << trial;
    EXPECT_EQ(choice.modes[1], ContactMode::stick) << "trial " << trial;
    for (int c = 0; c < 2; ++c) {
      const Vector3d f = choice.solution.f.segment<3>(3 * c);
      EXPECT_LE(f.head<2>().norm(), *ground.mu * f.z() + 1e-9) << "trial " << trial;
    }
    // The same motion as the equal split's: the split moves nothing.
    saltus::ContactForcesTpl<double> bounded;
    saltus::forward_kinematics(model, data, U, W);
    const saltus::VectorU<double, 4> Wd =
        saltus::contact_dynamics(model, data, Ni, std::span(points), ground, bounded);
    saltus::forward_kinematics(model, data, U, W);
    const saltus::VectorU<double, 4> Wd_equal =
        saltus::contact_dynamics(model, data, Ni, std::span(points), saltus::RigidGround{}, forces);
    EXPECT_LT((Wd - Wd_equal).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((bounded.force[0] + bounded.force[1] - forces.force[0] - forces.force[1]).norm(),
              1e-9);
  }
  EXPECT_GE(tested, 3);
}

TYPED_TEST(RigidContact, ASlidingPointFollowsCoulombsLaw) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const double mu = 0.6;
  for (int trial = 0; trial < 4; ++trial) {
    const auto U = s.gen.template U<N>();
    const auto W = s.gen.template W<N>();
    const auto Ni = s.gen.template torques<N>();
    saltus::forward_kinematics(s.model, s.data, U, W);
    GroundPoint toe{0, s.model.bodies[0].r, ContactMode::slide};
    toe.anchor = saltus::point_position(s.data, 0, toe.position);
    const Vector3d v = saltus::point_velocity(s.data, 0, toe.position);
    saltus::ContactForcesTpl<double> forces;
    const auto Wd =
        saltus::contact_dynamics(s.model, s.data, Ni, std::span(&toe, 1), {mu, 0.0}, forces);
    const Vector3d f = forces.force[0];
    const Vector3d a = saltus::point_jacobian(s.model, s.data, 0, toe.position) * Wd +
                       saltus::point_bias_acceleration(s.data, 0, toe.position);
    EXPECT_NEAR(a.z(), 0.0, 1e-9);
    // |Gamma_h| = mu Gamma_z, opposite to the slip.
    EXPECT_NEAR(f.head<2>().norm(), mu * std::abs(f.z()), 1e-9 * (1 + std::abs(f.z())));
    const Eigen::Vector2d t = v.head<2>().normalized();
    EXPECT_NEAR(f.head<2>().dot(t), -mu * f.z(), 1e-9 * (1 + std::abs(f.z())));
    // Friction's power on the sliding point is never positive when Gamma_z >= 0.
    if (f.z() >= 0) {
      EXPECT_LE(f.head<2>().dot(v.head<2>()), 0.0);
    }
    // At rest the slide keeps its given direction.
    saltus::VectorU<double, N> W0 = W;
    W0.template head<3>() -= v;  // the whole body translated: the toe at rest
    saltus::forward_kinematics(s.model, s.data, U, W0);
    ASSERT_LT(saltus::point_velocity(s.data, 0, toe.position).norm(), 1e-12);
    toe.slip_direction = Vector3d(0, 1, 0);
    saltus::contact_dynamics(s.model, s.data, Ni, std::span(&toe, 1), {mu, 0.0}, forces);
    EXPECT_NEAR(forces.force[0].x(), 0.0, 1e-9);
    EXPECT_NEAR(forces.force[0].y(), -mu * forces.force[0].z(), 1e-9);
  }
}

// ---------------------------------------------------------------------------------------------
// The choice of modes
// ---------------------------------------------------------------------------------------------

/// A one-point problem in the x-z plane with Delassus coefficients dxx, dxz, dzz.
saltus::ContactProblemTpl<double> planar_problem(double dxx, double dxz, double dzz,
                                                 const Vector3d& q0, std::optional<double> mu,
                                                 const Vector3d& slip = Vector3d::Zero()) {
  saltus::ContactProblemTpl<double> pb;
  pb.count = 1;
  pb.mu = mu;
  pb.D = saltus::ContactMatrix<double>::Zero(3, 3);
  pb.D(0, 0) = dxx;
  pb.D(0, 2) = pb.D(2, 0) = dxz;
  pb.D(2, 2) = dzz;
  pb.D(1, 1) = 1;
  pb.q0 = q0;
  pb.target = saltus::ContactVector<double>::Zero(3);
  pb.slip[0] = slip;
  return pb;
}

TEST(ContactModes, EachSimpleCaseHasItsOneMode) {
  using Outcome = saltus::ContactModeChoice::Outcome;
  // Pressed down and held by friction: stick.
  auto c = saltus::choose_contact_modes(planar_problem(1, 0.2, 1, {0.1, 0, -1}, 0.8));
  EXPECT_EQ(c.outcome, Outcome::unique);
  EXPECT_EQ(c.modes[0], ContactMode::stick);
  EXPECT_EQ(c.consistent, 1);
  // Pulled up: free.
  c = saltus::choose_contact_modes(planar_problem(1, 0.2, 1, {0.1, 0, 1}, 0.8));
  EXPECT_EQ(c.outcome, Outcome::unique);
  EXPECT_EQ(c.modes[0], ContactMode::free);
  // Pressed down, pushed sideways beyond the cone: a slide along the push, friction against it.
  c = saltus::choose_contact_modes(planar_problem(1, 0, 1, {3, 0, -1}, 0.5));
  ASSERT_EQ(c.outcome, Outcome::unique);
  EXPECT_EQ(c.modes[0], ContactMode::slide);
  EXPECT_NEAR(c.solution.f(2), 1.0, 1e-12);
  EXPECT_NEAR(c.solution.f(0), -0.5, 1e-12);
  EXPECT_NEAR(c.solution.q(0), 2.5, 1e-12);
  EXPECT_NEAR(c.solution.slip[0].x(), 1.0, 1e-12);
  // Unbounded friction never slides.
  c = saltus::choose_contact_modes(planar_problem(1, 0, 1, {3, 0, -1}, std::nullopt));
  EXPECT_EQ(c.modes[0], ContactMode::stick);
}

TEST(ContactModes, PainleveProblemsAreReportedNotChosen) {
  using Outcome = saltus::ContactModeChoice::Outcome;
  // Sliding along +x, where friction lifts the normal response: D_zz - mu D_zx < 0.
  const double mu = 2.0;
  // Pressed down: sliding would need a pulling force and leaving would go into the ground.
  auto c =
      saltus::choose_contact_modes(planar_problem(1, 0.9, 1, {0, 0, -1}, mu, Vector3d(1, 0, 0)));
  EXPECT_EQ(c.outcome, Outcome::none);
  EXPECT_EQ(c.consistent, 0);
  // Lifted: both leaving and sliding with a pressing force are consistent.
  c = saltus::choose_contact_modes(planar_problem(1, 0.9, 1, {0, 0, 1}, mu, Vector3d(1, 0, 0)));
  EXPECT_EQ(c.outcome, Outcome::several);
  EXPECT_EQ(c.consistent, 2);
  // The same problem with low friction is an ordinary one.
  c = saltus::choose_contact_modes(planar_problem(1, 0.9, 1, {0, 0, -1}, 0.5, Vector3d(1, 0, 0)));
  EXPECT_EQ(c.outcome, Outcome::unique);
  EXPECT_EQ(c.modes[0], ContactMode::slide);
}

TEST(ContactModes, AForceJustAtZeroIsNotAmbiguous) {
  // At a release event Gamma_z has just crossed zero: sticking (a tiny pull) and leaving (a tiny
  // rise) give the same motion; leaving keeps its conditions best.
  const auto c =
      saltus::choose_contact_modes(planar_problem(1, 0.2, 1, {0.0, 0, 1e-13}, std::nullopt));
  EXPECT_EQ(c.outcome, saltus::ContactModeChoice::Outcome::unique);
  EXPECT_EQ(c.modes[0], ContactMode::free);
  EXPECT_EQ(c.consistent, 2);
}

TYPED_TEST(RigidContact, TheChosenModesOfAStandingBodyAreComplementary) {
  constexpr int N = TypeParam::value;
  Setup<N> s;
  const auto all = s.points();
  const std::vector<GroundPoint> points = {all[0], all[1]};
  int sticks = 0, frees = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const auto U = s.gen.template U<N>();
    const auto W = s.gen.template W<N>(0.5);
    const auto Ni = s.gen.template torques<N>(100.0);
    saltus::forward_kinematics(s.model, s.data, U, W);
    saltus::mass_matrix(s.model, s.data);
    saltus::generalized_forces(s.model, s.data, Ni);
    s.data.llt.compute(s.data.M);
    const saltus::VectorU<double, N> Minv_rhs = s.data.llt.solve(s.data.rhs);
    Eigen::Matrix<double, 3 + 3 * N, Eigen::Dynamic, 0, 3 + 3 * N, 3 * saltus::kMaxContacts> JT,
        LinvJT;
    auto pb = saltus::acceleration_problem(s.model, s.data, std::span<const GroundPoint>(points),
                                           saltus::RigidGround{1.0, 0.0}, Minv_rhs, JT, LinvJT);
    const auto c = saltus::choose_contact_modes(pb);
    if (c.outcome != saltus::ContactModeChoice::Outcome::unique) continue;
    for (int p = 0; p < 2; ++p) {
      const Vector3d f = c.solution.f.template segment<3>(3 * p),
                     q = c.solution.q.template segment<3>(3 * p);
      // Gamma_z >= 0, a_z >= 0 and Gamma_z a_z = 0; the cone.
      EXPECT_GE(f.z(), -1e-9);
      EXPECT_LE(f.head<2>().norm(), f.z() + 1e-9);
      if (c.modes[p] == ContactMode::free) {
        EXPECT_GE(q.z(), -1e-9);
      } else {
        EXPECT_NEAR(q.z(), 0.0, 1e-9);
      }
      EXPECT_NEAR(f.z() * q.z(), 0.0, 1e-8);
      sticks += c.modes[p] == ContactMode::stick;
      frees += c.modes[p] == ContactMode::free;
    }
  }
  EXPECT_GT(sticks + frees, 0);
}

// ---------------------------------------------------------------------------------------------
// Derivatives
// ---------------------------------------------------------------------------------------------

using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

/// dW/dt of the contact dynamics with the toe and heel in `modes`, at (U, W), for any scalar.
template <typename Scalar>
saltus::VectorU<Scalar, 4> contact_accel(const saltus::Model& model,
                                         const saltus::VectorU<Scalar, 4>& U,
                                         const saltus::VectorU<Scalar, 4>& W, ContactMode toe,
                                         ContactMode heel) {
  saltus::DataTpl<Scalar, 4> data;
  const Vector3d r = model.bodies[0].r;
  const std::array<GroundPoint, 2> points{{{0, r, toe}, {0, r + Vector3d(-0.15, 0, 0.05), heel}}};
  saltus::forward_kinematics(model, data, U, W);
  saltus::ContactForcesTpl<Scalar> forces;
  const saltus::LinkTorques<Scalar, 4> Ni = saltus::LinkTorques<Scalar, 4>::Constant(Scalar(3.0));
  return saltus::contact_dynamics(model, data, Ni, points, saltus::RigidGround{0.7, 20.0}, forces);
}

TEST(RigidContactDerivatives, AutomaticDifferentiationMatchesFiniteDifferences) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus_test::StateGen gen(5u);
  const auto U = gen.U<4>();
  const auto W = gen.W<4>();
  for (const auto& [toe, heel] : {std::pair{ContactMode::stick, ContactMode::stick},
                                  std::pair{ContactMode::stick, ContactMode::slide},
                                  std::pair{ContactMode::slide, ContactMode::free}}) {
    // Seeds on W's components (the slip direction, the forces and the targets depend on them).
    saltus::VectorU<AD, 4> Ua, Wa;
    for (int i = 0; i < 15; ++i) {
      Ua(i) = AD(U(i), Eigen::VectorXd::Zero(30));
      Ua(i).derivatives()(i) = 1;
      Wa(i) = AD(W(i), Eigen::VectorXd::Zero(30));
      Wa(i).derivatives()(15 + i) = 1;
    }
    const auto Wd = contact_accel<AD>(model, Ua, Wa, toe, heel);
    Eigen::Matrix<double, 15, 30> jac;
    for (int r = 0; r < 15; ++r) jac.row(r) = Wd(r).derivatives().transpose();
    for (int c = 0; c < 30; ++c) {
      const auto f = [&](double h) {
        saltus::VectorU<double, 4> u = U, w = W;
        (c < 15 ? u(c) : w(c - 15)) += h;
        return contact_accel<double>(model, u, w, toe, heel);
      };
      const saltus::VectorU<double, 4> fd = saltus_test::fd1(f, 1e-5);
      EXPECT_LT((jac.col(c) - fd).cwiseAbs().maxCoeff(), 1e-6 * (1 + fd.cwiseAbs().maxCoeff()))
          << "column " << c;
    }
  }
}

}  // namespace
