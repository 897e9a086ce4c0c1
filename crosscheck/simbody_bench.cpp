// saltus vs Simbody on the impulse jump segment of impulse_flight_scenario() (the paper's impulse
// with pitch rates that lift off; physical model): from the post-impulse state through lift-off
// (toe pinned until Gamma_z falls to zero) and the flight to 0.75 s (0.61 s after the impulse), at
// several accuracies each. Error of a run = max over the output times of the CoG position
// difference (every body and the whole body) against a saltus reference at rtol 1e-13. Time =
// median of 5 runs, the runs of all settings of both engines interleaved: round k runs each setting
// twice, in alternating order, and times the second run (the first brings its code and data into
// the caches). Prints a table and the time ratio at equal error.
//
// saltus runs the segment on one saltus::Simulator into one saltus::JumpResult (as Simbody runs
// on one chain, reset per run, into one grid) with segment_scenario() (segment.hpp). Simbody starts
// from the reference run's post-impulse sample, drives the same controller (phase_command(liftoff):
// gain scale 0.5, upright, Nc pinned; in flight the paper mode, the same command) and disables the
// Constraint::Ball at a TriggeredEventHandler on Gamma_z. Simbody runs in simbody_worker, a process
// of its own beside this one's executable, so that both its Runge-Kutta-Merson and its CPodes (BDF)
// integrators can run (see simbody_worker.cpp); each reports its own process CPU time.
//
// Usage: simbody_bench [runs=5] [output_step=0.001] [per_decade=4]
// (Simbody's RungeKuttaMerson does not step past a stepTo time even with interpolation allowed, so
// a fine output grid caps its step; try output_step 0.01 or 0.061.) per_decade tolerances a decade
// for each integrator: saltus's rtol from 1e-4 and Simbody's accuracy from 1e-2, down to 1e-12.
// An integrator's error scatters by several times between neighbouring tolerances, so the time at
// equal error is given twice: on the Pareto front of the runs (the best tolerance, known after the
// fact) and on a least-squares line through them (a tolerance chosen without that knowledge); a
// few tolerances a decade make both steady.
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "saltus/core.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/simulator.hpp"
#include "segment.hpp"

