// saltus vs Simbody on the paper impulse jump segment (physical model): from the post-impulse
// state through lift-off (toe pinned until Gamma_z falls to zero) and the flight to 0.75 s (0.61 s
// after the impulse), at several accuracies each. Error of a run = max over the 1 ms output times
// of the CoG position difference (every body and the whole body) against a saltus reference at
// rtol 1e-13. Time = median of 5 runs, the runs of all settings of both engines interleaved:
// round k runs each setting twice, in alternating order, and times the second run (the first
// brings its code and data into the caches). Prints a table and the time ratio at equal error.
//
// saltus runs the segment on one saltus::Simulator (as Simbody runs on one chain, reset per run)
// with paper_impulse_scenario(), squat.duration = 0 (the impulse at t = 0; the squat is an exact
// equilibrium, so nothing else changes) and stop.time = 0.61. Simbody starts from the reference
// run's post-impulse sample, drives the same controller (phase_command(liftoff): gain scale 0.5,
// upright, Nc pinned; in flight the paper mode, the same command) and disables the Constraint::Ball
// at a TriggeredEventHandler on Gamma_z.
//
// Usage: simbody_bench [runs=5] [output_step=0.001] [cpodes]
// (Simbody's RungeKuttaMerson does not step past a stepTo time even with interpolation allowed, so
// a fine output grid caps its step; try output_step 0.01 or 0.061.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "saltus/core.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/simulator.hpp"
#include "saltus_bridge.hpp"
#include "simbody_model.hpp"

