#pragma once
/// Points of the bodies on the rigid ground z = 0 (normal +z), in the free coordinates of flight:
/// W = [V_1; Omega_1; ...; Omega_N] with nothing pinned. A point c on body b moves with
///   v_c = J_c W,   a_c = J_c dW/dt + b_c,
/// J_c the point's Jacobian (the general form of Hd') and b_c its velocity-product acceleration
/// (the general form of He, with the sign of an acceleration). The ground force Gamma_c on the
/// point enters the equations of motion as M dW/dt = rhs + sum_c J_c' Gamma_c.
///
/// Each point in contact is in one of three modes:
/// - stick: a_c = target_c (three equations; the target is zero, or the stabilisation below),
///   with the force inside the cone Gamma_z >= 0, |Gamma_h| <= mu Gamma_z;
/// - slide: a_cz = target_z, and the friction force Gamma_h = -mu Gamma_z t opposes the slip
///   direction t (that of the point's horizontal velocity; of its horizontal acceleration while
///   the slip speed is zero), Gamma_z >= 0;
/// - free: Gamma_c = 0, and at the ground a_cz >= 0.
///
/// The same algebra holds an impact (impact.hpp) with velocities in place of accelerations, so
/// both are written as one contact problem: the points' motion q (3 per point) responds to their
/// forces f (3 per point) through the Delassus operator D = J M^-1 J',
///   q = q0 + D f,
/// and a choice of modes turns it into a small linear system for the unknown forces.
/// choose_contact_modes() tries every choice for the points and keeps the consistent one.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "saltus/core/dynamics.hpp"

