// M = Ha' J Ha (eq. 15) and the generalised forces, against dense products built in the test.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace {

constexpr int N = 4;
using Vec = saltus_test::VecU<N>;
using Eigen::Vector3d;
using Dense6N = Eigen::Matrix<double, 6 * N, 6 * N>;

/// J = diag(m_1 I3, ..., m_N I3, I_1, ..., I_N), ordered like Ha's rows.
Dense6N J_matrix(const saltus::Model& model) {
  Eigen::Matrix<double, 6 * N, 1> d;
  for (int i = 0; i < N; ++i) {
    d.segment<3>(3 * i).setConstant(model.bodies[i].mass);
    d.segment<3>(3 * N + 3 * i) = model.bodies[i].inertia;
  }
  return d.asDiagonal();
}

struct Case {
  std::string name;
  Vec U, W;
  saltus::LinkTorques<double, N> Ni;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  saltus_test::StateGen gen(17);
  saltus::LinkTorques<double, N> t0;
  t0 << 3.1, -7.4, 12.0, -0.6, 1.9, 4.4, -2.2, 0.5, -8.8, 6.3, -1.7, 2.5;
  out.push_back({"general", saltus_test::general_U4(), saltus_test::general_W4(), t0});
  for (int k = 0; k < 8; ++k)
    out.push_back({"random" + std::to_string(k), gen.U<N>(), gen.W<N>(3.0), gen.torques<N>()});
  return out;
}

TEST(MassMatrix, EqualsDenseHaTransposeJHa) {
  for (const saltus::Model& model :
       {saltus::hemami_wyman_2012(), saltus::hemami_wyman_2012_physical()}) {
    saltus::Data data;
    const Dense6N J = J_matrix(model);
    for (const Case& c : cases()) {
      saltus::forward_kinematics(model, data, c.U, c.W);
      const auto Ha = saltus::Ha_matrix(model, data);
      const Eigen::Matrix<double, 15, 15> dense = Ha.transpose() * J * Ha;
      const auto& M = saltus::mass_matrix(model, data);
      EXPECT_EIGEN_NEAR(M, dense, 1e-12) << c.name;
      // off-diagonal blocks are mirrored exactly, diagonal blocks (J + mu P'P + m Q'Q) to round-off
      EXPECT_EIGEN_NEAR(M, M.transpose(), 1e-14) << c.name;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 15, 15>> es(M);
      EXPECT_GT(es.eigenvalues().minCoeff(), 1e-6) << c.name;
      // M_00 = total mass
      EXPECT_EIGEN_NEAR(M.topLeftCorner(3, 3), 70.0 * Eigen::Matrix3d::Identity(), 1e-13);
    }
  }
}

TEST(MassMatrix, HalfWTransposeMWIsTheKineticEnergy) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  for (const Case& c : cases()) {
    saltus::forward_kinematics(model, data, c.U, c.W);
    const auto& M = saltus::mass_matrix(model, data);
    const double t_M = 0.5 * c.W.dot(M * c.W);
    // by hand from the reference velocities
    const auto p = saltus_test::ref_pose<N>(model, c.U);
    const auto V = saltus_test::ref_velocities<N>(model, p, c.W);
    double t_ref = 0;
    for (int i = 0; i < N; ++i) {
      const Vector3d w = c.W.segment<3>(3 + 3 * i);
      t_ref += 0.5 * model.bodies[i].mass * V[i].squaredNorm() +
               0.5 * w.dot(model.bodies[i].inertia.cwiseProduct(w));
    }
    EXPECT_NEAR(t_M, t_ref, 1e-12 * t_ref) << c.name;
    EXPECT_NEAR(saltus::kinetic_energy(model, data), t_ref, 1e-12 * t_ref) << c.name;
  }
}

// rhs = Ha'(f + N + G) - Ha' J Hb with f_i = -Omega_i x J_i Omega_i and G_i = m_i g.
TEST(MassMatrix, GeneralizedForcesEqualTheDenseProjection) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  const Dense6N J = J_matrix(model);
  for (const Case& c : cases()) {
    saltus::forward_kinematics(model, data, c.U, c.W);
    const auto Ha = saltus::Ha_matrix(model, data);
    Eigen::Matrix<double, 6 * N, 1> fNG = Eigen::Matrix<double, 6 * N, 1>::Zero();
    for (int i = 0; i < N; ++i) {
      const auto& b = model.bodies[i];
      const Vector3d w = c.W.segment<3>(3 + 3 * i);
      fNG.segment<3>(3 * i) = b.mass * Vector3d(0, 0, -9.81);
      fNG.segment<3>(3 * N + 3 * i) = -w.cross(Vector3d(b.inertia.cwiseProduct(w))) + c.Ni.col(i);
    }
    const Vec dense = Ha.transpose() * fNG - Ha.transpose() * J * saltus::Hb_vector(data);
    const auto& rhs = saltus::generalized_forces(model, data, c.Ni);
    EXPECT_EIGEN_NEAR(rhs, dense, 1e-10) << c.name;
    EXPECT_GT(rhs.norm(), 100.0);  // non-trivial
  }
}

}  // namespace
