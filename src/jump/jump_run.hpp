#pragma once
// One jump run of a body of N bodies (JumpRun<N>): its state, the declarations of the phase
// machine (jump_phases.hpp), the CVODE callbacks (jump_callbacks.hpp) and the sampling and
// extrema (jump_sampling.hpp), and the evaluation of the dynamics at a CVODE state, inline
// below: the flattened callbacks and record() compile it into their own instruction-set clones
// (src/dispatch.hpp), which they can only do with its body in sight. Each body count the
// library simulates is instantiated in its own translation unit (jump_run_instance.cpp.in).
// Not installed.

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "body_count_ops.hpp"
#include "cvode_session.hpp"
#include "cvode_state.hpp"
#include "jump_command.hpp"
#include "jump_events.hpp"
#include "saltus/control/controller.hpp"
#include "saltus/control/jacobian.hpp"
#include "saltus/control/muscle_drive.hpp"
#include "saltus/core.hpp"
#include "saltus/core/compliant.hpp"
#include "saltus/jump/jump_controller.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus::detail {

/// What ended an integration segment.
enum class Event {
  reached,
  liftoff,
  apex,
  slip,
  fall,
  touchdown,
  inconsistent,    ///< no consistent contact state (inconsistency_ says why)
  ambiguous,       ///< several contact states, each consistent (inconsistency_ says which)
  contact_change,  ///< in the landing, a point on the ground reached the end of its mode
  rest,
  singular,
  failed
};

/// What the summary's extrema are taken of, at one point of the computed solution: the CoG and
/// foot heights with their rates, and in contact Gamma_1 with its rate along the step's
/// polynomial (when the polynomial's order gives one).
struct Probe {
  double t = 0;
  double com_z = 0, com_vz = 0, foot_z = 0, foot_vz = 0;
  std::array<double, kMaxPoints> point_z{};  ///< heights of the model's points (body_points())
  bool contact = false;                      ///< with the toe pinned (the push-off's extrema)
  bool landing = false;                      ///< in the landing (the landing's extrema)
  bool has_rate = false;
  double knee_flexion = 0;  ///< rad, when the model has a knee
  Eigen::Vector3d gamma = Eigen::Vector3d::Zero(), gamma_rate = Eigen::Vector3d::Zero();
};

/// Empties r as a default JumpResult, but keeps its trajectory's capacity.
void clear_keeping_storage(JumpResult& r);

template <int N>
class JumpRun {
 public:
  using Layout = StateLayout<N>;
  static constexpr int kN = N;
  static constexpr int kDof = Layout::kDof, kAngles = Layout::kAngles, kRates = Layout::kRates;
  static constexpr int kX1 = Layout::kX1, kV1 = Layout::kV1, kWork = Layout::kWork;
  static constexpr int kImpulse = Layout::kImpulse, kGroundWork = Layout::kGroundWork;
  static constexpr int kStates = Layout::kStates;
  using Vec15 = typename Layout::Vec15;
  using Data = DataTpl<double, N>;
  /// The body's block of the Newton matrix's column-major data, whose leading dimension is the
  /// whole state's.
  using BodyJacobian = Eigen::Map<Eigen::Matrix<double, kStates, kStates>, 0, Eigen::OuterStride<>>;

  /// Clears `result` for the run to fill (keeping its trajectory's storage) and sizes the
  /// workspace for N bodies. The scenario is validated (validate()), with these warnings.
  JumpRun(const Scenario& sc, const SimulateOptions& opts, Simulator::Workspace& ws,
          JumpResult& result, std::vector<std::string> warnings);

  JumpRun(const JumpRun&) = delete;
  JumpRun& operator=(const JumpRun&) = delete;

  /// Runs the jump into the result.
  void run();

  /// f(t, y) of the whole CVODE state (rhs_cb's work): the body's rates, then the muscles'
  /// states' and work integrals'. False if it is not finite. Inline, for the flattened rhs_cb.
  inline bool rates(double t, const double* y, double* f);

