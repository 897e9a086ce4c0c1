#pragma once
/// CVODE's Newton matrix M = I - gamma J at a compile-time size, in SUNDIALS' dense storage: a
/// direct linear solver by partial-pivoting LU with fixed-size loops, and the matrix operations
/// CVODE calls at every setup (copy, M = c M + I, clone) in Eigen. No allocation after
/// construction. These take the place of SUNLinSol_Dense and the dense SUNMatrix's generic
/// element loops.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>

#include "../dispatch.hpp"
#include "saltus/core/data.hpp"

namespace saltus::detail {

/// LU factorisation with partial pivoting, P A = L U, of a fixed-size n x n column-major matrix,
/// in place. The elimination steps are unrolled so that every block has a compile-time size
/// (at the Newton systems' sizes Eigen's PartialPivLU goes through dynamic-size blocked kernels).
template <int n>
struct FixedLu {
  Eigen::Matrix<double, n, n> lu;    ///< L (unit, below the diagonal) and U
  std::array<int, n> row{};          ///< row k of P A is row row[k] of A
  std::array<double, n> inv_diag{};  ///< 1 / U(k, k)

  /// Factors lu in place; false for a zero or non-finite pivot.
  bool factor() {
    for (int k = 0; k < n; ++k) row[k] = k;
    bool ok = true;
    unroll<0, n>([&](auto K) {
      constexpr int k = decltype(K)::value;
      constexpr int r = n - k - 1;  // size of the trailing block
      if (!ok) return;
      Eigen::Index p = 0;
      const double best = lu.col(k).template tail<n - k>().cwiseAbs().maxCoeff(&p);
      if (!(best > 0.0) || !std::isfinite(best)) {
        ok = false;
        return;
      }
      if (p != 0) {
        lu.row(k).swap(lu.row(k + p));
        std::swap(row[k], row[k + p]);
      }
      inv_diag[k] = 1.0 / lu(k, k);
      if constexpr (r > 0) {
        lu.col(k).template tail<r>() *= inv_diag[k];
        lu.template bottomRightCorner<r, r>().noalias() -=
            lu.col(k).template tail<r>() * lu.row(k).template tail<r>();
      }
    });
    return ok;
  }

  /// x = A^-1 b (x may be b). Scalar and unrolled, so that x stays in registers: the
  /// substitutions are a chain of dependent multiply-adds, which vector stores and reloads
  /// would lengthen.
  void solve(const double* b, double* x_out) const {
    double x[n];
    for (int k = 0; k < n; ++k) x[k] = b[row[k]];
#pragma GCC unroll 32
    for (int k = 0; k < n; ++k) {  // L y = P b
      const double v = x[k];
#pragma GCC unroll 32
      for (int i = k + 1; i < n; ++i) x[i] -= lu(i, k) * v;
    }
#pragma GCC unroll 32
    for (int k = n - 1; k >= 0; --k) {  // U x = y
      x[k] *= inv_diag[k];
      const double v = x[k];
#pragma GCC unroll 32
      for (int i = 0; i < k; ++i) x[i] -= lu(i, k) * v;
    }
    for (int k = 0; k < n; ++k) x_out[k] = x[k];
  }
};

/// A plain dense solver: partial-pivoting LU of the whole matrix.
template <int Size>
struct DenseLuContent {
  using Full = Eigen::Matrix<double, Size, Size>;
  Eigen::PartialPivLU<Full> lu{Size};
  sunindextype last_flag = 0;

  /// Factors M; 0, or SUNLS_LUFACT_FAIL for a zero or non-finite pivot.
  sunindextype factor(const double* data) {
    lu.compute(Eigen::Map<const Full>(data));
    const auto d = lu.matrixLU().diagonal();
    return (d.array() == 0.0).any() || !d.allFinite() ? SUNLS_LUFACT_FAIL : 0;
  }
  void solve(const double* b, double* x) const {
    Eigen::Map<Eigen::Matrix<double, Size, 1>> xv(x);
    xv = lu.solve(Eigen::Map<const Eigen::Matrix<double, Size, 1>>(b));
  }
};

/// The Newton system of a chain of B bodies whose states are laid out as
///   [angles a (3B) | angle rates w (3B) | passive p (Size - 6B)],
/// where the angles' rates depend on each body's own angles and rates only (da_i/dt =
/// B(a_i) w_i), and nothing depends on the passive states (X_1 and V_1, which the pin replaces in
/// contact and nothing reads in flight, and integrals). Then M_ap = M_wp = 0, and the blocks
/// D = M_aa and C = M_aw are block diagonal with 3 x 3 blocks, so
///   x_a = D^-1 (b_a - C x_w),   (M_ww - M_wa D^-1 C) x_w = b_w - M_wa D^-1 b_a,
///   M_pp x_p = b_p - M_pa x_a - M_pw x_w
/// needs four 3 x 3 inverses and the LUs of a 3B x 3B Schur complement and of M_pp. Setup checks
/// the zeros (they are structural: the Jacobian's entries there are exactly zero) and otherwise
/// factors the whole matrix.
template <int Size, int B>
struct ChainNewtonLuContent {
  static constexpr int K = 3 * B;     ///< angles, and rates
  static constexpr int C = 2 * K;     ///< angles and rates
  static constexpr int P = Size - C;  ///< passive states
  static constexpr int kP = P > 0 ? P : 1;
  static_assert(P >= 0, "the state holds the angles and rates");
  using Full = Eigen::Matrix<double, Size, Size>;

