#pragma once
/// Forward dynamics of the tree in reduced coordinates (eq. 15):
///   M dW/dt = Ha'(f + N + G) - Ha' J Hb + Hd Gamma_1,   M = Ha' J Ha,
/// with the toe either pinned at the origin (contact: Hd' dW/dt = He solved alongside, eqs. 17-18)
/// or free (flight: Gamma_1 = 0). The sums over Ha's blocks follow the tree (topology.hpp), so no
/// 6N x (3 + 3N) product is formed; reference.hpp forms them, for the tests. Up to four bodies
/// solve_dynamics factors the 3N x 3N system left once V_1 is eliminated (solve_dynamics_dense);
/// from five on it runs a recursion over the tree in O(N) (solve_dynamics_recursive).

#include <type_traits>

#include "saltus/core/kinematics.hpp"
#include "saltus/core/topology.hpp"

namespace saltus {

/// Whether the toe is held at the origin.
enum class Contact { pinned, flight };

/// M = Ha' J Ha, from the blocks of Ha (needs forward_kinematics). With mu_c the mass of the
/// subtree rooted at body c and the sums over the children c of body j:
///   M_00 = m I,   M_0j = sum_c mu_c P_c + m_j Q_j,
///   M_jj = J_j + sum_c mu_c P_c'P_c + m_j Q_j'Q_j,
///   M_ij = P_c' M_0j for i a strict ancestor of j (c the child of i toward j), 0 otherwise.
/// Since A_j is a rotation, P_c'P_c = l~_c' l~_c and Q_j'Q_j = r~_j' r~_j do not depend on the
/// state. For a chain these are the paper's blocks, with mu_j P_j the mass above body j.
template <typename MScalar, typename Scalar, int N>
const typename DataTpl<Scalar, N>::MatrixW& mass_matrix(const ModelTpl<MScalar>& model,
                                                        DataTpl<Scalar, N>& data) {
  detail::require_bodies(model, N, "mass_matrix");
  // Coefficient by coefficient: the 3 x 3 blocks are too small for packet arithmetic to pay.
  auto& M = data.M;
  const std::array<MScalar, N> mu = subtree_masses<N>(model);
  detail::unroll<0, N>([&](auto R) {
    constexpr int j = N - 1 - decltype(R)::value;
    constexpr int o = 3 + 3 * j;
    const auto& b = model.bodies[j];
    const Matrix3<Scalar>& Q = data.Q[j];
    // M_jj = J_j + sum_c mu_c (|l_c|^2 I - l_c l_c') + m_j (|r|^2 I - r r'), symmetric: the
    // model's alone
    std::array<int, N> kids;
    const int nk = children_of<N>(model, j, kids);
    MScalar diag(0), v[3][3];
    for (auto& row : v)
      for (auto& e : row) e = MScalar(0);
    for (int n = 0; n < nk; ++n) {
      const int c = kids[n];
      const Vector3<MScalar> l = model.lever(c);
      diag += mu[c] * l.squaredNorm();
      for (int q = 0; q < 3; ++q)
        for (int r = q; r < 3; ++r) v[r][q] -= mu[c] * l(r) * l(q);
    }
    if constexpr (j > 0) diag += b.mass * b.r.squaredNorm();
    for (int q = 0; q < 3; ++q)
      for (int r = q; r < 3; ++r) {
        MScalar e = v[r][q];
        if constexpr (j > 0) e -= b.mass * b.r(r) * b.r(q);
        if (r == q) e += diag + b.inertia(r);
        M(o + r, o + q) = Scalar(e);
        M(o + q, o + r) = Scalar(e);
      }
    // M_0j = sum_c mu_c P_c + m_j Q_j and its transpose
    for (int q = 0; q < 3; ++q)
      for (int r = 0; r < 3; ++r) {
        Scalar e(0);
        for (int n = 0; n < nk; ++n) e += mu[kids[n]] * data.P[kids[n]](r, q);
        if constexpr (j > 0) e += b.mass * Q(r, q);
        M(r, o + q) = e;
        M(o + q, r) = e;
      }
    // M_ij = P_c' M_0j for the strict ancestors i of j above the diagonal, zero for the other
    // bodies before j, and the transposes below
    const std::array<int, N> toward = path_children<N>(model, j);
    detail::unroll<0, j>([&](auto I) {
      constexpr int i = decltype(I)::value;
      constexpr int oi = 3 + 3 * i;
      if (toward[i] < 0) {
        for (int q = 0; q < 3; ++q)
          for (int r = 0; r < 3; ++r) {
            M(oi + r, o + q) = Scalar(0);
            M(o + q, oi + r) = Scalar(0);
          }
        return;
      }
      const Matrix3<Scalar>& Pc = data.P[toward[i]];
      for (int q = 0; q < 3; ++q)
        for (int r = 0; r < 3; ++r) {
          const Scalar e = Pc(0, r) * M(0, o + q) + Pc(1, r) * M(1, o + q) + Pc(2, r) * M(2, o + q);
          M(oi + r, o + q) = e;
          M(o + q, oi + r) = e;
        }
    });
  });
  for (int q = 0; q < 3; ++q)
    for (int r = 0; r < 3; ++r) M(r, q) = r == q ? Scalar(mu[0]) : Scalar(0);
  return M;
}

/// rhs = Ha'(f + N + G) - Ha' J Hb, with f_i = -Omega_i x J_i Omega_i, G_i = m_i g, and N_i the
/// link torques (body-i coordinates): with F_i = G_i - m_i Hb_i and S_c the sum of F over the
/// subtree rooted at c,
///   rhs_0 = S_1,   rhs_j = f_j + N_j + sum_c P_c' S_c + Q_j' F_j   (c the children of j).
/// Needs forward_kinematics.
template <typename MScalar, typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& generalized_forces(const ModelTpl<MScalar>& model,
                                                               DataTpl<Scalar, N>& data,
                                                               const Eigen::MatrixBase<DN>& Ni) {
  detail::require_bodies(model, N, "generalized_forces");
  detail::require_size(Ni, 3, N, "generalized_forces", "the link torques N_i");
  // Coefficient by coefficient: the 3-vectors are too small for packet arithmetic to pay.
  Scalar sub[N][3];  // S_j, leaves to root
  detail::unroll<0, N>([&](auto R) {
    constexpr int j = N - 1 - decltype(R)::value;
    const auto& b = model.bodies[j];
    const Matrix3<Scalar>& Q = data.Q[j];
    for (int k = 0; k < 3; ++k) data.F[j](k) = b.mass * (model.gravity(k) - data.Hb[j](k));
    std::array<int, N> kids;
    const int nk = children_of<N>(model, j, kids);
    const Vector3<Scalar>& w = data.omega[j];
    const Scalar Jw0 = b.inertia(0) * w(0), Jw1 = b.inertia(1) * w(1), Jw2 = b.inertia(2) * w(2);
    const Scalar f[3] = {Jw1 * w(2) - Jw2 * w(1), Jw2 * w(0) - Jw0 * w(2),
                         Jw0 * w(1) - Jw1 * w(0)};  // -Omega x J Omega
    for (int k = 0; k < 3; ++k) {
      Scalar v = f[k] + Ni(k, j);
      for (int n = 0; n < nk; ++n) {
        const int c = kids[n];
        const Matrix3<Scalar>& P = data.P[c];
        v += P(0, k) * sub[c][0] + P(1, k) * sub[c][1] + P(2, k) * sub[c][2];
      }
      if constexpr (j > 0)
        v += Q(0, k) * data.F[j](0) + Q(1, k) * data.F[j](1) + Q(2, k) * data.F[j](2);
      data.rhs(3 + 3 * j + k) = v;
    }
    for (int k = 0; k < 3; ++k) {
      sub[j][k] = data.F[j](k);
      for (int n = 0; n < nk; ++n) sub[j][k] = sub[kids[n]][k] + sub[j][k];
    }
  });
  for (int k = 0; k < 3; ++k) data.rhs(k) = sub[0][k];
  return data.rhs;
}

/// dW/dt (and Gamma_1 when pinned) for the state whose kinematics data already holds
/// (forward_kinematics), under link torques N_i (3 x N, body frames), through the mass matrix
/// and the generalised forces (it fills data.M and data.rhs). Returns data.Wdot.
///
/// Both modes solve a 3N x 3N system for the angular accelerations, eliminating V_1:
/// - flight: M_00 = m I, so dOmega/dt solves (M_ww - M_w0 M_0w / m) dOmega/dt = rhs_w - M_w0
/// rhs_0/m
///   and dV_1/dt = (rhs_0 - M_0w dOmega/dt) / m;
/// - contact: the pin gives V_1 = B Omega_1 with B = A_1 r~_1, so W = T Omega and
///   dV_1/dt = B dOmega_1/dt + He. Since T' Hd = 0, Gamma_1 drops out of T'(M dW/dt - rhs) = 0,
///   leaving (T' M T) dOmega/dt = T'(rhs - M [He; 0]); then Gamma_1 = (M dW/dt - rhs)_0. This is
///   the 18 x 18 system [M, -Hd; Hd', 0][dW/dt; Gamma_1] = [rhs; He] of eqs. 15-18, solved exactly.
/// T' M T differs from M_ww only in its first block column (and row), so only the lower triangle
/// of the reduced matrix is built, and a fixed-size Cholesky factorisation solves it.
/// A pinned toe may be given an acceleration a (the rigid ground's stabilisation, contact.hpp):
/// then dV_1/dt = B dOmega_1/dt + He + a, and He + a stands for He throughout.
template <typename MScalar, typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& solve_dynamics_dense(
    const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data, const Eigen::MatrixBase<DN>& Ni,
    Contact contact, const Vector3<Scalar>& toe_acceleration = Vector3<Scalar>::Zero()) {
  constexpr int kW = 3 * N;
  mass_matrix(model, data);
  generalized_forces(model, data, Ni);
  const MScalar m = model.total_mass();
  const auto& M = data.M;  // M_0w = M(0:3, 3:), the coefficients C(k, r) = M(k, 3 + r)
  const auto& rhs = data.rhs;
  auto& Mr = data.M_reduced;
  auto& Wd = data.Wdot;
  auto rr = Wd.template tail<kW>();  // the reduced right-hand side, then dOmega/dt
  // Coefficient by coefficient: the blocks are too small for packet arithmetic to pay.
  const auto C = [&M](int k, int r) -> const Scalar& { return M(k, 3 + r); };
  if (contact == Contact::flight) {
    const MScalar inv_m = MScalar(1) / m;
    // lower triangle of M_ww - M_w0 M_0w / m, and rhs_w - M_w0 rhs_0 / m
    for (int c = 0; c < kW; ++c) {
      const Scalar c0 = inv_m * C(0, c), c1 = inv_m * C(1, c), c2 = inv_m * C(2, c);
      for (int r = c; r < kW; ++r)
        Mr(r, c) = M(3 + r, 3 + c) - (c0 * C(0, r) + c1 * C(1, r) + c2 * C(2, r));
      rr(c) = rhs(3 + c) - (c0 * rhs(0) + c1 * rhs(1) + c2 * rhs(2));
    }
    detail::solve_spd(data.llt_reduced, Mr, rr);
    for (int k = 0; k < 3; ++k) {
      Scalar v = rhs(k);
      for (int r = 0; r < kW; ++r) v -= C(k, r) * rr(r);
      Wd(k) = inv_m * v;
    }
    data.Gamma1.setZero();
    return Wd;
  }
  Matrix3<Scalar> B;  // A_1 r~_1
  const Vector3<MScalar>& r1 = model.bodies[0].r;
  set_mul_skew(B, data.A[0], r1(0), r1(1), r1(2));
  const Vector3<Scalar> He = He_vector(model, data) + toe_acceleration;
  // T' M T: M_ww, with M_w0 B added to its first block column and B' M_0w_1 + m B' B to the
  // corner; T'(rhs - M [He; 0]) = rhs_w - M_w0 He, with B'(rhs_0 - m He) added to its head.
  if constexpr (std::is_floating_point_v<Scalar>) {
    Mr = M.template bottomRightCorner<kW, kW>();  // whole columns: packet copies
  } else {
    for (int c = 0; c < kW; ++c)
      for (int r = c; r < kW; ++r) Mr(r, c) = M(3 + r, 3 + c);
  }
  for (int c = 0; c < kW; ++c)
    rr(c) = rhs(3 + c) - (C(0, c) * He(0) + C(1, c) * He(1) + C(2, c) * He(2));
  for (int c = 0; c < 3; ++c) {
    for (int r = c; r < kW; ++r)
      Mr(r, c) += C(0, r) * B(0, c) + C(1, r) * B(1, c) + C(2, r) * B(2, c);
    for (int r = c; r < 3; ++r)
      Mr(r, c) += C(0, c) * B(0, r) + C(1, c) * B(1, r) + C(2, c) * B(2, r) +
                  m * (B(0, r) * B(0, c) + B(1, r) * B(1, c) + B(2, r) * B(2, c));
  }
  for (int r = 0; r < 3; ++r)
    rr(r) += B(0, r) * (rhs(0) - m * He(0)) + B(1, r) * (rhs(1) - m * He(1)) +
             B(2, r) * (rhs(2) - m * He(2));
  detail::solve_spd(data.llt_reduced, Mr, rr);
  for (int k = 0; k < 3; ++k) {
    const Scalar v1dot = He(k) + B(k, 0) * rr(0) + B(k, 1) * rr(1) + B(k, 2) * rr(2);
    Wd(k) = v1dot;
    Scalar g = m * v1dot - rhs(k);
    for (int r = 0; r < kW; ++r) g += C(k, r) * rr(r);
    data.Gamma1(k) = g;
  }
  return Wd;
}

namespace detail {
/// inv = S^-1 for a symmetric positive definite 3 x 3 S (its lower triangle read), by cofactors:
/// one division and no branch on the values, for any scalar.
template <typename Scalar>
EIGEN_STRONG_INLINE void inverse_spd3(const Matrix3<Scalar>& S, Matrix3<Scalar>& inv) {
  const Scalar c00 = S(1, 1) * S(2, 2) - S(2, 1) * S(2, 1);
  const Scalar c10 = S(2, 1) * S(2, 0) - S(1, 0) * S(2, 2);
  const Scalar c20 = S(1, 0) * S(2, 1) - S(1, 1) * S(2, 0);
  const Scalar c11 = S(0, 0) * S(2, 2) - S(2, 0) * S(2, 0);
  const Scalar c21 = S(1, 0) * S(2, 0) - S(0, 0) * S(2, 1);
  const Scalar c22 = S(0, 0) * S(1, 1) - S(1, 0) * S(1, 0);
  const Scalar inv_det = Scalar(1) / (S(0, 0) * c00 + S(1, 0) * c10 + S(2, 0) * c20);
  inv(0, 0) = c00 * inv_det;
  inv(1, 1) = c11 * inv_det;
  inv(2, 2) = c22 * inv_det;
  inv(1, 0) = inv(0, 1) = c10 * inv_det;
  inv(2, 0) = inv(0, 2) = c20 * inv_det;
  inv(2, 1) = inv(1, 2) = c21 * inv_det;
}
}  // namespace detail

/// The same dW/dt and Gamma_1 as solve_dynamics_dense, by a recursion over the tree in O(N)
/// (articulated bodies, as in Featherstone's algorithm, for the joint points' translations and
/// the bodies' absolute rates Omega_i). Needs forward_kinematics; fills data.articulated and
/// data.F, not data.M and data.rhs.
///
/// Body i's CoG accelerates as dV_i/dt = a_i + Q_i dOmega_i/dt + Hb_i, where a_i is its joint
/// point's acceleration less the velocity-squared part (a_c = a_i + P_c dOmega_i/dt for a child
/// c; the root's a is dV_1/dt, with Q_1 = 0). Its free-body equations, with the joint force
/// Gamma_i from the parent and F_i = G_i - m_i Hb_i, tau_i = -Omega_i x J_i Omega_i + N_i, are
///   m_i (a_i + Q_i dOmega_i/dt) = F_i + Gamma_i - sum_c Gamma_c,
///   J_i dOmega_i/dt = tau_i - Q_i'(Gamma_i - sum_c Gamma_c) - sum_c P_c' Gamma_c
/// (the joint forces' moments about the CoG, through the levers of Ha).
/// Leaves to root, each child's subtree answers Gamma_c = K_c a_c + k_c, so that
///   D_i dOmega_i/dt = u_i - E_i' a_i,   D_i = J_i + m_i Q_i'Q_i + sum_c P_c' K_c P_c,
///   E_i = m_i Q_i + sum_c K_c P_c,      u_i = tau_i + Q_i' F_i - sum_c P_c' k_c,
/// and body i's subtree answers Gamma_i = K_i a_i + k_i with
///   K_i = m_i I + sum_c K_c - E_i D_i^-1 E_i',   k_i = E_i D_i^-1 u_i - F_i + sum_c k_c.
/// At the root the contact closes the recursion:
/// - flight: Gamma_1 = 0, so dV_1/dt = a_1 = -K_1^-1 k_1;
/// - pinned: the toe is the root's joint point: with B = A_1 r~_1 in place of Q_1 (and P_c + B of
///   P_c for the root's children), a_1 = He and dV_1/dt = He + B dOmega_1/dt, and
///   Gamma_1 = K_1 He + k_1 (with He + toe_acceleration for He where the toe is given one).
/// Then root to leaves, dOmega_i/dt = D_i^-1 (u_i - E_i' a_i) and a_c = a_i + P_c dOmega_i/dt.
template <typename MScalar, typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& solve_dynamics_recursive(
    const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data, const Eigen::MatrixBase<DN>& Ni,
    Contact contact, const Vector3<Scalar>& toe_acceleration = Vector3<Scalar>::Zero()) {
  detail::require_bodies(model, N, "solve_dynamics_recursive");
  detail::require_size(Ni, 3, N, "solve_dynamics_recursive", "the link torques N_i");
  // Coefficient by coefficient: the 3 x 3 blocks are too small for packet arithmetic to pay.
  const bool pinned = contact == Contact::pinned;
  auto& art = data.articulated;
  Matrix3<Scalar> B;  // A_1 r~_1: the toe's lever on the root, its Q when pinned
  const Vector3<MScalar>& r1 = model.bodies[0].r;
  set_mul_skew(B, data.A[0], r1(0), r1(1), r1(2));
  // P_c for child c of body i, with the pinned root's B added.
  const auto lever = [&](int i, int c, Matrix3<Scalar>& P) {
    P = data.P[c];
    if (i == 0 && pinned)
      for (int q = 0; q < 3; ++q)
        for (int r = 0; r < 3; ++r) P(r, q) += B(r, q);
  };

  // Leaves to root: K_i, k_i, and Y_i = D_i^-1 E_i', z_i = D_i^-1 u_i.
  for (int i = N - 1; i >= 0; --i) {
    const auto& b = model.bodies[i];
    const MScalar m = b.mass;
    // Body i alone: F_i, tau_i, and D = J_i + m_i Q'Q, E = m_i Q, u = tau_i + Q'F_i, where Q'Q =
    // |r|^2 I - r r' does not depend on the state (Q = 0 for the free root).
    const bool has_Q = i > 0 || pinned;
    const Matrix3<Scalar>& Q = i > 0 ? data.Q[i] : B;
    Vector3<Scalar>& F = data.F[i];
    for (int k = 0; k < 3; ++k) F(k) = m * (model.gravity(k) - data.Hb[i](k));
    const Vector3<Scalar>& w = data.omega[i];
    const Scalar Jw0 = b.inertia(0) * w(0), Jw1 = b.inertia(1) * w(1), Jw2 = b.inertia(2) * w(2);
    Vector3<Scalar> u;  // -Omega x J Omega + N_i, then + Q'F
    u(0) = Jw1 * w(2) - Jw2 * w(1) + Ni(0, i);
    u(1) = Jw2 * w(0) - Jw0 * w(2) + Ni(1, i);
    u(2) = Jw0 * w(1) - Jw1 * w(0) + Ni(2, i);
    Matrix3<Scalar> D, E, K;  // D: lower triangle; K: sum of the children's K_c, lower triangle
    Vector3<Scalar> k;        // sum of the children's k_c
    const MScalar mr2 = has_Q ? m * b.r.squaredNorm() : MScalar(0);
    for (int q = 0; q < 3; ++q) {
      for (int r = q; r < 3; ++r) {
        D(r, q) = has_Q ? Scalar(-m * b.r(r) * b.r(q)) : Scalar(0);
        K(r, q) = Scalar(0);
      }
      D(q, q) += b.inertia(q) + mr2;
      k(q) = Scalar(0);
      for (int r = 0; r < 3; ++r) E(r, q) = has_Q ? Scalar(m * Q(r, q)) : Scalar(0);
      if (has_Q) u(q) += Q(0, q) * F(0) + Q(1, q) * F(1) + Q(2, q) * F(2);
    }
    // Each child c's subtree through its lever P: E += K_c P, D += P' K_c P, u -= P' k_c.
    std::array<int, N> kids;
    const int nk = children_of<N>(model, i, kids);
    for (int n = 0; n < nk; ++n) {
      const ArticulatedTpl<Scalar>& ch = art[kids[n]];
      Matrix3<Scalar> P, KP;
      lever(i, kids[n], P);
      for (int q = 0; q < 3; ++q)
        for (int r = 0; r < 3; ++r) {
          KP(r, q) = ch.K(r, 0) * P(0, q) + ch.K(r, 1) * P(1, q) + ch.K(r, 2) * P(2, q);
          E(r, q) += KP(r, q);
        }
      for (int q = 0; q < 3; ++q) {
        for (int r = q; r < 3; ++r) {
          D(r, q) += P(0, r) * KP(0, q) + P(1, r) * KP(1, q) + P(2, r) * KP(2, q);
          K(r, q) += ch.K(r, q);
        }
        u(q) -= P(0, q) * ch.k(0) + P(1, q) * ch.k(1) + P(2, q) * ch.k(2);
        k(q) += ch.k(q);
      }
    }
    // Y = D^-1 E', z = D^-1 u; K_i = m_i I + sum K_c - E Y (symmetric), k_i = E z - F + sum k_c.
    ArticulatedTpl<Scalar>& out = art[i];
    Matrix3<Scalar> Dinv;
    detail::inverse_spd3(D, Dinv);
    for (int q = 0; q < 3; ++q) {
      for (int r = 0; r < 3; ++r)
        out.Y(r, q) = Dinv(r, 0) * E(q, 0) + Dinv(r, 1) * E(q, 1) + Dinv(r, 2) * E(q, 2);
      out.z(q) = Dinv(q, 0) * u(0) + Dinv(q, 1) * u(1) + Dinv(q, 2) * u(2);
    }
    for (int q = 0; q < 3; ++q) {
      for (int r = q; r < 3; ++r) {
        Scalar e =
            K(r, q) - (E(r, 0) * out.Y(0, q) + E(r, 1) * out.Y(1, q) + E(r, 2) * out.Y(2, q));
        if (r == q) e += m;
        out.K(r, q) = e;
        out.K(q, r) = e;
      }
      out.k(q) = E(q, 0) * out.z(0) + E(q, 1) * out.z(1) + E(q, 2) * out.z(2) - F(q) + k(q);
    }
  }

  // The root's joint point: the toe held (a = He, Gamma_1 = K He + k) or free (Gamma_1 = 0).
  auto& Wd = data.Wdot;
  ArticulatedTpl<Scalar>& root = art[0];
  if (pinned) {
    root.a = He_vector(model, data) + toe_acceleration;
    for (int k = 0; k < 3; ++k)
      data.Gamma1(k) = root.K(k, 0) * root.a(0) + root.K(k, 1) * root.a(1) +
                       root.K(k, 2) * root.a(2) + root.k(k);
  } else {
    Matrix3<Scalar> Kinv;
    detail::inverse_spd3(root.K, Kinv);
    for (int k = 0; k < 3; ++k)
      root.a(k) = -(Kinv(k, 0) * root.k(0) + Kinv(k, 1) * root.k(1) + Kinv(k, 2) * root.k(2));
    data.Gamma1.setZero();
  }
  // Root to leaves: dOmega_i/dt = z_i - Y_i a_i, a_c = a_i + P_c dOmega_i/dt.
  for (int i = 0; i < N; ++i) {
    ArticulatedTpl<Scalar>& body = art[i];
    if (i > 0) {
      const int p = model.bodies[i].parent;
      Matrix3<Scalar> P;
      lever(p, i, P);
      const auto wp = Wd.template segment<3>(3 + 3 * p);
      for (int k = 0; k < 3; ++k)
        body.a(k) = art[p].a(k) + P(k, 0) * wp(0) + P(k, 1) * wp(1) + P(k, 2) * wp(2);
    }
    for (int k = 0; k < 3; ++k)
      Wd(3 + 3 * i + k) = body.z(k) - (body.Y(k, 0) * body.a(0) + body.Y(k, 1) * body.a(1) +
                                       body.Y(k, 2) * body.a(2));
  }
  // dV_1/dt: the root's a, with the toe's lever when pinned.
  for (int k = 0; k < 3; ++k) {
    Wd(k) = root.a(k);
    if (pinned) Wd(k) += B(k, 0) * Wd(3) + B(k, 1) * Wd(4) + B(k, 2) * Wd(5);
  }
  return Wd;
}

/// The bodies from which solve_dynamics runs the recursion rather than the dense solve. Below it
/// the dense solve stays, so that the paper's four-body results stay bit for bit what they were
/// (docs/performance.md measures both algorithms for every N).
inline constexpr int kRecursiveDynamicsFrom = 5;

/// dW/dt (and Gamma_1 when pinned) for the state whose kinematics data already holds
/// (forward_kinematics), under link torques N_i (3 x N, body frames), a pinned toe at rest or
/// given the acceleration toe_acceleration: solve_dynamics_dense for N < kRecursiveDynamicsFrom,
/// solve_dynamics_recursive from there on. Returns data.Wdot.
template <typename MScalar, typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& solve_dynamics(
    const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data, const Eigen::MatrixBase<DN>& Ni,
    Contact contact, const Vector3<Scalar>& toe_acceleration = Vector3<Scalar>::Zero()) {
  if constexpr (N >= kRecursiveDynamicsFrom)
    return solve_dynamics_recursive(model, data, Ni, contact, toe_acceleration);
  else
    return solve_dynamics_dense(model, data, Ni, contact, toe_acceleration);
}

/// dW/dt (and Gamma_1 when pinned) for the state (U, W) under link torques N_i (3 x N, body
/// frames): forward_kinematics followed by solve_dynamics. Returns data.Wdot.
template <typename MScalar, typename Scalar, int N, typename DU, typename DW, typename DN>
const typename DataTpl<Scalar, N>::VectorW& forward_dynamics(
    const ModelTpl<MScalar>& model, DataTpl<Scalar, N>& data, const Eigen::MatrixBase<DU>& U,
    const Eigen::MatrixBase<DW>& W, const Eigen::MatrixBase<DN>& Ni, Contact contact) {
  forward_kinematics(model, data, U, W);
  return solve_dynamics(model, data, Ni, contact);
}

/// Internal joint forces Gamma_2..Gamma_N and the CoG accelerations, from the free-body
/// translational equations m_i dV_i/dt = G_i + Gamma_i - sum_c Gamma_c (c the children of i):
/// leaves to root, Gamma_i = sum of m_k (dV_k/dt - g) over the subtree rooted at i. Gamma[0] is
/// the contact force Gamma_1 that the dynamics solved for. Needs forward_dynamics.
template <typename Scalar, int N>
void joint_forces(const ModelTpl<Scalar>& model, DataTpl<Scalar, N>& data) {
  detail::require_bodies(model, N, "joint_forces");
  // dV_i/dt = dV_1/dt + sum_c P_c dOmega_p(c)/dt + Q_i dOmega_i/dt + Hb_i, root to leaves
  std::array<Vector3<Scalar>, N> base;  // the sum without the body's own Q_i and Hb_i terms
  base[0] = data.Wdot.template head<3>();
  for (int i = 0; i < N; ++i) {
    const auto wd = data.Wdot.template segment<3>(3 + 3 * i);
    if (i > 0) {
      const int p = model.bodies[i].parent;
      base[i] = base[p] + data.P[i] * data.Wdot.template segment<3>(3 + 3 * p);
    }
    data.accel[i] = base[i] + data.Hb[i];
    if (i > 0) data.accel[i].noalias() += data.Q[i] * wd;
  }
  std::array<Vector3<Scalar>, N> load;
  for (int i = 0; i < N; ++i) load[i] = model.bodies[i].mass * (data.accel[i] - model.gravity);
  accumulate_subtrees(model, load);
  data.Gamma[0] = data.Gamma1;
  for (int i = 1; i < N; ++i) data.Gamma[i] = load[i];
}

}  // namespace saltus
