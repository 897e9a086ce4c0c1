// The compliant ground (compliant.hpp): Hunt and Crossley's normal force and the regularised
// friction against their formulas, no force above the ground and no pull, the dynamics against
// the equations of motion with the points' forces written out, and a body dropped on the
// compliant ground without friction: as the stiffness grows, its velocities after the contact
// approach those of the rigid impact with the restitution the same dissipation gives a point
// mass (the contact is then one degree of freedom, whatever the body).
#include <gtest/gtest.h>

#include "saltus/core/compliant.hpp"
#include "saltus/core/impact.hpp"
#include "saltus/core/reference.hpp"
#include "test_util.hpp"

namespace {

using Eigen::Vector3d;
using saltus::GroundPoint;

TEST(CompliantGround, HuntCrossleyForceFollowsItsFormula) {
  const saltus::CompliantGround g{2.0e6, 1.5, 0.8, 0.7, 0.05};
  // 4 mm deep, sinking at 0.5 m/s, slipping at (0.3, -0.4) m/s.
  const Vector3d p(0.1, 0.0, -0.004), v(0.3, -0.4, -0.5);
  const Vector3d F = saltus::hunt_crossley_force<double>(p, v, g);
  const double fz = 2.0e6 * std::pow(0.004, 1.5) * (1 + 1.5 * 0.8 * 0.5);
  EXPECT_NEAR(F.z(), fz, 1e-9 * fz);
  const double slip = std::sqrt(0.3 * 0.3 + 0.4 * 0.4 + 0.05 * 0.05);
  EXPECT_NEAR(F.x(), -0.7 * fz * 0.3 / slip, 1e-9 * fz);
  EXPECT_NEAR(F.y(), 0.7 * fz * 0.4 / slip, 1e-9 * fz);
  EXPECT_LT(F.head<2>().norm(), 0.7 * F.z());  // below Coulomb's bound, approaching it
  // Above the ground nothing; rising fast enough the damping would pull, so nothing.
  EXPECT_EQ(saltus::hunt_crossley_force<double>(Vector3d(0, 0, 1e-6), v, g), Vector3d::Zero());
  EXPECT_EQ(saltus::hunt_crossley_force<double>(p, Vector3d(0.3, 0, 1.0), g), Vector3d::Zero());
  // Without slip no friction.
  EXPECT_EQ(saltus::hunt_crossley_force<double>(p, Vector3d(0, 0, -0.5), g).head<2>().norm(), 0.0);
}

TEST(CompliantGround, DynamicsAreTheEquationsOfMotionWithThePointForces) {
  const saltus::Model model = saltus_test::make_tree<6>();
  saltus_test::StateGen gen(31u);
  saltus::DataTpl<double, 6> data;
  const saltus::CompliantGround g{1.0e6, 1.5, 1.0, 0.9, 0.02};
  const std::array<GroundPoint, 3> points{{{0, model.bodies[0].r},
                                           {0, model.bodies[0].r + Vector3d(-0.1, 0, 0.02)},
                                           {5, model.bodies[5].s}}};
  for (int trial = 0; trial < 5; ++trial) {
    auto U = gen.U<6>();
    const auto W = gen.W<6>();
    const auto Ni = gen.torques<6>();
    saltus::forward_kinematics(model, data, U, W);
    // Lower the body so that the toe is 3 mm deep.
    U(2) -= saltus::point_position(data, 0, points[0].position).z() + 0.003;
    saltus::forward_kinematics(model, data, U, W);
    saltus::ContactForcesTpl<double> forces;
    const auto Wd = saltus::compliant_dynamics(model, data, Ni, points, g, forces);
    saltus::VectorU<double, 6> b = saltus::reference::generalized_forces<6>(model, data, Ni);
    int pushed = 0;
    for (int c = 0; c < 3; ++c) {
      const auto& gp = points[c];
      const Vector3d F = saltus::hunt_crossley_force<double>(
          saltus::point_position(data, gp.body, gp.position),
          saltus::point_velocity(data, gp.body, gp.position), g);
      EXPECT_EIGEN_NEAR(forces.force[c], F, 0.0);
      b += saltus::point_jacobian(model, data, gp.body, gp.position).transpose() * F;
      pushed += F.z() > 0;
    }
    EXPECT_GE(pushed, 1 - (forces.force[0].z() == 0));  // the toe, unless it rises fast
    const auto M = saltus::reference::mass_matrix<6>(model, data);
    const Eigen::VectorXd Wd_ref = M.partialPivLu().solve(b);
    EXPECT_EIGEN_NEAR(Wd, Wd_ref, 1e-9);
  }
}

/// The coefficient of restitution that the compliant ground gives a point mass arriving at
/// speed v: the 1-D contact integrated by RK4 from touch to separation.
double point_mass_restitution(const saltus::CompliantGround& g, double mass, double v) {
  double z = 0, vz = -v;
  const double dt = 1e-7;
  auto accel = [&](double zz, double vv) {
    return saltus::hunt_crossley_force<double>(Vector3d(0, 0, zz), Vector3d(0, 0, vv), g).z() /
           mass;
  };
  for (int step = 0; step < 10000000; ++step) {
    const double k1z = vz, k1v = accel(z, vz);
    const double k2z = vz + 0.5 * dt * k1v, k2v = accel(z + 0.5 * dt * k1z, vz + 0.5 * dt * k1v);
    const double k3z = vz + 0.5 * dt * k2v, k3v = accel(z + 0.5 * dt * k2z, vz + 0.5 * dt * k2v);
    const double k4z = vz + dt * k3v, k4v = accel(z + dt * k3z, vz + dt * k3v);
    z += dt / 6 * (k1z + 2 * k2z + 2 * k3z + k4z);
    vz += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (z >= 0 || (vz >= 0 && accel(z, vz) == 0)) break;
  }
  return vz / v;
}

TEST(CompliantGround, ItsDropTendsToTheRigidImpactAsTheStiffnessGrows) {
  // A two-body pendulum (its toe at the root) dropped toe first with no gravity, over the short
  // contact; rigid: the impact with the restitution of the dissipation for the toe's speed.
  saltus::Model model = saltus_test::make_chain<2>(3u);
  model.gravity.setZero();
  saltus::DataTpl<double, 2> data;
  saltus::VectorU<double, 2> U, W;
  U << 0, 0, 0, 0, 0.3, 0, 0, -0.4, 0;
  W << 0.2, 0, -1.5, 0, 1.0, 0, 0, -2.0, 0;
  saltus::forward_kinematics(model, data, U, W);
  U(2) -= saltus::point_position(data, 0, model.bodies[0].r).z();  // the toe touching
  const GroundPoint toe{0, model.bodies[0].r};
  saltus::forward_kinematics(model, data, U, W);
  const double v_minus = -saltus::point_velocity(data, 0, toe.position).z();
  ASSERT_GT(v_minus, 0.5);

  const double dissipation = 0.5, mu = 0.0;
  double error_before = std::numeric_limits<double>::infinity();
  for (double k : {1e6, 1e7, 1e8}) {
    const saltus::CompliantGround g{k, 1.5, dissipation, mu, 1e-3};
    const double e = point_mass_restitution(g, 1.0, v_minus);
    const auto rigid =
        saltus::contact_impact(model, data, U, W, std::span(&toe, 1), saltus::ImpactLaw{mu, e});
    ASSERT_EQ(rigid.outcome, saltus::ContactModeChoice::Outcome::unique);
    // The compliant contact, RK4 with a step well inside its duration, until the toe leaves.
    saltus::VectorU<double, 2> u = U, w = W;
    const double dt = 2e-4 / std::sqrt(k / 1e6);
    saltus::ContactForcesTpl<double> forces;
    auto accel = [&](const saltus::VectorU<double, 2>& uu, const saltus::VectorU<double, 2>& ww) {
      saltus::forward_kinematics(model, data, uu, ww);
      return saltus::VectorU<double, 2>(saltus::compliant_dynamics(
          model, data, saltus::LinkTorques<double, 2>::Zero(), std::span(&toe, 1), g, forces));
    };
    for (int step = 0; step < 200000; ++step) {
      saltus_test::rk4_step<2>(u, w, dt, accel);
      saltus::forward_kinematics(model, data, u, w);
      if (step > 2 && saltus::point_position(data, 0, toe.position).z() >= 0) break;
    }
    const double error = (w - rigid.W_plus).cwiseAbs().maxCoeff();
    EXPECT_LT(error, error_before) << "k = " << k;
    error_before = error;
  }
  EXPECT_LT(error_before, 0.05);
}

}  // namespace
