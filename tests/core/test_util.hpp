#pragma once
/// Shared helpers of the core tests: an Eigen comparison macro, fixed-seed state generators,
/// reference kinematics written independently of saltus (eq. 8 from the model, attitudes from
/// Eigen::AngleAxis), finite differences and a fixed-step RK4.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "saltus/core.hpp"

namespace saltus_test {

// ------------------------------------------------------------------------------------------------
// Comparison
// ------------------------------------------------------------------------------------------------

/// Max-abs-difference comparison of two Eigen expressions with a printout of both on failure.
template <typename DA, typename DB>
::testing::AssertionResult eigen_near(const char* ea, const char* eb, const char* /*etol*/,
                                      const Eigen::MatrixBase<DA>& a,
                                      const Eigen::MatrixBase<DB>& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << ea << " is " << a.rows() << "x" << a.cols() << " but "
                                         << eb << " is " << b.rows() << "x" << b.cols();
  const Eigen::MatrixXd da = a.template cast<double>(), db = b.template cast<double>();
  const double err = (da - db).cwiseAbs().maxCoeff();
  if (da.allFinite() && db.allFinite() && err <= tol) return ::testing::AssertionSuccess();
  Eigen::IOFormat fmt(Eigen::FullPrecision, 0, ", ", "\n", "[", "]");
  std::ostringstream os;
  os << "max |" << ea << " - " << eb << "| = " << err << " > " << tol << "\n"
     << ea << " =\n"
     << da.format(fmt) << "\n"
     << eb << " =\n"
     << db.format(fmt) << "\ndifference =\n"
     << (da - db).format(fmt);
  return ::testing::AssertionFailure() << os.str();
}

#define EXPECT_EIGEN_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::saltus_test::eigen_near, a, b, tol)
#define ASSERT_EIGEN_NEAR(a, b, tol) ASSERT_PRED_FORMAT3(::saltus_test::eigen_near, a, b, tol)

/// |a - b| / max(|b|, floor)
inline double rel_err(double a, double b, double floor = 1e-300) {
  return std::abs(a - b) / std::max(std::abs(b), floor);
}

// ------------------------------------------------------------------------------------------------
// States
// ------------------------------------------------------------------------------------------------

template <int N>
using VecU = saltus::VectorU<double, N>;

/// The hand-picked general 3-D posture of the paper's chain: pitch near the squat, non-zero roll
/// and yaw on every body (columns [roll, pitch, yaw]).
inline Eigen::Matrix<double, 3, 4> general_theta4() {
  Eigen::Matrix<double, 3, 4> th;
  const Eigen::Vector4d pitch =
      saltus::paper_squat_pitch() + Eigen::Vector4d(0.03, -0.05, 0.04, -0.02);
  th.row(0) << 0.13, -0.07, 0.21, 0.05;
  th.row(1) = pitch.transpose();
  th.row(2) << -0.11, 0.17, 0.04, -0.19;
  return th;
}

/// U for general_theta4() with X_1 placed at an arbitrary (not pinned) point.
inline VecU<4> general_U4() {
  VecU<4> U;
  U.head<3>() << 0.047, -0.031, 0.062;
  const auto th = general_theta4();
  for (int i = 0; i < 4; ++i) U.segment<3>(3 + 3 * i) = th.col(i);
  return U;
}

/// A general velocity W = [V_1; Omega_1..4] (not pinned).
inline VecU<4> general_W4() {
  VecU<4> W;
  W << 0.21, -0.08, 0.35,  // V_1
      0.7, -1.3, 0.4,      // Omega_1
      -0.5, 2.1, 0.3,      // Omega_2
      0.9, -1.7, -0.6,     // Omega_3
      -0.3, 1.1, 0.8;      // Omega_4
  return W;
}

/// A general dW/dt for the kinematic checks.
inline VecU<4> general_Wdot4() {
  VecU<4> Wd;
  Wd << -0.9, 0.4, 1.7, 3.1, -2.3, 0.6, -1.9, 4.2, 0.8, 2.7, -3.4, -1.1, -0.6, 1.5, 2.2;
  return Wd;
}

/// Fixed-seed generator of general states of an N-body chain.
class StateGen {
 public:
  explicit StateGen(unsigned seed = 20120528u) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  /// U with |roll| <= 0.3, |yaw| <= 0.4, pitch in [-1.3, 1.3], X_1 within 0.1 m of the origin.
  template <int N>
  VecU<N> U() {
    VecU<N> u;
    for (int k = 0; k < 3; ++k) u(k) = uniform(-0.1, 0.1);
    for (int i = 0; i < N; ++i) {
      u(3 + 3 * i + saltus::kRoll) = uniform(-0.3, 0.3);
      u(3 + 3 * i + saltus::kPitch) = uniform(-1.3, 1.3);
      u(3 + 3 * i + saltus::kYaw) = uniform(-0.4, 0.4);
    }
    return u;
  }
  /// W with components in [-scale, scale] (V_1 in [-scale/3, scale/3]).
  template <int N>
  VecU<N> W(double scale = 2.0) {
    VecU<N> w;
    for (int k = 0; k < 3; ++k) w(k) = uniform(-scale / 3, scale / 3);
    for (int k = 3; k < 3 + 3 * N; ++k) w(k) = uniform(-scale, scale);
    return w;
  }
  /// Link torques, components in [-scale, scale] N m.
  template <int N>
  saltus::LinkTorques<double, N> torques(double scale = 20.0) {
    saltus::LinkTorques<double, N> t;
    for (int i = 0; i < N; ++i)
      for (int k = 0; k < 3; ++k) t(k, i) = uniform(-scale, scale);
    return t;
  }