  bool structured = false;              ///< the last setup found the structure
  std::array<Eigen::Matrix3d, B> Dinv;  ///< (M_aa)_i^-1
  std::array<Eigen::Matrix3d, B> G;     ///< (M_aa)_i^-1 (M_aw)_i
  Eigen::Matrix<double, K, K> M_wa;
  FixedLu<K> schur;
  Eigen::Matrix<double, kP, C> M_pc;
  FixedLu<kP> lu_pp;
  DenseLuContent<Size> full;
  sunindextype last_flag = 0;

  /// Whether the zeros are there: the bits of every entry that must be zero, sign aside, OR-ed
  /// together (a NaN there is not a zero). Column by column over contiguous runs, which
  /// vectorises; Eigen's any() over the blocks tests entry by entry.
  static bool has_structure(const double* M) {
    std::uint64_t bits = 0;
    auto add = [&](int col, int row0, int rows) {
      const double* x = M + static_cast<std::ptrdiff_t>(col) * Size + row0;
      for (int r = 0; r < rows; ++r) bits |= std::bit_cast<std::uint64_t>(x[r]);
    };
    for (int c = C; c < Size; ++c) add(c, 0, C);  // nothing depends on the passive states
    for (int c = 0; c < C; ++c) {  // the angles' rates: their own body's angles and rates only
      const int j = (c % K) / 3;
      add(c, 0, 3 * j);
      add(c, 3 * j + 3, K - 3 * j - 3);
    }
    return (bits << 1) == 0;
  }

  /// Factors M; 0, or SUNLS_LUFACT_FAIL for a singular or non-finite pivot.
  SALTUS_DISPATCH sunindextype factor(const double* data) {
    const Eigen::Map<const Full> M(data);
    structured = has_structure(data);
    if (!structured) return full.factor(data);
    for (int i = 0; i < B; ++i) {
      const Eigen::Matrix3d D = M.template block<3, 3>(3 * i, 3 * i);
      const double det = D.determinant();
      if (!(det != 0.0) || !std::isfinite(det)) return SUNLS_LUFACT_FAIL;
      Dinv[i] = D.inverse();
      G[i].noalias() = Dinv[i] * M.template block<3, 3>(3 * i, K + 3 * i);
    }
    M_wa = M.template block<K, K>(K, 0);
    schur.lu = M.template block<K, K>(K, K);
    for (int i = 0; i < B; ++i)
      schur.lu.template middleCols<3>(3 * i).noalias() -= M_wa.template middleCols<3>(3 * i) * G[i];
    if (!schur.factor()) return SUNLS_LUFACT_FAIL;
    if constexpr (P > 0) {
      M_pc = M.template block<P, C>(C, 0);
      lu_pp.lu = M.template block<P, P>(C, C);
      if (!lu_pp.factor()) return SUNLS_LUFACT_FAIL;
    }
    return 0;
  }

