#pragma once
// The CVODE session of a Simulator: the SUNDIALS context, vectors, Newton matrix and solver and
// the two methods' memories it keeps between runs, and the calls a run makes on them (set-up
// with a scenario's settings, restart with a phase's roots, statistics). Not installed.

#include <cvode/cvode.h>
#include <sundials/sundials_context.h>

#include <memory>
#include <span>
#include <string>

#include "cvode_state.hpp"
#include "saltus/control/jacobian.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus {

/// What a run integrates with, owned by a Simulator and kept between its runs: the SUNDIALS
/// context, the state, derivative and sample vectors, the Newton matrix and its solver (shared by
/// the two methods' memories: one integrates at a time, and CVODE sets the solver up again after
/// every (re)start), a CVODE memory of each method, made at its first use, and the exact
/// Jacobian's AD workspace. A run gives each memory its own settings and restarts it.
struct Simulator::Workspace {
  Workspace();
  ~Workspace();
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  void release();

  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector dky = nullptr;
  N_Vector sample = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  void* adams = nullptr;
  void* bdf = nullptr;
  std::unique_ptr<ClosedLoopJacobianWorkspace<detail::kN>> jws;
};

namespace detail {

/// The name of a CVODE return flag.
std::string flag_name(int flag);

/// The callbacks a run gives CVODE, with the run as their user data.
struct CvodeCallbacks {
  void* user_data = nullptr;
  CVRhsFn rhs = nullptr;
  CVErrHandlerFn err = nullptr;
  CVLsJacFn jac = nullptr;  ///< null: CVODE's difference quotients
};

/// The workspace's CVODE memory of method lmm (CV_BDF or CV_ADAMS), made at its first use, set
/// up with the integrator settings and the callbacks. Throws std::runtime_error if CVODE fails.
void* prepare_memory(Simulator::Workspace& ws, int lmm, const IntegratorSpec& settings,
                     const CvodeCallbacks& callbacks);

/// Restarts mem at t from y with the root functions g, one a direction in `directions`.
/// Returns CVODE's flag.
int restart(void* mem, double t, N_Vector y, CVRootFn g, std::span<const int> directions);

/// The integrator's counters of mem since its last restart. Throws std::runtime_error if CVODE
/// fails.
PhaseStats phase_stats(void* mem);

}  // namespace detail
}  // namespace saltus