 private:
  std::mt19937_64 rng_;
};

/// An N-body chain with distinct, physical (triangle inequality holds) parameters.
template <int N>
saltus::Model make_chain(unsigned seed = 7u) {
  std::mt19937_64 rng(seed);
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  saltus::Model m = saltus::make_chain_model(N);
  for (int i = 0; i < N; ++i) {
    auto& b = m.bodies[i];
    b.name = "link" + std::to_string(i + 1);
    b.mass = u(0.8, 12.0) + 0.37 * i;
    // principal moments of a real body: from positive second moments along x, y, z
    const double sx = u(0.002, 0.05), sy = u(0.002, 0.05), sz = u(0.01, 0.2);
    b.inertia = Eigen::Vector3d(sy + sz, sx + sz, sx + sy);
    b.r = Eigen::Vector3d(u(-0.02, 0.02), u(-0.02, 0.02), -u(0.08, 0.3));
    b.s = Eigen::Vector3d(u(-0.02, 0.02), u(-0.02, 0.02), u(0.08, 0.3));
  }
  return m;
}

/// An N-body tree from make_chain's bodies: body i's parent is drawn from the bodies before it
/// (fixed seed; body 2's parent is the root), and every second joint sits at a point `at` of its
/// own on the parent instead of the parent's s.
template <int N>
saltus::Model make_tree(unsigned seed = 11u) {
  saltus::Model m = make_chain<N>(seed);
  std::mt19937_64 rng(seed + 1);
  for (int i = 1; i < N; ++i) {
    auto& b = m.bodies[i];
    b.parent = i == 1 ? 0 : std::uniform_int_distribution<int>(0, i - 1)(rng);
    if (i % 2 == 0)
      b.at = Eigen::Vector3d(std::uniform_real_distribution<double>(-0.1, 0.1)(rng),
                             std::uniform_real_distribution<double>(-0.1, 0.1)(rng),
                             std::uniform_real_distribution<double>(-0.2, 0.2)(rng));
  }
  return m;
}

/// The trees every invariant test runs on: a chain, the paper's body with arms and a 12-body
/// tree (their sizes are the template arguments of the typed tests).
template <int N>
saltus::Model test_model() {
  if constexpr (N == 6)
    return saltus::hemami_wyman_2012_arms();
  else if constexpr (N == 12)
    return make_tree<12>();
  else
    return make_chain<N>();
}

// ------------------------------------------------------------------------------------------------
// Reference kinematics, written from the spec without calling saltus
// ------------------------------------------------------------------------------------------------

/// A(Theta) = Ry(pitch) Rx(roll) Rz(yaw) via Eigen::AngleAxis.
inline Eigen::Matrix3d ref_attitude(const Eigen::Vector3d& th) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(th(1), Vector3d::UnitY()) * AngleAxisd(th(0), Vector3d::UnitX()) *
          AngleAxisd(th(2), Vector3d::UnitZ()))
      .toRotationMatrix();
}

inline Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  const Eigen::Matrix3d K = 0.5 * (S - S.transpose());
  return {K(2, 1), K(0, 2), K(1, 0)};
}

inline Eigen::Matrix3d ref_skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v(2), v(1), v(2), 0, -v(0), -v(1), v(0), 0;
  return m;
}