namespace saltus {

/// How a point touches the ground.
enum class ContactMode { free, stick, slide };

/// The most points a contact problem holds at once.
inline constexpr int kMaxContacts = 8;

/// A point of a body on the ground and its mode.
struct GroundPoint {
  int body = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< in the body's frame, from its CoG, m
  ContactMode mode = ContactMode::stick;
  /// Where the point is held: a sticking point at anchor, a sliding one at anchor.z() = 0.
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  /// The unit horizontal direction a slide takes while its slip speed is below kSlipAtRest (at
  /// the start of a slide, when the horizontal velocity gives no direction).
  Eigen::Vector3d slip_direction = Eigen::Vector3d::Zero();
};

/// m/s: a horizontal velocity below this gives no slip direction.
inline constexpr double kSlipAtRest = 1e-9;

/// The rigid ground's parameters.
struct RigidGround {
  std::optional<double> mu;  ///< Coulomb's friction coefficient; absent: unbounded
  /// Baumgarte's stabilisation rate lambda (1/s): each held coordinate e of a point (its
  /// distance from its anchor) obeys d2e/dt2 + 2 lambda de/dt + lambda^2 e = 0, so that the
  /// integration's drift decays rather than grows. Zero holds the accelerations at zero.
  double stabilization = 0.0;
};

// ---------------------------------------------------------------------------------------------
// A point's kinematics
// ---------------------------------------------------------------------------------------------

/// J_c (3 x (3 + 3N)): v_c = J_c W for the point `position` (body frame) of body b, in the free
/// coordinates (needs position_kinematics). The rows of Ha for V_b (V_1 and the levers P_c of
/// the bodies on the path from the root, Q_b), and -A_b p~ in body b's columns.
template <typename MScalar, typename Scalar, int N>
Eigen::Matrix<Scalar, 3, 3 + 3 * N> point_jacobian(const ModelTpl<MScalar>& model,
                                                   const DataTpl<Scalar, N>& data, int b,
                                                   const Eigen::Vector3d& position) {
  Eigen::Matrix<Scalar, 3, 3 + 3 * N> J;
  J.setZero();
  J.template leftCols<3>().setIdentity();
  for (int c = b; c > 0; c = model.bodies[c].parent)
    J.template middleCols<3>(3 + 3 * model.bodies[c].parent) += data.P[c];
  if (b > 0) J.template middleCols<3>(3 + 3 * b) += data.Q[b];
  J.template middleCols<3>(3 + 3 * b) -= data.A[b] * skew(position).template cast<Scalar>();
  return J;
}

/// b_c: the point's acceleration when dW/dt = 0, dV_b/dt's Hb_b plus A_b (Omega x (Omega x p))
/// (needs forward_kinematics).
template <typename Scalar, int N>
Vector3<Scalar> point_bias_acceleration(const DataTpl<Scalar, N>& data, int b,
                                        const Eigen::Vector3d& position) {
  const Vector3<Scalar>& w = data.omega[b];
  const Vector3<Scalar> p = position.template cast<Scalar>();
  return data.Hb[b] + data.A[b] * w.cross(w.cross(p));
}

/// The point's position X_b + A_b p (needs position_kinematics).
template <typename Scalar, int N>
Vector3<Scalar> point_position(const DataTpl<Scalar, N>& data, int b,
                               const Eigen::Vector3d& position) {
  return data.X[b] + data.A[b] * position.template cast<Scalar>();
}

/// The point's velocity V_b + A_b (Omega_b x p) (needs forward_kinematics).
template <typename Scalar, int N>
Vector3<Scalar> point_velocity(const DataTpl<Scalar, N>& data, int b,
                               const Eigen::Vector3d& position) {
  return data.V[b] + data.A[b] * data.omega[b].cross(position.template cast<Scalar>());
}

// ---------------------------------------------------------------------------------------------
// The contact problem
// ---------------------------------------------------------------------------------------------

template <typename Scalar>
using ContactMatrix =
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 3 * kMaxContacts, 3 * kMaxContacts>;
template <typename Scalar>
using ContactVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 3 * kMaxContacts, 1>;

/// q = q0 + D f for `count` points (3 rows each: x, y, z), with what their modes hold.
template <typename Scalar>
struct ContactProblemTpl {
  int count = 0;
  ContactMatrix<Scalar> D;       ///< the Delassus operator J M^-1 J'
  ContactVector<Scalar> q0;      ///< the motion without contact forces
  ContactVector<Scalar> target;  ///< what stick holds q at, and slide its z
  /// Per point, the slip direction a slide keeps (unit, horizontal), or zero where the slide's
  /// direction is that of the resulting horizontal motion (a slide from rest, an impact).
  std::array<Vector3<Scalar>, kMaxContacts> slip;
  std::optional<double> mu;
};

/// The forces f and motion q of a contact problem under a choice of modes.
template <typename Scalar>
struct ContactSolutionTpl {
  ContactVector<Scalar> f, q;
  std::array<Vector3<Scalar>, kMaxContacts> slip;  ///< the slip direction of each slide
  bool converged = true;                           ///< a slide from rest found its direction
};

namespace detail {

/// The value of a scalar, through automatic differentiation's layers.
template <typename Scalar>
double real_value(const Scalar& x) {
  if constexpr (std::is_arithmetic_v<Scalar>)
    return static_cast<double>(x);
  else
    return real_value(x.value());
}

inline void require_contacts(int count, const char* fn) {
  if (count < 0 || count > kMaxContacts)
    throw std::invalid_argument(std::string(fn) + ": a contact problem holds 0 to " +
                                std::to_string(kMaxContacts) + " points (got " +
                                std::to_string(count) + ")");
}

/// The unit horizontal direction of v, or zero below `floor`.
template <typename Scalar>
Vector3<Scalar> horizontal_direction(const Vector3<Scalar>& v, double floor) {
  using std::sqrt;
  const Scalar n2 = v(0) * v(0) + v(1) * v(1);
  if (!(n2 > Scalar(floor * floor))) return Vector3<Scalar>::Zero();
  const Scalar n = sqrt(n2);
  return Vector3<Scalar>(v(0) / n, v(1) / n, Scalar(0));
}

/// The pivoted QR factorisation A' P = Q R of a square A of rank k, so that A = P R' Q'. Rows of
/// A that depend on others to 1e-10 of the largest pivot count as dependent.
inline void factor_least_norm(const ContactMatrix<double>& A,
                              Eigen::ColPivHouseholderQR<ContactMatrix<double>>& qr) {
  qr.setThreshold(1e-10);
  qr.compute(A.transpose());
}

/// The least-norm x with A x = r for each column r of `rhs` (in A's range), from A's
/// factor_least_norm(): x = Q [z; 0] with R_11' z = (P' r)_1..k. No allocation for fixed-size
/// columns.
template <typename Rhs>
Rhs solve_least_norm(const Eigen::ColPivHouseholderQR<ContactMatrix<double>>& qr, const Rhs& rhs) {
  const Eigen::Index k = qr.rank();
  const Rhs pr = qr.colsPermutation().transpose() * rhs;
  Rhs x = Rhs::Zero(rhs.rows(), rhs.cols());
  x.topRows(k) =
      qr.matrixR().topLeftCorner(k, k).template triangularView<Eigen::Upper>().transpose().solve(
          pr.topRows(k));
  qr.householderQ().applyThisOnTheLeft(x);
  return x;
}

/// A basis of the null space of A from its factor_least_norm(): Q's last columns.
inline ContactMatrix<double> null_space(
    const Eigen::ColPivHouseholderQR<ContactMatrix<double>>& qr) {
  const Eigen::Index n = qr.rows(), k = qr.rank();
  if (k == n) return ContactMatrix<double>(n, 0);
  const ContactMatrix<double> Q = qr.householderQ();
  return Q.rightCols(n - k);
}

/// A forward-mode automatic differentiation scalar over double (Eigen::AutoDiffScalar).
template <typename Scalar>
concept FirstOrderAD = requires(const Scalar& x) {
  { x.value() } -> std::same_as<const double&>;
  x.derivatives();
};

/// The least-norm x with A x = r in a first-order AD scalar, without factorising in it: the
/// values from the solve in double, the derivatives from differentiating A x = r,
///   A dx = dr - dA x,
/// solved for every derivative at once with the same factorisation. Where A is singular (the
/// points' constraints redundant) dx is the least-norm one: the motion's derivatives do not
/// depend on how the points share their forces.
template <FirstOrderAD Scalar>
ContactVector<Scalar> solve_least_norm_ad(const ContactMatrix<Scalar>& A,
                                          const ContactVector<Scalar>& r) {
  using Derivatives = std::remove_cvref_t<decltype(r(0).derivatives())>;
  constexpr int K = Derivatives::RowsAtCompileTime;
  using Rhs = Eigen::Matrix<double, Eigen::Dynamic, K, 0, 3 * kMaxContacts, K>;
  const Eigen::Index n = A.rows();
  // The widest gradient among the entries: a constant's may be empty where it is dynamic.
  Eigen::Index width = K == Eigen::Dynamic ? 0 : K;
  if constexpr (K == Eigen::Dynamic)
    for (Eigen::Index i = 0; i < n; ++i) {
      width = std::max(width, r(i).derivatives().size());
      for (Eigen::Index j = 0; j < n; ++j) width = std::max(width, A(i, j).derivatives().size());
    }
  ContactMatrix<double> Av(n, n);
  ContactVector<double> rv(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    rv(i) = r(i).value();
    for (Eigen::Index j = 0; j < n; ++j) Av(i, j) = A(i, j).value();
  }
  Eigen::ColPivHouseholderQR<ContactMatrix<double>> qr(n, n);
  factor_least_norm(Av, qr);
  const ContactVector<double> xv = solve_least_norm(qr, rv);
  // dr - dA x, one column per derivative.
  Rhs rhs = Rhs::Zero(n, width);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (r(i).derivatives().size() > 0) rhs.row(i) += r(i).derivatives().transpose();
    for (Eigen::Index j = 0; j < n; ++j)
      if (A(i, j).derivatives().size() > 0) rhs.row(i) -= xv(j) * A(i, j).derivatives().transpose();
  }
  const Rhs dx = solve_least_norm(qr, rhs);
  ContactVector<Scalar> x(n);
  for (Eigen::Index i = 0; i < n; ++i) x(i) = Scalar(xv(i), dx.row(i).transpose());
  return x;
}

/// The smallest of the points' margins under forces f: every point on the ground its Gamma_z, a
/// sticking one with bounded friction also mu Gamma_z - |Gamma_h|.
inline double smallest_force_margin(const ContactProblemTpl<double>& pb,
                                    std::span<const ContactMode> modes,
                                    const ContactVector<double>& f) {
  double margin = std::numeric_limits<double>::infinity();
  for (int c = 0; c < pb.count; ++c) {
    if (modes[c] == ContactMode::free) continue;
    const Eigen::Vector3d fc = f.segment<3>(3 * c);
    margin = std::min(margin, fc.z());
    if (modes[c] == ContactMode::stick && pb.mu)
      margin = std::min(margin, *pb.mu * fc.z() - fc.head<2>().norm());
  }
  return margin;
}

/// Where the points' constraints are redundant (two points of one body sticking), the forces
/// along the null space of the unknowns' equations (`null`) change no motion: of those splits,
/// the one with the largest smallest margin (smallest_force_margin(), concave in the split),
/// each basis direction maximised in turn by golden-section search. Among equal margins the
/// search keeps the split nearest x's. So sticking holds wherever some split of the forces lies
/// inside every cone, not only the least-norm one.
inline void best_split(const ContactProblemTpl<double>& pb, std::span<const ContactMode> modes,
                       const ContactMatrix<double>& E, const ContactMatrix<double>& null,
                       ContactVector<double>& x) {
  const double size = (E * x).cwiseAbs().maxCoeff() + 1.0;
  const double reach = 4 * (1 + pb.mu.value_or(0.0)) * size;  // beyond it the cones are left
  const double lean = 1e-12;  // per unit of split: the tie-break towards x
  const double d_scale = pb.D.cwiseAbs().maxCoeff() + 1e-300;
  const int sweeps = null.cols() == 1 ? 1 : 4;
  for (int sweep = 0; sweep < sweeps; ++sweep)
    for (Eigen::Index j = 0; j < null.cols(); ++j) {
      const ContactVector<double> n = null.col(j);
      if ((pb.D * (E * n)).cwiseAbs().maxCoeff() > 1e-9 * d_scale) continue;  // moves the body
      const ContactVector<double> x0 = x;
      const auto value = [&](double a) {
        return smallest_force_margin(pb, modes, E * (x0 + a * n)) - lean * size * std::abs(a);
      };
      constexpr double kGolden = 0.6180339887498949;
      double lo = -reach, hi = reach;
      double a = hi - kGolden * (hi - lo), b = lo + kGolden * (hi - lo);
      double fa = value(a), fb = value(b);
      for (int it = 0; it < 100 && hi - lo > 1e-14 * reach; ++it) {
        if (fa < fb) {
          lo = a;
          a = b;
          fa = fb;
          b = lo + kGolden * (hi - lo);
          fb = value(b);
        } else {
          hi = b;
          b = a;
          fb = fa;
          a = hi - kGolden * (hi - lo);
          fa = value(a);
        }
      }
      const double best = 0.5 * (lo + hi);
      if (value(best) > value(0.0)) x = x0 + best * n;
    }
}

/// Solves the contact problem for given modes and slip directions: the unknowns are the three
/// components of each sticking force and the normal component of each sliding one; the
/// equations hold each sticking point's q and each sliding point's q_z at their targets. Where
/// the points' constraints are redundant (two points of one body sticking share the force along
/// the line through them in any split) the split is best_split()'s in double, and the least-norm
/// one in AD scalars (the Jacobian's: the motion is the same).
template <typename Scalar>
void solve_modes(const ContactProblemTpl<Scalar>& pb, std::span<const ContactMode> modes,
                 const std::array<Vector3<Scalar>, kMaxContacts>& slip,
                 ContactSolutionTpl<Scalar>& out) {
  const int k = pb.count;
  const Scalar mu = pb.mu ? Scalar(*pb.mu) : Scalar(0);
  // f = E x: the unknowns' directions; rows: the equations' rows of q.
  int unknowns = 0;
  for (int c = 0; c < k; ++c)
    unknowns += modes[c] == ContactMode::stick ? 3 : modes[c] == ContactMode::slide ? 1 : 0;
  ContactMatrix<Scalar> E = ContactMatrix<Scalar>::Zero(3 * k, unknowns);
  std::array<int, 3 * kMaxContacts> rows{};
  int u = 0;
  for (int c = 0; c < k; ++c) {
    if (modes[c] == ContactMode::stick) {
      for (int a = 0; a < 3; ++a) {
        E(3 * c + a, u) = Scalar(1);
        rows[u++] = 3 * c + a;
      }
    } else if (modes[c] == ContactMode::slide) {
      E(3 * c + 0, u) = -mu * slip[c](0);
      E(3 * c + 1, u) = -mu * slip[c](1);
      E(3 * c + 2, u) = Scalar(1);
      rows[u++] = 3 * c + 2;
    }
  }
  out.f = ContactVector<Scalar>::Zero(3 * k);
  if (unknowns > 0) {
    const ContactMatrix<Scalar> DE = pb.D * E;
    ContactMatrix<Scalar> A(unknowns, unknowns);
    ContactVector<Scalar> r(unknowns);
    for (int i = 0; i < unknowns; ++i) {
      A.row(i) = DE.row(rows[i]);
      r(i) = pb.target(rows[i]) - pb.q0(rows[i]);
    }
    if constexpr (std::is_same_v<Scalar, double>) {
      // The motion does not depend on how redundant points share their forces; the events
      // (each point's cone and release) take the split that keeps them inside.
      Eigen::ColPivHouseholderQR<ContactMatrix<double>> qr(unknowns, unknowns);
      factor_least_norm(A, qr);
      ContactVector<double> x = solve_least_norm(qr, r);
      const ContactMatrix<double> null = null_space(qr);
      if (null.cols() > 0) best_split(pb, modes, E, null, x);
      out.f = E * x;
    } else {
      out.f = E * solve_least_norm_ad(A, r);
    }
  }
  out.q = pb.q0 + pb.D * out.f;
  out.slip = slip;
}

}  // namespace detail

