// The Eigen adapters under the simulator's CVODE: the Newton-matrix solver and matrix operations
// (dense_lu.hpp) and the vector operations (vector_ops.hpp), against direct formulas.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <limits>
#include <random>

#include "../../src/jump/dense_lu.hpp"
#include "../../src/jump/vector_ops.hpp"

namespace saltus::detail {
namespace {

constexpr int kSize = 34;
using Mat = Eigen::Matrix<double, kSize, kSize>;
using Vec = Eigen::Matrix<double, kSize, 1>;

class CvodeAdapters : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0); }
  void TearDown() override { SUNContext_Free(&ctx_); }
  Vec random_vec() {
    Vec v;
    for (int i = 0; i < kSize; ++i) v(i) = dist_(rng_);
    return v;
  }
  N_Vector new_vec(const Vec& v) {
    N_Vector x = N_VNew_Serial(kSize, ctx_);
    EXPECT_TRUE(use_eigen_vector_ops<kSize>(x));
    Eigen::Map<Vec>(NV_DATA_S(x)) = v;
    return x;
  }
  static Vec get(N_Vector x) { return Eigen::Map<Vec>(NV_DATA_S(x)); }
  SUNContext ctx_ = nullptr;
  std::mt19937 rng_{7};
  std::uniform_real_distribution<double> dist_{-2.0, 2.0};
};

TEST_F(CvodeAdapters, LuSolvesTheNewtonSystem) {
  SUNMatrix A = make_dense_matrix<kSize>(ctx_);
  SUNLinearSolver S = make_dense_lu<kSize>(ctx_);
  ASSERT_TRUE(A && S);
  EXPECT_EQ(SUNLinSolGetType(S), SUNLINEARSOLVER_DIRECT);
  Mat m;
  for (int j = 0; j < kSize; ++j) m.col(j) = random_vec();
  Eigen::Map<Mat>(SUNDenseMatrix_Data(A)) = m;
  const Vec b = random_vec();
  N_Vector x = new_vec(Vec::Zero()), bv = new_vec(b);
  ASSERT_EQ(SUNLinSolInitialize(S), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(S, A), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(S, A, x, bv, 0.0), SUNLS_SUCCESS);
  const Vec ref = m.fullPivLu().solve(b);
  EXPECT_LT((get(x) - ref).norm(), 1e-10 * ref.norm());
  EXPECT_LT((m * get(x) - b).norm(), 1e-10 * b.norm());
  // A singular matrix is a recoverable failure (CVODE retries with a smaller step).
  Mat singular = m;
  singular.col(5).setZero();
  Eigen::Map<Mat>(SUNDenseMatrix_Data(A)) = singular;
  EXPECT_EQ(SUNLinSolSetup(S, A), SUNLS_LUFACT_FAIL);
  EXPECT_GT(SUNLS_LUFACT_FAIL, 0);
  // A matrix of the wrong size is refused.
  SUNMatrix small = SUNDenseMatrix(3, 3, ctx_);
  EXPECT_EQ(SUNLinSolSetup(S, small), SUNLS_ILL_INPUT);
  SUNMatDestroy(small);
  N_VDestroy(x);
  N_VDestroy(bv);
  SUNLinSolFree(S);
  SUNMatDestroy(A);
}