template <int N>
struct RefPose {
  std::array<Eigen::Matrix3d, N> A;
  std::array<Eigen::Vector3d, N> X;
  Eigen::Vector3d toe;
  /// 3N vector of CoG positions [X_1; ...; X_N].
  Eigen::Matrix<double, 3 * N, 1> stacked() const {
    Eigen::Matrix<double, 3 * N, 1> p;
    for (int i = 0; i < N; ++i) p.template segment<3>(3 * i) = X[i];
    return p;
  }
};

/// Eq. 8 on the tree: X_c = X_p + A_p at_c - A_c r_c for every body c with parent p.
template <int N>
RefPose<N> ref_pose(const saltus::Model& model, const VecU<N>& U) {
  RefPose<N> p;
  for (int i = 0; i < N; ++i) p.A[i] = ref_attitude(U.template segment<3>(3 + 3 * i));
  p.X[0] = U.template head<3>();
  for (int c = 1; c < N; ++c) {
    const int q = model.bodies[c].parent;
    p.X[c] = p.X[q] + p.A[q] * model.joint_on_parent(c) - p.A[c] * model.bodies[c].r;
  }
  p.toe = p.X[0] + p.A[0] * model.bodies[0].r;
  return p;
}

/// Whole-body CoG from the reference pose.
template <int N>
Eigen::Vector3d ref_com(const saltus::Model& model, const RefPose<N>& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double m = 0;
  for (int i = 0; i < N; ++i) {
    c += model.bodies[i].mass * p.X[i];
    m += model.bodies[i].mass;
  }
  return c / m;
}

/// Fourth-order central difference of f at t = 0 with step h: (-f(2h) + 8f(h) - 8f(-h) +
/// f(-2h))/12h.
template <typename F>
auto fd1(F&& f, double h) {
  using R = std::decay_t<decltype(f(0.0))>;
  const R d = (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h);
  return d;
}

/// Richardson-extrapolated second central difference (O(h^4)).
template <typename F>
auto fd2(F&& f, double h) {
  using R = std::decay_t<decltype(f(0.0))>;
  const R f0 = f(0.0);
  const R d1 = (f(h) - 2 * f0 + f(-h)) / (h * h);
  const R d2 = (f(h / 2) - 2 * f0 + f(-h / 2)) / (h * h / 4);
  const R d = (4 * d2 - d1) / 3;
  return d;
}

// ------------------------------------------------------------------------------------------------
// Integration
// ------------------------------------------------------------------------------------------------

/// One classical RK4 step of dU/dt = B(U) W, dW/dt = accel(U, W).
template <int N, typename Accel>
void rk4_step(VecU<N>& U, VecU<N>& W, double dt, Accel&& accel) {
  auto rates = [](const VecU<N>& u, const VecU<N>& w) {
    return saltus::configuration_rates<double, N>(u, w);
  };
  const VecU<N> k1u = rates(U, W), k1w = accel(U, W);
  const VecU<N> U2 = U + 0.5 * dt * k1u, W2 = W + 0.5 * dt * k1w;
  const VecU<N> k2u = rates(U2, W2), k2w = accel(U2, W2);
  const VecU<N> U3 = U + 0.5 * dt * k2u, W3 = W + 0.5 * dt * k2w;
  const VecU<N> k3u = rates(U3, W3), k3w = accel(U3, W3);
  const VecU<N> U4 = U + dt * k3u, W4 = W + dt * k3w;
  const VecU<N> k4u = rates(U4, W4), k4w = accel(U4, W4);
  U += dt / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
  W += dt / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
}