  // CVODE callbacks (jump_callbacks.cpp).
  static int rhs_cb(double t, N_Vector y, N_Vector ydot, void* self);
  static int root_cb(double t, N_Vector y, double* g, void* self);
  static int jac_cb(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector, N_Vector,
                    N_Vector);
  static void err_cb(int code, const char* module, const char* fn, char* msg, void* self);

 private:
  /// The phase's root functions at t and state y into g (root_cb's work). Inline, so that the
  /// flattened root_cb compiles it into its clones.
  inline int root_values(double t, const double* y, double* g);

  // --- evaluation (inline, below) ---
  /// The squat and the push-off, before the first lift-off (or slip).
  bool pushing_off() const { return phase_ == Phase::squat || phase_ == Phase::liftoff; }
  /// On rigid ground, the toe pinned: the squat and the push-off.
  bool pinned() const { return !compliant_ && pushing_off(); }
  /// On rigid ground, the feet's points in their modes (a sliding push-off, the landing).
  bool contact_modes() const { return !compliant_ && phase_ == Phase::contact; }
  /// On compliant ground, every phase but the air's: the feet's points pushed by the ground.
  bool compliant_contact() const { return compliant_ && !airborne(); }
  /// The dynamics with the feet's points on the ground, rigid or compliant (landing_dynamics()).
  bool feet_on_ground() const { return contact_modes() || compliant_contact(); }
  bool airborne() const { return phase_ == Phase::airborne; }
  /// Kinematics, controller and dynamics at state y; fills data_ and ctl_. Returns false if the
  /// result is not finite. In the air without `accelerations`, the dynamics are left out (a
  /// sample records no acceleration, and Gamma_1 is zero there): data_.Wdot is then stale.
  bool evaluate(double t, const double* y, bool accelerations = true);
  /// The controller's torques at (U, W), whose kinematics data_ holds, under phase p's command
  /// at t, into out: the scenario's controller by `plan`, or the run's own (opts_.controller).
  void actuate(Phase p, double t, const ControllerPlanTpl<N>& plan, const Vec15& U, const Vec15& W,
               ControllerOutputTpl<double, N>& out);
  /// actuate(), then with musculotendons their torques at their states in y on the joints they
  /// cross (drive_muscles(), the evaluation's muscle_values_ left as they were): the link
  /// torques phase p's dynamics take at (U, W), for the choices of contact at a transition.
  void actuate_body(Phase p, double t, const ControllerPlanTpl<N>& plan, const Vec15& U,
                    const Vec15& W, const double* y, ControllerOutputTpl<double, N>& out);
  /// The run's own controller's torques for phase p at t and (U, W), whose kinematics data_
  /// holds, into out (its pair torques, for the outputs, E_N^-1 N unless it gives them). Not
  /// inlined into the flattened callbacks.
  [[gnu::noinline]] void user_torques(Phase p, double t, const Vec15& U, const Vec15& W,
                                      ControllerOutputTpl<double, N>& out);
  /// For the exact Jacobian with the run's own controller, at state y (U and W read from it) in
  /// the current phase: its torques there (user_N0_) and their derivatives along the [U; W]
  /// columns from `first_varied` on (user_dN_), by central differences, with the toe pinned at
  /// each perturbed state when it is pinned, so that the angles' columns carry the pin; in the
  /// air at the state where the body is. Not inlined.
  [[gnu::noinline]] void user_partials(double t, const double* y, const Vec15& U, const Vec15& W,
                                       int first_varied);
  /// In an AD pass on the Jacobian workspace w: w.out.N from user_partials()'s torques and their
  /// derivatives along the pass's variables.
  template <typename Ws>
  void user_torques_ad(Ws& w) const;
  /// actuate_body() in an AD pass on the Jacobian workspace w, whose kinematics it holds: into
  /// w.out the segment's controller's torques (or the run's own controller's, from
  /// user_partials()), then the muscles' (drive_muscles(), into values and rates).
  template <typename Ws>
  void actuate_body_ad(Ws& w, double t, const double* y, MuscleValuesTpl<typename Ws::AD>* values,
                       typename Ws::AD* rates) const;
  /// Whether the run's own controller gave muscle m's excitation at its last call, and which.
  bool user_excites() const { return user_out_.excitations.size() != 0; }
  /// The excitation it gave muscle m, in the scalar of the evaluation: at the last call in
  /// double, in an AD pass from user_partials()'s value and derivatives along (U, W)'s.
  template <typename Scalar>
  Scalar user_excitation(int m, const VectorU<Scalar, N>& U, const VectorU<Scalar, N>& W) const;
  /// What the run's own controller sees for phase p at t and (U, W), whose kinematics data_
  /// holds.
  ControllerInput controller_input(Phase p, double t, const Vec15& U, const Vec15& W);
  /// In the air, from the CoG in y and data_ evaluated at X_1 = V_1 = 0: X_1 and V_1.
  void flight_origin(const double* y, Eigen::Vector3d& x1, Eigen::Vector3d& v1) const;
  /// The next instant after t where the pulse's torques change their law (the profile's breaks:
  /// the ramps' corners, a table's rows, the pulse's end), or infinity: CVODE stop times.
  double next_pulse_edge(double t) const;
  /// The plan of phase p's command at t, its ramp's share set (plan_ is the segment's, and
  /// evaluate() and the Jacobian set its share at each call).
  ControllerPlanTpl<N> plan_at(Phase p, double t) const;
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
  /// The probe of the evaluated state (data_, U_, W_) at t, with Gamma_1 as data_ holds it.
  Probe probe_evaluated(double t) const;