TEST_F(CvodeAdapters, MatrixOperations) {
  SUNMatrix A = make_dense_matrix<kSize>(ctx_);
  Mat m;
  for (int j = 0; j < kSize; ++j) m.col(j) = random_vec();
  Eigen::Map<Mat>(SUNDenseMatrix_Data(A)) = m;
  SUNMatrix B = SUNMatClone(A);  // a clone has the same operations
  ASSERT_TRUE(B);
  EXPECT_EQ(B->ops->scaleaddi, A->ops->scaleaddi);
  ASSERT_EQ(SUNMatCopy(A, B), 0);
  EXPECT_EQ(Eigen::Map<Mat>(SUNDenseMatrix_Data(B)), m);
  ASSERT_EQ(SUNMatScaleAddI(-0.25, B), 0);
  const Mat want = -0.25 * m + Mat::Identity();
  EXPECT_EQ((Eigen::Map<Mat>(SUNDenseMatrix_Data(B)) - want).cwiseAbs().maxCoeff(), 0.0);
  ASSERT_EQ(SUNMatZero(B), 0);
  EXPECT_EQ(Eigen::Map<Mat>(SUNDenseMatrix_Data(B)).cwiseAbs().maxCoeff(), 0.0);
  SUNMatDestroy(B);
  SUNMatDestroy(A);
}

TEST_F(CvodeAdapters, VectorOperationsMatchTheFormulas) {
  const Vec a = random_vec(), b = random_vec(), c = random_vec(), w = random_vec().cwiseAbs();
  N_Vector x = new_vec(a), y = new_vec(b), z = new_vec(c), wv = new_vec(w);
  N_Vector wrong = N_VNew_Serial(kSize + 1, ctx_);  // another length is refused
  EXPECT_FALSE(use_eigen_vector_ops<kSize>(wrong));
  EXPECT_NE(wrong->ops->nvlinearsum, x->ops->nvlinearsum);
  N_VDestroy(wrong);
  N_Vector clone = N_VClone(x);  // CVODE's work vectors are clones
  EXPECT_EQ(clone->ops->nvwrmsnorm, x->ops->nvwrmsnorm);

  const double want_norm = std::sqrt((a.cwiseProduct(w)).squaredNorm() / kSize);
  EXPECT_NEAR(N_VWrmsNorm(x, wv), want_norm, 1e-14 * want_norm);

  N_VLinearSum(2.0, x, -3.0, y, clone);
  EXPECT_LT((get(clone) - (2.0 * a - 3.0 * b)).norm(), 1e-13);
  N_VLinearSum(2.0, x, -3.0, y, x);  // z aliasing x
  EXPECT_LT((get(x) - (2.0 * a - 3.0 * b)).norm(), 1e-13);
  Eigen::Map<Vec>(NV_DATA_S(x)) = a;

  N_VScale(0.5, y, clone);
  EXPECT_LT((get(clone) - 0.5 * b).norm(), 1e-15);

  // The error-weight operations.
  N_VConst(0.75, clone);
  EXPECT_EQ(get(clone), Vec::Constant(0.75));
  N_VAbs(x, clone);
  EXPECT_EQ(get(clone), a.cwiseAbs());
  N_VAddConst(x, 2.5, clone);
  EXPECT_LT((get(clone) - (a.array() + 2.5).matrix()).norm(), 1e-14);
  N_VInv(wv, clone);
  EXPECT_LT((get(clone) - w.cwiseInverse()).norm(), 1e-12 * w.cwiseInverse().norm());
  N_VProd(x, y, clone);
  EXPECT_LT((get(clone) - a.cwiseProduct(b)).norm(), 1e-14);

  double coef[3] = {1.5, -2.0, 0.25};
  N_Vector X[3] = {z, x, y};
  ASSERT_EQ(N_VLinearCombination(3, coef, X, z), 0);  // z = 1.5 z - 2 x + 0.25 y
  EXPECT_LT((get(z) - (1.5 * c - 2.0 * a + 0.25 * b)).norm(), 1e-13);
  N_Vector Xc[2] = {x, y};
  ASSERT_EQ(N_VLinearCombination(2, coef, Xc, clone), 0);
  EXPECT_LT((get(clone) - (1.5 * a - 2.0 * b)).norm(), 1e-13);

  Eigen::Map<Vec>(NV_DATA_S(z)) = c;
  double s[2] = {3.0, -1.0};
  N_Vector Y[2] = {y, z}, Z[2] = {clone, z};  // Z_1 aliasing Y_1
  ASSERT_EQ(N_VScaleAddMulti(2, s, x, Y, Z), 0);
  EXPECT_LT((get(clone) - (3.0 * a + b)).norm(), 1e-13);
  EXPECT_LT((get(z) - (-a + c)).norm(), 1e-13);

  for (N_Vector v : {x, y, z, wv, clone}) N_VDestroy(v);
}