namespace detail {

/// The slip direction of slide c that its resulting horizontal motion follows, q_h = |q_h| t,
/// the others' directions held: the roots of q_h x t over the angle of t, found by a scan of 72
/// angles and bisection, the one nearest slip[c] (its start) kept. Returns whether there is one;
/// out holds its solution.
inline bool follow_by_angle(const ContactProblemTpl<double>& pb, std::span<const ContactMode> modes,
                            std::array<Eigen::Vector3d, kMaxContacts>& slip, int c,
                            ContactSolutionTpl<double>& out) {
  const double start = std::atan2(slip[c].y(), slip[c].x());
  // g: the motion's turn from t (q_h x t), h: its part along t.
  const auto at = [&](double angle, double& g, double& h) {
    slip[c] = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0);
    solve_modes(pb, modes, slip, out);
    const Eigen::Vector3d q = out.q.segment<3>(3 * c);
    g = q.x() * slip[c].y() - q.y() * slip[c].x();
    h = q.x() * slip[c].x() + q.y() * slip[c].y();
  };
  constexpr int kScan = 72;
  constexpr double kStep = 2 * 3.14159265358979323846 / kScan;
  double best = std::numeric_limits<double>::quiet_NaN(), distance = 1e300, largest = 0;
  double g0, h0;
  at(start, g0, h0);
  largest = std::abs(g0) + std::abs(h0);
  // No horizontal motion in the direction it starts in (other points hold this one): a slide
  // at zero speed, friction on the cone's edge.
  const double still = 1e-12 * std::max(1.0, pb.q0.cwiseAbs().maxCoeff());
  if (largest <= still) return true;
  for (int i = 0; i < kScan; ++i) {
    double a = start + i * kStep, b = a + kStep, ga = g0, ha = h0, gb, hb;
    at(b, gb, hb);
    largest = std::max(largest, std::abs(gb) + std::abs(hb));
    g0 = gb;
    h0 = hb;
    if ((ga > 0) == (gb > 0) || ha + hb <= 0) continue;
    for (int k = 0; k < 60; ++k) {  // bisection on the sign of g
      const double m = 0.5 * (a + b);
      double gm, hm;
      at(m, gm, hm);
      if ((gm > 0) == (ga > 0)) {
        a = m;
        ga = gm;
      } else {
        b = m;
      }
    }
    const double root = 0.5 * (a + b);
    const double d = std::min(root - start, 2 * 3.14159265358979323846 - (root - start));
    if (d < distance) {
      distance = d;
      best = root;
    }
  }
  if (std::isnan(best)) {
    at(start, g0, h0);
    return false;
  }
  at(best, g0, h0);
  return h0 >= -still;  // along t, or not moving
}

}  // namespace detail