  // --- the phase machine (jump_phases.cpp) ---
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
  /// (Re)starts CVODE at t from the current y_ in phase p, with the phase's event table.
  void enter_phase(Phase p, double t);
  void collect_stats();
  Event advance(double t_target);
  /// What the roots found at t do (`found` as CVodeGetRootInfo gives it, in the order of the
  /// phase's table): the outcomes in Outcome's order, each found entry's in table order, until
  /// one ends the segment. Nothing if none does.
  std::optional<Event> on_roots(const int* found, double t);
  /// The same in the landing, whose roots are LandingEvents' (jump_landing.hpp).
  std::optional<Event> on_landing_roots(const int* found, double t);
  /// The same on compliant ground, whose roots are CompliantEvents' (jump_landing.hpp).
  std::optional<Event> on_compliant_roots(const int* found, double t);
  /// m: the lowest of the feet's points at the evaluated state (data_).
  double lowest_foot() const;
  /// W: the power of the ground's forces on the feet's points (forces_) at the evaluated state.
  double ground_power() const;
  /// J: the compliant ground's elastic energy, sum of k d^(n+1) / (n+1) over the feet's points
  /// at depth d, at the evaluated state (zero on rigid ground).
  double ground_energy() const;
  /// What a found entry of the phase's table does at t (its Outcome); nothing if the segment
  /// goes on.
  std::optional<Event> on_root(Outcome outcome, double t);
  /// Point k (points_) reached the ground at t: a touchdown (reported) if it is moving down.
  bool touchdown(int k, double t);
  /// The checks at the start of a phase or segment at t, on the sample recorded there (a new one
  /// if `new_sample`, as on both sides of a pulse edge): a body already below a fall bound falls;
  /// in contact, a vertical force <= 0 is a lift-off (release()) and a force outside the cone a
  /// slip.
  Event start_segment(double t, bool new_sample);
  /// At Gamma_z = 0 in contact, time t: lift-off if the toe, freed, would not accelerate into the
  /// ground (the free dynamics under the airborne command); otherwise no consistent contact state.
  Event release(double t);
  /// The summary's touchdown report for point k (points_) at t, from the evaluated state.
  void report_touchdown(int k, double t);