namespace {

using namespace saltus;
using namespace saltus::crosscheck;

/// Process CPU time, ms (the machine may be shared: CPU time is steadier than wall time).
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

constexpr double kEnd = 0.61;  // s after the impulse (0.75 s on the paper's time axis)
double kOut = 1e-3;            // output step, s (second argument)

/// CoG of every body and of the whole body, at one time.
using Cogs = std::array<Eigen::Vector3d, 5>;

Scenario segment_scenario(double rtol) {
  Scenario sc = paper_impulse_scenario();
  sc.model = hemami_wyman_2012_physical();
  sc.squat.duration = 0.0;
  sc.stop.time = kEnd;
  sc.integrator.rtol = rtol;
  sc.integrator.atol = rtol * 1e-2;
  sc.integrator.output_step = kOut;
  return sc;
}

/// CoGs of a saltus run on the output grid (k = 0..n), from the grid samples.
std::vector<Cogs> saltus_grid(const Model& model, const JumpResult& r) {
  const int n = static_cast<int>(std::lround(kEnd / kOut));
  std::vector<Cogs> out(n + 1);
  std::vector<bool> seen(n + 1, false);
  Data d(model);
  for (const Sample& s : r.trajectory) {
    const long k = std::lround(s.t / kOut);
    if (k < 0 || k > n || std::abs(s.t - k * kOut) > 1e-12 || seen[k]) continue;
    forward_kinematics(model, d, s.U, s.W);
    for (int i = 0; i < 4; ++i) out[k][i] = d.X[i];
    out[k][4] = center_of_mass(model, d);
    seen[k] = true;
  }
  for (int k = 0; k <= n; ++k)
    if (!seen[k]) {
      std::fprintf(stderr, "saltus run has no sample at t = %g\n", k * kOut);
      std::exit(1);
    }
  return out;
}

double max_error(const std::vector<Cogs>& a, const std::vector<Cogs>& ref) {
  double e = 0;
  for (std::size_t k = 0; k < ref.size(); ++k)
    for (int i = 0; i < 5; ++i) e = std::max(e, (a[k][i] - ref[k][i]).norm());
  return e;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Row {
  std::string engine, setting;
  double tol = 0, error = 0, ms = 0;
  long steps = 0;
  double liftoff = 0;
};

/// Time at a given error: log-log interpolation over the Pareto front of one engine's runs
/// (a run is dropped when a more accurate run was also faster). NaN outside the measured range.
double time_at_error(std::vector<Row> all, double err) {
  std::sort(all.begin(), all.end(), [](const Row& a, const Row& b) { return a.error < b.error; });
  std::vector<Row> rows;
  for (const Row& r : all)
    if (rows.empty() || r.ms < rows.back().ms) rows.push_back(r);
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    const Row &lo = rows[i], &hi = rows[i + 1];
    if (err >= lo.error && err <= hi.error) {
      const double f =
          (std::log(err) - std::log(lo.error)) / (std::log(hi.error) - std::log(lo.error));
      return std::exp(std::log(lo.ms) + f * (std::log(hi.ms) - std::log(lo.ms)));
    }
  }
  return NAN;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  if (argc > 2) kOut = std::atof(argv[2]);
  if (!(kOut > 0) || std::abs(kEnd / kOut - std::round(kEnd / kOut)) > 1e-9) {
    std::fprintf(stderr, "output_step must divide %g s\n", kEnd);
    return 2;
  }
  std::printf(
      "segment: post-impulse state to lift-off and flight to %.2f s after the impulse; "
      "output every %g s\n",
      kEnd, kOut);
  const Model model = hemami_wyman_2012_physical();

  // Reference.
  const Scenario ref_sc = segment_scenario(1e-13);
  const JumpResult ref = simulate(ref_sc);
  if (ref.summary.status == Status::error || !ref.summary.liftoff_time) {
    std::fprintf(stderr, "reference run failed: %s\n", ref.summary.message.c_str());
    return 1;
  }
  const std::vector<Cogs> ref_grid = saltus_grid(model, ref);
  const Sample* post = nullptr;
  for (const Sample& s : ref.trajectory)
    if (s.phase == Phase::liftoff) {
      post = &s;
      break;
    }
  std::printf("reference: saltus rtol 1e-13, lift-off %.9f s after the impulse, status %s\n",
              *ref.summary.liftoff_time, to_string(ref.summary.status));

  // One job a setting of either engine, each made once: a saltus::Simulator, or a Simbody chain
  // reset per run. The rounds run every job once, in alternating order, so that the machine's
  // drift falls on both engines alike.
  struct Job {
    Row row;
    std::function<void()> run;         ///< one timed run
    std::function<void(Row&)> finish;  ///< error, steps and lift-off of the last run
    std::vector<double> times;
  };
  std::vector<Job> jobs;
  // saltus: CVODE BDF, Adams, and Adams on the ground with BDF in the air.
  for (auto method : {IntegratorMethod::bdf, IntegratorMethod::adams, IntegratorMethod::adams_bdf})
    for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
      Scenario sc = segment_scenario(rtol);
      sc.integrator.method = method;
      auto simulator = std::make_shared<Simulator>();
      auto result = std::make_shared<JumpResult>();
      Job job;
      job.row.engine = "saltus";
      job.row.setting = method == IntegratorMethod::bdf     ? "CVODE BDF"
                        : method == IntegratorMethod::adams ? "CVODE Adams"
                                                            : "CVODE A/BDF";
      job.row.tol = rtol;
      job.run = [=] { *result = simulator->simulate(sc); };
      job.finish = [&model, &ref_grid, result](Row& row) {
        const bool failed = result->summary.status == Status::error;
        row.error = failed ? NAN : max_error(saltus_grid(model, *result), ref_grid);
        row.steps = result->summary.stats.steps;
        row.liftoff = result->summary.liftoff_time.value_or(NAN);
      };
      jobs.push_back(std::move(job));
    }