/// Solves the contact problem for the modes given, one per point. A slide whose problem gives no
/// slip direction takes that of its resulting horizontal motion, searched from the opposite of
/// the force that sticking would need there (else from q0's direction): over the angle for one
/// such slide, by fixed-point iteration for several. out.converged says whether one was found.
template <typename Scalar>
ContactSolutionTpl<Scalar> solve_contact_problem(const ContactProblemTpl<Scalar>& pb,
                                                 std::span<const ContactMode> modes) {
  detail::require_contacts(pb.count, "solve_contact_problem");
  if (static_cast<int>(modes.size()) != pb.count)
    throw std::invalid_argument("solve_contact_problem: one mode per point");
  ContactSolutionTpl<Scalar> out;
  std::array<Vector3<Scalar>, kMaxContacts> slip = pb.slip;
  std::array<bool, kMaxContacts> follows{};
  bool any = false;
  for (int c = 0; c < pb.count; ++c) {
    follows[c] = modes[c] == ContactMode::slide && !(slip[c].squaredNorm() > Scalar(0));
    any = any || follows[c];
  }
  if (!any) {
    detail::solve_modes(pb, modes, slip, out);
    return out;
  }
  // Start the slides from rest opposite to the force that sticking would need, else along q0.
  {
    std::array<ContactMode, kMaxContacts> stuck{};
    for (int c = 0; c < pb.count; ++c) stuck[c] = follows[c] ? ContactMode::stick : modes[c];
    ContactSolutionTpl<Scalar> s;
    detail::solve_modes(pb, std::span<const ContactMode>(stuck.data(), pb.count), slip, s);
    for (int c = 0; c < pb.count; ++c) {
      if (!follows[c]) continue;
      Vector3<Scalar> d = detail::horizontal_direction<Scalar>(-s.f.template segment<3>(3 * c), 0);
      if (!(d.squaredNorm() > Scalar(0)))
        d = detail::horizontal_direction<Scalar>(pb.q0.template segment<3>(3 * c), 0);
      if (!(d.squaredNorm() > Scalar(0))) d = Vector3<Scalar>(Scalar(1), Scalar(0), Scalar(0));
      slip[c] = d;
    }
  }
  int followers = 0, follower = -1;
  for (int c = 0; c < pb.count; ++c)
    if (follows[c]) {
      ++followers;
      follower = c;
    }
  if constexpr (std::is_same_v<Scalar, double>) {
    if (followers == 1) {
      out.converged = detail::follow_by_angle(pb, modes, slip, follower, out);
      return out;
    }
  }
  // Several at once: the direction of the resulting motion, until it no longer moves.
  out.converged = false;
  for (int iteration = 0; iteration < 200; ++iteration) {
    detail::solve_modes(pb, modes, slip, out);
    double change = 0;
    for (int c = 0; c < pb.count; ++c) {
      if (!follows[c]) continue;
      const Vector3<Scalar> d =
          detail::horizontal_direction<Scalar>(out.q.template segment<3>(3 * c), 0);
      if (!(d.squaredNorm() > Scalar(0))) continue;  // no motion: any direction holds
      change = std::max(change, detail::real_value((d - slip[c]).norm()));
      slip[c] = d;
    }
    if (change < 1e-12) {
      out.converged = true;
      break;
    }
  }
  out.slip = slip;
  return out;
}

