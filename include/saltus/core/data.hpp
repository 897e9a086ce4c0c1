#pragma once
/// DataTpl: every buffer the rigid-body algorithms write, for any model of N bodies (chain or
/// tree). One Data per
/// thread; built once, then reused without allocation.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <type_traits>
#include <utility>

#include "saltus/core/attitude.hpp"
#include "saltus/core/model.hpp"

namespace Eigen {
template <typename DerivativeType>
class AutoDiffScalar;
}  // namespace Eigen

namespace saltus {

/// Generalised coordinates U = [X_1; Theta_1; ...; Theta_N] and velocities
/// W = [V_1; Omega_1; ...; Omega_N] (Omega_i in body-i coordinates): 3 + 3N each.
template <typename Scalar, int N>
using VectorU = Eigen::Matrix<Scalar, 3 + 3 * N, 1>;
/// Link torques N_i, one column per body, in body-i coordinates (N m).
template <typename Scalar, int N>
using LinkTorques = Eigen::Matrix<Scalar, 3, N>;
/// Forces on the bodies, one column per body, inertial frame (N).
template <typename Scalar, int N>
using BodyForces = Eigen::Matrix<Scalar, 3, N>;

namespace detail {
/// f(std::integral_constant<int, i>()) for i = B, ..., E - 1, expanded at compile time.
template <int B, typename F, int... I>
EIGEN_STRONG_INLINE void unroll_sequence(F& f, std::integer_sequence<int, I...>) {
  (f(std::integral_constant<int, B + I>()), ...);
}
template <int B, int E, typename F>
EIGEN_STRONG_INLINE void unroll(F&& f) {
  if constexpr (E > B) unroll_sequence<B>(f, std::make_integer_sequence<int, E - B>());
}

/// Eigen::LLT (lower) of a small fixed-size SPD matrix that can also be filled by
/// factorize_forward(), a Cholesky factorisation fused with the forward substitution of one
/// right-hand side, and finished by backward(). The factor is an ordinary LLT factor, so
/// solve(), matrixL(), info() and reconstructedMatrix() work as for Eigen::LLT.
template <typename MatrixType>
class ChainLLT : public Eigen::LLT<MatrixType, Eigen::Lower> {
  using Base = Eigen::LLT<MatrixType, Eigen::Lower>;

 public:
  using Scalar = typename MatrixType::Scalar;
  using RealScalar = typename Base::RealScalar;
  static constexpr int kSize = MatrixType::RowsAtCompileTime;

  ChainLLT() {
    this->m_matrix.setZero();
    inv_diag_.setZero();
    this->m_l1_norm = RealScalar(0);
  }

  /// Factors S = L L' (S symmetric positive definite; only its lower triangle is read) and
  /// overwrites b with L^-1 b. A pivot that is not positive sets info() to NumericalIssue (and
  /// its square root makes the factor NaN from there on).
  template <typename DB>
  void factorize_forward(const MatrixType& S, Eigen::MatrixBase<DB>& b) {
    if constexpr (std::is_floating_point_v<Scalar>)
      factorize_forward_unrolled(S, b);
    else
      factorize_forward_loops(S, b);
  }

  /// Overwrites y with L'^-1 y (after factorize_forward: the solution of S x = b).
  template <typename DY>
  void backward(Eigen::MatrixBase<DY>& y) const {
    const MatrixType& L = this->m_matrix;
    if constexpr (std::is_floating_point_v<Scalar>) {
      unroll<0, kSize>([&](auto R) {
        constexpr int j = kSize - 1 - decltype(R)::value;
        Scalar xj = y(j);
        // Newest unknown last: y(j + 1), just computed, enters the sum at its end.
        unroll<0, kSize - 1 - j>([&](auto I) {
          constexpr int i = kSize - 1 - decltype(I)::value;
          xj -= L(i, j) * y(i);
        });
        y(j) = xj * inv_diag_(j);
      });
    } else {
      for (int j = kSize - 1; j >= 0; --j) {
        Scalar xj = y(j);
        for (int i = j + 1; i < kSize; ++i) xj -= L(i, j) * y(i);
        y(j) = xj * inv_diag_(j);
      }
    }
  }

  /// Reciprocal condition number estimate (the 1-norm of the matrix is rebuilt from the factor).
  RealScalar rcond() const {
    const MatrixType a = this->reconstructedMatrix();
    RealScalar l1(0);
    for (int c = 0; c < kSize; ++c) {
      const RealScalar sum = a.col(c).template lpNorm<1>();
      if (sum > l1) l1 = sum;
    }
    return Eigen::internal::rcond_estimate_helper(l1, static_cast<const Base&>(*this));
  }

