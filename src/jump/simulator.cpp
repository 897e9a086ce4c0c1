// The phase machine of a jump, integrated with CVODE.
#include "saltus/jump/simulator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "../dispatch.hpp"
#include "dense_lu.hpp"
#include "saltus/control/controller.hpp"
#include "saltus/control/jacobian.hpp"
#include "saltus/core.hpp"
#include "saltus/jump/analysis.hpp"
#include "vector_ops.hpp"

namespace saltus {
namespace {

constexpr int kN = 4;
constexpr int kDof = 3 + 3 * kN;
// CVODE state: the angles of U (3N), the angle rates of W (3N), X_1 (3), V_1 (3), the actuator
// work (1) and the integral of (Gamma_1 + m g) over contact (3). The order is the Newton
// solver's (make_chain_newton_lu): the kinematic rows, the dynamic rows, then the states nothing
// depends on. In the air the X_1 and V_1 slots hold the whole-body CoG and its velocity instead:
// their motion is a parabola, which the integrator follows exactly, so only the internal motion
// limits the step; X_1 and V_1 follow from them and the angles and rates.
constexpr int kAngles = 0;
constexpr int kRates = 3 * kN;
constexpr int kX1 = 6 * kN;
constexpr int kV1 = kX1 + 3;
constexpr int kWork = kV1 + 3;
constexpr int kImpulse = kWork + 1;
constexpr int kStates = kImpulse + 3;

using Vec15 = VectorU<double, kN>;
using VecA = Eigen::Matrix<double, 3 * kN, 1>;

/// U and W from the CVODE state y.
void get_state(const double* y, Vec15& U, Vec15& W) {
  U.head<3>() = Eigen::Map<const Eigen::Vector3d>(y + kX1);
  U.tail<3 * kN>() = Eigen::Map<const VecA>(y + kAngles);
  W.head<3>() = Eigen::Map<const Eigen::Vector3d>(y + kV1);
  W.tail<3 * kN>() = Eigen::Map<const VecA>(y + kRates);
}

/// Writes U and W (or their rates) into the CVODE state y.
void put_state(const Vec15& U, const Vec15& W, double* y) {
  Eigen::Map<Eigen::Vector3d>(y + kX1) = U.head<3>();
  Eigen::Map<VecA>(y + kAngles) = U.tail<3 * kN>();
  Eigen::Map<Eigen::Vector3d>(y + kV1) = W.head<3>();
  Eigen::Map<VecA>(y + kRates) = W.tail<3 * kN>();
}

/// The index in the CVODE state of entry k of [U; W].
constexpr int state_index(int k) {
  return k < 3          ? kX1 + k
         : k < kDof     ? kAngles + k - 3
         : k < kDof + 3 ? kV1 + k - kDof
                        : kRates + k - kDof - 3;
}

// Root functions, all crossing zero downwards: in every phase the fall bounds and the distance
// of the attitudes from the angle convention's singularity (|cos roll| = 0); in contact the
// vertical contact force, the friction cone (or |Gamma_h| = Gamma_z), the end of the window
// Gamma_z >= 5% of the weight over which the friction ratio is reported, and the heights of the
// points above the toe (ankle, knee, hip, head); in the air the CoG's vertical velocity and the
// heights of every point, the toe included.
enum Root : int {
  kRootFallCoG = 0,
  kRootFallTrunk = 1,
  kRootSingular = 2,
  kRootLiftoff = 3,
  kRootFriction = 4,
  kRootLoad = 5,
  kRootContactPoints = 6,  ///< chain points 1..N
  kRootApex = 3,
  kRootFlightPoints = 4,  ///< chain points 0..N
};
constexpr int kRootsContact = kRootContactPoints + kN, kRootsFlight = kRootFlightPoints + kN + 1;
constexpr int kMaxRoots = std::max(kRootsContact, kRootsFlight);
/// The friction ratio |Gamma_h|/Gamma_z is reported while Gamma_z is at least this share of the
/// weight (it grows without bound as Gamma_z goes to zero at lift-off).
constexpr double kFrictionWindow = 0.05;
/// |cos(roll)| below this ends the run: the angle rates blow up at roll = +-pi/2.
constexpr double kMinRegularity = 1e-2;
/// m: a point this close to the ground at a phase's start (the toe at lift-off) is on it. Until
/// it has risen above this height its touchdown is where it reaches -kOnGround: rounding in its
/// height (about 1e-16 m) must not read as a touchdown the instant it leaves.
constexpr double kOnGround = 1e-9;

}  // namespace

/// What a run integrates with, owned by a Simulator and kept between its runs: the SUNDIALS
/// context, the state, derivative and sample vectors, the Newton matrix and its solver (shared by
/// the two methods' memories: one integrates at a time, and CVODE sets the solver up again after
/// every (re)start), a CVODE memory of each method, made at its first use, and the exact
/// Jacobian's AD workspace. A run gives each memory its own settings and restarts it.
struct Simulator::Workspace {
  Workspace() {
    try {
      if (SUNContext_Create(nullptr, &ctx) != 0)
        throw std::runtime_error("SUNContext_Create failed");
      y = N_VNew_Serial(kStates, ctx);
      if (!y) throw std::runtime_error("CVODE: out of memory");
      if (!detail::use_eigen_vector_ops<kStates>(y))
        throw std::logic_error("CVODE state of the wrong length");
      dky = N_VClone(y);
      sample = N_VClone(y);
      if (!dky || !sample) throw std::runtime_error("CVODE: out of memory");
      jac = detail::make_dense_matrix<kStates>(ctx);
      ls = detail::make_chain_newton_lu<kStates, kN>(ctx);
      if (!jac || !ls) throw std::runtime_error("CVODE: out of memory (dense linear solver)");
    } catch (...) {
      release();
      throw;
    }
  }
  ~Workspace() { release(); }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  void release() {
    if (bdf) CVodeFree(&bdf);
    if (adams) CVodeFree(&adams);
    if (ls) SUNLinSolFree(ls);
    if (jac) SUNMatDestroy(jac);
    if (sample) N_VDestroy(sample);
    if (dky) N_VDestroy(dky);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector dky = nullptr;
  N_Vector sample = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  void* adams = nullptr;
  void* bdf = nullptr;
  std::unique_ptr<ClosedLoopJacobianWorkspace<kN>> jws;
};

namespace {

/// The name of a CVODE return flag (CVodeGetReturnFlagName allocates it; the caller frees).
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "unknown CVODE flag " + std::to_string(flag);
  std::free(name);
  return s;
}

/// What ended an integration segment.
enum class Event {
  reached,
  liftoff,
  apex,
  slip,
  fall,
  touchdown,
  inconsistent,  ///< Gamma_z = 0, but the freed toe would accelerate into the ground
  singular,
  failed
};

/// What the summary's extrema are taken of, at one point of the computed solution: the CoG and
/// foot heights with their rates, and in contact Gamma_1 with its rate along the step's
/// polynomial (when the polynomial's order gives one).
struct Probe {
  double t = 0;
  double com_z = 0, com_vz = 0, foot_z = 0, foot_vz = 0;
  std::array<double, kN + 1> point_z{};  ///< heights of the chain points, toe to head
  bool contact = false, has_rate = false;
  Eigen::Vector3d gamma = Eigen::Vector3d::Zero(), gamma_rate = Eigen::Vector3d::Zero();
};

/// The zero of f in (a, b), where f(a) > 0 > f(b), by the Illinois method; f is a function of
/// time. Returns the last point evaluated.
template <typename F>
double locate_zero(double a, double fa, double b, double fb, F&& f) {
  double c = b;
  int side = 0;
  for (int it = 0; it < 60 && b - a > 1e-14 * std::max(1.0, std::abs(b)); ++it) {
    c = (fa * b - fb * a) / (fa - fb);
    const double fc = f(c);
    if (fc == 0.0) break;
    if ((fc > 0) == (fb > 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa /= 2;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb /= 2;
      side = 1;
    }
  }
  return c;
}

class JumpRun {
 public:
  /// Validates the scenario (which may throw), then clears `result` for the run to fill,
  /// keeping its trajectory's storage.
  JumpRun(const Scenario& sc, const SimulateOptions& opts, Simulator::Workspace& ws,
          JumpResult& result)
      : sc_(sc), opts_(opts), model_(sc.model), ws_(ws), result_(result) {
    std::vector<std::string> warnings = validate(sc_);
    clear_keeping_storage(result_);
    result_.warnings = std::move(warnings);
    for (int c = 0; c < 3; ++c) E4inv_[c] = sc_.control.muscles.single_joint_block(c).inverse();
    weight_ = model_.weight();
  }

  JumpRun(const JumpRun&) = delete;
  JumpRun& operator=(const JumpRun&) = delete;

  /// Runs the jump into the result.
  void run();

  /// Empties r as a default JumpResult, but keeps its trajectory's capacity.
  static void clear_keeping_storage(JumpResult& r) {
    std::vector<Sample> trajectory = std::move(r.trajectory);
    trajectory.clear();
    r = JumpResult{};
    r.trajectory = std::move(trajectory);
  }

  // CVODE callbacks.
  static int rhs_cb(double t, N_Vector y, N_Vector ydot, void* self);
  static int root_cb(double t, N_Vector y, double* g, void* self);
  static int jac_cb(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector, N_Vector,
                    N_Vector);
  static void err_cb(int code, const char* module, const char* fn, char* msg, void* self);

 private:
  // --- evaluation ---
  bool contact() const { return phase_ != Phase::airborne; }
  /// Kinematics, controller and dynamics at state y; fills data_ and ctl_. Returns false if the
  /// result is not finite. In the air without `accelerations`, the dynamics are left out (a
  /// sample records no acceleration, and Gamma_1 is zero there): data_.Wdot is then stale.
  bool evaluate(const double* y, bool accelerations = true);
  /// In the air: X_1 and V_1 into U_ and W_, and the body's positions and velocities in data_
  /// moved there, from the CoG in y and data_ evaluated at X_1 = V_1 = 0.
  void place_at_com(const double* y);
  /// In the air: U_, W_ and data_'s attitudes, positions and velocities at y, without the
  /// dynamics.
  void flight_positions(const double* y);
  /// In contact, at the end t_n of CVODE's last step (or its initial time): U_, W_ (X_1 and V_1
  /// from the pin) and data_'s attitudes, positions and velocities at y, and data_.Gamma1 from
  /// the step's polynomial: its derivative of the contact impulse, whose rate is Gamma_1 + m g.
  /// There the polynomial satisfies the ODE, so that derivative is f(t_n, y_n) to the
  /// corrector's convergence, without the dynamics. False, before any work, at any other t (a
  /// root search inside the step, an output time), where the dynamics give Gamma_1.
  bool contact_step_end(double t, const double* y);
  /// U and W from the CVODE state of the current phase, and back (in the air through the CoG;
  /// both use data_).
  void read_state(const double* y, Vec15& U, Vec15& W);
  void write_state(const Vec15& U, const Vec15& W, double* y);
  /// The controller command of phase p for the segment starting at t (the pulse if it is on).
  ControllerCommand command(Phase p, double t) const;
  ControllerCommand command(double t) const { return command(phase_, t); }
  void init_cvode();
  /// The workspace's CVODE memory of method lmm (made at its first use) with this run's
  /// settings; the phases (re)start it.
  void* cvode(int lmm);
  void enter_phase(Phase p, double t);
  void collect_stats();
  Event advance(double t_target);
  /// The checks at the start of a phase or segment at t, on the sample recorded there (a new one
  /// if `new_sample`, as on both sides of a pulse edge): a body already below a fall bound falls;
  /// in contact, a vertical force <= 0 is a lift-off (release()) and a force outside the cone a
  /// slip.
  Event start_segment(double t, bool new_sample);
  /// At Gamma_z = 0 in contact, time t: lift-off if the toe, freed, would not accelerate into the
  /// ground (the free dynamics under the airborne command); otherwise no consistent contact state.
  Event release(double t);
  /// The summary's touchdown report for chain point k at t, from the evaluated state.
  void report_touchdown(int k, double t);
  /// The summary's status, message and derived figures (flight time, jump height) for the
  /// event that ended the run.
  void finish(Event ev);
  /// The vertical momentum balance over the contact, which ends at the last sample.
  void close_momentum_balance();
  /// Appends the sample at t of state y (by default the integrator's, y_); false (and status
  /// error) if the state is not finite.
  bool record(double t, const double* y = nullptr);
  /// With a trajectory: records the output grid's samples up to t (up to but not at t unless
  /// `through`), from the last step's polynomial, which covers them (CVODE steps one at a time
  /// and returns at each step's end or root). False if a sample fails.
  bool record_grid(double t, bool through);
  /// record(t) unless the last sample already is (t, phase); evaluates the state either way.
  bool record_once(double t);
  /// Whether the last sample is at t in the current phase.
  bool recorded_at(double t) const { return recorded_ && last_t_ == t && last_phase_ == phase_; }
  void fail_nonfinite(double t);
  void energise(double t);
  void fail(int flag, double t);
  std::string where(double t) const;

  /// The probe of the evaluated state (data_, U_, W_) at t, with Gamma_1 as data_ holds it.
  Probe probe_evaluated(double t) const;
  /// The probe at t in the last step, from its polynomial: the state, and in contact Gamma_1 and
  /// its rate from the polynomial's derivatives of the contact impulse. False if CVODE fails.
  bool probe_polynomial(double t, Probe& p);
  /// In contact: p's Gamma_1 and its rate at t from the step's polynomial.
  bool polynomial_force(double t, Probe& p);
  /// Updates the summary's extrema over the last CVODE return, from t0 (the one before) to t1:
  /// the values at t1, and each maximum inside (t0, t1) located on the step's polynomial where
  /// the quantity's rate changes sign from + to -. So the extrema are those of the computed
  /// solution, whatever the output grid, and never past the event that ends a run.
  bool track_step(double t0, double t1);
  /// Updates the summary's extrema with one point: foot rise, CoG apex (and in the air its
  /// apex), and in contact the peak contact force and friction ratio.
  void track(const Probe& p);

  const Scenario& sc_;
  const SimulateOptions opts_;
  Model model_;
  Data data_;
  ControllerOutput ctl_;
  /// The controller of the current segment's command: constant between phase changes and pulse
  /// edges, which are CVODE stop times, so a step ending on an edge still sees the segment's own
  /// command.
  ControllerPlan plan_;
  Vec15 U_, W_;  ///< the state evaluate() saw, with X_1 and V_1 from the pin in contact
  std::array<Eigen::Matrix4d, 3> E4inv_;
  Simulator::Workspace& ws_;
  /// The exact Jacobian's AD workspace (the workspace's; null unless integrator.jacobian =
  /// exact) and result.
  ClosedLoopJacobianWorkspace<kN>* jws_ = nullptr;
  ClosedLoopJacobian<kN> jac_closed_loop_;
  double weight_ = 0;

  Phase phase_ = Phase::squat;
  double t_energise_ = 0, t_pulse_end_ = -1;
  bool energised_ = false;
  int n_roots_ = 0;
  bool stop_requested_ = false;
  std::string cvode_message_;
  Probe last_probe_;      ///< at the last CVODE return (or the phase's start)
  Probe step_end_probe_;  ///< root_cb's at the last step's end
  bool step_end_valid_ = false;
  int touchdown_point_ = -1;  ///< the chain point of a touchdown root
  /// Added to each point's height in its touchdown root: kOnGround for a point that started the
  /// phase on the ground and has not yet risen above kOnGround, else 0.
  std::array<double, kN + 1> ground_margin_{};
  double com_liftoff_z_ = 0;            ///< CoG height at lift-off, m
  std::optional<double> com_apex_air_;  ///< highest CoG in the air, m
  std::string inconsistency_;           ///< release()'s sentence when the toe cannot lift off

  // The workspace's (see Simulator::Workspace).
  void* ground_mem_ = nullptr;  ///< CVODE in contact (the squat and the push-off)
  void* air_mem_ = nullptr;     ///< CVODE in the air: ground_mem_ unless the method is adams_bdf
  void* mem_ = nullptr;         ///< the phase's: ground_mem_ or air_mem_
  N_Vector y_ = nullptr;
  N_Vector dky_ = nullptr;  ///< the last step's derivative (contact_step_end)
  long next_output_ = 0;

  JumpResult& result_;
  double foot_z0_ = 0, pz0_ = 0;
  bool tracked_ = false;   ///< whether track() ran yet
  bool recorded_ = false;  ///< whether record() ran yet; then the last record's time and phase:
  double last_t_ = 0;
  Phase last_phase_ = Phase::squat;
  Eigen::Vector3d last_com_v_ = Eigen::Vector3d::Zero();
  double last_com_z_ = 0;
};

std::string JumpRun::where(double t) const {
  std::ostringstream os;
  os << "at t = " << t << " s in phase " << to_string(phase_);
  return os.str();
}

ControllerCommand JumpRun::command(Phase p, double t) const {
  const auto& c = sc_.control;
  ControllerCommand cmd = phase_command(sc_, p);
  const auto type = sc_.energise.type;
  const bool pulse = type == EnergiseType::pulse_link || type == EnergiseType::pulse_joint;
  if (pulse && energised_ && t < t_pulse_end_) {
    const int P = c.muscles.pairs();
    cmd.feedforward = PairTorques::Zero(3, P);
    const Eigen::Vector4d u = type == EnergiseType::pulse_joint
                                  ? Eigen::Vector4d(sc_.energise.values)
                                  : Eigen::Vector4d(E4inv_[kPitch] * sc_.energise.values);
    cmd.feedforward.row(kPitch).head<kN>() = u.transpose();
  }
  return cmd;
}

bool JumpRun::evaluate(const double* y, bool accelerations) {
  get_state(y, U_, W_);
  if (contact()) {
    pin_toe(model_, U_, W_);
    closed_loop_dynamics(model_, data_, plan_, U_, W_, Contact::pinned, ctl_);
  } else {
    // The flight dynamics do not depend on X_1 and V_1 (translations and Galilean boosts):
    // evaluate at X_1 = V_1 = 0, then place the body at its CoG.
    U_.head<3>().setZero();
    W_.head<3>().setZero();
    if (accelerations) {
      closed_loop_dynamics(model_, data_, plan_, U_, W_, Contact::flight, ctl_);
    } else {
      forward_kinematics(model_, data_, U_, W_);
      controller_torques(model_, data_, plan_, U_, W_, ctl_);
      data_.Gamma1.setZero();
    }
    place_at_com(y);
    if (!accelerations) return ctl_.N.allFinite();
  }
  return data_.Wdot.allFinite() && data_.Gamma1.allFinite() && ctl_.N.allFinite();
}

void JumpRun::place_at_com(const double* y) {
  const Eigen::Vector3d x1 =
      Eigen::Map<const Eigen::Vector3d>(y + kX1) - center_of_mass(model_, data_);
  const Eigen::Vector3d v1 =
      Eigen::Map<const Eigen::Vector3d>(y + kV1) - com_velocity(model_, data_);
  U_.head<3>() = x1;
  W_.head<3>() = v1;
  for (int i = 0; i < kN; ++i) {
    data_.X[i] += x1;
    data_.V[i] += v1;
  }
}

void JumpRun::flight_positions(const double* y) {
  get_state(y, U_, W_);
  U_.head<3>().setZero();
  W_.head<3>().setZero();
  position_kinematics(model_, data_, U_, W_);
  place_at_com(y);
}

bool JumpRun::contact_step_end(double t, const double* y) {
  double tn = 0;
  if (CVodeGetCurrentTime(mem_, &tn) != CV_SUCCESS || t != tn) return false;
  get_state(y, U_, W_);
  pin_toe(model_, U_, W_);
  position_kinematics(model_, data_, U_, W_);
  if (CVodeGetDky(mem_, t, 1, dky_) != CV_SUCCESS) return false;
  data_.Gamma1 = Eigen::Map<const Eigen::Vector3d>(N_VGetArrayPointer(dky_) + kImpulse) -
                 model_.total_mass() * model_.gravity;
  return data_.Gamma1.allFinite();
}

void JumpRun::read_state(const double* y, Vec15& U, Vec15& W) {
  if (contact()) {
    get_state(y, U, W);
    return;
  }
  flight_positions(y);
  U = U_;
  W = W_;
}

void JumpRun::write_state(const Vec15& U, const Vec15& W, double* y) {
  put_state(U, W, y);
  if (contact()) return;
  position_kinematics(model_, data_, U, W);
  Eigen::Map<Eigen::Vector3d>(y + kX1) = center_of_mass(model_, data_);
  Eigen::Map<Eigen::Vector3d>(y + kV1) = com_velocity(model_, data_);
}

SALTUS_DISPATCH int JumpRun::rhs_cb(double /*t*/, N_Vector y, N_Vector ydot, void* self) {
  auto* run = static_cast<JumpRun*>(self);
  const double* yv = N_VGetArrayPointer(y);
  double* dv = N_VGetArrayPointer(ydot);
  if (!run->evaluate(yv)) return 1;  // recoverable: CVODE retries with a smaller step
  const Vec15 &U = run->U_, &W = run->W_;
  put_state(configuration_rates(run->data_, W), run->data_.Wdot, dv);
  if (!run->contact())  // the CoG: d/dt (c, v_c) = (v_c, g)
    for (int k = 0; k < 3; ++k) {
      dv[kX1 + k] = yv[kV1 + k];
      dv[kV1 + k] = run->model_.gravity(k);
    }
  double power = 0;
  for (int i = 0; i < kN; ++i) power += run->data_.omega[i].dot(run->ctl_.N.col(i));
  dv[kWork] = power;
  const Eigen::Vector3d net =
      run->contact()
          ? Eigen::Vector3d(run->data_.Gamma1 + run->model_.total_mass() * run->model_.gravity)
          : Eigen::Vector3d::Zero();
  Eigen::Map<Eigen::Vector3d>(dv + kImpulse) = net;
  return std::isfinite(power) && U.allFinite() ? 0 : 1;
}

SALTUS_DISPATCH int JumpRun::root_cb(double t, N_Vector y, double* g, void* self) {
  auto* run = static_cast<JumpRun*>(self);
  const double* yv = N_VGetArrayPointer(y);
  bool step_end = true;
  if (run->contact()) {
    // The contact force: at a step's end from the step's polynomial, elsewhere (in a root
    // search) from the dynamics, so that a root is where the dynamics' force crosses.
    step_end = run->contact_step_end(t, yv);
    if (!step_end && !run->evaluate(yv)) return 1;
  } else {
    run->flight_positions(yv);  // in the air every root function needs only these
    double tn = 0;
    step_end = CVodeGetCurrentTime(run->mem_, &tn) == CV_SUCCESS && t == tn;
  }
  const auto& d = run->data_;
  const Eigen::Vector3d com = center_of_mass(run->model_, d);
  // CVODE evaluates the roots first at every step's end: keep what the extrema need there.
  run->step_end_valid_ = step_end;
  if (step_end) run->step_end_probe_ = run->probe_evaluated(t);
  g[kRootFallCoG] = com.z() - run->sc_.fall.com_below;
  g[kRootFallTrunk] = d.X[kN - 1].z() - run->sc_.fall.trunk_below;
  double regular = 1.0;
  for (int i = 0; i < kN; ++i) regular = std::min(regular, std::abs(d.trig[i].cr));
  g[kRootSingular] = regular - kMinRegularity;
  if (run->contact()) {
    const double gz = d.Gamma1.z(), gh = d.Gamma1.head<2>().norm();
    g[kRootLiftoff] = gz;
    const auto& mu = run->sc_.friction.mu;
    g[kRootFriction] = mu ? *mu * gz - gh : gz - gh;  // slip, or where |Gamma_h|/Gamma_z passes 1
    g[kRootLoad] = gz - kFrictionWindow * run->weight_;
    for (int k = 1; k <= kN; ++k)
      g[kRootContactPoints + k - 1] = chain_point(run->model_, d, k).z() + run->ground_margin_[k];
  } else {
    g[kRootApex] = com_velocity(run->model_, d).z();
    for (int k = 0; k <= kN; ++k)
      g[kRootFlightPoints + k] = chain_point(run->model_, d, k).z() + run->ground_margin_[k];
  }
  return 0;
}

/// df/dy of the whole CVODE state: the closed loop's [U; W] block by automatic differentiation,
/// and the rows of the two integrals, power = sum_i Omega_i . N_i and Gamma_1 + m g in contact,
/// from the same pass (nothing depends on the integrals, so their columns are zero).
SALTUS_DISPATCH int JumpRun::jac_cb(double /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix J,
                                    void* self, N_Vector, N_Vector, N_Vector) {
  auto* run = static_cast<JumpRun*>(self);
  const double* yv = N_VGetArrayPointer(y);
  Vec15 U, W;
  get_state(yv, U, W);
  auto& ws = *run->jws_;
  const Contact contact = run->contact() ? Contact::pinned : Contact::flight;
  closed_loop_jacobian(ws, run->plan_, U, W, contact, run->jac_closed_loop_);
  Eigen::Map<Eigen::Matrix<double, kStates, kStates>> Jm(SUNDenseMatrix_Data(J));
  Jm.setZero();
  for (int c = 0; c < 2 * kDof; ++c)
    for (int r = 0; r < 2 * kDof; ++r)
      Jm(state_index(r), state_index(c)) = run->jac_closed_loop_(r, c);
  // In the air the X_1 and V_1 slots hold the CoG: d/dt (c, v_c) = (v_c, g), whose Jacobian rows
  // are [0 I] (as for X_1) and zero; nothing depends on c or v_c (their columns are zero).
  if (contact == Contact::flight) Jm.block<3, kStates>(kV1, 0).setZero();
  // Gradients over the AD variables: the angles U(3..) then the rates W(3..).
  using Grad = ClosedLoopJacobianWorkspace<kN>::Gradient;
  constexpr int V = 3 * kN;
  auto put_row = [&](int row, const Grad& g) {
    Jm.block<1, V>(row, kAngles) = g.head<V>().transpose();
    Jm.block<1, V>(row, kRates) = g.tail<V>().transpose();
  };
  // The power as rhs_cb computes it, in the AD scalar.
  ClosedLoopJacobianWorkspace<kN>::AD power(0.0, Grad::Zero());
  for (int i = 0; i < kN; ++i) power += ws.data.omega[i].dot(ws.out.N.col(i));
  put_row(kWork, power.derivatives());
  if (contact == Contact::pinned)
    for (int a = 0; a < 3; ++a) put_row(kImpulse + a, ws.data.Gamma1(a).derivatives());
  return ws.f.allFinite() && Jm.allFinite() ? 0 : 1;
}

void JumpRun::err_cb(int /*code*/, const char* /*module*/, const char* fn, char* msg, void* self) {
  auto* run = static_cast<JumpRun*>(self);
  run->cvode_message_ = std::string(fn) + ": " + msg;
}

void JumpRun::init_cvode() {
  y_ = ws_.y;
  dky_ = ws_.dky;
  N_VConst(0.0, y_);  // every run starts its integrals (work, contact impulse) at zero
  if (sc_.integrator.jacobian == JacobianKind::exact) {
    if (ws_.jws)
      ws_.jws->set_model(model_);
    else
      ws_.jws = std::make_unique<ClosedLoopJacobianWorkspace<kN>>(model_);
    jws_ = ws_.jws.get();
  }
  const IntegratorMethod m = sc_.integrator.method;
  ground_mem_ = cvode(m == IntegratorMethod::bdf ? CV_BDF : CV_ADAMS);
  // The air's memory is set up at the first lift-off.
  air_mem_ = m == IntegratorMethod::adams_bdf ? nullptr : ground_mem_;
  mem_ = ground_mem_;
}

void* JumpRun::cvode(int lmm) {
  void*& mem = lmm == CV_BDF ? ws_.bdf : ws_.adams;
  auto check = [&](int flag, const char* what) {
    if (flag != CV_SUCCESS)
      throw std::runtime_error(std::string("CVODE ") + what + ": " + flag_name(flag));
  };
  if (!mem) {
    void* made = CVodeCreate(lmm, ws_.ctx);
    if (!made) throw std::runtime_error("CVODE: out of memory");
    int flag = CVodeInit(made, rhs_cb, 0.0, y_);
    if (flag == CV_SUCCESS) flag = CVodeSetLinearSolver(made, ws_.ls, ws_.jac);
    if (flag == CV_SUCCESS) flag = CVodeSetMaxHnilWarns(made, -1);
    if (flag != CV_SUCCESS) {
      CVodeFree(&made);
      check(flag, "set-up");
    }
    mem = made;
  }
  check(CVodeSetUserData(mem, this), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(mem, err_cb, this), "CVodeSetErrHandlerFn");
  check(CVodeSStolerances(mem, sc_.integrator.rtol, sc_.integrator.atol), "CVodeSStolerances");
  // Without a function CVODE's difference quotients.
  check(CVodeSetJacFn(mem, jws_ ? jac_cb : nullptr), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem, sc_.integrator.max_steps), "CVodeSetMaxNumSteps");
  // 0: no bound.
  check(CVodeSetMaxStep(mem, sc_.integrator.max_step), "CVodeSetMaxStep");
  return mem;
}

void JumpRun::collect_stats() {
  PhaseStats s;
  long nfe = 0, nfels = 0;
  const int flags[] = {CVodeGetNumSteps(mem_, &s.steps),
                       CVodeGetNumRhsEvals(mem_, &nfe),
                       CVodeGetNumLinRhsEvals(mem_, &nfels),
                       CVodeGetNumGEvals(mem_, &s.root_evals),
                       CVodeGetNumJacEvals(mem_, &s.jac_evals),
                       CVodeGetNumErrTestFails(mem_, &s.error_test_failures),
                       CVodeGetNumNonlinSolvConvFails(mem_, &s.nonlinear_failures)};
  for (int flag : flags)
    if (flag != CV_SUCCESS)
      throw std::runtime_error(std::string("CVODE statistics: ") + flag_name(flag));
  // CVodeReInit zeroes the integrator's counters, but the linear solver's (Jacobians, difference
  // quotients) are zeroed only at the first step after it: a phase that took none (a squat of
  // duration 0) would report its memory's previous phase's.
  if (nfe == 0) s.jac_evals = nfels = 0;
  s.rhs_evals = nfe + nfels;
  result_.summary.phase_stats[static_cast<int>(phase_)] += s;
  result_.summary.stats += s;
}

/// (Re)starts CVODE at t from the current y_ in phase p: the right-hand side changes at every
/// phase boundary and pulse edge, so the integrator never steps across one.
void JumpRun::enter_phase(Phase p, double t) {
  if (phase_ != p || t > 0) collect_stats();
  // In contact X_1 and V_1 follow from the pin; make the stored state say so before and after.
  double* y = N_VGetArrayPointer(y_);
  Vec15 U, W;
  read_state(y, U, W);
  if (contact()) pin_toe(model_, U, W);
  phase_ = p;
  if (contact()) pin_toe(model_, U, W);
  write_state(U, W, y);
  plan_.build(sc_.control.muscles, command(t));
  if (!contact() && !air_mem_) air_mem_ = cvode(CV_BDF);
  mem_ = contact() ? ground_mem_ : air_mem_;
  int flag = CVodeReInit(mem_, t, y_);
  if (flag == CV_SUCCESS) {
    n_roots_ = contact() ? kRootsContact : kRootsFlight;
    flag = CVodeRootInit(mem_, n_roots_, root_cb);
  }
  if (flag == CV_SUCCESS) {
    int dirs[kMaxRoots];
    std::fill(dirs, dirs + kMaxRoots, -1);
    flag = CVodeSetRootDirection(mem_, dirs);
  }
  if (flag != CV_SUCCESS) {
    fail(flag, t);
    return;
  }
  // The extrema's first point of the phase: the state it starts from; and the points that start
  // it on the ground.
  if (!evaluate(y)) return;
  last_probe_ = probe_evaluated(t);
  for (int k = 0; k <= kN; ++k)
    ground_margin_[k] = std::abs(last_probe_.point_z[k]) <= kOnGround ? kOnGround : 0.0;
}

void JumpRun::fail(int flag, double t) {
  auto& s = result_.summary;
  s.status = Status::error;
  std::ostringstream os;
  os << "CVODE " << flag_name(flag) << " " << where(t);
  if (!cvode_message_.empty()) os << " (" << cvode_message_ << ")";
  s.message = os.str();
  stop_requested_ = true;
}

bool JumpRun::record_once(double t) {
  if (!recorded_at(t)) return record(t);
  return evaluate(N_VGetArrayPointer(y_));
}

void JumpRun::fail_nonfinite(double t) {
  auto& s = result_.summary;
  s.status = Status::error;
  s.message = "the state or the dynamics became non-finite (NaN or Inf) " + where(t);
  stop_requested_ = true;
}

/// Whether the friction ratio is reported at vertical force gz: the window's end is a root,
/// found where Gamma_z has just crossed, so allow for that.
bool in_friction_window(double gz, double weight) {
  return gz >= (1 - 1e-6) * kFrictionWindow * weight;
}

/// |Gamma_h| / Gamma_z and its rate along the polynomial.
std::pair<double, double> friction_ratio(const Probe& p) {
  const double gh = p.gamma.head<2>().norm(), gz = p.gamma.z();
  const double gh_rate = gh > 0 ? p.gamma.head<2>().dot(p.gamma_rate.head<2>()) / gh : 0.0;
  return {gh / gz, (gh_rate * gz - gh * p.gamma_rate.z()) / (gz * gz)};
}

Probe JumpRun::probe_evaluated(double t) const {
  Probe p;
  p.t = t;
  p.com_z = center_of_mass(model_, data_).z();
  p.com_vz = com_velocity(model_, data_).z();
  p.foot_z = U_(2);
  p.foot_vz = W_(2);
  for (int k = 0; k <= kN; ++k) p.point_z[k] = chain_point(model_, data_, k).z();
  p.contact = contact();
  p.gamma = data_.Gamma1;
  return p;
}

bool JumpRun::probe_polynomial(double t, Probe& p) {
  if (CVodeGetDky(mem_, t, 0, ws_.sample) != CV_SUCCESS) return false;
  const double* y = N_VGetArrayPointer(ws_.sample);
  if (contact()) {
    get_state(y, U_, W_);
    pin_toe(model_, U_, W_);
    position_kinematics(model_, data_, U_, W_);
  } else {
    flight_positions(y);
  }
  p = probe_evaluated(t);
  return !contact() || polynomial_force(t, p);
}

bool JumpRun::polynomial_force(double t, Probe& p) {
  // Gamma_1 and its rate: the polynomial's first and second derivatives of the contact impulse,
  // whose rate is Gamma_1 + m g. The second needs a polynomial of order 2 or more.
  if (CVodeGetDky(mem_, t, 1, dky_) != CV_SUCCESS) return false;
  p.gamma = Eigen::Map<const Eigen::Vector3d>(N_VGetArrayPointer(dky_) + kImpulse) -
            model_.total_mass() * model_.gravity;
  int order = 0;
  p.has_rate = CVodeGetLastOrder(mem_, &order) == CV_SUCCESS && order >= 2 &&
               CVodeGetDky(mem_, t, 2, dky_) == CV_SUCCESS;
  if (p.has_rate)
    p.gamma_rate = Eigen::Map<const Eigen::Vector3d>(N_VGetArrayPointer(dky_) + kImpulse);
  return true;
}

bool JumpRun::track_step(double t0, double t1) {
  // The end: root_cb's probe when the return is the step's end, else from the polynomial.
  Probe end;
  if (step_end_valid_ && step_end_probe_.t == t1) {
    end = step_end_probe_;
    if (contact() && !polynomial_force(t1, end)) return false;
  } else if (!probe_polynomial(t1, end)) {
    return false;
  }
  // In contact, Gamma_1 and its rate at t0 along this step's polynomial.
  Probe start = last_probe_;
  if (contact() && !polynomial_force(t0, start)) return false;
  track(end);
  for (int k = 0; k <= kN; ++k)
    if (end.point_z[k] > kOnGround) ground_margin_[k] = 0;
  // Each quantity's maximum inside the step, where its rate turns from + to -.
  using Rate = double (*)(const Probe&);
  std::array<Rate, 6> rates{};
  int n_rates = 0;
  rates[n_rates++] = [](const Probe& p) { return p.com_vz; };
  rates[n_rates++] = [](const Probe& p) { return p.foot_vz; };
  if (contact() && start.has_rate && end.has_rate) {
    rates[n_rates++] = [](const Probe& p) {
      return p.gamma.x() < 0 ? -p.gamma_rate.x() : p.gamma_rate.x();
    };
    rates[n_rates++] = [](const Probe& p) {
      return p.gamma.y() < 0 ? -p.gamma_rate.y() : p.gamma_rate.y();
    };
    rates[n_rates++] = [](const Probe& p) { return p.gamma_rate.z(); };
    if (in_friction_window(start.gamma.z(), weight_) && in_friction_window(end.gamma.z(), weight_))
      rates[n_rates++] = [](const Probe& p) { return friction_ratio(p).second; };
  }
  bool ok = true;
  for (int i = 0; i < n_rates; ++i) {
    const Rate rate = rates[i];
    const double r0 = rate(start), r1 = rate(end);
    if (!(r0 > 0 && r1 < 0)) continue;
    auto rate_at = [&](double t) {
      Probe p;
      ok = ok && probe_polynomial(t, p);
      if (!ok) return 0.0;
      track(p);
      return rate(p);
    };
    locate_zero(t0, r0, t1, r1, rate_at);
  }
  last_probe_ = end;
  return ok;
}

void JumpRun::track(const Probe& p) {
  auto& s = result_.summary;
  s.foot_rise = std::max(s.foot_rise, p.foot_z - foot_z0_);
  s.com_apex = tracked_ ? std::max(s.com_apex, p.com_z) : p.com_z;
  tracked_ = true;
  if (!p.contact) {
    com_apex_air_ = com_apex_air_ ? std::max(*com_apex_air_, p.com_z) : p.com_z;
    return;
  }
  s.peak_contact_force = s.peak_contact_force.cwiseMax(p.gamma.cwiseAbs());
  if (!in_friction_window(p.gamma.z(), weight_)) return;
  const double ratio = p.gamma.head<2>().norm() / p.gamma.z();
  s.max_friction_ratio = std::max(s.max_friction_ratio, ratio);
  if (ratio > 1 && !s.friction_ratio_above_1_time) s.friction_ratio_above_1_time = p.t;
}

SALTUS_DISPATCH bool JumpRun::record(double t, const double* y) {
  // An event's sample (the integrator's state) counts in the extrema; a grid sample, between
  // the steps' ends, does not: track_step() takes the maxima inside the steps.
  const bool event = !y;
  if (!y) y = N_VGetArrayPointer(y_);
  if (!evaluate(y, /*accelerations=*/false) ||
      !Eigen::Map<const Eigen::Matrix<double, kStates, 1>>(y).allFinite()) {
    fail_nonfinite(t);
    return false;
  }
  const Eigen::Vector3d com = center_of_mass(model_, data_), com_v = com_velocity(model_, data_);
  if (!recorded_) pz0_ = linear_momentum(model_, data_).z();
  recorded_ = true;
  last_t_ = t;
  last_phase_ = phase_;
  last_com_v_ = com_v;
  last_com_z_ = com.z();
  if (event) track(probe_evaluated(t));
  result_.summary.final_time = t;
  if (!opts_.trajectory) return true;

  Sample smp;
  smp.t = t;
  smp.phase = phase_;
  smp.U = U_;
  smp.W = W_;
  smp.gamma1 = data_.Gamma1;
  smp.com = com;
  smp.com_v = com_v;
  smp.kinetic = kinetic_energy(model_, data_);
  smp.potential = potential_energy(model_, data_);
  smp.work = y[kWork];
  smp.link_torque = ctl_.N;
  // Nc is not a pair torque: attribute its pitch part to the single-joint pairs.
  smp.u_pitch = ctl_.u.row(kPitch).transpose();
  const Eigen::Vector4d nc_pairs = E4inv_[kPitch] * ctl_.Nc.row(kPitch).transpose();
  smp.u_pitch.head<kN>() += nc_pairs;
  smp.joint_torque_pitch = E4inv_[kPitch] * ctl_.N.row(kPitch).transpose();
  smp.external_torque = ctl_.external_torque;
  for (int k = 0; k <= kN; ++k) smp.points[k] = chain_point(model_, data_, k);
  result_.trajectory.push_back(std::move(smp));
  return true;
}

void JumpRun::energise(double t) {
  energised_ = true;
  auto& s = result_.summary;
  s.energise_time = t;
  double* y = N_VGetArrayPointer(y_);
  Vec15 U, W;
  get_state(y, U, W);
  const auto type = sc_.energise.type;
  if (type == EnergiseType::impulse_rates || type == EnergiseType::impulse_torques) {
    forward_kinematics(model_, data_, U, W);
    const double ke_minus = kinetic_energy(model_, data_);
    ImpulseTpl<double, kN> imp;
    if (type == EnergiseType::impulse_rates) {
      Eigen::Matrix<double, 12, 1> omega = W.tail<12>();
      for (int i = 0; i < kN; ++i) omega(3 * i + kPitch) = sc_.energise.values(i);
      imp = impulse_from_rates(model_, data_, U, Vec15(W), omega);
    } else {
      LinkTorques<double, kN> Nd = LinkTorques<double, kN>::Zero();
      Nd.row(kPitch) = sc_.energise.values.transpose();
      imp = impulse_from_torques(model_, data_, U, Vec15(W), Nd);
    }
    W = imp.W_plus;
    put_state(U, W, y);
    forward_kinematics(model_, data_, U, W);
    ImpulseReport rep;
    rep.gamma_d = imp.Gamma_d;
    rep.nd_pitch = imp.Nd.row(kPitch).transpose();
    rep.v1 = W.head<3>();
    for (int i = 0; i < kN; ++i) rep.pitch_rates(i) = W(3 + 3 * i + kPitch);
    rep.energy = kinetic_energy(model_, data_) - ke_minus;
    y[kWork] += rep.energy;  // the impulsive torques do this work
    Eigen::Map<Eigen::Vector3d>(y + kImpulse) += imp.Gamma_d;
    s.impulse = rep;
  } else if (type == EnergiseType::pulse_link || type == EnergiseType::pulse_joint) {
    t_pulse_end_ = t + sc_.energise.width;
    s.pulse_end_time = t_pulse_end_;
  }
}

/// Integrates the current phase up to t_target (a CVODE stop time). With a trajectory CVODE
/// takes one step a call and the output grid's samples come from each step's polynomial, so
/// that the grid's times are neither CVODE returns nor root checks.
Event JumpRun::advance(double t_target) {
  auto& s = result_.summary;
  int flag = CVodeSetStopTime(mem_, t_target);
  if (flag != CV_SUCCESS) {
    fail(flag, t_target);
    return Event::failed;
  }
  double t = s.final_time;  // the integrator's: every return ends in a sample at its time
  while (true) {
    if (t < t_target) {
      cvode_message_.clear();
      const double t_before = t;
      flag = CVode(mem_, t_target, y_, &t, CV_ONE_STEP);
      if (flag < 0) {
        fail(flag, t);
        return Event::failed;
      }
      if (!track_step(t_before, t)) {
        fail_nonfinite(t);
        return Event::failed;
      }
    } else {
      flag = CV_TSTOP_RETURN;
    }
    if (flag == CV_ROOT_RETURN) {
      int found[kMaxRoots] = {};
      flag = CVodeGetRootInfo(mem_, found);
      if (flag != CV_SUCCESS) {
        fail(flag, t);
        return Event::failed;
      }
      if (!record_grid(t, /*through=*/false) || !record(t)) return Event::failed;
      if (found[kRootSingular]) return Event::singular;
      if (found[kRootFallCoG] || found[kRootFallTrunk]) return Event::fall;
      const int first_point = contact() ? 1 : 0;
      const int point_roots = contact() ? kRootContactPoints : kRootFlightPoints;
      // A point reaching the ground from above; a root where it is rising is the integration's
      // error about a point that has just left the ground, not an arrival.
      for (int k = first_point; k <= kN; ++k)
        if (found[point_roots + k - first_point] &&
            chain_point_velocity(model_, data_, k).z() < 0) {
          report_touchdown(k, t);
          return Event::touchdown;
        }
      if (contact()) {
        if (found[kRootLiftoff]) return release(t);
        if (found[kRootFriction]) {
          if (sc_.friction.mu) return Event::slip;
          if (!s.friction_ratio_above_1_time && in_friction_window(data_.Gamma1.z(), weight_))
            s.friction_ratio_above_1_time = t;
        }
      } else if (found[kRootApex]) {
        if (!s.apex_time) s.apex_time = t;
        if (sc_.stop.at == StopAt::apex) return Event::apex;
      }
      continue;
    }
    const bool reached = flag == CV_TSTOP_RETURN || t >= t_target;
    if (!record_grid(t, /*through=*/!reached)) return Event::failed;
    if (reached) return record_once(t) ? Event::reached : Event::failed;
    // One step a call: CVODE's step limit (per call) is the run's, per phase.
    long steps = 0;
    if (CVodeGetNumSteps(mem_, &steps) == CV_SUCCESS && steps >= sc_.integrator.max_steps) {
      cvode_message_ = std::to_string(steps) + " steps taken in the phase (integrator.max_steps)";
      fail(CV_TOO_MUCH_WORK, t);
      return Event::failed;
    }
  }
}

bool JumpRun::record_grid(double t, bool through) {
  if (!opts_.trajectory) return true;
  const double h = sc_.integrator.output_step;
  while (true) {
    const double tg = static_cast<double>(next_output_) * h;
    if (tg > t || (tg == t && !through)) {
      if (tg == t) ++next_output_;  // the caller records t
      return true;
    }
    ++next_output_;
    if (recorded_at(tg)) continue;
    const int flag = CVodeGetDky(mem_, tg, 0, ws_.sample);
    if (flag != CV_SUCCESS) {
      fail(flag, tg);
      return false;
    }
    if (!record(tg, N_VGetArrayPointer(ws_.sample))) return false;
  }
}

Event JumpRun::start_segment(double t, bool new_sample) {
  if (stop_requested_) return Event::failed;
  if (!(new_sample ? record(t) : record_once(t))) return Event::failed;
  if (last_com_z_ < sc_.fall.com_below || data_.X[kN - 1].z() < sc_.fall.trunk_below)
    return Event::fall;
  if (!contact()) return Event::reached;
  const double gz = data_.Gamma1.z(), gh = data_.Gamma1.head<2>().norm();
  if (gz <= 0.0) return release(t);
  if (sc_.friction.mu && gh > *sc_.friction.mu * gz) return Event::slip;
  return Event::reached;
}

Event JumpRun::release(double t) {
  // The contact state at t, then the same state with the toe free under the airborne command.
  Vec15 U, W;
  get_state(N_VGetArrayPointer(y_), U, W);
  pin_toe(model_, U, W);
  forward_kinematics(model_, data_, U, W);
  const Eigen::Vector3d gamma = data_.Gamma1;
  const ControllerPlan air(sc_.control.muscles, command(Phase::airborne, t));
  ControllerOutput out;
  closed_loop_dynamics(model_, data_, air, U, W, Contact::flight, out);
  const double toe_az = toe_acceleration(model_, data_).z();
  if (toe_az >= 0.0) return Event::liftoff;
  char numbers[160];
  std::snprintf(numbers, sizeof numbers,
                " with %.1f N of horizontal force still on the pinned toe; freed, the toe would "
                "accelerate into the ground at %.1f m/s^2",
                gamma.head<2>().norm(), -toe_az);
  std::ostringstream os;
  os << "the vertical contact force reached zero " << where(t) << numbers
     << ", so it cannot lift off: it must slide, which the pinned toe cannot (friction.mu ends "
        "the contact where the toe would start to slide)";
  inconsistency_ = os.str();
  return Event::inconsistent;
}

void JumpRun::report_touchdown(int k, double t) {
  touchdown_point_ = k;
  TouchdownReport td;
  td.time = t;
  td.point = kPointNames[k];
  td.position = chain_point(model_, data_, k);
  td.velocity = chain_point_velocity(model_, data_, k);
  td.U = U_;
  td.W = W_;
  result_.summary.touchdown = td;
}

void JumpRun::close_momentum_balance() {
  auto& s = result_.summary;
  s.contact_impulse_z = N_VGetArrayPointer(y_)[kImpulse + 2];
  s.momentum_gain_z = model_.total_mass() * last_com_v_.z() - pz0_;
}

void JumpRun::run() {
  init_cvode();
  if (opts_.trajectory) {
    const double samples = sc_.stop.time / sc_.integrator.output_step + 16;
    result_.trajectory.reserve(static_cast<std::size_t>(std::min(samples, 65536.0)));
  }
  auto& s = result_.summary;
  // Initial state: the squat posture with the toe pinned.
  double* y = N_VGetArrayPointer(y_);
  {
    Vec15 U = pinned_posture<kN>(model_, sc_.squat.angles()), W = Vec15::Zero();
    for (int i = 0; i < kN; ++i) W.segment<3>(3 + 3 * i) = sc_.squat.omega.col(i);
    pin_toe(model_, U, W);
    put_state(U, W, y);
    foot_z0_ = U(2);
  }
  const double t_end = sc_.stop.time;
  t_energise_ = std::min(sc_.squat.duration, t_end);
  phase_ = Phase::squat;
  enter_phase(Phase::squat, 0.0);
  next_output_ = 1;

  // The squat, then the energising at its end.
  Event ev = start_segment(0.0, false);
  if (ev == Event::reached && t_energise_ > 0) ev = advance(t_energise_);
  double t = s.final_time;
  if (ev == Event::reached && t < t_end) {
    energise(t);
    enter_phase(Phase::liftoff, t);
    ev = start_segment(t, false);
  }
  // Each phase up to its end event, with pulse edges as stop times: the integrator restarts
  // across the discontinuity, and the edge is sampled on both sides.
  auto integrate_phase = [&] {
    while (ev == Event::reached && t < t_end && !stop_requested_) {
      const double edge = (t_pulse_end_ > t && t_pulse_end_ < t_end) ? t_pulse_end_ : t_end;
      ev = advance(edge);
      t = s.final_time;
      if (ev == Event::reached && t < t_end) {
        enter_phase(phase_, t);
        ev = start_segment(t, /*new_sample=*/true);
      }
    }
  };
  integrate_phase();
  close_momentum_balance();
  if (ev == Event::liftoff) {
    t = s.final_time;
    s.liftoff_time = t;
    s.com_takeoff_velocity = last_com_v_;
    com_liftoff_z_ = last_com_z_;
    enter_phase(Phase::airborne, t);
    ev = start_segment(t, false);
    integrate_phase();
  }
  collect_stats();
  finish(ev);
}

void JumpRun::finish(Event ev) {
  auto& s = result_.summary;
  if (s.liftoff_time) {
    s.flight_time = (s.touchdown ? s.touchdown->time : s.final_time) - *s.liftoff_time;
    if (com_apex_air_) s.takeoff_rise = *com_apex_air_ - com_liftoff_z_;
  }
  s.jump_height = s.com_apex - standing_com_height(model_);
  if (s.status == Status::error) return;
  switch (ev) {
    case Event::apex:
      s.status = Status::apex;
      s.message = "apex reached " + where(s.final_time);
      break;
    case Event::slip:
      s.status = Status::slip;
      s.message = "the contact force left the friction cone " + where(s.final_time);
      break;
    case Event::fall:
      s.status = Status::fall;
      s.message = "the body fell below the bound " + where(s.final_time);
      break;
    case Event::touchdown:
      s.status = Status::touchdown;
      s.message = std::string("the ") + kPointNames[touchdown_point_] + " reached the ground " +
                  where(s.final_time);
      break;
    case Event::inconsistent:
      s.status = Status::contact_inconsistent;
      s.message = inconsistency_;
      break;
    case Event::singular:
      s.status = Status::error;
      s.message =
          "a body's roll came within |cos roll| < 0.01 of +-pi/2, the singularity of "
          "the angle convention, " +
          where(s.final_time);
      break;
    default:
      if (phase_ == Phase::airborne) {
        s.status = Status::end;
        s.message = "end time reached in the air";
      } else {
        s.status = Status::no_liftoff;
        s.message = "end time reached without lift-off";
      }
  }
}

template <typename Derived>
void require_finite(const Eigen::MatrixBase<Derived>& v, const char* key) {
  if (!v.allFinite()) throw ScenarioValueError(std::string(key) + ": must be finite");
}

void require(bool ok, const char* key, const char* rule) {
  if (!ok) throw ScenarioValueError(std::string(key) + ": " + rule);
}

}  // namespace

std::vector<std::string> validate(const Scenario& sc) {
  std::vector<std::string> warnings = validate(sc.model);
  require_finite(sc.squat.pitch, "squat.pitch");
  require_finite(sc.squat.roll, "squat.roll");
  require_finite(sc.squat.yaw, "squat.yaw");
  require_finite(sc.squat.omega, "squat.omega");
  require((sc.squat.roll.array().cos().abs() > kMinRegularity).all(), "squat.roll",
          "must keep |roll| away from pi/2 (the angle convention's singularity)");
  require(sc.squat.duration >= 0 && std::isfinite(sc.squat.duration), "squat.duration",
          "must be finite and >= 0 s");
  const std::string below = squat_below_ground(sc);
  require(below.empty(), "squat", below.c_str());
  require_finite(sc.energise.values, "energise.values");
  const bool pulse =
      sc.energise.type == EnergiseType::pulse_link || sc.energise.type == EnergiseType::pulse_joint;
  require(!pulse || (sc.energise.width > 0 && std::isfinite(sc.energise.width)), "energise.width",
          "must be finite and > 0 s for a pulse");
  const auto& c = sc.control;
  for (double v : {c.velocity_gain_ratio, c.gain_scale_squat, c.gain_scale_after_squat})
    require(v >= 0 && std::isfinite(v), "control",
            "gain scales and velocity_gain_ratio must be finite and >= 0");
  require_finite(c.desired_after_squat, "control.desired_after_squat");
  const auto& ms = c.muscles;
  for (int a = 0; a < 3; ++a) {
    require(ms.E[a].cols() == ms.gain[a].size(), "control.muscles",
            "E and gains must have the same number of pairs");
    require(ms.E[a].cols() >= 4, "control.muscles.E",
            "needs at least 4 pairs (the single-joint ones first)");
    require_finite(ms.E[a], "control.muscles.E");
    require(ms.gain[a].allFinite() && (ms.gain[a].array() >= 0).all(), "control.muscles.gains",
            "must be finite and >= 0 N m/rad");
    require(Eigen::FullPivLU<Eigen::Matrix4d>(ms.single_joint_block(a)).isInvertible(),
            "control.muscles.E", "its first four columns (single-joint pairs) must be invertible");
  }
  require(!sc.friction.mu || (*sc.friction.mu > 0 && std::isfinite(*sc.friction.mu)), "friction.mu",
          "must be finite and > 0");
  require(std::isfinite(sc.fall.com_below) && std::isfinite(sc.fall.trunk_below), "fall",
          "bounds must be finite");
  require(sc.stop.time > 0 && std::isfinite(sc.stop.time), "stop.time", "must be finite and > 0 s");
  const auto& in = sc.integrator;
  require(in.rtol > 0 && in.rtol <= 1e-2, "integrator.rtol", "must be in (0, 1e-2]");
  require(in.atol > 0 && in.atol <= 1, "integrator.atol", "must be in (0, 1]");
  require(in.output_step > 0 && in.output_step <= 1, "integrator.output_step",
          "must be in (0, 1] s");
  require(sc.stop.time / in.output_step <= 1e6, "integrator.output_step",
          "must give at most 1e6 output samples (stop.time / output_step)");
  require(in.max_steps > 0, "integrator.max_steps", "must be > 0");
  require(in.max_step >= 0 && std::isfinite(in.max_step), "integrator.max_step",
          "must be finite and >= 0 s");
  return warnings;
}

Simulator::Simulator() : ws_(std::make_unique<Workspace>()) {}
Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

JumpResult Simulator::simulate(const Scenario& scenario, const SimulateOptions& options) {
  JumpResult result;
  simulate(scenario, options, result);
  return result;
}

void Simulator::simulate(const Scenario& scenario, const SimulateOptions& options,
                         JumpResult& result) {
  if (!ws_) throw std::logic_error("saltus::Simulator used after a move");
  JumpRun run(scenario, options, *ws_, result);
  try {
    run.run();
  } catch (...) {
    JumpRun::clear_keeping_storage(result);  // no partial result
    throw;
  }
}

JumpResult simulate(const Scenario& scenario, const SimulateOptions& options) {
  Simulator simulator;
  return simulator.simulate(scenario, options);
}

}  // namespace saltus