// ---------------------------------------------------------------------------------------------
// The consistent modes
// ---------------------------------------------------------------------------------------------

/// How far a solution may break its modes' conditions and still count as consistent.
struct ContactTolerances {
  double force = 1e-9;   ///< of the forces (or impulses)
  double motion = 1e-9;  ///< of the motion (accelerations or velocities)
};

/// What choose_contact_modes() found.
struct ContactModeChoice {
  enum class Outcome {
    unique,   ///< one consistent choice of modes (or several with the same motion)
    none,     ///< no consistent choice (Painleve's paradox: the rigid model has no answer)
    several,  ///< several consistent choices that move the body differently
  };
  Outcome outcome = Outcome::none;
  std::array<ContactMode, kMaxContacts> modes{};
  ContactSolutionTpl<double> solution;
  int consistent = 0;  ///< the number of consistent choices
};

/// How far a solution keeps the conditions of its modes: the smallest of each point's margins
/// (stick: Gamma_z and mu Gamma_z - |Gamma_h|; slide: Gamma_z, and along a slip direction it
/// follows, the motion's agreement with it; free: q_z - target_z), each over its tolerance.
/// Consistent when it is at least -1.
inline double contact_margin(const ContactProblemTpl<double>& pb,
                             std::span<const ContactMode> modes,
                             const ContactSolutionTpl<double>& s, const ContactTolerances& tol) {
  double margin = std::numeric_limits<double>::infinity();
  const auto keep = [&margin](double value, double scale) {
    margin = std::min(margin, value / scale);
  };
  for (int c = 0; c < pb.count; ++c) {
    const Eigen::Vector3d f = s.f.segment<3>(3 * c), q = s.q.segment<3>(3 * c);
    switch (modes[c]) {
      case ContactMode::stick:
        keep(f.z(), tol.force);
        if (pb.mu) keep(*pb.mu * f.z() - f.head<2>().norm(), tol.force);
        break;
      case ContactMode::slide:
        keep(f.z(), tol.force);
        if (pb.slip[c].squaredNorm() == 0) {
          // The motion follows the slip direction: q_h = |q_h| t.
          if (!s.converged) keep(-2 * tol.motion, tol.motion);
          const Eigen::Vector3d t = s.slip[c];
          const double along = q.head<2>().dot(t.head<2>());
          keep(along, tol.motion);
          keep(-(q.head<2>() - along * t.head<2>()).norm(), tol.motion);
        }
        break;
      case ContactMode::free:
        keep(q.z() - pb.target(3 * c + 2), tol.motion);
        break;
    }
  }
  return margin;
}

