// The compliant landing against the rigid one as the ground stiffens: scenarios/jump-and-land-
// compliant.yaml on Hunt-Crossley grounds of stiffness k from 1e5 to 1e9 N/m^1.5 (the
// dissipation growing as sqrt(k) and the friction's transition speed falling, so that the limit
// is the rigid, perfectly inelastic ground), beside the same jump on the rigid ground. Prints one
// CSV row per stiffness: the CoG state's largest difference 0.05, 0.15 and 0.3 s after the rigid
// touchdown, the lowest CoG's difference, the peak force after the impact (20 ms on) against the
// rigid one's, the peak force of the impact itself (N) and the body's weight (N).
//
//   build/examples/ground_convergence [scenarios/jump-and-land-compliant.yaml] > convergence.csv
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>

#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/simulator.hpp"

namespace {

/// The CoG's position and velocity at the first sample at or after t.
Eigen::Matrix<double, 6, 1> com_state(const saltus::JumpResult& r, double t) {
  for (const saltus::Sample& s : r.trajectory)
    if (s.t >= t - 1e-12) return (Eigen::Matrix<double, 6, 1>() << s.com, s.com_v).finished();
  return (Eigen::Matrix<double, 6, 1>() << r.trajectory.back().com, r.trajectory.back().com_v)
      .finished();
}

/// The largest vertical ground force from t0 on.
double peak_after(const saltus::JumpResult& r, double t0) {
  double peak = 0;
  for (const saltus::Sample& s : r.trajectory)
    if (s.t >= t0) peak = std::max(peak, s.gamma1.z());
  return peak;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    saltus::Scenario sc =
        saltus::load_scenario(argc > 1 ? argv[1] : "scenarios/jump-and-land-compliant.yaml");
    sc.stop.at = saltus::StopAt::end;
    sc.stop.time = 1.1;
    saltus::Scenario rigid_sc = sc;
    rigid_sc.ground.model = saltus::GroundModel::rigid;
    const saltus::JumpResult rigid = saltus::simulate(rigid_sc);
    if (!rigid.summary.touchdown) {
      std::fprintf(stderr, "the rigid run does not land: %s\n", rigid.summary.message.c_str());
      return 1;
    }
    const double t_td = rigid.summary.touchdown->time;
    const double rigid_peak = peak_after(rigid, t_td + 0.02);
    std::printf(
        "stiffness,dissipation,com_state_error,lowest_com_error,peak_after_impact,"
        "rigid_peak_after_impact,impact_peak,weight\n");
    for (const double k : {1e5, 3e5, 1e6, 3e6, 1e7, 3e7, 1e8, 3e8, 1e9}) {
      saltus::Scenario c = sc;
      c.ground.model = saltus::GroundModel::compliant;
      c.ground.stiffness = k;
      c.ground.dissipation = 2.0 * std::sqrt(k / 1e6);
      c.ground.transition_speed = 1e-2 * std::sqrt(1e6 / k);
      const saltus::JumpResult r = saltus::simulate(c);
      if (!r.summary.touchdown || !r.summary.landing) {
        std::fprintf(stderr, "k = %g: %s\n", k, r.summary.message.c_str());
        return 1;
      }
      double e = 0;
      for (const double dt : {0.05, 0.15, 0.3})
        e = std::max(e, (com_state(r, t_td + dt) - com_state(rigid, t_td + dt)).norm());
      const double low = *r.summary.landing->lowest_com_z - *rigid.summary.landing->lowest_com_z;
      std::printf("%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", k, c.ground.dissipation, e,
                  std::abs(low), peak_after(r, t_td + 0.02), rigid_peak,
                  r.summary.landing->peak_gamma_z, sc.model.weight());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ground_convergence: %s\n", e.what());
    return 1;
  }
}
