// The library's compiled forward dynamics (saltus/core/compiled.hpp) against the templates, for
// every compiled chain size, pinned and in flight, on general 3-D states.
#include "saltus/core/compiled.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <type_traits>

#include "test_util.hpp"

namespace {

template <typename T>
class Compiled : public ::testing::Test {};

using Sizes = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>,
                               std::integral_constant<int, 4>, std::integral_constant<int, 6>,
                               std::integral_constant<int, 8>>;
TYPED_TEST_SUITE(Compiled, Sizes);

static_assert(saltus::kCompiledChain<4> && !saltus::kCompiledChain<5>);

// The two differ in rounding only (fused multiply-adds where the CPU runs the x86-64-v3 copy):
// dW/dt, Gamma_1 and the mass matrix (or the root's articulated inertia) agree to 1e-12 relative
// to each one's largest entry.
TYPED_TEST(Compiled, EqualsTheTemplateToRounding) {
  constexpr int N = TypeParam::value;
  const auto model = saltus_test::make_chain<N>(300 + N);
  saltus::DataTpl<double, N> ref, data;
  saltus_test::StateGen gen(400 + N);
  for (const saltus::Contact contact : {saltus::Contact::pinned, saltus::Contact::flight}) {
    for (int k = 0; k < 4; ++k) {
      auto U = gen.template U<N>();
      auto W = gen.template W<N>();
      const auto Ni = gen.template torques<N>();
      if (contact == saltus::Contact::pinned) saltus::pin_toe(model, U, W);
      const auto expected = saltus::forward_dynamics(model, ref, U, W, Ni, contact).eval();
      const auto& got = saltus::forward_dynamics_compiled(model, data, U, W, Ni, contact);
      EXPECT_EQ(&got, &data.Wdot);
      const double scale = expected.cwiseAbs().maxCoeff();
      ASSERT_GT(scale, 1.0);
      EXPECT_EIGEN_NEAR(got, expected, 1e-12 * scale);
      const double gamma_scale = std::max(ref.Gamma1.norm(), 1.0);
      EXPECT_EIGEN_NEAR(data.Gamma1, ref.Gamma1, 1e-12 * gamma_scale);
      if (contact == saltus::Contact::pinned) {
        EXPECT_GT(ref.Gamma1.norm(), 1.0);
      }
      // the solve's intermediate results: M for the dense solve, the whole body's articulated
      // inertia at the root for the recursion
      if constexpr (N < saltus::kRecursiveDynamicsFrom) {
        EXPECT_EIGEN_NEAR(data.M, ref.M, 1e-12 * ref.M.cwiseAbs().maxCoeff());
      } else {
        const auto& K = ref.articulated[0].K;
        EXPECT_EIGEN_NEAR(data.articulated[0].K, K, 1e-12 * K.cwiseAbs().maxCoeff());
      }
    }
  }
}

}  // namespace
