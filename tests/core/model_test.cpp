// Model parameters (Table 1), validation, and the paper's squat posture.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "test_util.hpp"

namespace {

using Eigen::Vector3d;

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

/// The message validate() throws, or "" when it does not throw ModelError.
std::string error_of(const saltus::Model& m) {
  try {
    saltus::validate(m);
  } catch (const saltus::ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(Model, Table1) {
  const saltus::Model m = saltus::hemami_wyman_2012();
  const double mass[4] = {2, 6, 16, 46};
  const double r[4] = {-0.15, -0.27, -0.25, -0.28};
  const double s[4] = {0.15, 0.24, 0.20, 0.28};
  const Vector3d I[4] = {{0.0193, 0.0154, 0.0047},
                         {0.2411, 0.21, 0.567},
                         {0.2963, 0.18, 0.1735},
                         {2.35, 0.900, 0.4570}};
  const char* names[4] = {"foot", "leg", "thigh", "trunk"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(m.bodies[i].name, names[i]);
    EXPECT_EQ(m.bodies[i].mass, mass[i]);
    EXPECT_EQ(m.bodies[i].r, Vector3d(0, 0, r[i]));
    EXPECT_EQ(m.bodies[i].s, Vector3d(0, 0, s[i]));
    EXPECT_EQ(m.bodies[i].inertia, I[i]);
  }
  EXPECT_EQ(m.gravity, Vector3d(0, 0, -9.81));
  EXPECT_DOUBLE_EQ(m.total_mass(), 70.0);
  EXPECT_NEAR(m.weight(), 686.7, 1e-12);
  EXPECT_EQ(m.dof(), 15);
  EXPECT_EQ(m.size(), 4);

  // the physical variant differs only in leg I_zz and trunk I_xx; I_yy (pitch) untouched
  const saltus::Model p = saltus::hemami_wyman_2012_physical();
  EXPECT_EQ(p.bodies[1].inertia, Vector3d(0.2411, 0.21, 0.40));
  EXPECT_EQ(p.bodies[3].inertia, Vector3d(1.30, 0.900, 0.4570));
  EXPECT_EQ(p.bodies[0].inertia, m.bodies[0].inertia);
  EXPECT_EQ(p.bodies[2].inertia, m.bodies[2].inertia);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(p.bodies[i].inertia(1), m.bodies[i].inertia(1));
}

TEST(Model, ValidateWarnsAboutTheTriangleInequality) {
  const auto w = saltus::validate(saltus::hemami_wyman_2012());
  ASSERT_EQ(w.size(), 2u);
  EXPECT_TRUE(contains(w[0], "triangle inequality")) << w[0];
  EXPECT_TRUE(contains(w[0], "body 2")) << w[0];
  EXPECT_TRUE(contains(w[0], "leg")) << w[0];
  EXPECT_TRUE(contains(w[1], "triangle inequality")) << w[1];
  EXPECT_TRUE(contains(w[1], "body 4")) << w[1];
  EXPECT_TRUE(contains(w[1], "trunk")) << w[1];
  EXPECT_TRUE(saltus::validate(saltus::hemami_wyman_2012_physical()).empty());
  // the boundary (a flat plate, I_zz = I_xx + I_yy) is legal
  saltus::Model m = saltus::hemami_wyman_2012_physical();
  m.bodies[0].inertia = Vector3d(0.01, 0.02, 0.03);
  EXPECT_TRUE(saltus::validate(m).empty());
}

TEST(Model, ValidateRefusesWhatCannotBeSimulated) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[2].mass = 0.0;
    const std::string e = error_of(m);
    EXPECT_TRUE(contains(e, "body 3") && contains(e, "thigh") && contains(e, "mass")) << e;
  }
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[0].mass = -2.0;
    const std::string e = error_of(m);
    EXPECT_TRUE(contains(e, "body 1") && contains(e, "mass") && contains(e, "-2")) << e;
  }
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[3].mass = nan;
    EXPECT_TRUE(contains(error_of(m), "mass")) << error_of(m);
  }
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[1].inertia(1) = nan;
    const std::string e = error_of(m);
    EXPECT_TRUE(contains(e, "body 2") && contains(e, "inertia")) << e;
  }
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[3].inertia(2) = 0.0;
    const std::string e = error_of(m);
    EXPECT_TRUE(contains(e, "body 4") && contains(e, "inertia")) << e;
  }
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[0].inertia(0) = -0.01;
    EXPECT_TRUE(contains(error_of(m), "inertia")) << error_of(m);
  }
  {
    // Positive but so thin or so light that the mass matrix is singular in double.
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[3].inertia(2) = 4.9e-324;
    const std::string e = error_of(m);
    EXPECT_TRUE(contains(e, "body 4") && contains(e, "1e-9 times its largest")) << e;
    m = saltus::hemami_wyman_2012_physical();
    m.bodies[0].mass = 1e-9;
    EXPECT_TRUE(contains(error_of(m), "1e-9 times the heaviest")) << error_of(m);
  }
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[2].r = m.bodies[2].s;
    const std::string e = error_of(m);
    EXPECT_TRUE(contains(e, "body 3") && contains(e, "zero-length")) << e;
  }
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.bodies[1].s(0) = nan;
    EXPECT_FALSE(error_of(m).empty());
  }
  {
    saltus::Model m = saltus::hemami_wyman_2012_physical();
    m.gravity(2) = nan;
    EXPECT_TRUE(contains(error_of(m), "gravity")) << error_of(m);
  }
  // ModelError is an std::invalid_argument
  saltus::Model m = saltus::hemami_wyman_2012();
  m.bodies[0].mass = 0;
  EXPECT_THROW(saltus::validate(m), std::invalid_argument);
}

