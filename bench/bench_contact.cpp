// The right-hand side with points on the ground (contact.hpp, compliant.hpp) for the paper's
// body in a general 3-D state: forward_kinematics followed by contact_dynamics with the toe
// sticking (the pinned solve, and contact_dynamics_general's contact problem for comparison),
// the toe and a heel sticking (the flat foot, redundant), the toe sliding, and
// compliant_dynamics with both points in the ground.
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "saltus/core.hpp"

namespace {

using saltus::ContactMode;
using saltus::GroundPoint;

struct State {
  saltus::Model model = saltus::hemami_wyman_2012();
  saltus::VectorU<double, 4> U, W;
  saltus::LinkTorques<double, 4> Ni;
  State() {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> ang(-1.0, 1.0), rate(-3.0, 3.0);
    for (int k = 0; k < U.size(); ++k) {
      U(k) = ang(rng);
      W(k) = rate(rng);
    }
    for (int i = 0; i < 4; ++i) U(3 + 3 * i + saltus::kRoll) *= 0.5;
    for (int k = 0; k < Ni.size(); ++k) Ni(k) = 10.0 * ang(rng);
  }
  GroundPoint toe(ContactMode mode) const { return {0, model.bodies[0].r, mode}; }
  GroundPoint heel(ContactMode mode) const { return {0, Eigen::Vector3d(-0.06, 0, 0.17), mode}; }
};

void BM_Pinned(benchmark::State& state) {
  State s;
  saltus::pin_toe(s.model, s.U, s.W);
  saltus::DataTpl<double, 4> data;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.U.data());
    benchmark::DoNotOptimize(
        saltus::forward_dynamics(s.model, data, s.U, s.W, s.Ni, saltus::Contact::pinned).data());
    benchmark::ClobberMemory();
  }
}

void BM_Rigid(benchmark::State& state, int points, ContactMode mode, bool general) {
  State s;
  const std::array<GroundPoint, 2> ground{s.toe(mode), s.heel(mode)};
  const std::span<const GroundPoint> on_ground(ground.data(), points);
  saltus::DataTpl<double, 4> data;
  saltus::ContactForcesTpl<double> forces;
  const saltus::RigidGround rigid{0.8, 50.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.U.data());
    saltus::forward_kinematics(s.model, data, s.U, s.W);
    if (general)
      benchmark::DoNotOptimize(
          saltus::contact_dynamics_general(s.model, data, s.Ni, on_ground, rigid, forces).data());
    else
      benchmark::DoNotOptimize(
          saltus::contact_dynamics(s.model, data, s.Ni, on_ground, rigid, forces).data());
    benchmark::ClobberMemory();
  }
}

void BM_Compliant(benchmark::State& state) {
  State s;
  const std::array<GroundPoint, 2> ground{s.toe(ContactMode::free), s.heel(ContactMode::free)};
  saltus::DataTpl<double, 4> data;
  saltus::forward_kinematics(s.model, data, s.U, s.W);
  // Both points 5 mm deep.
  for (const auto& p : ground)
    s.U(2) =
        std::min(s.U(2), s.U(2) - saltus::point_position(data, p.body, p.position).z() - 0.005);
  saltus::ContactForcesTpl<double> forces;
  const saltus::CompliantGround soft{6.9e5, 1.5, 1.0, 0.8, 0.01};
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.U.data());
    saltus::forward_kinematics(s.model, data, s.U, s.W);
    benchmark::DoNotOptimize(
        saltus::compliant_dynamics(s.model, data, s.Ni, ground, soft, forces).data());
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK(BM_Pinned)->Name("Contact/pinned_toe");
BENCHMARK_CAPTURE(BM_Rigid, toe_stick, 1, ContactMode::stick, false)->Name("Contact/toe_stick");
BENCHMARK_CAPTURE(BM_Rigid, toe_stick_general, 1, ContactMode::stick, true)
    ->Name("Contact/toe_stick_general");
BENCHMARK_CAPTURE(BM_Rigid, toe_slide, 1, ContactMode::slide, false)->Name("Contact/toe_slide");
BENCHMARK_CAPTURE(BM_Rigid, flat_foot, 2, ContactMode::stick, false)
    ->Name("Contact/toe_heel_stick");
BENCHMARK(BM_Compliant)->Name("Contact/compliant_toe_heel");
BENCHMARK_MAIN();
