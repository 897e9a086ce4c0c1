// The core instantiated with Eigen::AutoDiffScalar: derivatives of the forward dynamics against
// central finite differences of the double version.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdio>
#include <unsupported/Eigen/AutoDiff>

#include "test_util.hpp"

namespace {

constexpr int N = 4;
constexpr int D = 3 + 3 * N;  // 15
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, Eigen::Dynamic, 1>>;
using Vec = saltus_test::VecU<N>;
using VecAD = saltus::VectorU<AD, N>;
using Torques = saltus::LinkTorques<double, N>;
using Jac = Eigen::Matrix<double, D, 2 * D>;  // d/d[U; W]

struct Result {
  Vec Wdot;
  Eigen::Vector3d Gamma1;
  Jac dWdot;                           // d Wdot / d[U; W]
  Eigen::Matrix<double, 3, 2 * D> dG;  // d Gamma1 / d[U; W]
};

Result with_autodiff(const saltus::Model& model, const Vec& U, const Vec& W, const Torques& Ni,
                     saltus::Contact contact) {
  const saltus::ModelTpl<AD> mad = model.cast<AD>();
  saltus::DataTpl<AD, N> data;
  VecAD Ua, Wa;
  for (int k = 0; k < D; ++k) {
    Ua(k) = AD(U(k), 2 * D, k);
    Wa(k) = AD(W(k), 2 * D, D + k);
  }
  saltus::LinkTorques<AD, N> Na;
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < 3; ++k) Na(k, i) = AD(Ni(k, i), Eigen::VectorXd::Zero(2 * D));
  saltus::forward_dynamics(mad, data, Ua, Wa, Na, contact);
  Result r;
  for (int k = 0; k < D; ++k) {
    r.Wdot(k) = data.Wdot(k).value();
    const auto& d = data.Wdot(k).derivatives();
    r.dWdot.row(k) = d.size() ? Eigen::RowVectorXd(d.transpose()) : Eigen::RowVectorXd::Zero(2 * D);
  }
  for (int k = 0; k < 3; ++k) {
    r.Gamma1(k) = data.Gamma1(k).value();
    const auto& d = data.Gamma1(k).derivatives();
    r.dG.row(k) = d.size() ? Eigen::RowVectorXd(d.transpose()) : Eigen::RowVectorXd::Zero(2 * D);
  }
  return r;
}

Result with_fd(const saltus::Model& model, const Vec& U, const Vec& W, const Torques& Ni,
               saltus::Contact contact) {
  saltus::Data data;
  Result r;
  r.Wdot = saltus::forward_dynamics(model, data, U, W, Ni, contact);
  r.Gamma1 = data.Gamma1;
  for (int k = 0; k < 2 * D; ++k) {
    auto f = [&](double t) {
      Vec u = U, w = W;
      (k < D ? u(k) : w(k - D)) += t;
      saltus::forward_dynamics(model, data, u, w, Ni, contact);
      Eigen::Matrix<double, D + 3, 1> out;
      out << data.Wdot, data.Gamma1;
      return out;
    };
    const Eigen::Matrix<double, D + 3, 1> d = saltus_test::fd1(f, 1e-4);
    r.dWdot.col(k) = d.head<D>();
    r.dG.col(k) = d.tail<3>();
  }
  return r;
}

template <typename DA, typename DB>
double rel_jac_err(const Eigen::MatrixBase<DA>& ad, const Eigen::MatrixBase<DB>& fd) {
  return (ad - fd).cwiseAbs().maxCoeff() / fd.cwiseAbs().maxCoeff();
}