// Section 4: the paper's squat, pitch [-3pi/8, pi/4, -pi/3, pi/3], toe at the origin.
TEST(Model, PaperSquatPosture) {
  const Eigen::Vector4d p = saltus::paper_squat_pitch();
  EXPECT_DOUBLE_EQ(p(0), -3.0 * std::numbers::pi / 8.0);
  EXPECT_DOUBLE_EQ(p(1), std::numbers::pi / 4.0);
  EXPECT_DOUBLE_EQ(p(2), -std::numbers::pi / 3.0);
  EXPECT_DOUBLE_EQ(p(3), std::numbers::pi / 3.0);
  const saltus::Model m = saltus::hemami_wyman_2012();
  const auto U = saltus::pinned_pitch_posture<4>(m, p);
  saltus::Data data;
  saltus::forward_kinematics(m, data, U, saltus_test::VecU<4>::Zero());
  EXPECT_EIGEN_NEAR(data.X[0], Vector3d(-0.1386, 0, 0.0574), 1e-4);
  EXPECT_EIGEN_NEAR(saltus::center_of_mass(m, data), Vector3d(-0.0837, 0, 0.7174), 1e-4);
  // by hand: foot CoG = -A_1 r_1 = 0.15 (sin p1, 0, cos p1)
  EXPECT_EIGEN_NEAR(data.X[0], Vector3d(0.15 * std::sin(p(0)), 0, 0.15 * std::cos(p(0))), 1e-15);
  EXPECT_EIGEN_NEAR(saltus_test::ref_com<4>(m, saltus_test::ref_pose<4>(m, U)),
                    Vector3d(-0.0837, 0, 0.7174), 1e-4);
  EXPECT_LT(saltus::toe_position(m, data).norm(), 1e-16);
  // pinned_posture with a general 3-D Theta also pins the toe
  const auto U3 = saltus::pinned_posture<4>(m, saltus_test::general_theta4());
  EXPECT_LT(saltus_test::ref_pose<4>(m, U3).toe.norm(), 1e-15);
  EXPECT_EIGEN_NEAR(U3.tail<12>(), saltus_test::general_U4().tail<12>(), 0.0);
}

}  // namespace
