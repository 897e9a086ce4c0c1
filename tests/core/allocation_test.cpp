// The algorithms allocate nothing after construction: Eigen's runtime malloc check plus a
// counting global operator new/delete.
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace alloc_count {
inline std::atomic<long> news{0};
inline std::atomic<long> eigen_assert_failures{0};
}  // namespace alloc_count

// Active in Release too (NDEBUG disables Eigen's own assert): count every failed Eigen assertion,
// among them "heap allocation is forbidden" from EIGEN_RUNTIME_NO_MALLOC.
#define eigen_assert(x)                                          \
  do {                                                           \
    if (!(x)) ::alloc_count::eigen_assert_failures.fetch_add(1); \
  } while (false)

// GCC's -Wmismatched-new-delete flags free() inside a replaced operator delete; the pairing is
// intended here (every replaced new uses malloc).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  alloc_count::news.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  alloc_count::news.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace {

constexpr int N = 4;
using Vec = saltus_test::VecU<N>;
using Torques = saltus::LinkTorques<double, N>;

struct Window {
  long news0 = 0, asserts0 = 0;
  void open() {
    news0 = alloc_count::news.load();
    asserts0 = alloc_count::eigen_assert_failures.load();
    Eigen::internal::set_is_malloc_allowed(false);
  }
  void close() { Eigen::internal::set_is_malloc_allowed(true); }
  long news() const { return alloc_count::news.load() - news0; }
  long asserts() const { return alloc_count::eigen_assert_failures.load() - asserts0; }
};

// The detector itself works: a dynamic Eigen vector and a std::vector in the window are seen.
TEST(Allocation, DetectorSeesAllocations) {
  Window w;
  w.open();
  Eigen::VectorXd v(50);
  v.setOnes();
  w.close();
  EXPECT_GE(w.news() + w.asserts(), 1);
  EXPECT_GE(w.asserts(), 1);
  w.open();
  auto* p = new int(3);
  w.close();
  EXPECT_EQ(w.news(), 1);
  delete p;
  EXPECT_EQ(v.sum(), 50.0);
}

template <int M>
double run_all(const saltus::Model& model, saltus::DataTpl<double, M>& data,
               saltus::VectorU<double, M>& U, saltus::VectorU<double, M>& W,
               const saltus::LinkTorques<double, M>& Ni,
               const Eigen::Matrix<double, 3 * M, 1>& omega_plus) {
  double sum = 0;
  saltus::pin_toe(model, U, W);
  sum += saltus::forward_dynamics(model, data, U, W, Ni, saltus::Contact::pinned).sum();
  saltus::joint_forces(model, data);
  sum += data.Gamma[1].sum() + data.Gamma1.sum();
  sum += saltus::forward_dynamics(model, data, U, W, Ni, saltus::Contact::flight).sum();
  saltus::joint_forces(model, data);
  sum += data.Gamma[M - 1].sum();
  // both of solve_dynamics' algorithms, whichever it picks for M
  for (const auto contact : {saltus::Contact::pinned, saltus::Contact::flight}) {
    sum += saltus::solve_dynamics_recursive(model, data, Ni, contact).sum() + data.Gamma1.sum();
    sum += saltus::solve_dynamics_dense(model, data, Ni, contact).sum() + data.Gamma1.sum();
  }
  const auto c2 = saltus::impulse_from_rates(model, data, U, W, omega_plus);
  sum += c2.Gamma_d.sum() + c2.Nd.sum();
  const auto c1 = saltus::impulse_from_torques(model, data, U, W, c2.Nd);
  sum += c1.W_plus.sum();
  saltus::forward_kinematics(model, data, U, W);
  const Eigen::Vector3d c = saltus::center_of_mass(model, data);
  sum += c.sum() + saltus::linear_momentum(model, data).sum() +
         saltus::com_velocity(model, data).sum() + saltus::angular_momentum(model, data, c).sum() +
         saltus::kinetic_energy(model, data) + saltus::potential_energy(model, data);
  sum += saltus::toe_position(model, data).sum() + saltus::toe_velocity(model, data).sum() +
         saltus::He_vector(model, data).sum() + saltus::chain_point(model, data, M).sum();
  sum += saltus::configuration_rates<double, M>(U, W).sum();
  sum += saltus::mass_matrix(model, data).sum() + saltus::generalized_forces(model, data, Ni).sum();
  // Points on the ground: toe and heel sticking, sliding, in an impact and on compliant ground.
  const Eigen::Vector3d toe = model.bodies[0].r;
  std::array<saltus::GroundPoint, 2> feet{{{0, toe}, {0, toe + Eigen::Vector3d(-0.1, 0, 0.2)}}};
  saltus::ContactForcesTpl<double> forces;
  sum +=
      saltus::contact_dynamics(model, data, Ni, feet, saltus::RigidGround{0.8, 30.0}, forces).sum();
  feet[1].mode = saltus::ContactMode::slide;
  sum +=
      saltus::contact_dynamics(model, data, Ni, feet, saltus::RigidGround{0.8, 30.0}, forces).sum();
  const auto hit = saltus::contact_impact(model, data, U, W, feet, saltus::ImpactLaw{0.8, 0.2});
  sum += hit.W_plus.sum() + hit.energy_lost;
  const saltus::CompliantGround soft{7e5, 1.5, 1.0, 0.8, 0.01};
  sum += saltus::compliant_dynamics(model, data, Ni, feet, soft, forces).sum();
  return sum;
}