 private:
  /// Fully unrolled, in the root-free form S = G D^-1 G' (G lower, diag(G) = D), so that a
  /// pivot costs one division on the critical path and the square roots of the LLT factor
  /// L = G D^-1/2 are off it. Sums run from the oldest column to the newest.
  template <typename DB>
  EIGEN_STRONG_INLINE void factorize_forward_unrolled(const MatrixType& S,
                                                      Eigen::MatrixBase<DB>& b) {
    using std::sqrt;
    MatrixType& L = this->m_matrix;
    MatrixType G;  // lower triangle: G; strictly upper: U(k, i) = G(i, k) / D_k
    Eigen::Matrix<Scalar, kSize, 1> invD, z;
    bool ok = true;
    unroll<0, kSize>([&](auto J) {
      constexpr int j = decltype(J)::value;
      unroll<j, kSize>([&](auto I) {
        constexpr int i = decltype(I)::value;
        Scalar g = S(i, j);
        unroll<0, j>([&](auto K) { g -= G(i, K.value) * G(K.value, j); });
        G(i, j) = g;
      });
      Scalar zj = b(j);
      unroll<0, j>([&](auto K) { zj -= G(K.value, j) * z(K.value); });
      z(j) = zj;
      ok = ok && G(j, j) > Scalar(0);
      invD(j) = Scalar(1) / G(j, j);
      unroll<j + 1, kSize>([&](auto I) { G(j, I.value) = G(I.value, j) * invD(j); });
    });
    unroll<0, kSize>([&](auto J) {
      constexpr int j = decltype(J)::value;
      const Scalar rs = sqrt(invD(j));  // 1 / L(j, j)
      inv_diag_(j) = rs;
      L(j, j) = G(j, j) * rs;
      unroll<j + 1, kSize>([&](auto I) { L(I.value, j) = G(I.value, j) * rs; });
      b(j) = z(j) * rs;
    });
    finish(ok);
  }

  template <typename DB>
  void factorize_forward_loops(const MatrixType& S, Eigen::MatrixBase<DB>& b) {
    using std::sqrt;
    MatrixType& L = this->m_matrix;
    bool ok = true;
    for (int j = 0; j < kSize; ++j) {
      for (int i = j; i < kSize; ++i) L(i, j) = S(i, j);
      Scalar yj = b(j);
      for (int k = 0; k < j; ++k) {
        const Scalar ljk = L(j, k);
        for (int i = j; i < kSize; ++i) L(i, j) -= L(i, k) * ljk;
        yj -= ljk * b(k);
      }
      ok = ok && L(j, j) > Scalar(0);
      const Scalar d = sqrt(L(j, j));
      const Scalar inv = Scalar(1) / d;
      inv_diag_(j) = inv;
      L(j, j) = d;
      for (int i = j + 1; i < kSize; ++i) L(i, j) *= inv;
      b(j) = yj * inv;
    }
    finish(ok);
  }

  void finish(bool ok) {
    this->m_l1_norm = RealScalar(0);  // see rcond()
    this->m_isInitialized = true;
    this->m_info = ok ? Eigen::Success : Eigen::NumericalIssue;
  }

  Eigen::Matrix<Scalar, kSize, 1> inv_diag_;
};

template <typename T>
struct IsAutoDiff : std::false_type {};
template <typename D>
struct IsAutoDiff<Eigen::AutoDiffScalar<D>> : std::true_type {};

/// Solves S x = b in place through llt (S symmetric positive definite, its lower triangle read):
/// factorize_forward(), then backward(). For an Eigen::AutoDiffScalar the factorisation and the
/// substitutions run on the values alone, and the gradients follow from S x = b differentiated,
/// S dx = db - dS x: two substitutions in double per gradient entry, instead of every operation
/// of the factorisation on gradients. llt's own factor is then not formed. A gradient of size 0
/// (a constant, with a dynamic-size gradient) counts as zero.
template <typename MatrixType, typename DB>
void solve_spd(ChainLLT<MatrixType>& llt, const MatrixType& S, Eigen::MatrixBase<DB>& b) {
  using Scalar = typename MatrixType::Scalar;
  if constexpr (IsAutoDiff<Scalar>::value) {
    constexpr int K = MatrixType::RowsAtCompileTime;
    using Der = typename Scalar::DerType;
    using Real = typename Der::Scalar;
    using Values = Eigen::Matrix<Real, K, K>;
    Values Sv;
    Eigen::Matrix<Real, K, 1> x;
    Eigen::Index nd = 0;
    for (int j = 0; j < K; ++j) {
      x(j) = b(j).value();
      nd = std::max(nd, b(j).derivatives().size());
      for (int i = j; i < K; ++i) {
        Sv(i, j) = S(i, j).value();
        nd = std::max(nd, S(i, j).derivatives().size());
      }
    }
    ChainLLT<Values> values;
    values.factorize_forward(Sv, x);
    values.backward(x);
    // Column i of G: the gradient of row i, db_i - sum_j dS_ij x_j, then of x_i.
    Eigen::Matrix<Real, Der::RowsAtCompileTime, K, 0, Der::MaxRowsAtCompileTime, K> G(nd, K);
    G.setZero();
    for (int i = 0; i < K; ++i) {
      if (b(i).derivatives().size() == nd) G.col(i) = b(i).derivatives();
      for (int j = 0; j < K; ++j) {
        const auto& d = (j <= i ? S(i, j) : S(j, i)).derivatives();
        if (d.size() == nd) G.col(i) -= x(j) * d;
      }
    }
    // L L' dx = G, one column operation at a time.
    const Values& L = values.matrixLLT();
    for (int i = 0; i < K; ++i) {
      for (int k = 0; k < i; ++k) G.col(i) -= L(i, k) * G.col(k);
      G.col(i) /= L(i, i);
    }
    for (int i = K - 1; i >= 0; --i) {
      for (int k = i + 1; k < K; ++k) G.col(i) -= L(k, i) * G.col(k);
      G.col(i) /= L(i, i);
    }
    for (int i = 0; i < K; ++i) b(i) = Scalar(x(i), G.col(i));
  } else {
    llt.factorize_forward(S, b);
    llt.backward(b);
  }
}
}  // namespace detail

/// The recursive solve's record of the subtree rooted at body i (solve_dynamics_recursive): for a
/// the acceleration of body i's joint point less its velocity-squared part, the parent's force on
/// the subtree there is Gamma_i = K a + k, and dOmega_i/dt = z - Y a. K, k and a are inertial
/// (K symmetric); a holds the last solve's value.
template <typename Scalar>
struct ArticulatedTpl {
  Matrix3<Scalar> K, Y;
  Vector3<Scalar> k, z, a;
};

template <typename Scalar, int N>
struct DataTpl {
  static constexpr int kDof = 3 + 3 * N;
  using MatrixW = Eigen::Matrix<Scalar, kDof, kDof>;
  using VectorW = Eigen::Matrix<Scalar, kDof, 1>;