  // --- the landing (jump_landing.hpp) ---
  /// The feet's points (foot_points_) that touch or rest on the ground at the state y_ (at t):
  /// those in contact and those within kImpactGap of the ground; `moving_down` keeps only those
  /// of the latter approaching it.
  int touching_feet(bool moving_down, std::array<int, kMaxContacts>& which) const;
  /// The impact of a foot's point reaching the ground at t, with every foot point touching it
  /// then (a pinned toe among them, sticking): the velocities jump (contact_impact), the landing
  /// report takes the first impact's impulse and energy; then the contact modes are chosen
  /// (choose_modes()).
  Event impact(double t);
  /// The contact modes of the feet's points at the state y_ (at t), from the acceleration-level
  /// contact problem of those on the ground (choose_contact_modes()); the landing's segment then
  /// starts with them. No consistent choice, or several, end the run.
  Event choose_modes(double t);
  /// The landing's rest check at the end of a step at t: rest once every velocity has stayed
  /// below landing.rest_speed for landing.rest_time.
  bool at_rest(double t);
  /// The landing's extrema at one probe.
  void track_landing(const Probe& p);
  /// The feet's points `which` (n of them), for messages: "toe and heel".
  std::string point_list(const std::array<int, kMaxContacts>& which, int n) const;
  /// Ends the run where a choice of modes for `what` at t gave none or several (outcome).
  Event no_unique_modes(ContactModeChoice::Outcome outcome, const std::string& what, double t);
  /// With the feet's points on the ground, at U_ and W_: the kinematics, the controller and the
  /// dynamics with the points in their modes on rigid ground, or pushed by the compliant ground
  /// (forces_); data_.Gamma1 holds the total ground force. Not inlined into the flattened
  /// callbacks: the landing runs the plain code.
  [[gnu::noinline]] void landing_dynamics(double t, const double* y);
  /// With the feet's points on the ground, at the kinematics data_ holds: the dynamics under link
  /// torques Nt (landing_dynamics()'s solve).
  [[gnu::noinline]] void landing_solve(const LinkTorques<double, N>& Nt);
  /// With the feet's points on the ground, df/dy of the whole CVODE state at U and W into J
  /// (column-major, kStates square): the [U; W] block by automatic differentiation over X_1 and V_1
  /// too (the points' heights and speeds depend on them), and the rows of the power and of the
  /// total ground force plus m g. False if it is not finite. Not inlined, as landing_dynamics().
  /// On the toe or in the air with a controller of one's own or musculotendons: the [U; W]
  /// block of df/dy into jac_closed_loop_ by AD passes over the plain dynamics, and the
  /// integrals' and muscles' rows of J along them. Not inlined into the flattened jac_cb.
  [[gnu::noinline]] void plain_jacobian(double t, const double* y, const Vec15& U, const Vec15& W,
                                        Contact contact, double* J);
  /// In J, from the AD pass on jws_ whose variables start at `first`: the rows of the actuators'
  /// power and (toe pinned) of Gamma_1 + m g, and with `muscle_rates` (the pass's
  /// drive_muscles() rates) the muscles' rows.
  template <typename Ws>
  void integral_rows(Contact contact, int first, const typename Ws::AD* muscle_rates,
                     double* J) const;
  /// Shows the Jacobian J at state y to the thread's jacobian_probe. Not inlined.
  [[gnu::noinline]] void show_jacobian(double t, const double* y, const double* J);
  [[gnu::noinline]] bool landing_jacobian(double t, const double* y, const Vec15& U, const Vec15& W,
                                          double* J);
  // --- the musculotendons (jump_muscles.hpp) ---
  bool has_muscles() const { return !drive_.empty(); }
  /// The energising table's excitation of muscle m at t, or NaN where it has none.
  double pattern_excitation(int m, double t) const;
  /// In the scalar of an evaluation (double, or an AD pass's): with the muscles' states in y and
  /// the controller's torques at (U, W) in out (and the run's own controller's excitations, if
  /// it gave them), their values and the rates of their states and
  /// work integrals (rates: drive_.states() + 2), and out.N with their torques in place of the
  /// controller's on the joints they cross.
  template <typename Scalar>
  void drive_muscles(double t, const double* y, const VectorU<Scalar, N>& U,
                     const VectorU<Scalar, N>& W, ControllerOutputTpl<Scalar, N>& out,
                     MuscleValuesTpl<Scalar>* values, Scalar* rates) const;
  /// drive_muscles() on the evaluation at t (U_, W_, ctl_), into muscle_values_ and
  /// muscle_rates_. Nothing without musculotendons.
  [[gnu::noinline]] void apply_muscles(double t, const double* y);
  /// The muscles' states in y at rest in the squat y holds, under the excitations there (the
  /// feedback's, or the run's own controller's).
  void init_muscle_states(double* y);
  /// In the exact Jacobian J (column-major, states_ square): the muscles' rows along the AD
  /// pass's variables from `first` on, from the rates drive_muscles() gave in it.
  template <typename Ws>
  void muscle_rows_ad(const typename Ws::AD* rates, int first, double* J) const;
  /// In J, the columns of the muscles' states at state y and t.
  [[gnu::noinline]] void muscle_columns(double t, const double* y, double* J);
  /// At the kinematics data_ holds, the current phase's dynamics under link torques Nt.
  void dynamics_with(const LinkTorques<double, N>& Nt);
  /// The rates of the body's states (the first kStates of y) at the evaluated state: rhs_cb's.
  inline void body_rates(const double* y, double* dv) const;