/// Every choice of modes for the problem's points (stick, free, and slide where the friction is
/// bounded; a point with a slip direction already cannot stick), solved and checked
/// (contact_margin). One consistent choice is the answer. Several that give the same motion
/// within the tolerances are one answer, the one with the largest margin (at an event where a
/// force has just reached zero, sticking and leaving agree; a flat foot sticking, or with a point
/// on its cone's edge, differ only in how its points share the force). Otherwise the outcome
/// says none or several.
inline ContactModeChoice choose_contact_modes(const ContactProblemTpl<double>& pb,
                                              const ContactTolerances& tol = {}) {
  detail::require_contacts(pb.count, "choose_contact_modes");
  ContactModeChoice best;
  std::array<ContactMode, kMaxContacts> modes{};
  double best_margin = -std::numeric_limits<double>::infinity();
  bool differ = false;
  int combinations = 1;
  for (int c = 0; c < pb.count; ++c) combinations *= 3;
  for (int index = 0; index < combinations; ++index) {
    bool possible = true;
    for (int c = 0, rest = index; c < pb.count; ++c, rest /= 3) {
      modes[c] = static_cast<ContactMode>(rest % 3);
      if (modes[c] == ContactMode::slide && !pb.mu) possible = false;
      if (modes[c] == ContactMode::stick && pb.slip[c].squaredNorm() > 0) possible = false;
    }
    if (!possible) continue;
    const std::span<const ContactMode> choice(modes.data(), static_cast<std::size_t>(pb.count));
    const ContactSolutionTpl<double> s = solve_contact_problem(pb, choice);
    const double margin = contact_margin(pb, choice, s, tol);
    if (!(margin >= -1)) continue;
    if (best.consistent > 0) {
      // The same motion of the points is the same motion of the body (D df = 0 gives J' df = 0),
      // whatever the split of the forces of redundant points.
      const bool same = (s.q - best.solution.q).cwiseAbs().maxCoeff() <= 2 * tol.motion;
      differ = differ || !same;
    }
    ++best.consistent;
    if (margin > best_margin) {
      best_margin = margin;
      best.modes = modes;
      best.solution = s;
    }
  }
  best.outcome = best.consistent == 0 ? ContactModeChoice::Outcome::none
                 : differ             ? ContactModeChoice::Outcome::several
                                      : ContactModeChoice::Outcome::unique;
  return best;
}

