// Attitude convention A(Theta) = Ry(pitch) Rx(roll) Rz(yaw) and the rate maps B, C.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "test_util.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using saltus_test::ref_attitude;
using saltus_test::vee;

std::vector<Vector3d> general_thetas() {
  std::vector<Vector3d> out;
  const auto th = saltus_test::general_theta4();
  for (int i = 0; i < 4; ++i) out.push_back(th.col(i));
  saltus_test::StateGen gen(11);
  for (int k = 0; k < 16; ++k)
    out.emplace_back(gen.uniform(-1.2, 1.2), gen.uniform(-3.0, 3.0), gen.uniform(-3.0, 3.0));
  // flat foot, with and without roll/yaw
  out.emplace_back(0.0, -std::numbers::pi / 2, 0.0);
  out.emplace_back(0.13, -std::numbers::pi / 2, -0.11);
  return out;
}

TEST(Attitude, IsARotationAndMatchesAngleAxisComposition) {
  for (const Vector3d& th : general_thetas()) {
    const Matrix3d A = saltus::attitude_matrix(th);
    EXPECT_EIGEN_NEAR(A.transpose() * A, Matrix3d::Identity(), 1e-14) << th.transpose();
    EXPECT_NEAR(A.determinant(), 1.0, 1e-14);
    EXPECT_EIGEN_NEAR(A, ref_attitude(th), 1e-14) << th.transpose();
  }
}

TEST(Attitude, PurePitchIsRy) {
  for (double p : {0.83, -3.0 * std::numbers::pi / 8.0, -std::numbers::pi / 2, 2.9}) {
    const double c = std::cos(p), s = std::sin(p);
    Matrix3d expected;
    expected << c, 0, s, 0, 1, 0, -s, 0, c;
    EXPECT_EIGEN_NEAR(saltus::attitude_matrix(Vector3d(0, p, 0)), expected, 1e-15);
  }
  // pure roll and pure yaw are the elementary rotations about x and z
  const double a = 0.37, c = std::cos(a), s = std::sin(a);
  Matrix3d rx, rz;
  rx << 1, 0, 0, 0, c, -s, 0, s, c;
  rz << c, -s, 0, s, c, 0, 0, 0, 1;
  EXPECT_EIGEN_NEAR(saltus::attitude_matrix(Vector3d(a, 0, 0)), rx, 1e-15);
  EXPECT_EIGEN_NEAR(saltus::attitude_matrix(Vector3d(0, 0, a)), rz, 1e-15);
  // order: pitch applied last (outermost)
  const Vector3d th(0.13, 0.83, -0.11);
  Matrix3d ry;
  ry << std::cos(0.83), 0, std::sin(0.83), 0, 1, 0, -std::sin(0.83), 0, std::cos(0.83);
  Matrix3d rx2, rz2;
  rx2 << 1, 0, 0, 0, std::cos(0.13), -std::sin(0.13), 0, std::sin(0.13), std::cos(0.13);
  rz2 << std::cos(-0.11), -std::sin(-0.11), 0, std::sin(-0.11), std::cos(-0.11), 0, 0, 0, 1;
  EXPECT_EIGEN_NEAR(saltus::attitude_matrix(th), ry * rx2 * rz2, 1e-15);
}

