// Downstream consumer of an installed saltus. Extend with more public headers as they appear.
#include <cstdio>
#include <saltus/core.hpp>
#include <saltus/version.hpp>

int main() {
  std::printf("saltus consumer: header %s, library %s\n", saltus::kVersionString,
              saltus::version_string());
  // The paper's Case 2 impulse from the squat: pitch rates [2.70, -2.70, 3.6, -2.70] rad/s.
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data(model);
  const auto U = saltus::pinned_pitch_posture<4>(model, saltus::paper_squat_pitch());
  Eigen::Matrix<double, 12, 1> omega = Eigen::Matrix<double, 12, 1>::Zero();
  omega(1) = 2.70;
  omega(4) = -2.70;
  omega(7) = 3.6;
  omega(10) = -2.70;
  const auto impulse =
      saltus::impulse_from_rates(model, data, U, saltus::VectorU<double, 4>::Zero(), omega);
  std::printf("saltus consumer: Case 2 Gamma_d z = %.4f N s\n", impulse.Gamma_d.z());
  return 0;
}
