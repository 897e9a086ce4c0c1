#pragma once
/// Forward dynamics of the tree in reduced coordinates (eq. 15):
///   M dW/dt = Ha'(f + N + G) - Ha' J Hb + Hd Gamma_1,   M = Ha' J Ha,
/// with the toe either pinned at the origin (contact: Hd' dW/dt = He solved alongside, eqs. 17-18)
/// or free (flight: Gamma_1 = 0). The sums over Ha's blocks follow the tree (topology.hpp), so no
/// 6N x (3 + 3N) product is formed; reference.hpp forms them, for the tests.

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
/// (forward_kinematics), under link torques N_i (3 x N, body frames). Returns data.Wdot.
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
template <typename MScalar, typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& solve_dynamics(const ModelTpl<MScalar>& model,
                                                           DataTpl<Scalar, N>& data,
                                                           const Eigen::MatrixBase<DN>& Ni,
                                                           Contact contact) {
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
  const Vector3<Scalar> He = He_vector(model, data);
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