  /// The summary's status, message and derived figures (flight time, jump height) for the
  /// event that ended the run.
  void finish(Event ev);
  /// The vertical momentum balance over the contact, which ends at the last sample.
  void close_momentum_balance();
  void energise(double t);
  void fail_nonfinite(double t);
  void fail(int flag, double t);
  std::string where(double t) const;

  // --- sampling and extrema (jump_sampling.cpp) ---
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
  /// The summary's reports of the joint limits that act at the evaluated state (ctl_) at t.
  void track_joint_limits(double t);
  /// Updates the summary's extrema with one point: foot rise, CoG apex (and in the air its
  /// apex), and in contact the peak contact force and friction ratio. Inline, so that the
  /// flattened record() can compile it into its clones (an external function of a
  /// position-independent library is not inlined).
  inline void track(const Probe& p);

  static void get_state(const double* y, Vec15& U, Vec15& W) { Layout::get_state(y, U, W); }
  static void put_state(const Vec15& U, const Vec15& W, double* y) { Layout::put_state(U, W, y); }
  /// The points watched in the current phase: all in the air, all but the contact point (the
  /// first) with the toe pinned.
  int first_watched_point() const { return pinned() ? 1 : 0; }
  /// Whether point k (points_) is one of the feet's (foot_points_).
  int foot_index(int k) const;