// ---------------------------------------------------------------------------------------------
// The dynamics with points on the rigid ground
// ---------------------------------------------------------------------------------------------

/// The contact forces of contact_dynamics(), ground on body, inertial frame (N).
template <typename Scalar>
struct ContactForcesTpl {
  int count = 0;
  std::array<Vector3<Scalar>, kMaxContacts> force;
};

namespace detail {
/// The acceleration at which Baumgarte's stabilisation holds point gp (velocity v):
/// -2 lambda v - lambda^2 (p - anchor).
template <typename Scalar, int N>
Vector3<Scalar> stabilized_target(const DataTpl<Scalar, N>& data, const GroundPoint& gp,
                                  double lambda, const Vector3<Scalar>& v) {
  const Vector3<Scalar> e = point_position(data, gp.body, gp.position) - gp.anchor.cast<Scalar>();
  return -2 * lambda * v - lambda * lambda * e;
}
}  // namespace detail

/// The contact problem of the points at the acceleration level, for the state whose kinematics
/// data holds (forward_kinematics), after mass_matrix() and data.llt.compute(data.M) and with
/// Minv_rhs = M^-1 rhs. Fills JT with the points' J_c' (one block column each) and LinvJT with
/// L^-1 JT, L the Cholesky factor of M (M = L L'), so that D = (L^-1 JT)' (L^-1 JT). The targets
/// hold the stabilised accelerations; a sliding point's slip direction is its horizontal velocity's
/// (its slip_direction while the slip speed is below kSlipAtRest).
template <typename MScalar, typename Scalar, int N>
ContactProblemTpl<Scalar> acceleration_problem(
    const ModelTpl<MScalar>& model, const DataTpl<Scalar, N>& data,
    std::span<const GroundPoint> points, const RigidGround& ground,
    const VectorU<Scalar, N>& Minv_rhs,
    Eigen::Matrix<Scalar, 3 + 3 * N, Eigen::Dynamic, 0, 3 + 3 * N, 3 * kMaxContacts>& JT,
    Eigen::Matrix<Scalar, 3 + 3 * N, Eigen::Dynamic, 0, 3 + 3 * N, 3 * kMaxContacts>& LinvJT) {
  const int k = static_cast<int>(points.size());
  detail::require_contacts(k, "acceleration_problem");
  ContactProblemTpl<Scalar> pb;
  pb.count = k;
  pb.mu = ground.mu;
  pb.q0.resize(3 * k);
  pb.target.resize(3 * k);
  JT.resize(3 + 3 * N, 3 * k);
  const double lambda = ground.stabilization;
  for (int c = 0; c < k; ++c) {
    const GroundPoint& gp = points[c];
    const auto J = point_jacobian(model, data, gp.body, gp.position);
    JT.template middleCols<3>(3 * c) = J.transpose();
    pb.q0.template segment<3>(3 * c) =
        J * Minv_rhs + point_bias_acceleration(data, gp.body, gp.position);
    const Vector3<Scalar> v = point_velocity(data, gp.body, gp.position);
    pb.target.template segment<3>(3 * c) = detail::stabilized_target(data, gp, lambda, v);
    pb.slip[c] = Vector3<Scalar>::Zero();
    if (gp.mode == ContactMode::slide) {
      pb.slip[c] = detail::horizontal_direction<Scalar>(v, kSlipAtRest);
      if (!(pb.slip[c].squaredNorm() > Scalar(0))) pb.slip[c] = gp.slip_direction.cast<Scalar>();
    }
  }
  // D = J L^-T L^-1 J': one triangular solve a column, and D by coefficients (for a few points'
  // columns a blocked matrix solve and product cost more than they save).
  LinvJT.resize(3 + 3 * N, 3 * k);
  for (int j = 0; j < 3 * k; ++j) LinvJT.col(j) = data.llt.matrixL().solve(JT.col(j));
  pb.D.noalias() = LinvJT.transpose().lazyProduct(LinvJT);
  return pb;
}