  /// x = M^-1 b (x may be b).
  SALTUS_DISPATCH void solve(const double* b, double* x) const {
    if (!structured) {
      full.solve(b, x);
      return;
    }
    Eigen::Matrix<double, K, 1> t, r, xw;
    for (int i = 0; i < B; ++i)
      t.template segment<3>(3 * i).noalias() =
          Dinv[i] * Eigen::Map<const Eigen::Vector3d>(b + 3 * i);
    r = Eigen::Map<const Eigen::Matrix<double, K, 1>>(b + K);
    r.noalias() -= M_wa.lazyProduct(t);  // small: coefficient-based, not the GEMV kernel
    schur.solve(r.data(), xw.data());
    Eigen::Matrix<double, C, 1> xc;
    xc.template tail<K>() = xw;
    for (int i = 0; i < B; ++i)
      xc.template segment<3>(3 * i) =
          t.template segment<3>(3 * i) - G[i] * xw.template segment<3>(3 * i);
    if constexpr (P > 0) {
      Eigen::Matrix<double, P, 1> bp = Eigen::Map<const Eigen::Matrix<double, P, 1>>(b + C);
      bp.noalias() -= M_pc.lazyProduct(xc);
      lu_pp.solve(bp.data(), x + C);
    }
    Eigen::Map<Eigen::Matrix<double, C, 1>> xcv(x);
    xcv = xc;
  }
};

template <typename Content>
Content& lu_content(SUNLinearSolver S) {
  return *static_cast<Content*>(S->content);
}

template <int Size>
using DenseMap = Eigen::Map<Eigen::Matrix<double, Size, Size>>;

/// The dense SUNMatrix operations CVODE calls at every Newton setup (copy, M = c M + I) and per
/// Jacobian (zero), at a fixed size and compiled for the CPU they run on (SALTUS_DISPATCH).
template <int Size>
struct DenseMatrixOps {
  SALTUS_DISPATCH static int zero(SUNMatrix a) {
    DenseMap<Size>(SUNDenseMatrix_Data(a)).setZero();
    return 0;
  }
  SALTUS_DISPATCH static int copy(SUNMatrix a, SUNMatrix b) {  // b = a
    if (SUNDenseMatrix_Rows(b) != Size || SUNDenseMatrix_Columns(b) != Size) return 1;
    DenseMap<Size>(SUNDenseMatrix_Data(b)) = DenseMap<Size>(SUNDenseMatrix_Data(a));
    return 0;
  }
  SALTUS_DISPATCH static int scaleaddi(realtype c, SUNMatrix a) {  // a = c a + I
    DenseMap<Size> m(SUNDenseMatrix_Data(a));
    m *= c;
    m.diagonal().array() += 1.0;
    return 0;
  }
};

/// A Size x Size dense SUNMatrix whose copy, scale-add-identity, zero and clone run in Eigen;
/// nullptr when out of memory. Destroy with SUNMatDestroy.
template <int Size>
SUNMatrix make_dense_matrix(SUNContext ctx) {
  SUNMatrix A = SUNDenseMatrix(Size, Size, ctx);
  if (!A) return nullptr;
  A->ops->clone = [](SUNMatrix a) { return make_dense_matrix<Size>(a->sunctx); };
  A->ops->zero = DenseMatrixOps<Size>::zero;
  A->ops->copy = DenseMatrixOps<Size>::copy;
  A->ops->scaleaddi = DenseMatrixOps<Size>::scaleaddi;
  return A;
}

/// A SUNLinearSolver around a Content (DenseLuContent or ChainNewtonLuContent) for Size x Size
/// dense matrices; nullptr when out of memory. Free with SUNLinSolFree.
template <int Size, typename Content>
SUNLinearSolver make_lu_solver(SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  auto* content = new (std::nothrow) Content();
  if (!content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->content = content;
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->initialize = [](SUNLinearSolver s) {
    lu_content<Content>(s).last_flag = 0;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->setup = [](SUNLinearSolver s, SUNMatrix A) {
    auto& c = lu_content<Content>(s);
    if (SUNDenseMatrix_Rows(A) != Size || SUNDenseMatrix_Columns(A) != Size) {
      c.last_flag = SUNLS_ILL_INPUT;
      return static_cast<int>(SUNLS_ILL_INPUT);
    }
    // A zero pivot: singular for this gamma; CVODE recovers with a smaller step.
    c.last_flag = c.factor(SUNDenseMatrix_Data(A));
    return static_cast<int>(c.last_flag);
  };
  S->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto& c = lu_content<Content>(s);
    c.solve(N_VGetArrayPointer(b), N_VGetArrayPointer(x));
    c.last_flag = SUNLS_SUCCESS;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->lastflag = [](SUNLinearSolver s) { return lu_content<Content>(s).last_flag; };
  S->ops->free = [](SUNLinearSolver s) {
    if (!s) return static_cast<int>(SUNLS_SUCCESS);
    delete static_cast<Content*>(s->content);
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return static_cast<int>(SUNLS_SUCCESS);
  };
  return S;
}

/// A plain dense LU solver for Size x Size systems.
template <int Size>
SUNLinearSolver make_dense_lu(SUNContext ctx) {
  return make_lu_solver<Size, DenseLuContent<Size>>(ctx);
}

/// The solver for the Newton systems of a chain of B bodies (see ChainNewtonLuContent).
template <int Size, int B>
SUNLinearSolver make_chain_newton_lu(SUNContext ctx) {
  return make_lu_solver<Size, ChainNewtonLuContent<Size, B>>(ctx);
}

}  // namespace saltus::detail