// CVODE's difference-quotient Jacobian forms column j as (1/h) f(y + h e_j) - (1/h) f(y): where
// f did not change the entry must be exactly zero, however small h and however the compiler
// fuses the products (SUNDIALS' own serial vector computes a (x - y) there). The same for
// b = a, and for a combination of two vectors, which CVODE also uses.
TEST_F(CvodeAdapters, LinearSumCancelsExactly) {
  const Vec a = 1e3 * random_vec();
  N_Vector x = new_vec(a), y = new_vec(a), z = new_vec(random_vec());
  for (double inv_h : {1.0 / 3.0, 1.0 / 1.5e-9, 1.3e26}) {
    N_VLinearSum(inv_h, x, -inv_h, y, z);
    EXPECT_EQ(get(z).cwiseAbs().maxCoeff(), 0.0) << inv_h;
    N_VLinearSum(inv_h, x, inv_h, y, z);
    EXPECT_EQ(get(z), Vec(inv_h * (a + a))) << inv_h;
    double c[2] = {inv_h, -inv_h};
    N_Vector X[2] = {x, y};
    ASSERT_EQ(N_VLinearCombination(2, c, X, z), 0);
    EXPECT_EQ(get(z).cwiseAbs().maxCoeff(), 0.0) << inv_h;
  }
  for (N_Vector v : {x, y, z}) N_VDestroy(v);
}

}  // namespace
}  // namespace saltus::detail