// A' dA/dt = Omega~ along dTheta/dt = B(Theta) Omega, by central differences of A.
TEST(Attitude, RatesFromOmegaMatchesFiniteDifferences) {
  const std::vector<Vector3d> omegas = {
      {0.7, -1.3, 2.1}, {-2.4, 0.35, -0.9}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  double worst = 0;
  for (const Vector3d& th : general_thetas()) {
    const Matrix3d B = saltus::rates_from_omega(th);
    const Matrix3d C = saltus::omega_from_rates(th);
    EXPECT_EIGEN_NEAR(C * B, Matrix3d::Identity(), 1e-13) << th.transpose();
    EXPECT_EIGEN_NEAR(B * C, Matrix3d::Identity(), 1e-13) << th.transpose();
    for (const Vector3d& w : omegas) {
      const Vector3d dth = B * w;
      const Matrix3d dA =
          saltus_test::fd1([&](double t) { return Matrix3d(ref_attitude(th + t * dth)); }, 1e-3);
      const Matrix3d Om = ref_attitude(th).transpose() * dA;
      // skew to FD accuracy, and equal to Omega~
      EXPECT_EIGEN_NEAR(Om, saltus_test::ref_skew(w), 1e-9) << th.transpose();
      worst = std::max(worst, (vee(Om) - w).cwiseAbs().maxCoeff());
      // C maps the rates back to Omega
      EXPECT_EIGEN_NEAR(C * dth, w, 1e-13);
    }
  }
  RecordProperty("max_fd_error", std::to_string(worst));
  EXPECT_LT(worst, 1e-9);
}

TEST(Attitude, FlatFootIsRegular) {
  for (const Vector3d& th :
       {Vector3d(0, -std::numbers::pi / 2, 0), Vector3d(0.13, -std::numbers::pi / 2, -0.11),
        Vector3d(-0.07, -std::numbers::pi / 2, 0.17)}) {
    const Matrix3d B = saltus::rates_from_omega(th);
    ASSERT_TRUE(B.allFinite());
    EXPECT_LT(B.norm(), 3.0);
    EXPECT_EIGEN_NEAR(saltus::omega_from_rates(th) * B, Matrix3d::Identity(), 1e-14);
    EXPECT_NEAR(saltus::attitude_regularity(th), std::abs(std::cos(th(0))), 1e-15);
    EXPECT_GT(saltus::attitude_regularity(th), 0.99);
  }
  // pure pitch: B is the identity on the pitch axis (dpitch/dt = Omega_y)
  const Matrix3d B = saltus::rates_from_omega(Vector3d(0, -std::numbers::pi / 2, 0));
  EXPECT_EIGEN_NEAR(B, Matrix3d::Identity(), 1e-15);
  // the singularity is where the convention says: roll = pi/2
  EXPECT_NEAR(saltus::attitude_regularity(Vector3d(std::numbers::pi / 2, 0.3, 0.2)), 0.0, 1e-15);
}

}  // namespace

namespace {

// sin_cos_batch (the kinematics' trigonometry for double) against the
// long-double library functions: within 2e-16 over [-1e5, 1e5], and std::sin/std::cos exactly
// when any argument is out of range or not finite.
TEST(Attitude, SinCosBatchIsAccurateAndFallsBack) {
  saltus_test::StateGen gen(29);
  double worst = 0;
  for (double range : {0.8, 4.0, 100.0, 1e5}) {
    for (int it = 0; it < 20000; ++it) {
      double x[12], s[12], c[12];
      for (double& v : x) v = gen.uniform(-range, range);
      saltus::detail::sin_cos_batch<12>(x, s, c);
      for (int k = 0; k < 12; ++k) {
        const long double ls = std::sin(static_cast<long double>(x[k]));
        const long double lc = std::cos(static_cast<long double>(x[k]));
        worst = std::max({worst, std::abs(static_cast<double>(s[k] - ls)),
                          std::abs(static_cast<double>(c[k] - lc))});
      }
    }
  }
  EXPECT_LT(worst, 2e-16);
  // Quadrant boundaries and exact values.
  const double pi = std::numbers::pi;
  double x[8] = {0.0, -0.0, pi / 4, pi / 2, pi, -pi / 2, 3 * pi / 4, 1e-300};
  double s[8], c[8];
  saltus::detail::sin_cos_batch<8>(x, s, c);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(s[k], std::sin(x[k]), 2e-16) << x[k];
    EXPECT_NEAR(c[k], std::cos(x[k]), 2e-16) << x[k];
  }
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(s[7], 1e-300);
  // One argument past the limit, or a NaN: the whole batch from the library.
  for (double bad : {2e5, -1e300, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    double y[3] = {0.3, bad, -2.0}, ys[3], yc[3];
    saltus::detail::sin_cos_batch<3>(y, ys, yc);
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(std::sin(y[k]))) {
        EXPECT_TRUE(std::isnan(ys[k]) && std::isnan(yc[k]));
      } else {
        EXPECT_EQ(ys[k], std::sin(y[k]));
        EXPECT_EQ(yc[k], std::cos(y[k]));
      }
    }
  }
}

}  // namespace