namespace {

using namespace saltus;
using namespace saltus::crosscheck;

using Vec15 = VectorU<double, 4>;
constexpr double kEnd = kSegmentEnd;
double kOut = 1e-3;  // output step, s (second argument)
int kPerDecade = 4;  // tolerances a decade (third argument)

/// From `loose` down to `tight`, kPerDecade a decade, both ends included.
std::vector<double> tolerances(double loose, double tight) {
  const int n = static_cast<int>(std::lround(std::log10(loose / tight) * kPerDecade));
  std::vector<double> v;
  for (int k = 0; k <= n; ++k)
    v.push_back(loose * std::pow(10.0, -static_cast<double>(k) / kPerDecade));
  return v;
}

/// CoGs of a saltus run on the output grid (k = 0..n), from the grid samples.
std::vector<Cogs> saltus_grid(const Model& model, const JumpResult& r) {
  const int n = static_cast<int>(std::lround(kEnd / kOut));
  std::vector<Cogs> out(n + 1);
  std::vector<bool> seen(n + 1, false);
  Data d;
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
double time_at_error(const std::vector<Row>& runs, double err) {
  std::vector<Row> all = runs;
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

/// Time at a given error from all of one engine's runs, not only the Pareto front's: the
/// least-squares line of log time against log error through the runs whose error is within a
/// decade of it. An engine's error at a given tolerance scatters by several times from one
/// tolerance to the next, so the front picks the tolerances that happened to land well; the line
/// is what a tolerance chosen without that knowledge gives. NaN with fewer than 3 such runs.
double fitted_time_at_error(const std::vector<Row>& all, double err) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const Row& r : all) {
    const double x = std::log10(r.error) - std::log10(err), y = std::log10(r.ms);
    if (std::abs(x) > 1) continue;
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double det = n * sxx - sx * sx;
  if (n < 3 || !(det > 0)) return NAN;
  return std::pow(10.0, (sxx * sy - sx * sxy) / det);  // the line's value at x = 0
}

/// The worker ended (crashed, or could not be started): nothing more can be asked of it.
struct WorkerEnded : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// simbody_worker (beside this executable), started once, one request and reply a line (see
/// simbody_worker.cpp). A failed request throws std::runtime_error, a worker that ended
/// WorkerEnded.
class SimbodyWorker {
 public:
  SimbodyWorker() {
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe");
    const std::string path = (exe.parent_path() / "simbody_worker").string();
    // This process and the worker (which inherits it) on one CPU, as when both engines ran in
    // one process: the machine's state then falls on both alike, and neither waits on an idle
    // CPU while the other runs. (If the CPU cannot be chosen, they run where they are put.)
    cpu_set_t cpu;
    CPU_ZERO(&cpu);
    const int here = sched_getcpu();
    if (here >= 0) {
      CPU_SET(here, &cpu);
      sched_setaffinity(0, sizeof cpu, &cpu);
    }
    std::signal(SIGPIPE, SIG_IGN);  // a worker that ended shows as the end of its replies
    int to_child[2], from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0)
      throw std::runtime_error("simbody_worker: pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("simbody_worker: fork failed");
    if (pid_ == 0) {
      dup2(to_child[0], STDIN_FILENO);
      dup2(from_child[1], STDOUT_FILENO);
      for (int fd : {to_child[0], to_child[1], from_child[0], from_child[1]}) close(fd);
      execl(path.c_str(), path.c_str(), static_cast<char*>(nullptr));
      std::fprintf(stderr, "simbody_bench: cannot run %s\n", path.c_str());
      _exit(127);
    }
    close(to_child[0]);
    close(from_child[1]);
    to_ = fdopen(to_child[1], "w");
    from_ = fdopen(from_child[0], "r");
    if (!to_ || !from_) throw std::runtime_error("simbody_worker: fdopen failed");
  }
  ~SimbodyWorker() {
    if (to_) std::fclose(to_);  // end of input: the worker exits
    if (from_) std::fclose(from_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  SimbodyWorker(const SimbodyWorker&) = delete;
  SimbodyWorker& operator=(const SimbodyWorker&) = delete;

  /// Sends the segment: output step, post-impulse state and reference grid.
  void send_segment(double output_step, const Vec15& U, const Vec15& W,
                    const std::vector<Cogs>& ref) {
    std::fprintf(to_, "segment %.17g %zu\n", output_step, ref.size());
    for (const Vec15* v : {&U, &W})
      for (int k = 0; k < 15; ++k) std::fprintf(to_, "%.17g ", (*v)(k));
    std::fputc('\n', to_);
    for (const Cogs& row : ref) {
      for (const Eigen::Vector3d& c : row)
        std::fprintf(to_, "%.17g %.17g %.17g ", c.x(), c.y(), c.z());
      std::fputc('\n', to_);
    }
  }

  /// The reply to `request` after its "ok", as a stream.
  std::istringstream ask(const std::string& request) {
    std::fprintf(to_, "%s\n", request.c_str());
    std::fflush(to_);
    std::string line;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, from_)) {
      line += buf;
      if (!line.empty() && line.back() == '\n') break;
    }
    if (line.empty()) throw WorkerEnded("simbody_worker ended (request: " + request + ")");
    if (line.back() == '\n') line.pop_back();
    if (line.rfind("ok", 0) != 0)
      throw std::runtime_error("simbody_worker: " + line + " (request: " + request + ")");
    return std::istringstream(line.substr(2));
  }

 private:
  pid_t pid_ = -1;
  FILE* to_ = nullptr;
  FILE* from_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) try {
  if (argc > 4) {
    std::fprintf(stderr, "usage: simbody_bench [runs=5] [output_step=0.001] [per_decade=4]\n");
    return 2;
  }
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  if (argc > 2) kOut = std::atof(argv[2]);
  if (argc > 3) kPerDecade = std::atoi(argv[3]);
  if (kPerDecade < 1 || kPerDecade > 16) {
    std::fprintf(stderr, "per_decade must be 1 to 16\n");
    return 2;
  }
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
  const Scenario ref_sc = segment_scenario(1e-13, kOut);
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

  // One job a setting of either engine, each made once: a saltus::Simulator here, or a Simbody
  // chain in the worker, reset per run. The rounds run every job once, in alternating order, so
  // that the machine's drift falls on both engines alike.
  struct Job {
    Row row;
    std::function<double()> run;       ///< one run; its process CPU time, ms
    std::function<void(Row&)> finish;  ///< error, steps and lift-off of the last run
    std::vector<double> times;
    std::string failure;  ///< why a run failed (the job is not run again)
  };
  std::vector<Job> jobs;
  // Each integrator's name in the rows, in the tables' column order.
  constexpr const char* kSettings[] = {"CVODE BDF", "CVODE Adams", "CVODE A/BDF", "RK Merson",
                                       "CPodes BDF"};
  // saltus: CVODE BDF, Adams, and Adams on the ground with BDF in the air.
  constexpr IntegratorMethod kMethods[] = {IntegratorMethod::bdf, IntegratorMethod::adams,
                                           IntegratorMethod::adams_bdf};
  for (std::size_t m = 0; m < std::size(kMethods); ++m)
    for (double rtol : tolerances(1e-4, 1e-12)) {
      const IntegratorMethod method = kMethods[m];
      Scenario sc = segment_scenario(rtol, kOut);
      sc.integrator.method = method;
      auto simulator = std::make_shared<Simulator>();
      auto result = std::make_shared<JumpResult>();
      Job job;
      job.row.engine = "saltus";
      job.row.setting = kSettings[m];
      job.row.tol = rtol;
      job.run = [=] {
        const double t0 = cpu_ms();
        simulator->simulate(sc, {}, *result);
        const double ms = cpu_ms() - t0;
        if (result->summary.status == Status::error)
          throw std::runtime_error(result->summary.message);
        return ms;
      };
      job.finish = [&model, &ref_grid, result](Row& row) {
        row.error = max_error(saltus_grid(model, *result), ref_grid);
        row.steps = result->summary.stats.steps;
        row.liftoff = result->summary.liftoff_time.value_or(NAN);
      };
      jobs.push_back(std::move(job));
    }

  // Simbody: Runge-Kutta-Merson and CPodes (BDF, Newton), in the worker.
  SimbodyWorker worker;
  worker.send_segment(kOut, post->U, post->W, ref_grid);
  constexpr const char* kIntegrators[] = {"rkm", "cpodes"};  // the worker's names
  static_assert(std::size(kSettings) == std::size(kMethods) + std::size(kIntegrators));
  for (std::size_t i = 0; i < std::size(kIntegrators); ++i)
    for (double acc : tolerances(1e-2, 1e-12)) {
      const char* integ = kIntegrators[i];
      std::ostringstream make;
      make.precision(17);
      make << "make " << integ << " " << acc;
      std::size_t id = 0;
      worker.ask(make.str()) >> id;
      Job job;
      job.row.engine = "Simbody";
      job.row.setting = kSettings[std::size(kMethods) + i];
      job.row.tol = acc;
      const std::string run = "run " + std::to_string(id), result = "result " + std::to_string(id);
      job.run = [&worker, run] {
        double ms = NAN;
        worker.ask(run) >> ms;
        return ms;
      };
      job.finish = [&worker, result](Row& row) {
        std::istringstream in = worker.ask(result);
        in >> row.error >> row.steps >> row.liftoff;
      };
      jobs.push_back(std::move(job));
    }

  for (int k = 0; k < runs; ++k)
    for (std::size_t n = 0; n < jobs.size(); ++n) {
      Job& job = jobs[k % 2 == 0 ? n : jobs.size() - 1 - n];
      if (!job.failure.empty()) continue;
      try {
        job.run();  // untimed: the timed run finds the job's code and data in the caches, as in
                    // a series of runs of one engine, not the other engine's
        job.times.push_back(job.run());
      } catch (const WorkerEnded&) {
        throw;
      } catch (const std::exception& e) {
        job.failure = e.what();
      }
    }
  std::vector<Row> rows;
  for (Job& job : jobs) {
    if (job.failure.empty()) {
      job.finish(job.row);
      job.row.ms = median(job.times);
    }
    if (!job.failure.empty() || !std::isfinite(job.row.error)) {
      std::printf("%s %s %g failed%s%s\n", job.row.engine.c_str(), job.row.setting.c_str(),
                  job.row.tol, job.failure.empty() ? "" : ": ", job.failure.c_str());
      continue;
    }
    rows.push_back(job.row);
  }

  std::printf("\nmedian of %d runs, process CPU time\n", runs);
  std::printf("%-8s %-12s %9s %12s %10s %7s %14s\n", "engine", "integrator", "tol", "max CoG err",
              "time ms", "steps", "lift-off s");
  for (const Row& r : rows)
    std::printf("%-8s %-12s %9.3g %12.3e %10.3f %7ld %14.9f\n", r.engine.c_str(), r.setting.c_str(),
                r.tol, r.error, r.ms, r.steps, r.liftoff);

  // Each integrator's runs, in the tables' column order.
  std::vector<std::vector<Row>> by_setting;
  for (const char* setting : kSettings) {
    std::vector<Row>& v = by_setting.emplace_back();
    for (const Row& r : rows)
      if (r.setting == setting) v.push_back(r);
  }
  // The time at equal error of each integrator and the ratio of the fastest of each engine.
  auto table = [&](const char* title, double (*at)(const std::vector<Row>&, double)) {
    std::printf("\ntime at equal error (%s), ms:\n", title);
    std::printf("%10s %12s %12s %12s %12s %14s %18s\n", "error m", "saltus BDF", "saltus Adams",
                "saltus A/BDF", "Simbody RKM", "Simbody CPodes", "Simbody/saltus");
    for (double err : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11}) {
      double t[5];
      for (int k = 0; k < 5; ++k) t[k] = at(by_setting[k], err);
      const double best_sa = std::fmin(std::fmin(t[0], t[1]), t[2]),
                   best_sb = std::fmin(t[3], t[4]);
      std::printf("%10.0e %12.3f %12.3f %12.3f %12.3f %14.3f %18.2f\n", err, t[0], t[1], t[2], t[3],
                  t[4], best_sb / best_sa);
    }
  };
  table("log-log interpolation on each Pareto front", time_at_error);
  table(
      "least-squares line of log time on log error through each integrator's runs within a "
      "decade of it",
      fitted_time_at_error);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "simbody_bench: %s\n", e.what());
  return 1;
}