namespace saltus::detail {
namespace {

// The chain's Newton solver: with the structure (angle rows coupled to their own body's angles
// and rates only, nothing depending on the passive states) it solves through the 3 x 3 blocks
// and the Schur complement; with any of those zeros broken it falls back to the whole matrix.
// Both solve, in place too, and a singular matrix is a recoverable failure either way.
TEST(CvodeAdaptersChain, SolvesWithAndWithoutTheStructure) {
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  constexpr int kB = 3, kK = 3 * kB, kC = 2 * kK, kSize = kC + 4;
  using Mat = Eigen::Matrix<double, kSize, kSize>;
  using Vec = Eigen::Matrix<double, kSize, 1>;
  using Content = ChainNewtonLuContent<kSize, kB>;
  SUNMatrix A = make_dense_matrix<kSize>(ctx);
  SUNLinearSolver S = make_chain_newton_lu<kSize, kB>(ctx);
  ASSERT_TRUE(A && S);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  Mat m;
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) m(i, j) = dist(rng) + (i == j ? 2.0 : 0.0);
  // The structure: zero M_ap, M_wp, and the off-diagonal 3 x 3 blocks of M_aa and M_aw.
  Mat structured = m;
  structured.topRightCorner<kC, kSize - kC>().setZero();
  for (int i = 0; i < kB; ++i)
    for (int j = 0; j < kB; ++j)
      if (i != j) {
        structured.block<3, 3>(3 * i, 3 * j).setZero();
        structured.block<3, 3>(3 * i, kK + 3 * j).setZero();
      }
  Mat broken_a = structured, broken_p = structured, signed_zeros = structured;
  Mat broken_b = structured;
  broken_a(1, kK + 5) = 0.3;        // an angle row reading another body's rate
  broken_b(7, 1) = 0.4;             // ... and one reading an earlier body's angle
  broken_p(kK + 2, kC + 1) = -0.2;  // a rate row reading a passive state
  signed_zeros(0, 4) = -0.0;        // -gamma times a zero: still a zero
  signed_zeros(kK + 1, kC + 2) = -0.0;
  struct Case {
    const char* name;
    Mat matrix;
    bool structured;
  };
  for (const Case& c :
       {Case{"structured", structured, true}, Case{"-0", signed_zeros, true},
        Case{"angle row", broken_a, false}, Case{"angle row, below", broken_b, false},
        Case{"passive column", broken_p, false}, Case{"dense", m, false}}) {
    Eigen::Map<Mat>(SUNDenseMatrix_Data(A)) = c.matrix;
    ASSERT_EQ(SUNLinSolSetup(S, A), SUNLS_SUCCESS) << c.name;
    EXPECT_EQ(lu_content<Content>(S).structured, c.structured) << c.name;
    Vec b;
    for (int i = 0; i < kSize; ++i) b(i) = dist(rng);
    N_Vector x = N_VNew_Serial(kSize, ctx), bv = N_VNew_Serial(kSize, ctx);
    Eigen::Map<Vec>(NV_DATA_S(bv)) = b;
    ASSERT_EQ(SUNLinSolSolve(S, A, x, bv, 0.0), SUNLS_SUCCESS);
    const Vec got = Eigen::Map<Vec>(NV_DATA_S(x));
    const Vec ref = c.matrix.fullPivLu().solve(b);
    EXPECT_LT((got - ref).norm(), 1e-12 * ref.norm()) << c.name;
    EXPECT_LT((c.matrix * got - b).norm(), 1e-12 * b.norm()) << c.name;
    // In place (x = b), as CVODE may call it.
    ASSERT_EQ(SUNLinSolSolve(S, A, bv, bv, 0.0), SUNLS_SUCCESS);
    EXPECT_LT((Eigen::Map<Vec>(NV_DATA_S(bv)) - got).norm(), 1e-14 * got.norm()) << c.name;
    N_VDestroy(x);
    N_VDestroy(bv);
  }
  // Singular: a zero 3 x 3 angle block, a singular Schur complement (two equal rate rows), a
  // singular passive block, and a non-finite entry.
  Mat sing_d = structured, sing_s = structured, sing_p = structured, nan = structured;
  sing_d.block<3, 3>(3, 3).setZero();
  sing_s.row(kK + 4) = sing_s.row(kK + 1);
  sing_p.row(kC + 2).setZero();
  nan(kK + 3, kK + 3) = std::numeric_limits<double>::quiet_NaN();
  for (const Mat* bad : {&sing_d, &sing_s, &sing_p, &nan}) {
    Eigen::Map<Mat>(SUNDenseMatrix_Data(A)) = *bad;
    EXPECT_EQ(SUNLinSolSetup(S, A), SUNLS_LUFACT_FAIL);
  }
  // A NaN where a zero belongs is not a zero: the whole matrix is factored, and fails.
  Mat nan_zero = structured;
  nan_zero(2, kK + 7) = std::numeric_limits<double>::quiet_NaN();
  Eigen::Map<Mat>(SUNDenseMatrix_Data(A)) = nan_zero;
  EXPECT_EQ(SUNLinSolSetup(S, A), SUNLS_LUFACT_FAIL);
  EXPECT_FALSE(lu_content<Content>(S).structured);
  // FixedLu on its own: a permuted matrix needs the pivoting.
  FixedLu<4> lu;
  lu.lu << 0, 2, 1, 0,  //
      1, 0, 0, 3,       //
      0, 0, 4, 1,       //
      5, 1, 0, 0;
  const Eigen::Matrix4d a4 = lu.lu;
  ASSERT_TRUE(lu.factor());
  const Eigen::Vector4d b4(1, -2, 3, 0.5);
  Eigen::Vector4d x4;
  lu.solve(b4.data(), x4.data());
  EXPECT_LT((a4 * x4 - b4).norm(), 1e-14);
  SUNLinSolFree(S);
  SUNMatDestroy(A);
  SUNContext_Free(&ctx);
}

}  // namespace
}  // namespace saltus::detail
