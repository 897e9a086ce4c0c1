// The Simbody side of simbody_bench, in a process of its own: libSimTKmath bundles its own copy
// of SUNDIALS' N_Vector and dense routines, under the system SUNDIALS' names, and
// CPodesIntegrator needs its own copy, where saltus's CVODE needs the system's (see
// CMakeLists.txt). This executable links the Simbody libraries first, and never runs CVODE.
//
// simbody_bench starts it and talks to it over its stdin and stdout, one line a request:
//   stdin, first:  segment OUTPUT_STEP ROWS, then the post-impulse U and W (30 numbers) and the
//                  reference CoGs, ROWS x 15 numbers (t = 0, OUTPUT_STEP, ...; 5 CoGs a row)
//   make rkm|cpodes ACCURACY  ->  ok ID          (a chain with that integrator and accuracy)
//   run ID                    ->  ok MS          (one run of the segment, process CPU time)
//   result ID                 ->  ok ERROR STEPS LIFTOFF   (of the last run)
// A request that fails is answered "error MESSAGE". End of input ends the process.
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "saltus/jump/analysis.hpp"
#include "saltus_bridge.hpp"
#include "segment.hpp"
#include "simbody_model.hpp"

namespace {

using namespace saltus;
using namespace saltus::crosscheck;

struct Job {
  std::unique_ptr<SimbodyChain> chain;
  std::vector<Cogs> grid;
};

template <typename T>
bool read_numbers(std::istream& in, T& v) {
  for (int k = 0; k < v.size(); ++k)
    if (!(in >> v(k))) return false;
  return true;
}

int fail_input(const char* what) {
  std::fprintf(stderr, "simbody_worker: bad input (%s)\n", what);
  return 2;
}

}  // namespace

int main() {
  std::string word;
  double output_step = 0;
  std::size_t rows = 0;
  if (!(std::cin >> word >> output_step >> rows) || word != "segment" || !(output_step > 0) ||
      rows < 2)
    return fail_input("segment OUTPUT_STEP ROWS");
  Vec15 U, W;
  if (!read_numbers(std::cin, U) || !read_numbers(std::cin, W)) return fail_input("U and W");
  std::vector<Cogs> ref(rows);
  for (Cogs& row : ref)
    for (Eigen::Vector3d& c : row)
      if (!read_numbers(std::cin, c)) return fail_input("reference CoGs");

  const Scenario sc = segment_scenario(1e-8, output_step);
  const Model model = sc.model;
  const ControllerCommand cmd = phase_command(sc, Phase::liftoff);
  std::vector<Job> jobs;

  std::string line;
  std::getline(std::cin, line);  // the end of the last number's line
  while (std::getline(std::cin, line)) {
    std::istringstream req(line);
    std::string verb;
    req >> verb;
    std::ostringstream reply;
    reply.precision(17);
    try {
      if (verb == "make") {
        std::string integ;
        double acc = 0;
        if (!(req >> integ >> acc) || (integ != "rkm" && integ != "cpodes") || !(acc > 0))
          throw std::invalid_argument("make rkm|cpodes ACCURACY");
        SimbodyOptions opt;
        opt.torques = controller_fn(model, sc.control.muscles, cmd);
        opt.liftoff_event = true;
        opt.integrator =
            integ == "cpodes" ? SimbodyIntegrator::cpodes : SimbodyIntegrator::runge_kutta_merson;
        opt.accuracy = acc;
        opt.constraint_tolerance = acc;
        opt.allow_interpolation = true;
        jobs.push_back(
            {std::make_unique<SimbodyChain>(chain_params(model), opt), std::vector<Cogs>(rows)});
        reply << "ok " << jobs.size() - 1;
      } else if (verb == "run" || verb == "result") {
        std::size_t id = 0;
        if (!(req >> id) || id >= jobs.size()) throw std::invalid_argument(verb + " ID");
        Job& job = jobs[id];
        if (verb == "run") {
          const double t0 = cpu_ms();
          job.chain->reset(U, W, true, 0.0);
          for (std::size_t j = 0; j < rows; ++j) {
            if (j > 0) job.chain->step_to(static_cast<double>(j) * output_step);
            for (int i = 0; i < 4; ++i) job.grid[j][i] = job.chain->body_cog(i);
            job.grid[j][4] = job.chain->system_cog();
          }
          reply << "ok " << cpu_ms() - t0;
        } else {
          reply << "ok " << max_error(job.grid, ref) << " " << job.chain->steps_taken() << " "
                << job.chain->liftoff_time();
        }
      } else {
        throw std::invalid_argument("unknown request '" + verb + "'");
      }
    } catch (const std::exception& e) {
      reply.str("");
      std::string what = e.what();
      for (char& c : what)
        if (c == '\n') c = ' ';
      reply << "error " << what;
    }
    std::cout << reply.str() << std::endl;
  }
  return 0;
}