  DataTpl() {
    M.setZero();
    M_reduced.setZero();
    rhs.setZero();
    Wdot.setZero();
    Gamma1.setZero();
    for (auto& g : Gamma) g.setZero();
  }

  // --- kinematics (forward_kinematics) ---
  std::array<AngleTrig<Scalar>, N> trig;  ///< sines and cosines of each Theta_i
  std::array<Matrix3<Scalar>, N> A;       ///< A_i: body i -> inertial
  std::array<Vector3<Scalar>, N> X;       ///< CoG positions X_i, m
  std::array<Vector3<Scalar>, N> V;       ///< CoG velocities V_i, m/s
  std::array<Vector3<Scalar>, N> omega;   ///< Omega_i, body-i coordinates, rad/s
  /// Blocks of Ha: V_i = V_1 + sum_c P_c Omega_p(c) + Q_i Omega_i over the bodies c on the path
  /// from the root to i, with P_c = -A_p l~_c (p the parent of c, l_c = at_c - r_p, and
  /// l_c = at_c on the root) and Q_i = A_i r~_i (P_1 = Q_1 = 0). For a chain, P_{i+1} is the
  /// paper's -A_i l~_i.
  std::array<Matrix3<Scalar>, N> P;
  std::array<Matrix3<Scalar>, N> Q;
  std::array<Vector3<Scalar>, N> Hb;  ///< Hb_i: centripetal part of dV_i/dt, m/s^2

  // --- dynamics ---
  MatrixW M;                         ///< M = Ha' J Ha (mass_matrix)
  VectorW rhs;                       ///< Ha'(f + N + G) - Ha' J Hb (generalized_forces)
  std::array<Vector3<Scalar>, N> F;  ///< G_i - m_i Hb_i, N
  Eigen::LLT<MatrixW> llt;           ///< Cholesky factor of M (impulses)
  /// The 3N x 3N system left for dOmega/dt once V_1 is eliminated (solve_dynamics; the matrix
  /// is symmetric and only its lower triangle is written), and its Cholesky factor (for a
  /// floating-point scalar; with AD the values are factored apart, see detail::solve_spd).
  Eigen::Matrix<Scalar, 3 * N, 3 * N> M_reduced;
  detail::ChainLLT<Eigen::Matrix<Scalar, 3 * N, 3 * N>> llt_reduced;
  /// The recursive solve (solve_dynamics_recursive), per body i: the subtree rooted at i seen at
  /// its joint point (the toe for the pinned root, the CoG for the free one).
  std::array<ArticulatedTpl<Scalar>, N> articulated;
  VectorW Wdot;            ///< dW/dt
  Vector3<Scalar> Gamma1;  ///< Gamma_1: force of the ground on the toe, inertial, N
  /// Gamma_i, i = 1..N: force the parent exerts on body i at r_i (Gamma[0] = Gamma_1, the
  /// ground's), inertial, N.
  std::array<Vector3<Scalar>, N> Gamma;
  std::array<Vector3<Scalar>, N> accel;  ///< CoG accelerations dV_i/dt (joint_forces), m/s^2
};

using Data = DataTpl<double, 4>;

}  // namespace saltus