  const Scenario& sc_;
  const SimulateOptions opts_;
  Model model_;
  std::vector<BodyPoint> points_;  ///< the model's points (body_points()), sampled and watched
  int trunk_ = 0;                  ///< the body fall.trunk_below watches
  int knee_ = -1;                  ///< the body below the joint named "knee", or -1
  /// The feet's points, which can land and stand (the root body's contact point and its named
  /// points), as indices into points_; in the landing each has a mode in ground_points_.
  std::array<int, kMaxContacts> foot_points_{};
  int feet_ = 0;
  std::array<GroundPoint, kMaxContacts> ground_points_{};
  ContactForcesTpl<double> forces_;  ///< the feet's ground forces at the evaluated state
  RigidGround ground_;
  bool compliant_ = false;  ///< ground.model compliant: compliant_ground_, no contact events
  CompliantGround compliant_ground_;
  std::optional<double> slow_since_;  ///< since when every velocity is below rest_speed
  int fallen_point_ = -1;  ///< the point (points_), not a foot's, whose touchdown is a fall
  /// The change of mode an event asks for (the foot point whose mode ended, and its next mode),
  /// which choose_modes() takes where it is consistent: at the event the old mode still holds
  /// to the tolerance, and keeping it would step past its end.
  struct ModeChange {
    int point = -1;  ///< in foot_points_; -1: none
    ContactMode to = ContactMode::free;
    Eigen::Vector3d slip = Eigen::Vector3d::Zero();  ///< a slide's direction from rest
  };
  ModeChange pending_change_;
  MusclesTpl<N> muscles_;
  MuscleDrive drive_;  ///< the scenario's musculotendons; empty: every pair is a torque
  /// The CVODE state's length: the body's kStates, then with musculotendons their states and two
  /// work integrals (the fibres' and the muscles' on the joints).
  int states_ = kStates;
  Eigen::Matrix<double, N, N> EN_pitch_;  ///< the single-joint pairs' pitch block of E
  std::array<MuscleValuesTpl<double>, kMaxMuscles> muscle_values_{};  ///< at the evaluated state
  std::array<double, 2 * kMaxMuscles + 2> muscle_rates_{};            ///< ... and their rates
  JumpController* user_ = nullptr;  ///< a controller of one's own (opts_.controller), or null
  ControllerTorques user_out_;      ///< its last torques
  LinkTorques<double, N> user_N0_;  ///< user_partials(): its torques ...
  Eigen::Matrix<double, 3 * N, 2 * kDof> user_dN_;  ///< ... and d vec(N) / d[U; W]
  /// user_partials(): its excitations (empty if it gave none) and d e / d[U; W].
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMuscles, 1> user_e0_;
  Eigen::Matrix<double, Eigen::Dynamic, 2 * kDof, 0, kMaxMuscles, 2 * kDof> user_de_;
  std::array<ContactMode, kMaxContacts> user_modes_{};  ///< the feet's modes, for its input
  /// An exception it threw inside a CVODE callback, rethrown once CVODE returns.
  std::exception_ptr controller_error_;
  Data data_;
  ControllerOutputTpl<double, N> ctl_;
  /// The controller of the current segment's command: constant between phase changes and pulse
  /// edges, which are CVODE stop times, so a step ending on an edge still sees the segment's own
  /// command; within a pulse's ramp its feed-forward share follows the time of each call.
  ControllerPlanTpl<N> plan_;
  Vec15 U_, W_;  ///< the state evaluate() saw, with X_1 and V_1 from the pin in contact
  /// Per axis the inverse of the single-joint pairs' block of E: joint torques from link torques.
  std::array<Eigen::Matrix<double, N, N>, 3> Ejinv_;
  PulseProfile<N> pulse_;  ///< the energising pulse's torques in time; empty without one
  Simulator::Workspace& ws_;
  /// The exact Jacobian's AD workspace (the workspace's; null unless integrator.jacobian =
  /// exact) and result.
  ClosedLoopJacobianWorkspace<N>* jws_ = nullptr;
  ClosedLoopJacobianWorkspace<N, true>* contact_jws_ = nullptr;  ///< the landing's
  ClosedLoopJacobian<N> jac_closed_loop_;
  double weight_ = 0;

  Phase phase_ = Phase::squat;
  double t_energise_ = 0, t_pulse_start_ = -1, t_pulse_end_ = -1;
  bool energised_ = false;
  bool stop_requested_ = false;
  std::string cvode_message_;
  Probe last_probe_;      ///< at the last CVODE return (or the phase's start)
  Probe step_end_probe_;  ///< root_cb's at the last step's end
  bool step_end_valid_ = false;
  int touchdown_point_ = -1;  ///< the point (points_) of a touchdown root
  /// After an impact in the push-off, until the next phase starts: the state holds the
  /// velocities after it, in which the toe may leave the ground, so it is not pinned again.
  bool pin_released_ = false;
  /// Added to each point's height in its touchdown root: kOnGround for a point that started the
  /// phase on the ground and has not yet risen above kOnGround, else 0.
  std::array<double, kMaxPoints> ground_margin_{};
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
  double ground_energy0_ = 0;  ///< J: ground_energy() at t = 0
};

// ---------------------------------------------------------------------------------------------
// Evaluation at a CVODE state
// ---------------------------------------------------------------------------------------------

template <int N>
double JumpRun<N>::next_pulse_edge(double t) const {
  double next = std::numeric_limits<double>::infinity();
  if (energised_ && sc_.energise.type == EnergiseType::excitation_table) {
    // The excitation table's rows (they hold over the push-off only).
    const Eigen::VectorXd& time = sc_.energise.excitations.time;
    for (Eigen::Index k = 1; k < time.size(); ++k)
      if (const double edge = t_pulse_start_ + time(k); edge > t) next = std::min(next, edge);
    return next;
  }
  if (!energised_ || !is_pulse(sc_.energise.type)) return next;
  for (std::size_t k = 1; k < pulse_.time.size(); ++k)
    if (const double edge = pulse_.edge(t_pulse_start_, k); edge > t) next = std::min(next, edge);
  return next;
}

