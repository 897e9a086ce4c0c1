// The paper's Case 2 impulse (section 4.1): from the squat, the impulse that sets the pitch rates
// [2.70, -2.70, 3.6, -2.70] rad/s. Prints one JSON object: what saltus computes beside the paper.
#include <cstdio>

#include "saltus/core.hpp"

int main() {
  const saltus::Model model = saltus::hemami_wyman_2012();
  saltus::Data data;
  const auto U = saltus::pinned_pitch_posture<4>(model, saltus::paper_squat_pitch());
  const saltus::VectorU<double, 4> W_minus = saltus::VectorU<double, 4>::Zero();

  Eigen::Matrix<double, 12, 1> omega_plus = Eigen::Matrix<double, 12, 1>::Zero();
  const double pitch_rates[4] = {2.70, -2.70, 3.6, -2.70};
  for (int i = 0; i < 4; ++i) omega_plus(3 * i + saltus::kPitch) = pitch_rates[i];

  const auto imp = saltus::impulse_from_rates(model, data, U, W_minus, omega_plus);
  const auto& v1 = imp.W_plus;
  std::printf("{\n");
  std::printf("  \"v1\": [%.4f, %.4f, %.4f],\n", v1(0), v1(1), v1(2));
  std::printf("  \"gamma_d\": [%.4f, %.4f, %.4f],\n", imp.Gamma_d(0), imp.Gamma_d(1),
              imp.Gamma_d(2));
  std::printf("  \"nd_pitch\": [%.4f, %.4f, %.4f, %.4f],\n", imp.Nd(1, 0), imp.Nd(1, 1),
              imp.Nd(1, 2), imp.Nd(1, 3));
  std::printf("  \"paper\": {\n");
  std::printf("    \"v1\": [0.1560, 0, 0.3737],\n");
  std::printf("    \"gamma_d\": [-14.8850, 0, 222.5888],\n");
  std::printf("    \"nd_pitch\": [59.6840, -84.1700, 74.9272, -45.9776]\n");
  std::printf("  }\n}\n");
  return 0;
}