TEST(Allocation, CoreAlgorithmsAllocateNothing) {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  Vec U = saltus_test::general_U4(), W = saltus_test::general_W4();
  Torques Ni;
  Ni << 3.1, -7.4, 12.0, -0.6, 1.9, 4.4, -2.2, 0.5, -8.8, 6.3, -1.7, 2.5;
  const Eigen::Matrix<double, 12, 1> omega_plus = W.tail<12>();
  const double warm = run_all(model, data, U, W, Ni, omega_plus);  // warm-up
  Window w;
  w.open();
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += run_all(model, data, U, W, Ni, omega_plus);
  w.close();
  EXPECT_EQ(w.news(), 0);
  EXPECT_EQ(w.asserts(), 0);
  EXPECT_NEAR(sum, 3 * warm, 1e-9 * std::abs(warm));
}

/// Everything run_all() covers on `model` at a random state allocates nothing after warm-up.
template <int M>
void expect_no_allocation(const saltus::Model& model, unsigned seed) {
  saltus::DataTpl<double, M> data;
  saltus_test::StateGen gen(seed);
  auto U = gen.U<M>();
  auto W = gen.W<M>();
  const auto Ni = gen.torques<M>(5.0);
  const Eigen::Matrix<double, 3 * M, 1> omega_plus = W.template tail<3 * M>();
  const double warm = run_all(model, data, U, W, Ni, omega_plus);
  Window w;
  w.open();
  const double sum = run_all(model, data, U, W, Ni, omega_plus);
  w.close();
  EXPECT_EQ(w.news(), 0);
  EXPECT_EQ(w.asserts(), 0);
  EXPECT_NEAR(sum, warm, 1e-9 * std::abs(warm));
}

TEST(Allocation, EightBodyChainAllocatesNothing) {
  expect_no_allocation<8>(saltus_test::make_chain<8>(5), 61);
}

// The trees, where solve_dynamics runs the recursion: the paper's body with arms and a 12-body
// tree with branches.
TEST(Allocation, ArmsModelAllocatesNothing) {
  expect_no_allocation<6>(saltus::hemami_wyman_2012_arms(), 62);
}

TEST(Allocation, TwelveBodyTreeAllocatesNothing) {
  const saltus::Model tree = saltus_test::make_tree<12>();
  ASSERT_FALSE(tree.is_chain());
  expect_no_allocation<12>(tree, 63);
}

}  // namespace
