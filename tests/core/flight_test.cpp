// Flight without torques: ballistic CoG, conserved momenta and energy, joint forces consistent
// with the rotational free-body equations. Fixed-step RK4, dt = 1e-4, 0.5 s.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_util.hpp"

namespace {

constexpr int N = 4;
using Vec = saltus_test::VecU<N>;
using Torques = saltus::LinkTorques<double, N>;
using Eigen::Vector3d;

struct Totals {
  Vector3d com, p, h;  // CoG, linear momentum, angular momentum about the CoG
  double energy;
};

/// Whole-body totals from the reference kinematics (no saltus quantities involved).
Totals ref_totals(const saltus::Model& model, const Vec& U, const Vec& W) {
  const auto pose = saltus_test::ref_pose<N>(model, U);
  const auto V = saltus_test::ref_velocities<N>(model, pose, W);
  Totals t;
  t.com = saltus_test::ref_com<N>(model, pose);
  t.p.setZero();
  t.h.setZero();
  for (int i = 0; i < N; ++i) {
    const auto& b = model.bodies[i];
    const Vector3d w = W.segment<3>(3 + 3 * i);
    t.p += b.mass * V[i];
    t.h += b.mass * (pose.X[i] - t.com).cross(V[i]) + pose.A[i] * b.inertia.cwiseProduct(w);
  }
  t.energy = saltus_test::ref_energy<N>(model, U, W);
  return t;
}

void run_flight(const saltus::Model& model, Vec U, Vec W, const char* label) {
  saltus::Data data;
  const double m = model.total_mass();
  const Vector3d g = model.gravity;
  auto accel = [&](const Vec& u, const Vec& w) {
    return Vec(
        saltus::forward_dynamics(model, data, u, w, Torques::Zero(), saltus::Contact::flight));
  };
  const Totals t0 = ref_totals(model, U, W);
  const Vector3d v0 = t0.p / m;
  const double dt = 1e-4;
  double e_com = 0, e_p = 0, e_h = 0, e_E = 0, e_api = 0;
  std::array<double, 2> e_fb{0, 0};
  for (int k = 1; k <= 5000; ++k) {
    saltus_test::rk4_step<N>(U, W, dt, accel);
    const double t = k * dt;
    const Totals tk = ref_totals(model, U, W);
    e_com = std::max(e_com, (tk.com - (t0.com + v0 * t + 0.5 * g * t * t)).norm());
    e_p = std::max(e_p, (tk.p - (t0.p + m * g * t)).norm() / t0.p.norm());
    e_h = std::max(e_h, (tk.h - t0.h).norm() / t0.h.norm());
    e_E = std::max(e_E, std::abs(tk.energy - t0.energy) / std::abs(t0.energy));
    if (k % 250 == 0) {
      // saltus' quantities agree with the reference ones
      saltus::forward_dynamics(model, data, U, W, Torques::Zero(), saltus::Contact::flight);
      const Vector3d c = saltus::center_of_mass(model, data);
      e_api = std::max({e_api, (c - tk.com).norm(),
                        (saltus::linear_momentum(model, data) - tk.p).norm() / t0.p.norm(),
                        (saltus::com_velocity(model, data) - tk.p / m).norm(),
                        (saltus::angular_momentum(model, data, c) - tk.h).norm() / t0.h.norm()});
      // joint forces: rotational free-body equations during flight (Gamma_1 = 0)
      saltus::joint_forces(model, data);
      EXPECT_EIGEN_NEAR(data.Gamma[0], Vector3d::Zero(), 0.0);
      const auto r = saltus_test::free_body_residuals<N>(model, data, Torques::Zero());
      e_fb = {std::max(e_fb[0], r[0]), std::max(e_fb[1], r[1])};
    }
  }
  std::printf(
      "%s: |h0| = %.4g N m s, max CoG error %.3g m, momentum rel %.3g, angular momentum rel %.3g, "
      "energy rel %.3g, api mismatch %.3g, free-body residuals %.3g N / %.3g N m\n",
      label, t0.h.norm(), e_com, e_p, e_h, e_E, e_api, e_fb[0], e_fb[1]);
  EXPECT_GT(t0.h.norm(), 1.0);
  EXPECT_LT(e_com, 1e-9);
  EXPECT_LT(e_p, 1e-9);
  EXPECT_LT(e_h, 1e-9);
  EXPECT_LT(e_E, 1e-9);
  EXPECT_LT(e_api, 1e-12);
  EXPECT_LT(e_fb[0], 1e-9);
  EXPECT_LT(e_fb[1], 1e-9);
}

TEST(Flight, GeneralStatePaperModel) {
  run_flight(saltus::hemami_wyman_2012(), saltus_test::general_U4(), saltus_test::general_W4(),
             "paper");
}

TEST(Flight, GeneralStatePhysicalModel) {
  run_flight(saltus::hemami_wyman_2012_physical(), saltus_test::general_U4(),
             saltus_test::general_W4(), "physical");
}

TEST(Flight, RandomState) {
  saltus_test::StateGen gen(43);
  Vec U = gen.U<N>(), W = gen.W<N>(2.0);
  run_flight(saltus::hemami_wyman_2012_physical(), U, W, "random");
}

// Sagittal symmetry: from a pure pitch state roll and yaw stay zero (contact and flight).
TEST(Flight, PurePitchStaysPlanar) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  for (saltus::Contact contact : {saltus::Contact::pinned, saltus::Contact::flight}) {
    Vec U = saltus::pinned_pitch_posture<4>(model, saltus::paper_squat_pitch());
    Vec W = Vec::Zero();
    for (int i = 0; i < N; ++i) W(3 + 3 * i + 1) = std::array{0.7, -1.3, 2.1, -0.9}[i];
    saltus::pin_toe(model, U, W);
    Torques Ni = Torques::Zero();
    Ni.row(1) << 5.0, -12.0, 8.0, -3.0;
    auto accel = [&](const Vec& u, const Vec& w) {
      return Vec(saltus::forward_dynamics(model, data, u, w, Ni, contact));
    };
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {
      saltus_test::rk4_step<N>(U, W, 1e-4, accel);
      for (int i = 0; i < N; ++i)
        worst = std::max({worst, std::abs(U(3 + 3 * i)), std::abs(U(5 + 3 * i)),
                          std::abs(W(3 + 3 * i)), std::abs(W(5 + 3 * i))});
      worst = std::max({worst, std::abs(U(1)), std::abs(W(1))});
    }
    EXPECT_LT(worst, 1e-13);
  }
}

}  // namespace