template <int N>
ControllerPlanTpl<N> JumpRun<N>::plan_at(Phase p, double t) const {
  ControllerPlanTpl<N> plan(muscles_, command(p, t));
  plan.feedforward_scale = plan.ramp_share(t);
  return plan;
}

template <int N>
void JumpRun<N>::actuate(Phase p, double t, const ControllerPlanTpl<N>& plan, const Vec15& U,
                         const Vec15& W, ControllerOutputTpl<double, N>& out) {
  if (user_)
    user_torques(p, t, U, W, out);
  else
    controller_torques(model_, data_, plan, U, W, out);
}

template <int N>
void JumpRun<N>::actuate_body(Phase p, double t, const ControllerPlanTpl<N>& plan, const Vec15& U,
                              const Vec15& W, const double* y,
                              ControllerOutputTpl<double, N>& out) {
  actuate(p, t, plan, U, W, out);
  if (!has_muscles()) return;
  std::array<MuscleValuesTpl<double>, kMaxMuscles> values;
  std::array<double, 2 * kMaxMuscles + 2> rates;
  drive_muscles<double>(t, y, U, W, out, values.data(), rates.data());
}

template <int N>
template <typename Ws>
void JumpRun<N>::user_torques_ad(Ws& w) const {
  for (int i = 0; i < N; ++i)
    for (int c = 0; c < 3; ++c) {
      const int row = c + 3 * i;
      typename Ws::Gradient g = Ws::Gradient::Zero();
      for (int k = Ws::kFirstVaried; k < kDof; ++k)
        g += user_dN_(row, k) * w.U(k).derivatives() +
             user_dN_(row, kDof + k) * w.W(k).derivatives();
      w.out.N(c, i) = typename Ws::AD(user_N0_(c, i), g);
    }
}

template <int N>
template <typename Scalar>
Scalar JumpRun<N>::user_excitation(int m, const VectorU<Scalar, N>& U,
                                   const VectorU<Scalar, N>& W) const {
  if constexpr (std::is_same_v<Scalar, double>) {
    return user_out_.excitations(m);
  } else {
    auto g = U(0).derivatives();
    g.setZero();
    for (int k = 0; k < kDof; ++k)
      g += user_de_(m, k) * U(k).derivatives() + user_de_(m, kDof + k) * W(k).derivatives();
    return Scalar(user_e0_(m), g);
  }
}

template <int N>
template <typename Ws>
void JumpRun<N>::actuate_body_ad(Ws& w, double t, const double* y,
                                 MuscleValuesTpl<typename Ws::AD>* values,
                                 typename Ws::AD* rates) const {
  if (user_)
    user_torques_ad(w);
  else
    controller_torques(w.model, w.data, plan_, w.U, w.W, w.out);
  if (has_muscles()) drive_muscles(t, y, w.U, w.W, w.out, values, rates);
}

template <int N>
bool JumpRun<N>::evaluate(double t, const double* y, bool accelerations) {
  plan_.feedforward_scale = plan_.ramp_share(t);
  get_state(y, U_, W_);
  if (pinned()) {
    pin_toe(model_, U_, W_);
    forward_kinematics(model_, data_, U_, W_);
    actuate(phase_, t, plan_, U_, W_, ctl_);
    if (has_muscles()) apply_muscles(t, y);
    solve_dynamics(model_, data_, ctl_.N, Contact::pinned);
  } else if (feet_on_ground()) {
    landing_dynamics(t, y);
  } else {
    // The flight dynamics do not depend on X_1 and V_1 (translations and Galilean boosts):
    // evaluate at X_1 = V_1 = 0, then place the body at its CoG.
    U_.template head<3>().setZero();
    W_.template head<3>().setZero();
    forward_kinematics(model_, data_, U_, W_);
    if (user_) {
      // The run's own controller sees the state where the body is.
      Vec15 U = U_, W = W_;
      Eigen::Vector3d x1, v1;
      flight_origin(y, x1, v1);
      U.template head<3>() = x1;
      W.template head<3>() = v1;
      user_torques(phase_, t, U, W, ctl_);
    } else {
      controller_torques(model_, data_, plan_, U_, W_, ctl_);
    }
    if (has_muscles()) apply_muscles(t, y);
    if (accelerations)
      solve_dynamics(model_, data_, ctl_.N, Contact::flight);
    else
      data_.Gamma1.setZero();
    place_at_com(y);
    if (!accelerations) return ctl_.N.allFinite();
  }
  return data_.Wdot.allFinite() && data_.Gamma1.allFinite() && ctl_.N.allFinite();
}

