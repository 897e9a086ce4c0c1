// Forward-dynamics right-hand side (forward_kinematics + solve_dynamics: the dense solve up to
// four bodies, the recursion over the tree from five) for chains and trees of N = 2 to 12 bodies
// and the paper's body with arms, double, general 3-D states (non-zero roll, pitch and yaw on
// every body and every velocity component non-zero). For the chains the other algorithm is
// measured too (ForwardDynamicsDense / ForwardDynamicsRecursive).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <utility>

#include "saltus/control/controller.hpp"
#include "saltus/core.hpp"
#include "saltus/core/compiled.hpp"

namespace {

/// A chain of N bodies: the paper's four for N = 4, otherwise generic links of similar size.
template <int N>
saltus::Model chain_model() {
  if constexpr (N == 4) {
    return saltus::hemami_wyman_2012();
  } else {
    saltus::Model m = saltus::make_chain_model(N);
    for (int i = 0; i < N; ++i) {
      auto& b = m.bodies[i];
      b.name = "body" + std::to_string(i + 1);
      b.mass = 2.0 + 4.0 * i;
      b.inertia = saltus::Vector3<double>(0.20 + 0.02 * i, 0.18 + 0.01 * i, 0.10 + 0.01 * i);
      b.r = saltus::Vector3<double>(0.01, 0.0, -0.20);
      b.s = saltus::Vector3<double>(0.0, 0.01, 0.20);
    }
    return m;
  }
}

/// A tree of N bodies with chain_model's bodies: body i's parent is body (i - 1) / 2 (a binary
/// tree), joined at the parent's s.
template <int N>
saltus::Model tree_model() {
  saltus::Model m = chain_model<N>();
  for (int i = 1; i < N; ++i) m.bodies[i].parent = (i - 1) / 2;
  return m;
}

/// What BM_ForwardDynamics runs: forward_dynamics compiled here (the templates, for this build's
/// target), the library's compiled copy (saltus/core/compiled.hpp: with runtime dispatch, the
/// x86-64-v3 code on a CPU that has it), or forward_kinematics followed by one of
/// solve_dynamics' two algorithms.
enum class Solve { header, library, dense, recursive };

template <int N, Solve kSolve>
void BM_ForwardDynamics(benchmark::State& state, saltus::Contact contact,
                        const saltus::Model& model) {
  saltus::DataTpl<double, N> data;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> ang(-1.0, 1.0), rate(-3.0, 3.0);
  saltus::VectorU<double, N> U, W;
  for (int k = 0; k < U.size(); ++k) {
    U(k) = ang(rng);
    W(k) = rate(rng);
  }
  for (int i = 0; i < N; ++i) U(3 + 3 * i + saltus::kRoll) *= 0.5;  // keep |roll| < pi/2
  saltus::LinkTorques<double, N> Ni;
  for (int k = 0; k < Ni.size(); ++k) Ni(k) = 10.0 * ang(rng);
  if (contact == saltus::Contact::pinned) saltus::pin_toe(model, U, W);
  for (auto _ : state) {
    benchmark::DoNotOptimize(U.data());
    if constexpr (kSolve == Solve::library) {
      benchmark::DoNotOptimize(
          saltus::forward_dynamics_compiled(model, data, U, W, Ni, contact).data());
    } else if constexpr (kSolve == Solve::header) {
      benchmark::DoNotOptimize(saltus::forward_dynamics(model, data, U, W, Ni, contact).data());
    } else {
      saltus::forward_kinematics(model, data, U, W);
      if constexpr (kSolve == Solve::dense)
        benchmark::DoNotOptimize(saltus::solve_dynamics_dense(model, data, Ni, contact).data());
      else
        benchmark::DoNotOptimize(saltus::solve_dynamics_recursive(model, data, Ni, contact).data());
    }
    benchmark::DoNotOptimize(data.Gamma1.data());
    benchmark::ClobberMemory();
  }
  state.counters["dof"] = 3 + 3 * N;
}

/// The paper's controller (six pairs per axis, gravity compensation with the toe pinned) on the
/// same kind of state, its kinematics evaluated once outside the loop, the command's plan built
/// once.
void BM_Controller(benchmark::State& state) {
  const auto model = saltus::hemami_wyman_2012();
  saltus::Data data;
  const saltus::Muscles muscles = saltus::paper_muscles();
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> ang(-1.0, 1.0), rate(-3.0, 3.0);
  saltus::VectorU<double, 4> U, W;
  for (int k = 0; k < U.size(); ++k) {
    U(k) = ang(rng);
    W(k) = rate(rng);
  }
  saltus::ControllerCommand cmd;
  cmd.desired.setZero(3, 4);
  cmd.desired.row(saltus::kPitch) << 0.3, -0.6, 0.6, -0.3;
  saltus::forward_kinematics(model, data, U, W);
  saltus::ControllerOutput out;
  const saltus::ControllerPlan plan(muscles, cmd);
  for (auto _ : state) {
    benchmark::DoNotOptimize(U.data());
    saltus::controller_torques(model, data, plan, U, W, out);
    benchmark::DoNotOptimize(out.N.data());
    benchmark::ClobberMemory();
  }
}

template <int N>
void register_n() {
  const std::string n = std::to_string(N);
  for (const auto& [name, contact] : {std::pair{"pinned", saltus::Contact::pinned},
                                      std::pair{"flight", saltus::Contact::flight}}) {
    const std::string mode(name);
    benchmark::RegisterBenchmark(("ForwardDynamics/" + mode + "/N:" + n).c_str(),
                                 BM_ForwardDynamics<N, Solve::header>, contact, chain_model<N>());
    if constexpr (saltus::kCompiledChain<N>)
      benchmark::RegisterBenchmark(("ForwardDynamicsCompiled/" + mode + "/N:" + n).c_str(),
                                   BM_ForwardDynamics<N, Solve::library>, contact,
                                   chain_model<N>());
    // the algorithm solve_dynamics does not pick for N
    if constexpr (N < saltus::kRecursiveDynamicsFrom)
      benchmark::RegisterBenchmark(("ForwardDynamicsRecursive/" + mode + "/N:" + n).c_str(),
                                   BM_ForwardDynamics<N, Solve::recursive>, contact,
                                   chain_model<N>());
    else
      benchmark::RegisterBenchmark(("ForwardDynamicsDense/" + mode + "/N:" + n).c_str(),
                                   BM_ForwardDynamics<N, Solve::dense>, contact, chain_model<N>());
    if constexpr (N >= 3)
      benchmark::RegisterBenchmark(("ForwardDynamicsTree/" + mode + "/N:" + n).c_str(),
                                   BM_ForwardDynamics<N, Solve::header>, contact, tree_model<N>());
    if constexpr (N == 6)
      benchmark::RegisterBenchmark(("ForwardDynamicsArms/" + mode + "/N:6").c_str(),
                                   BM_ForwardDynamics<6, Solve::header>, contact,
                                   saltus::hemami_wyman_2012_arms());
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_n<2>();
  register_n<3>();
  register_n<4>();
  register_n<5>();
  register_n<6>();
  register_n<7>();
  register_n<8>();
  register_n<9>();
  register_n<10>();
  register_n<11>();
  register_n<12>();
  benchmark::RegisterBenchmark("Controller/paper", BM_Controller);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
