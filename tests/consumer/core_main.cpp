// Downstream consumer of the installed header-only core alone: no libsaltus, no SUNDIALS.
#include <cstdio>
#include <saltus/core.hpp>
#include <saltus/version.hpp>

int main() {
  std::printf("saltus core consumer: header %s\n", saltus::kVersionString);
  // The paper's Case 2 impulse from the squat: pitch rates [2.70, -2.70, 3.6, -2.70] rad/s.
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  const auto U = saltus::pinned_pitch_posture<4>(model, saltus::paper_squat_pitch());
  Eigen::Matrix<double, 12, 1> omega = Eigen::Matrix<double, 12, 1>::Zero();
  omega(1) = 2.70;
  omega(4) = -2.70;
  omega(7) = 3.6;
  omega(10) = -2.70;
  const auto impulse =
      saltus::impulse_from_rates(model, data, U, saltus::VectorU<double, 4>::Zero(), omega);
  std::printf("saltus core consumer: Case 2 Gamma_d z = %.4f N s\n", impulse.Gamma_d.z());
  // Passive forward dynamics after the impulse, toe pinned: the toe stays on the ground.
  const saltus::LinkTorques<double, 4> N = saltus::LinkTorques<double, 4>::Zero();
  const auto& Wdot =
      saltus::forward_dynamics(model, data, U, impulse.W_plus, N, saltus::Contact::pinned);
  if (!Wdot.allFinite() || !(data.Gamma1.z() > 0)) return 1;
  std::printf("saltus core consumer: Gamma_1 z = %.2f N\n", data.Gamma1.z());
  return 0;
}