void check(const saltus::Model& model, Vec U, Vec W, const Torques& Ni, saltus::Contact contact,
           const char* label) {
  if (contact == saltus::Contact::pinned) saltus::pin_toe(model, U, W);
  const Result ad = with_autodiff(model, U, W, Ni, contact);
  const Result fd = with_fd(model, U, W, Ni, contact);
  EXPECT_EIGEN_NEAR(ad.Wdot, fd.Wdot, 1e-12 * fd.Wdot.cwiseAbs().maxCoeff());
  EXPECT_EIGEN_NEAR(ad.Gamma1, fd.Gamma1, 1e-12 * std::max(1.0, fd.Gamma1.norm()));
  const double eU = rel_jac_err(ad.dWdot.leftCols<D>(), fd.dWdot.leftCols<D>());
  const double eW = rel_jac_err(ad.dWdot.rightCols<D>(), fd.dWdot.rightCols<D>());
  // column by column, relative to each column's own size (skipping columns that are ~0)
  double ecol = 0;
  for (int k = 0; k < 2 * D; ++k) {
    const double s = fd.dWdot.col(k).cwiseAbs().maxCoeff();
    if (s > 1e-6 * fd.dWdot.cwiseAbs().maxCoeff())
      ecol = std::max(ecol, (ad.dWdot.col(k) - fd.dWdot.col(k)).cwiseAbs().maxCoeff() / s);
  }
  EXPECT_LT(eU, 1e-6) << label;
  EXPECT_LT(eW, 1e-6) << label;
  EXPECT_LT(ecol, 1e-6) << label;
  EXPECT_GT(fd.dWdot.rightCols<D>().cwiseAbs().maxCoeff(), 1.0);  // W does matter
  if (contact == saltus::Contact::pinned) {
    const double eG = rel_jac_err(ad.dG.rightCols<D>(), fd.dG.rightCols<D>());
    const double eGU = rel_jac_err(ad.dG.leftCols<D>(), fd.dG.leftCols<D>());
    EXPECT_LT(eG, 1e-6) << label;
    EXPECT_LT(eGU, 1e-6) << label;
    EXPECT_GT(fd.dG.rightCols<D>().cwiseAbs().maxCoeff(), 1.0);
    std::printf(
        "%s: rel err dWdot/dU %.3g, dWdot/dW %.3g, per column %.3g, dGamma1/dW %.3g, "
        "dGamma1/dU %.3g\n",
        label, eU, eW, ecol, eG, eGU);
  } else {
    EXPECT_EQ(ad.dG.cwiseAbs().maxCoeff(), 0.0);
    std::printf("%s: rel err dWdot/dU %.3g, dWdot/dW %.3g, per column %.3g\n", label, eU, eW, ecol);
  }
}

Torques some_torques() {
  Torques t;
  t << 3.1, -7.4, 12.0, -0.6, 1.9, 4.4, -2.2, 0.5, -8.8, 6.3, -1.7, 2.5;
  return t;
}

TEST(AutoDiff, ContactDerivativesMatchFiniteDifferences) {
  check(saltus::hemami_wyman_2012(), saltus_test::general_U4(), saltus_test::general_W4(),
        some_torques(), saltus::Contact::pinned, "contact general");
  saltus_test::StateGen gen(53);
  check(saltus::hemami_wyman_2012_physical(), gen.U<N>(), gen.W<N>(), gen.torques<N>(10),
        saltus::Contact::pinned, "contact random");
}

TEST(AutoDiff, FlightDerivativesMatchFiniteDifferences) {
  check(saltus::hemami_wyman_2012(), saltus_test::general_U4(), saltus_test::general_W4(),
        some_torques(), saltus::Contact::flight, "flight general");
  saltus_test::StateGen gen(59);
  check(saltus::hemami_wyman_2012_physical(), gen.U<N>(), gen.W<N>(), gen.torques<N>(10),
        saltus::Contact::flight, "flight random");
}

// The rest of the core compiles and runs with AD too: impulses and quantities.
TEST(AutoDiff, ImpulseAndQuantitiesInstantiate) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  const auto mad = model.cast<AD>();
  saltus::DataTpl<AD, N> data;
  const Vec U = saltus::pinned_pitch_posture<4>(model, saltus::paper_squat_pitch());
  VecAD Ua = U.cast<AD>(), Wa = VecAD::Zero();
  Eigen::Matrix<AD, 12, 1> omega;  // 12 body rates; one derivative: the foot pitch rate
  for (int k = 0; k < 12; ++k) omega(k) = AD(0.0, Eigen::VectorXd::Zero(1));
  const double rates[4] = {2.70, -2.70, 3.6, -2.70};
  for (int i = 0; i < N; ++i) omega(3 * i + 1).value() = rates[i];
  omega(1).derivatives()(0) = 1.0;
  const auto c2 = saltus::impulse_from_rates(mad, data, Ua, Wa, omega);
  // Gamma_d is linear in the rates: its derivative along the foot rate is Gamma_d(e_foot)
  saltus::Data dd;
  Eigen::Matrix<double, 12, 1> e = Eigen::Matrix<double, 12, 1>::Zero();
  e(1) = 1.0;
  const auto unit = saltus::impulse_from_rates(model, dd, U, Vec::Zero(), e);
  for (int k = 0; k < 3; ++k) {
    const auto& d = c2.Gamma_d(k).derivatives();
    EXPECT_NEAR(d.size() ? d(0) : 0.0, unit.Gamma_d(k), 1e-10);
  }
  EXPECT_NEAR(c2.Gamma_d(2).value(), 222.22, 0.05);
  saltus::forward_kinematics(mad, data, Ua, c2.W_plus);
  EXPECT_NEAR(saltus::linear_momentum(mad, data)(2).value(), c2.Gamma_d(2).value(), 1e-10);
  EXPECT_GT(saltus::kinetic_energy(mad, data).value(), 0.0);
  EXPECT_NEAR(saltus::center_of_mass(mad, data)(2).value(), 0.7174, 1e-4);
}

}  // namespace