  // Simbody: Runge-Kutta-Merson. (CPodesIntegrator cannot run in this process: libSimTKmath's
  // bundled SUNDIALS symbols clash with the system SUNDIALS that saltus links; see
  // CMakeLists.txt. Pass "cpodes" as the second argument to try it anyway.)
  const ControllerCommand cmd = phase_command(ref_sc, Phase::liftoff);
  std::vector<SimbodyIntegrator> sb_integrators{SimbodyIntegrator::runge_kutta_merson};
  if (argc > 3 && std::string(argv[3]) == "cpodes")
    sb_integrators.push_back(SimbodyIntegrator::cpodes);
  for (auto integ : sb_integrators)
    for (double acc : {1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
      SimbodyOptions opt;
      opt.torques = controller_fn(model, ref_sc.control.muscles, cmd);
      opt.liftoff_event = true;
      opt.integrator = integ;
      opt.accuracy = acc;
      opt.constraint_tolerance = acc;
      opt.allow_interpolation = true;
      auto chain = std::make_shared<SimbodyChain>(chain_params(model), opt);
      auto grid = std::make_shared<std::vector<Cogs>>(ref_grid.size());
      Job job;
      job.row.engine = "Simbody";
      job.row.setting = integ == SimbodyIntegrator::cpodes ? "CPodes BDF" : "RK Merson";
      job.row.tol = acc;
      job.run = [chain, grid, post] {
        chain->reset(post->U, post->W, true, 0.0);
        for (std::size_t j = 0; j < grid->size(); ++j) {
          if (j > 0) chain->step_to(static_cast<double>(j) * kOut);
          for (int i = 0; i < 4; ++i) (*grid)[j][i] = chain->body_cog(i);
          (*grid)[j][4] = chain->system_cog();
        }
      };
      job.finish = [&ref_grid, chain, grid](Row& row) {
        row.error = max_error(*grid, ref_grid);
        row.steps = chain->steps_taken();
        row.liftoff = chain->liftoff_time();
      };
      jobs.push_back(std::move(job));
    }

  for (int k = 0; k < runs; ++k)
    for (std::size_t n = 0; n < jobs.size(); ++n) {
      Job& job = jobs[k % 2 == 0 ? n : jobs.size() - 1 - n];
      job.run();  // untimed: the timed run finds the job's code and data in the caches, as in
                  // a series of runs of one engine, not the other engine's
      const double t0 = cpu_ms();
      job.run();
      job.times.push_back(cpu_ms() - t0);
    }
  std::vector<Row> rows;
  for (Job& job : jobs) {
    job.finish(job.row);
    job.row.ms = median(job.times);
    if (std::isnan(job.row.error)) {
      std::printf("%s %s %g failed\n", job.row.engine.c_str(), job.row.setting.c_str(),
                  job.row.tol);
      continue;
    }
    rows.push_back(job.row);
  }

  std::printf("\nmedian of %d runs, process CPU time\n", runs);
  std::printf("%-8s %-12s %8s %12s %10s %7s %14s\n", "engine", "integrator", "tol", "max CoG err",
              "time ms", "steps", "lift-off s");
  for (const Row& r : rows)
    std::printf("%-8s %-12s %8.0e %12.3e %10.3f %7ld %14.9f\n", r.engine.c_str(), r.setting.c_str(),
                r.tol, r.error, r.ms, r.steps, r.liftoff);

  auto pick = [&](const std::string& setting) {
    std::vector<Row> v;
    for (const Row& r : rows)
      if (r.setting == setting) v.push_back(r);
    return v;
  };
  std::printf("\ntime at equal error (log-log interpolation on each Pareto front), ms:\n");
  std::printf("%10s %12s %12s %12s %12s %14s %18s\n", "error m", "saltus BDF", "saltus Adams",
              "saltus A/BDF", "Simbody RKM", "Simbody CPodes", "Simbody/saltus");
  for (double err : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11}) {
    const double a = time_at_error(pick("CVODE BDF"), err);
    const double b = time_at_error(pick("CVODE Adams"), err);
    const double h = time_at_error(pick("CVODE A/BDF"), err);
    const double c = time_at_error(pick("RK Merson"), err);
    const double d = time_at_error(pick("CPodes BDF"), err);
    const double best_sa = std::fmin(std::fmin(a, b), h), best_sb = std::fmin(c, d);
    std::printf("%10.0e %12.3f %12.3f %12.3f %12.3f %14.3f %18.2f\n", err, a, b, h, c, d,
                best_sb / best_sa);
  }
  return 0;
}
