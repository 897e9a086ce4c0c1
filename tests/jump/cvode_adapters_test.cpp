// The Eigen adapters under the simulator's CVODE: the Newton-matrix solver and matrix operations
// (dense_lu.hpp) and the vector operations (vector_ops.hpp), against direct formulas.
#include <gtest/gtest.h>

#include <Eigen/LU>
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
    use_eigen_vector_ops(x);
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

}  // namespace
}  // namespace saltus::detail

namespace saltus::detail {
namespace {

// With states that nothing depends on (zero columns of J, so M_cp = 0), the solver factors the
// core and passive blocks apart; with M_cp != 0 it falls back to the whole matrix. Both solve.
TEST(CvodeAdaptersSplit, SolvesWithAndWithoutTheSplit) {
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  constexpr int kSize = 8, kCore = 5;
  using Mat = Eigen::Matrix<double, kSize, kSize>;
  using Vec = Eigen::Matrix<double, kSize, 1>;
  const std::array<int, kCore> core = {1, 2, 4, 6, 7};
  const std::array<int, kSize - kCore> passive = {0, 3, 5};
  SUNMatrix A = make_dense_matrix<kSize>(ctx);
  SUNLinearSolver S = make_dense_lu<kSize, kCore>(ctx, core);
  ASSERT_TRUE(A && S);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  Mat m;
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) m(i, j) = dist(rng) + (i == j ? 3.0 : 0.0);
  for (bool split : {true, false}) {
    Mat mm = m;
    if (split)
      for (int j : passive)
        for (int i : core) mm(i, j) = 0.0;
    Eigen::Map<Mat>(SUNDenseMatrix_Data(A)) = mm;
    ASSERT_EQ(SUNLinSolSetup(S, A), SUNLS_SUCCESS);
    EXPECT_EQ((dense_lu_content<kSize, kCore>(S).split), split);
    Vec b;
    for (int i = 0; i < kSize; ++i) b(i) = dist(rng);
    N_Vector x = N_VNew_Serial(kSize, ctx), bv = N_VNew_Serial(kSize, ctx);
    Eigen::Map<Vec>(NV_DATA_S(bv)) = b;
    ASSERT_EQ(SUNLinSolSolve(S, A, x, bv, 0.0), SUNLS_SUCCESS);
    const Vec got = Eigen::Map<Vec>(NV_DATA_S(x));
    EXPECT_LT((mm * got - b).norm(), 1e-12 * b.norm()) << "split " << split;
    // In place (x = b), as CVODE may call it.
    ASSERT_EQ(SUNLinSolSolve(S, A, bv, bv, 0.0), SUNLS_SUCCESS);
    EXPECT_LT((Eigen::Map<Vec>(NV_DATA_S(bv)) - got).norm(), 1e-14 * got.norm());
    N_VDestroy(x);
    N_VDestroy(bv);
  }
  // A singular core block is a recoverable failure.
  Mat sing = m;
  for (int j : passive)
    for (int i : core) sing(i, j) = 0.0;
  for (int i = 0; i < kSize; ++i) sing(i, core[2]) = 0.0;
  Eigen::Map<Mat>(SUNDenseMatrix_Data(A)) = sing;
  EXPECT_EQ(SUNLinSolSetup(S, A), SUNLS_LUFACT_FAIL);
  SUNLinSolFree(S);
  SUNMatDestroy(A);
  SUNContext_Free(&ctx);
}

}  // namespace
}  // namespace saltus::detail
