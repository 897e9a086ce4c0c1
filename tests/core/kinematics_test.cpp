// Kinematic operators of eq. 8, 14, 16-18 against finite differences of positions computed
// independently from the model (eq. 8 written in the test, attitudes from Eigen::AngleAxis).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_util.hpp"

namespace {

constexpr int N = 4;
using Vec = saltus_test::VecU<N>;
using Free = Eigen::Matrix<double, 6 * N, 1>;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using saltus_test::ref_pose;

const saltus::Model kModel = saltus::hemami_wyman_2012();

struct Case {
  std::string name;
  Vec U, W;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({"general", saltus_test::general_U4(), saltus_test::general_W4()});
  saltus_test::StateGen gen(3);
  for (int k = 0; k < 8; ++k)
    out.push_back({"random" + std::to_string(k), gen.U<N>(), gen.W<N>(2.5)});
  return out;
}

/// d/dt of the 24 free-body coordinates [X_1..X_4; "attitudes"] along U(t) = U + t dU, where the
/// attitude part is vee(A_i' dA_i/dt) (the body angular velocity).
Free free_velocity_fd(const Vec& U, const Vec& dU) {
  const auto p0 = ref_pose<N>(kModel, U);
  const double h = 1e-3;
  Free v;
  v.head<3 * N>() = saltus_test::fd1(
      [&](double t) {
        return Eigen::Matrix<double, 3 * N, 1>(ref_pose<N>(kModel, Vec(U + t * dU)).stacked());
      },
      h);
  for (int i = 0; i < N; ++i) {
    const Matrix3d dA = saltus_test::fd1(
        [&](double t) {
          return Matrix3d(saltus_test::ref_attitude(Vector3d((U + t * dU).segment<3>(3 + 3 * i))));
        },
        h);
    v.segment<3>(3 * N + 3 * i) = saltus_test::vee(p0.A[i].transpose() * dA);
  }
  return v;
}

TEST(Kinematics, ForwardKinematicsMatchesEq8) {
  saltus::Data data;
  for (const Case& c : cases()) {
    saltus::forward_kinematics(kModel, data, c.U, c.W);
    const auto p = ref_pose<N>(kModel, c.U);
    const auto V = saltus_test::ref_velocities<N>(kModel, p, c.W);
    for (int i = 0; i < N; ++i) {
      EXPECT_EIGEN_NEAR(data.A[i], p.A[i], 1e-14) << c.name << " body " << i + 1;
      EXPECT_EIGEN_NEAR(data.X[i], p.X[i], 1e-14) << c.name << " body " << i + 1;
      EXPECT_EIGEN_NEAR(data.V[i], V[i], 1e-13) << c.name << " body " << i + 1;
    }
    EXPECT_EIGEN_NEAR(saltus::toe_position(kModel, data), p.toe, 1e-14);
    // chain points: toe, ankle, knee, hip, top; each joint seen from both bodies
    EXPECT_EIGEN_NEAR(saltus::chain_point(kModel, data, 0), p.toe, 1e-14);
    for (int k = 1; k < N; ++k) {
      const Vector3d below = p.X[k - 1] + p.A[k - 1] * kModel.bodies[k - 1].s;
      const Vector3d above = p.X[k] + p.A[k] * kModel.bodies[k].r;
      EXPECT_EIGEN_NEAR(below, above, 1e-14);
      EXPECT_EIGEN_NEAR(saltus::chain_point(kModel, data, k), below, 1e-14);
    }
    EXPECT_EIGEN_NEAR(saltus::chain_point(kModel, data, N),
                      Vector3d(p.X[N - 1] + p.A[N - 1] * kModel.bodies[N - 1].s), 1e-14);
  }
  EXPECT_THROW(saltus::chain_point(kModel, data, N + 1), std::out_of_range);
  EXPECT_THROW(saltus::chain_point(kModel, data, -1), std::out_of_range);
}

// position_kinematics fills what it says exactly as forward_kinematics does, and leaves the Ha
// blocks and Hb alone.
TEST(Kinematics, PositionKinematicsIsForwardKinematicsWithoutHa) {
  saltus::Data full, part;
  for (const Case& c : cases()) {
    saltus::forward_kinematics(kModel, full, c.U, c.W);
    for (int i = 0; i < N; ++i) {
      part.P[i].setConstant(7.0);
      part.Q[i].setConstant(7.0);
      part.Hb[i].setConstant(7.0);
    }
    saltus::position_kinematics(kModel, part, c.U, c.W);
    for (int i = 0; i < N; ++i) {
      EXPECT_EQ(part.A[i], full.A[i]) << c.name << " body " << i + 1;
      EXPECT_EQ(part.X[i], full.X[i]) << c.name << " body " << i + 1;
      EXPECT_EQ(part.V[i], full.V[i]) << c.name << " body " << i + 1;
      EXPECT_EQ(part.omega[i], full.omega[i]) << c.name << " body " << i + 1;
      EXPECT_EQ(part.trig[i].cr, full.trig[i].cr) << c.name << " body " << i + 1;
      EXPECT_EQ(part.P[i], Matrix3d::Constant(7.0));
      EXPECT_EQ(part.Q[i], Matrix3d::Constant(7.0));
      EXPECT_EQ(part.Hb[i], Vector3d::Constant(7.0));
    }
    EXPECT_EQ(saltus::center_of_mass(kModel, part), saltus::center_of_mass(kModel, full));
    EXPECT_EQ(saltus::com_velocity(kModel, part), saltus::com_velocity(kModel, full));
  }
}

// Ha W = d/dt (free-body coordinates) along dU = configuration_rates(U, W), for general W and
// for every unit W (the whole Jacobian).
TEST(Kinematics, HaIsTheDerivativeOfTheFreeBodyPositions) {
  saltus::Data data;
  double worst = 0;
  for (const Case& c : cases()) {
    saltus::forward_kinematics(kModel, data, c.U, c.W);
    const auto Ha = saltus::Ha_matrix(kModel, data);
    std::vector<Vec> Ws = {c.W};
    for (int k = 0; k < 3 + 3 * N; ++k) Ws.push_back(Vec::Unit(k));
    for (const Vec& W : Ws) {
      const Vec dU = saltus::configuration_rates<double, N>(c.U, W);
      const Free fd = free_velocity_fd(c.U, dU);
      const Free an = Ha * W;
      EXPECT_EIGEN_NEAR(an, fd, 1e-9) << c.name;
      worst = std::max(worst, (an - fd).cwiseAbs().maxCoeff());
    }
    // the blocks in data agree with the dense matrix (V_i = data.V from the same W)
    const Free hw = Ha * c.W;
    for (int i = 0; i < N; ++i) EXPECT_EIGEN_NEAR(hw.segment<3>(3 * i), data.V[i], 1e-13);
  }
  std::printf("Ha: max |Ha W - FD| = %.3g\n", worst);
}

// Free-body accelerations = Ha dW/dt + Hb: second central differences of the positions along the
// trajectory U(t) integrated with W(t) = W + t Wdot.
TEST(Kinematics, HbIsTheCentripetalPartOfTheAcceleration) {
  saltus::Data data;
  saltus_test::StateGen gen(5);
  double worst = 0;
  int idx = 0;
  for (const Case& c : cases()) {
    const Vec Wdot = idx++ == 0 ? saltus_test::general_Wdot4() : gen.W<N>(4.0);
    for (const Vec& Wd : {Wdot, Vec(Vec::Zero())}) {
      saltus::forward_kinematics(kModel, data, c.U, c.W);
      const Free acc = saltus::Ha_matrix(kModel, data) * Wd + saltus::Hb_vector(data);
      const Eigen::Matrix<double, 3 * N, 1> fd = saltus_test::fd2(
          [&](double t) {
            const Vec Ut = saltus_test::integrate_prescribed<N>(c.U, c.W, Wd, t);
            return Eigen::Matrix<double, 3 * N, 1>(ref_pose<N>(kModel, Ut).stacked());
          },
          4e-3);
      EXPECT_EIGEN_NEAR(acc.head<3 * N>(), fd, 1e-7) << c.name;
      worst = std::max(worst, (acc.head<3 * N>() - fd).cwiseAbs().maxCoeff());
      // rotational rows: dOmega/dt = Wdot, nothing centripetal
      EXPECT_EIGEN_NEAR(acc.tail<3 * N>(), Wd.tail<3 * N>(), 1e-15);
      for (int i = 0; i < N; ++i)
        EXPECT_EIGEN_NEAR(
            data.Hb[i],
            acc.segment<3>(3 * i) - (saltus::Ha_matrix(kModel, data) * Wd).segment<3>(3 * i),
            1e-12);
    }
  }
  std::printf("Hb: max |Ha Wdot + Hb - FD2| = %.3g\n", worst);
}

// Hd' W is the toe velocity (FD of the reference toe position) and toe_velocity() agrees.
TEST(Kinematics, HdTransposeIsTheToeVelocity) {
  saltus::Data data;
  double worst = 0;
  for (const Case& c : cases()) {
    saltus::forward_kinematics(kModel, data, c.U, c.W);
    const Vec dU = saltus::configuration_rates<double, N>(c.U, c.W);
    const Vector3d fd = saltus_test::fd1(
        [&](double t) { return Vector3d(ref_pose<N>(kModel, Vec(c.U + t * dU)).toe); }, 1e-3);
    const Vector3d an = saltus::Hd_matrix(kModel, data).transpose() * c.W;
    EXPECT_EIGEN_NEAR(an, fd, 1e-9) << c.name;
    EXPECT_EIGEN_NEAR(saltus::toe_velocity(kModel, data), an, 1e-14) << c.name;
    EXPECT_EIGEN_NEAR(an, saltus_test::ref_toe_velocity<N>(kModel, c.U, c.W), 1e-14);
    worst = std::max(worst, (an - fd).cwiseAbs().maxCoeff());
    // Hd = [I3; r~_1 A_1'; 0]
    const auto Hd = saltus::Hd_matrix(kModel, data);
    EXPECT_EIGEN_NEAR(Hd.topRows<3>(), Matrix3d::Identity(), 0.0);
    EXPECT_EIGEN_NEAR(Hd.middleRows<3>(3),
                      Matrix3d(saltus_test::ref_skew(kModel.bodies[0].r) *
                               saltus_test::ref_attitude(c.U.segment<3>(3)).transpose()),
                      1e-15);
    EXPECT_EIGEN_NEAR(Hd.bottomRows<3 * N - 3>(), Eigen::MatrixXd::Zero(3 * N - 3, 3), 0.0);
  }
  std::printf("Hd: max |Hd' W - FD| = %.3g\n", worst);
}

// d/dt (Hd' W) = Hd' Wdot - He, so Hd' Wdot = He is zero toe acceleration.
TEST(Kinematics, HeMakesTheToeAccelerationZero) {
  saltus::Data data;
  saltus_test::StateGen gen(9);
  double worst = 0;
  for (const Case& c : cases()) {
    saltus::forward_kinematics(kModel, data, c.U, c.W);
    const auto Hd = saltus::Hd_matrix(kModel, data);
    const Vector3d He = saltus::He_vector(kModel, data);
    // He = -A_1 Omega~_1 Omega~_1 r_1, by hand
    const Vector3d w1 = c.W.segment<3>(3);
    EXPECT_EIGEN_NEAR(
        He,
        Vector3d(-saltus_test::ref_attitude(c.U.segment<3>(3)) * saltus_test::ref_skew(w1) *
                 saltus_test::ref_skew(w1) * kModel.bodies[0].r),
        1e-14);
    Vec Wdot = gen.W<N>(4.0);
    for (int pass = 0; pass < 2; ++pass) {
      const Vector3d fd = saltus_test::fd1(
          [&](double t) {
            const Vec Ut = saltus_test::integrate_prescribed<N>(c.U, c.W, Wdot, t);
            return Vector3d(saltus_test::ref_toe_velocity<N>(kModel, Ut, Vec(c.W + t * Wdot)));
          },
          1e-3);
      const Vector3d an = Hd.transpose() * Wdot - He;
      EXPECT_EIGEN_NEAR(an, fd, 1e-9) << c.name << " pass " << pass;
      worst = std::max(worst, (an - fd).cwiseAbs().maxCoeff());
      if (pass == 0) {
        EXPECT_GT(an.norm(), 1e-2);  // the unconstrained Wdot does accelerate the toe
        // project Wdot onto Hd' Wdot = He (change dV_1/dt only)
        Wdot.head<3>() = He - Hd.middleRows<3>(3).transpose() * Wdot.segment<3>(3);
        ASSERT_EIGEN_NEAR(Vector3d(Hd.transpose() * Wdot), He, 1e-14);
      } else {
        EXPECT_LT(fd.norm(), 1e-9) << c.name;  // zero toe acceleration
      }
    }
  }
  std::printf("He: max |Hd' Wdot - He - FD| = %.3g\n", worst);
}

TEST(Kinematics, ConfigurationRatesArePerBodyB) {
  const Vec U = saltus_test::general_U4(), W = saltus_test::general_W4();
  const Vec dU = saltus::configuration_rates<double, N>(U, W);
  EXPECT_EIGEN_NEAR(dU.head<3>(), W.head<3>(), 0.0);
  for (int i = 0; i < N; ++i) {
    const Vector3d th = U.segment<3>(3 + 3 * i);
    EXPECT_EIGEN_NEAR(Vector3d(saltus::omega_from_rates(th) * dU.segment<3>(3 + 3 * i)),
                      Vector3d(W.segment<3>(3 + 3 * i)), 1e-14);
  }
}

TEST(Kinematics, PinToePutsTheToeAtTheOriginAtRest) {
  Vec U = saltus_test::general_U4(), W = saltus_test::general_W4();
  saltus::pin_toe(kModel, U, W);
  EXPECT_EIGEN_NEAR(ref_pose<N>(kModel, U).toe, Vector3d::Zero(), 1e-15);
  EXPECT_EIGEN_NEAR(saltus_test::ref_toe_velocity<N>(kModel, U, W), Vector3d::Zero(), 1e-15);
  // angles and angular velocities untouched
  EXPECT_EIGEN_NEAR(U.tail<3 * N>(), saltus_test::general_U4().tail<3 * N>(), 0.0);
  EXPECT_EIGEN_NEAR(W.tail<3 * N>(), saltus_test::general_W4().tail<3 * N>(), 0.0);
}

}  // namespace

namespace {

TEST(Kinematics, ConfigurationRatesFromTheStoredSinesAndCosines) {
  saltus::Data data;
  for (const Case& c : cases()) {
    saltus::forward_kinematics(kModel, data, c.U, c.W);
    const Vec from_angles = saltus::configuration_rates<double, N>(c.U, c.W);
    const Vec from_data = saltus::configuration_rates(data, c.W);
    EXPECT_LE((from_angles - from_data).cwiseAbs().maxCoeff(), 1e-14 * from_angles.norm())
        << c.name;
    // Omega = C dTheta/dt undoes it.
    for (int i = 0; i < N; ++i) {
      const Vector3d omega =
          saltus::omega_from_rates(c.U.segment<3>(3 + 3 * i)) * from_data.segment<3>(3 + 3 * i);
      EXPECT_EIGEN_NEAR(omega, c.W.segment<3>(3 + 3 * i), 1e-12) << c.name;
    }
  }
}

}  // namespace