// detail::solve_spd on AD scalars solves through the values and S dx = db - dS x: the same values
// and gradients as a Cholesky factorisation carried out in AD, for fixed- and dynamic-size
// gradients, with constant entries (empty dynamic gradients) among them.
TEST(AutoDiff, SpdSolveDifferentiatesTheSolution) {
  static constexpr int K = 12, V = 5;
  using Fixed = Eigen::AutoDiffScalar<Eigen::Matrix<double, V, 1>>;
  const auto check = [](auto tag, bool constants) {
    using S = decltype(tag);
    using Mat = Eigen::Matrix<S, K, K>;
    Mat A;
    Eigen::Matrix<S, K, 1> b;
    std::srand(7);
    const Eigen::Matrix<double, K, K> R = Eigen::Matrix<double, K, K>::Random();
    const Eigen::Matrix<double, K, K> Sv =
        R * R.transpose() + double(K) * Eigen::Matrix<double, K, K>::Identity();
    const Eigen::Matrix<double, K, V* K> dS = Eigen::Matrix<double, K, V * K>::Random();
    const Eigen::Matrix<double, K, V> db = Eigen::Matrix<double, K, V>::Random();
    for (int j = 0; j < K; ++j) {
      for (int i = j; i < K; ++i) {
        // symmetric gradients: the lower triangle's, mirrored
        Eigen::Matrix<double, V, 1> g;
        for (int v = 0; v < V; ++v) g(v) = dS(i, V * j + v) + dS(j, V * i + v);
        A(i, j) = (constants && i == j + 1) ? S(Sv(i, j)) : S(Sv(i, j), g);
        A(j, i) = A(i, j);
      }
      b(j) = (constants && j == 3) ? S(double(j) - 4.0) : S(double(j) - 4.0, db.row(j).transpose());
    }
    // the reference: the LLT carried out in AD (constants given zero gradients)
    Mat Az = A;
    Eigen::Matrix<S, K, 1> bz = b;
    for (int j = 0; j < K; ++j) {
      if (bz(j).derivatives().size() == 0) bz(j).derivatives() = Eigen::VectorXd::Zero(V);
      for (int i = 0; i < K; ++i)
        if (Az(i, j).derivatives().size() == 0) Az(i, j).derivatives() = Eigen::VectorXd::Zero(V);
    }
    const Eigen::Matrix<S, K, 1> ref = Eigen::LLT<Mat>(Az).solve(bz);
    saltus::detail::ChainLLT<Mat> llt;
    Eigen::Matrix<S, K, 1> x = b;
    saltus::detail::solve_spd(llt, A, x);
    for (int i = 0; i < K; ++i) {
      EXPECT_NEAR(x(i).value(), ref(i).value(), 1e-13) << i;
      ASSERT_EQ(x(i).derivatives().size(), V) << i;
      EXPECT_LT((x(i).derivatives() - ref(i).derivatives()).cwiseAbs().maxCoeff(), 1e-13) << i;
    }
    // and the gradients are those of the solution: a finite difference along direction 0
    const double h = 1e-6;
    Eigen::Matrix<double, K, K> Sp, Sm;
    Eigen::Matrix<double, K, 1> bp, bm;
    for (int i = 0; i < K; ++i) {
      for (int j = 0; j < K; ++j) {
        const double d = Az(i, j).derivatives()(0);
        Sp(i, j) = Sv(i, j) + h * d;
        Sm(i, j) = Sv(i, j) - h * d;
      }
      bp(i) = b(i).value() + h * bz(i).derivatives()(0);
      bm(i) = b(i).value() - h * bz(i).derivatives()(0);
    }
    const Eigen::Matrix<double, K, 1> fd = (Sp.llt().solve(bp) - Sm.llt().solve(bm)) / (2 * h);
    for (int i = 0; i < K; ++i) EXPECT_NEAR(x(i).derivatives()(0), fd(i), 1e-8) << i;
  };
  check(Fixed(), false);
  check(AD(), false);
  check(AD(), true);
}