/// Integrates U along dU/dt = B(U) W(t) with the prescribed W(t) = W + t Wdot from 0 to t
/// (t may be negative), in `steps` RK4 steps.
template <int N>
VecU<N> integrate_prescribed(const VecU<N>& U0, const VecU<N>& W0, const VecU<N>& Wdot, double t,
                             int steps = 20) {
  VecU<N> U = U0;
  const double dt = t / steps;
  auto f = [&](const VecU<N>& u, double tau) {
    const VecU<N> w = W0 + tau * Wdot;
    return saltus::configuration_rates<double, N>(u, w);
  };
  for (int k = 0; k < steps; ++k) {
    const double tau = k * dt;
    const VecU<N> k1 = f(U, tau);
    const VecU<N> k2 = f(U + 0.5 * dt * k1, tau + 0.5 * dt);
    const VecU<N> k3 = f(U + 0.5 * dt * k2, tau + 0.5 * dt);
    const VecU<N> k4 = f(U + dt * k3, tau + dt);
    U += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return U;
}

/// CoG velocities by differentiating eq. 8 by hand: V_c = V_p + A_p (w_p x at_c)
/// - A_c (w_c x r_c).
template <int N>
std::array<Eigen::Vector3d, N> ref_velocities(const saltus::Model& model, const RefPose<N>& p,
                                              const VecU<N>& W) {
  std::array<Eigen::Vector3d, N> V;
  V[0] = W.template head<3>();
  for (int c = 1; c < N; ++c) {
    const int q = model.bodies[c].parent;
    const Eigen::Vector3d wq = W.template segment<3>(3 + 3 * q);
    const Eigen::Vector3d wc = W.template segment<3>(3 + 3 * c);
    V[c] =
        V[q] + p.A[q] * wq.cross(model.joint_on_parent(c)) - p.A[c] * wc.cross(model.bodies[c].r);
  }
  return V;
}

/// Total energy (kinetic + potential, zero at z = 0) from the reference kinematics.
template <int N>
double ref_energy(const saltus::Model& model, const VecU<N>& U, const VecU<N>& W) {
  const RefPose<N> p = ref_pose<N>(model, U);
  const auto V = ref_velocities<N>(model, p, W);
  double e = 0;
  for (int i = 0; i < N; ++i) {
    const auto& b = model.bodies[i];
    const Eigen::Vector3d w = W.template segment<3>(3 + 3 * i);
    e += 0.5 * b.mass * V[i].squaredNorm() + 0.5 * w.dot(b.inertia.cwiseProduct(w)) -
         b.mass * model.gravity.dot(p.X[i]);
  }
  return e;
}

/// Toe velocity by hand: V_1 + A_1 (w_1 x r_1).
template <int N>
Eigen::Vector3d ref_toe_velocity(const saltus::Model& model, const VecU<N>& U, const VecU<N>& W) {
  const Eigen::Vector3d w1 = W.template segment<3>(3);
  return W.template head<3>() +
         ref_attitude(U.template segment<3>(3)) * w1.cross(model.bodies[0].r);
}

/// Residuals of the 6N free-body equations (eqs. 4-7) with the joint forces of saltus:
///   m_i a_i - (m_i g + Gamma_i - sum_c Gamma_c) (translation) J_i dw_i + w_i x J_i w_i - (N_i +
///   r~_i A_i' Gamma_i - sum_c at~_c A_i' Gamma_c)     (rotation)
/// over the children c of i, with a_i = (Ha Wdot + Hb)_i and dw_i from Wdot. Needs
/// forward_dynamics and joint_forces on data. Returns [max translational residual (N), max
/// rotational residual (N m)].
template <int N, typename DN>
std::array<double, 2> free_body_residuals(const saltus::Model& model,
                                          const saltus::DataTpl<double, N>& data,
                                          const Eigen::MatrixBase<DN>& Ni) {
  const Eigen::Matrix<double, 6 * N, 1> acc =
      saltus::Ha_matrix(model, data) * data.Wdot + saltus::Hb_vector(data);
  std::array<double, 2> worst{0, 0};
  for (int i = 0; i < N; ++i) {
    const auto& b = model.bodies[i];
    const Eigen::Matrix3d A = data.A[i];
    const Eigen::Vector3d Gi = data.Gamma[i];
    Eigen::Vector3d out_force = Eigen::Vector3d::Zero(), out_torque = Eigen::Vector3d::Zero();
    for (int c = i + 1; c < N; ++c) {
      if (model.bodies[c].parent != i) continue;
      const Eigen::Vector3d Gc = data.Gamma[c];
      out_force += Gc;
      out_torque += model.joint_on_parent(c).cross(A.transpose() * Gc);
    }
    const Eigen::Vector3d a = acc.template segment<3>(3 * i);
    const Eigen::Vector3d tr = b.mass * a - (b.mass * model.gravity + Gi - out_force);
    const Eigen::Vector3d w = data.omega[i];
    const Eigen::Vector3d dw = data.Wdot.template segment<3>(3 + 3 * i);
    const Eigen::Vector3d Jw = b.inertia.cwiseProduct(w);
    const Eigen::Vector3d rot =
        b.inertia.cwiseProduct(dw) + w.cross(Jw) -
        (Eigen::Vector3d(Ni.col(i)) + b.r.cross(A.transpose() * Gi) - out_torque);
    worst[0] = std::max(worst[0], tr.cwiseAbs().maxCoeff());
    worst[1] = std::max(worst[1], rot.cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace saltus_test
