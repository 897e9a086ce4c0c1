// Downstream consumer of an installed saltus. Extend with more public headers as they appear.
#include <cstdio>
#include <saltus/core.hpp>
#include <saltus/core/compiled.hpp>
#include <saltus/jump/simulator.hpp>
#include <saltus/version.hpp>

int main() {
  std::printf("saltus consumer: header %s, library %s\n", saltus::kVersionString,
              saltus::version_string());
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
  std::printf("saltus consumer: Case 2 Gamma_d z = %.4f N s\n", impulse.Gamma_d.z());
  // The library's compiled forward dynamics against the template, passive squat, toe pinned.
  const saltus::LinkTorques<double, 4> N = saltus::LinkTorques<double, 4>::Zero();
  const saltus::VectorU<double, 4> W = impulse.W_plus;
  const Eigen::Matrix<double, 15, 1> expected =
      saltus::forward_dynamics(model, data, U, W, N, saltus::Contact::pinned);
  saltus::Data data2;
  const auto& got =
      saltus::forward_dynamics_compiled(model, data2, U, W, N, saltus::Contact::pinned);
  const double err = (got - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff();
  std::printf("saltus consumer: compiled forward dynamics within %.1e of the template\n", err);
  if (!(err < 1e-12)) return 1;
  // An impulse jump to its apex, through the library's CVODE callbacks (the paper's four bodies,
  // which every build compiles).
  if (!saltus::body_count_compiled(4)) return 1;
  saltus::Scenario sc = saltus::impulse_flight_scenario();
  sc.stop.at = saltus::StopAt::apex;
  const saltus::Summary s = saltus::simulate(sc, {.trajectory = false}).summary;
  std::printf("saltus consumer: impulse jump: %s\n", saltus::to_string(s.status));
  return s.status == saltus::Status::apex ? 0 : 1;
}