namespace detail {
/// What the dynamics with points on the ground share: the checks, M and rhs, and M's Cholesky
/// factor in data.llt. Returns the number of points.
template <typename MScalar, typename Scalar, int N, typename DN>
int factor_for_points(const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data,
                      const Eigen::MatrixBase<DN>& Ni, std::span<const GroundPoint> points,
                      const char* fn) {
  require_bodies(model, N, fn);
  const int k = static_cast<int>(points.size());
  require_contacts(k, fn);
  mass_matrix(model, data);
  generalized_forces(model, data, Ni);
  data.llt.compute(data.M);
  return k;
}
}  // namespace detail

/// dW/dt for the state whose kinematics data holds (forward_kinematics), under link torques N_i
/// (3 x N, body frames), with the points on the ground in their modes (free points are left
/// out of the solve) and the forces Gamma_c they take into `forces` (zero for a free point),
/// from the contact problem for any points and modes: contact_dynamics()'s plain form. Fills
/// data.M, data.rhs and data.llt; returns data.Wdot.
template <typename MScalar, typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& contact_dynamics_general(
    const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data, const Eigen::MatrixBase<DN>& Ni,
    std::span<const GroundPoint> points, const RigidGround& ground,
    ContactForcesTpl<Scalar>& forces) {
  const int k = detail::factor_for_points(model, data, Ni, points, "contact_dynamics");
  const VectorU<Scalar, N> Minv_rhs = data.llt.solve(data.rhs);
  Eigen::Matrix<Scalar, 3 + 3 * N, Eigen::Dynamic, 0, 3 + 3 * N, 3 * kMaxContacts> JT, LinvJT;
  const ContactProblemTpl<Scalar> pb =
      acceleration_problem(model, data, points, ground, Minv_rhs, JT, LinvJT);
  std::array<ContactMode, kMaxContacts> modes{};
  for (int c = 0; c < k; ++c) modes[c] = points[c].mode;
  const ContactSolutionTpl<Scalar> s =
      solve_contact_problem(pb, std::span<const ContactMode>(modes.data(), k));
  data.Wdot = data.llt.solve(data.rhs + JT * s.f);  // M^-1 (rhs + sum_c J_c' Gamma_c)
  forces.count = k;
  for (int c = 0; c < k; ++c) forces.force[c] = s.f.template segment<3>(3 * c);
  return data.Wdot;
}

namespace detail {
/// The one point on the ground if it sticks at the root's joint point (the toe standing, the
/// others free), else -1.
template <typename MScalar>
int held_at_root_joint(const ModelTpl<MScalar>& model, std::span<const GroundPoint> points) {
  int held = -1;
  for (std::size_t c = 0; c < points.size(); ++c) {
    if (points[c].mode == ContactMode::free) continue;
    if (held >= 0 || points[c].mode != ContactMode::stick || points[c].body != 0) return -1;
    for (int a = 0; a < 3; ++a)
      if (!(points[c].position(a) == real_value(model.bodies[0].r(a)))) return -1;
    held = static_cast<int>(c);
  }
  return held;
}
}  // namespace detail

/// contact_dynamics_general()'s dW/dt and forces. Where the one point on the ground sticks at
/// the root's joint point (the toe standing) the system is the pinned one, and solve_dynamics()
/// solves it with the toe's acceleration at its stabilised target, in O(N) and without the
/// contact problem; there data.llt is left as it was, and data.M and data.rhs are filled as
/// solve_dynamics() fills them. Returns data.Wdot.
template <typename MScalar, typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& contact_dynamics(const ModelTpl<MScalar>& model,
                                                             DataTpl<Scalar, N>& data,
                                                             const Eigen::MatrixBase<DN>& Ni,
                                                             std::span<const GroundPoint> points,
                                                             const RigidGround& ground,
                                                             ContactForcesTpl<Scalar>& forces) {
  const int held = detail::held_at_root_joint(model, points);
  if (held < 0) return contact_dynamics_general(model, data, Ni, points, ground, forces);
  detail::require_bodies(model, N, "contact_dynamics");
  detail::require_contacts(static_cast<int>(points.size()), "contact_dynamics");
  const GroundPoint& toe = points[static_cast<std::size_t>(held)];
  const Vector3<Scalar> v = point_velocity(data, 0, toe.position);
  solve_dynamics(model, data, Ni, Contact::pinned,
                 detail::stabilized_target(data, toe, ground.stabilization, v));
  forces.count = static_cast<int>(points.size());
  for (int c = 0; c < forces.count; ++c) forces.force[c].setZero();
  forces.force[static_cast<std::size_t>(held)] = data.Gamma1;
  return data.Wdot;
}

}  // namespace saltus