template <int N>
void JumpRun<N>::body_rates(const double* yv, double* dv) const {
  put_state(configuration_rates(data_, W_), data_.Wdot, dv);
  if (airborne())  // the CoG: d/dt (c, v_c) = (v_c, g)
    for (int k = 0; k < 3; ++k) {
      dv[kX1 + k] = yv[kV1 + k];
      dv[kV1 + k] = model_.gravity(k);
    }
  double power = 0;
  for (int i = 0; i < N; ++i) power += data_.omega[i].dot(ctl_.N.col(i));
  dv[kWork] = power;
  const Eigen::Vector3d net =
      !airborne() ? Eigen::Vector3d(data_.Gamma1 + model_.total_mass() * model_.gravity)
                  : Eigen::Vector3d::Zero();
  Eigen::Map<Eigen::Vector3d>(dv + kImpulse) = net;
  dv[kGroundWork] = feet_on_ground() ? ground_power() : 0.0;
}

template <int N>
void JumpRun<N>::dynamics_with(const LinkTorques<double, N>& Nt) {
  if (pinned())
    solve_dynamics(model_, data_, Nt, Contact::pinned);
  else if (feet_on_ground())
    landing_solve(Nt);
  else
    solve_dynamics(model_, data_, Nt, Contact::flight);
}

template <int N>
void JumpRun<N>::flight_origin(const double* y, Eigen::Vector3d& x1, Eigen::Vector3d& v1) const {
  x1 = Eigen::Map<const Eigen::Vector3d>(y + kX1) - center_of_mass(model_, data_);
  v1 = Eigen::Map<const Eigen::Vector3d>(y + kV1) - com_velocity(model_, data_);
}

template <int N>
void JumpRun<N>::place_at_com(const double* y) {
  Eigen::Vector3d x1, v1;
  flight_origin(y, x1, v1);
  U_.template head<3>() = x1;
  W_.template head<3>() = v1;
  for (int i = 0; i < N; ++i) {
    data_.X[i] += x1;
    data_.V[i] += v1;
  }
}

template <int N>
void JumpRun<N>::flight_positions(const double* y) {
  get_state(y, U_, W_);
  U_.template head<3>().setZero();
  W_.template head<3>().setZero();
  position_kinematics(model_, data_, U_, W_);
  place_at_com(y);
}

template <int N>
bool JumpRun<N>::contact_step_end(double t, const double* y) {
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

template <int N>
Probe JumpRun<N>::probe_evaluated(double t) const {
  Probe p;
  p.t = t;
  p.com_z = center_of_mass(model_, data_).z();
  p.com_vz = com_velocity(model_, data_).z();
  p.foot_z = U_(2);
  p.foot_vz = W_(2);
  for (std::size_t k = 0; k < points_.size(); ++k)
    p.point_z[k] = point_position(data_, points_[k]).z();
  p.contact = pushing_off();
  p.landing = phase_ == Phase::contact;
  p.gamma = data_.Gamma1;
  if (knee_ >= 0) {
    const int above = model_.bodies[knee_].parent;
    p.knee_flexion = std::abs(U_(3 + 3 * knee_ + kPitch) - U_(3 + 3 * above + kPitch));
  }
  return p;
}

}  // namespace saltus::detail
