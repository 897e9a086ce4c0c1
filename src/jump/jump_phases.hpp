#pragma once
// The phase machine of a jump: squat (toe pinned, held) -> energise (impulse or pulse) ->
// push-off (toe pinned until Gamma_z = 0) -> flight -> landing (an impact, then the feet's
// points on the ground in their contact modes, chosen again at every change, jump_landing.hpp),
// each phase integrated up to the first of its events (jump_events.hpp) and CVODE restarted at
// every phase boundary, contact change and pulse edge.
// Included by the translation units that instantiate JumpRun<N>. Not installed.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <span>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "jump_run.hpp"
#include "saltus/jump/analysis.hpp"

namespace saltus::detail {

// ---------------------------------------------------------------------------------------------
// Set-up
// ---------------------------------------------------------------------------------------------

template <int N>
JumpRun<N>::JumpRun(const Scenario& sc, const SimulateOptions& opts, Simulator::Workspace& ws,
                    JumpResult& result, std::vector<std::string> warnings)
    : sc_(sc),
      opts_(opts),
      model_(sc.model),
      points_(body_points(sc.model)),
      trunk_(fall_watch_body(sc.model)),
      knee_(knee_body(sc.model)),
      muscles_(sc.control.muscles),
      user_(opts.controller),
      ws_(ws),
      result_(result) {
  if (!sc.control.musculotendons.empty()) {
    drive_ = make_muscle_drive(sc.control.musculotendons, N);
    states_ = kStates + drive_.states() + 2;
  }
  size_workspace<N>(ws_, states_);
  clear_keeping_storage(result_);
  result_.warnings = std::move(warnings);
  for (int c = 0; c < 3; ++c) Ejinv_[c] = muscles_.single_joint_block(c).inverse();
  EN_pitch_ = muscles_.single_joint_block(kPitch);
  pulse_ = pulse_profile<N>(sc_, Ejinv_[kPitch]);
  weight_ = model_.weight();
  for (std::size_t k = 0; k < points_.size(); ++k)
    if (is_foot_point(points_[k]) && feet_ < kMaxContacts) {
      foot_points_[static_cast<std::size_t>(feet_)] = static_cast<int>(k);
      ground_points_[static_cast<std::size_t>(feet_)] = {points_[k].body, points_[k].position,
                                                         ContactMode::free};
      ++feet_;
    }
  ground_.mu = sc.friction.mu;
  ground_.stabilization = sc.ground.stabilization;
  compliant_ = sc.ground.model == GroundModel::compliant;
  if (compliant_)
    compliant_ground_ = {sc.ground.stiffness, sc.ground.exponent, sc.ground.dissipation,
                         sc.friction.mu.value_or(0.0), sc.ground.transition_speed};
}

template <int N>
void run_jump(const Scenario& sc, const SimulateOptions& opts, Simulator::Workspace& ws,
              JumpResult& result, std::vector<std::string> warnings) {
  JumpRun<N> run(sc, opts, ws, result, std::move(warnings));
  try {
    run.run();
  } catch (...) {
    clear_keeping_storage(result);  // no partial result
    throw;
  }
}

template <int N>
std::string JumpRun<N>::where(double t) const {
  std::ostringstream os;
  os << "at t = " << t << " s in phase " << to_string(phase_);
  return os.str();
}

template <int N>
ControllerCommand JumpRun<N>::command(Phase p, double t) const {
  const auto& touchdown = result_.summary.touchdown;
  return segment_command<N>(sc_, pulse_, p, t, touchdown ? &*touchdown : nullptr,
                            energised_ ? t_pulse_start_ : std::numeric_limits<double>::quiet_NaN());
}

// ---------------------------------------------------------------------------------------------
// A controller of one's own (SimulateOptions::controller)
// ---------------------------------------------------------------------------------------------

template <int N>
ControllerInput JumpRun<N>::controller_input(Phase p, double t, const Vec15& U, const Vec15& W) {
  ControllerInput in;
  in.t = t;
  in.phase = p;
  if (p == Phase::airborne)
    in.contact = GroundContact::none;
  else if (compliant_)
    in.contact = GroundContact::compliant;
  else if (p == Phase::contact)
    in.contact = GroundContact::points;
  else
    in.contact = GroundContact::toe_pinned;
  if (in.contact == GroundContact::points) {
    for (int c = 0; c < feet_; ++c)
      user_modes_[static_cast<std::size_t>(c)] = ground_points_[static_cast<std::size_t>(c)].mode;
    in.modes = std::span<const ContactMode>(user_modes_.data(), static_cast<std::size_t>(feet_));
  }
  const auto& s = result_.summary;
  if (s.energise_time) in.t_energise = *s.energise_time;
  in.touchdown = s.touchdown ? &*s.touchdown : nullptr;
  in.model = &model_;
  in.attitudes = std::span<const Eigen::Matrix3d>(data_.A.data(), N);
  in.u = U.data();
  in.w = W.data();
  in.dofs = kDof;
  return in;
}

/// A controller's excitations: none, or one a musculotendon, finite, then clamped to [0, 1].
inline void check_excitations(Eigen::VectorXd& e, int muscles) {
  if (e.size() == 0) return;
  if (e.size() != muscles)
    throw std::invalid_argument(
        "JumpController::torques: excitations must be empty or one a "
        "musculotendon (" +
        std::to_string(muscles) + "), it gave " + std::to_string(e.size()));
  if (!e.allFinite())
    throw std::invalid_argument("JumpController::torques: an excitation is not finite");
  e = e.cwiseMax(0.0).cwiseMin(1.0);
}

template <int N>
void JumpRun<N>::user_torques(Phase p, double t, const Vec15& U, const Vec15& W,
                              ControllerOutputTpl<double, N>& out) {
  ControllerTorques& given = user_out_;
  given.N.setZero(3, N);
  given.gravity_compensation.setZero(3, N);
  given.pairs.resize(3, 0);
  given.excitations.resize(0);
  user_->torques(controller_input(p, t, U, W), given);
  check_excitations(given.excitations, drive_.size());
  const int P = muscles_.pairs();
  if (given.N.cols() != N || given.gravity_compensation.cols() != N ||
      (given.pairs.cols() != 0 && given.pairs.cols() != P))
    throw std::invalid_argument(
        "JumpController::torques: N and gravity_compensation must keep their " + std::to_string(N) +
        " columns and pairs have 0 or " + std::to_string(P) + " (it gave " +
        std::to_string(given.N.cols()) + ", " + std::to_string(given.gravity_compensation.cols()) +
        " and " + std::to_string(given.pairs.cols()) + ")");
  out.N = given.N;
  out.Nc = given.gravity_compensation;
  out.torque_limited = out.range_limited = 0;  // control.joint_limits are the scenario's own
  if (given.pairs.cols() == P) {
    out.u = given.pairs;
  } else {
    // The single-joint pairs' share of N, nothing on the others.
    out.u.setZero(3, P);
    for (int c = 0; c < 3; ++c)
      out.u.row(c).template head<N>() = (Ejinv_[c] * out.N.row(c).transpose()).transpose();
  }
  out.external_torque = external_torque(data_, out.N);
}

template <int N>
void JumpRun<N>::user_partials(double t, const double* y, const Vec15& U, const Vec15& W,
                               int first_varied) {
  Vec15 U0 = U, W0 = W;
  if (airborne()) {
    // X_1 and V_1 from the CoG in y, as evaluate() gives them.
    U0.template head<3>().setZero();
    W0.template head<3>().setZero();
    position_kinematics(model_, data_, U0, W0);
    Eigen::Vector3d x1, v1;
    flight_origin(y, x1, v1);
    U0.template head<3>() = x1;
    W0.template head<3>() = v1;
  }
  ControllerOutputTpl<double, N> out;
  const bool pin = pinned();
  // Its torques and excitations at a state: the torques stacked, then the excitations.
  using Given = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * N + kMaxMuscles, 1>;
  const auto given_at = [&](Vec15 Up, Vec15 Wp) {
    if (pin) pin_toe(model_, Up, Wp);
    position_kinematics(model_, data_, Up, Wp);
    user_torques(phase_, t, Up, Wp, out);
    Given g(3 * N + user_out_.excitations.size());
    g << Eigen::Map<const Eigen::Matrix<double, 3 * N, 1>>(out.N.data()), user_out_.excitations;
    return g;
  };
  const Given g0 = given_at(U0, W0);
  const Eigen::Index muscles = g0.size() - 3 * N;
  user_N0_ = Eigen::Map<const LinkTorques<double, N>>(g0.data());
  user_e0_ = g0.tail(muscles);
  user_dN_.setZero();
  user_de_.setZero(muscles, 2 * kDof);
  for (int col = 0; col < 2 * kDof; ++col) {
    const int k = col % kDof;
    if (k < first_varied) continue;
    Vec15 Up = U0, Wp = W0, Um = U0, Wm = W0;
    Vec15 &xp = col < kDof ? Up : Wp, &xm = col < kDof ? Um : Wm;
    const double h = 1e-6 * std::max(1.0, std::abs(xp(k)));
    xp(k) += h;
    xm(k) -= h;
    const Given gp = given_at(Up, Wp), gm = given_at(Um, Wm);
    if (gp.size() != g0.size() || gm.size() != g0.size())
      throw std::invalid_argument(
          "JumpController::torques: it gave excitations at some states of a segment and not at "
          "others");
    user_dN_.col(col) = (gp.template head<3 * N>() - gm.template head<3 * N>()) / (2 * h);
    user_de_.col(col) = (gp.tail(muscles) - gm.tail(muscles)) / (2 * h);
  }
  // Its last call at the state itself, as an evaluation there leaves it.
  given_at(U0, W0);
}

// ---------------------------------------------------------------------------------------------
// The state across a phase boundary: in contact X_1 and V_1 follow from the pin, in the air
// their slots hold the CoG
// ---------------------------------------------------------------------------------------------

template <int N>
void JumpRun<N>::read_state(const double* y, Vec15& U, Vec15& W) {
  if (!airborne()) {
    get_state(y, U, W);
    return;
  }
  flight_positions(y);
  U = U_;
  W = W_;
}

template <int N>
void JumpRun<N>::write_state(const Vec15& U, const Vec15& W, double* y) {
  put_state(U, W, y);
  if (!airborne()) return;
  position_kinematics(model_, data_, U, W);
  Eigen::Map<Eigen::Vector3d>(y + kX1) = center_of_mass(model_, data_);
  Eigen::Map<Eigen::Vector3d>(y + kV1) = com_velocity(model_, data_);
}

// ---------------------------------------------------------------------------------------------
// CVODE: this run's memories, their restarts and statistics
// ---------------------------------------------------------------------------------------------

template <int N>
void JumpRun<N>::init_cvode() {
  y_ = ws_.y;
  dky_ = ws_.dky;
  N_VConst(0.0, y_);  // every run starts its integrals (work, contact impulse) at zero
  if (sc_.integrator.jacobian == JacobianKind::exact) {
    // The workspace holds one of this body count: size_workspace() dropped any other.
    if (!ws_.jws) ws_.jws = std::make_unique<SizedJacobianWorkspace<N>>(model_);
    auto& sized = static_cast<SizedJacobianWorkspace<N>&>(*ws_.jws);
    sized.set_model(model_);
    jws_ = &sized.ws;
    contact_jws_ = &sized.contact;
  }
  const IntegratorMethod m = sc_.integrator.method;
  ground_mem_ = cvode(m == IntegratorMethod::bdf ? CV_BDF : CV_ADAMS);
  // The air's memory is set up at the first lift-off.
  air_mem_ = m == IntegratorMethod::adams_bdf ? nullptr : ground_mem_;
  mem_ = ground_mem_;
}

template <int N>
void* JumpRun<N>::cvode(int lmm) {
  // Without a Jacobian function CVODE's difference quotients.
  return prepare_memory(ws_, lmm, sc_.integrator, {this, rhs_cb, err_cb, jws_ ? jac_cb : nullptr});
}

template <int N>
void JumpRun<N>::collect_stats() {
  const PhaseStats s = phase_stats(mem_);
  result_.summary.phase_stats[static_cast<int>(phase_)] += s;
  result_.summary.stats += s;
}

/// The right-hand side changes at every phase boundary and pulse edge, so the integrator never
/// steps across one.
template <int N>
void JumpRun<N>::enter_phase(Phase p, double t) {
  if (phase_ != p || t > 0) collect_stats();
  // In contact X_1 and V_1 follow from the pin; make the stored state say so before and after.
  double* y = N_VGetArrayPointer(y_);
  Vec15 U, W;
  read_state(y, U, W);
  if (pinned() && !pin_released_) pin_toe(model_, U, W);
  phase_ = p;
  pin_released_ = false;
  if (pinned()) pin_toe(model_, U, W);
  write_state(U, W, y);
  plan_.build(muscles_, command(t));
  if (user_) {
    position_kinematics(model_, data_, U, W);  // the attitudes of its input
    user_->begin_segment(controller_input(phase_, t, U, W));
  }
  if (!pinned() && !air_mem_) air_mem_ = cvode(CV_BDF);
  mem_ = pinned() ? ground_mem_ : air_mem_;
  std::array<int, kMaxRoots> directions{};
  int roots = 0;
  if (compliant_contact()) {
    roots = root_directions(CompliantEvents<N>::kTable, 0, directions);
    for (int k = feet_; k < static_cast<int>(points_.size()); ++k)
      directions[static_cast<std::size_t>(roots++)] = -1;
  } else if (contact_modes()) {
    roots = root_directions(LandingEvents<N>::kTable, 0, directions);
    for (int c = 0; c < feet_; ++c)
      for (const PointEventEntry& e :
           LandingEvents<N>::kPointEvents[std::size_t(ground_points_[std::size_t(c)].mode)])
        directions[static_cast<std::size_t>(roots++)] = e.direction;
    for (int k = feet_; k < static_cast<int>(points_.size()); ++k)
      directions[static_cast<std::size_t>(roots++)] = -1;
  } else {
    const int watched = static_cast<int>(points_.size()) - first_watched_point();
    roots = pinned() ? root_directions(PhaseEvents<N>::kContact, watched, directions)
                     : root_directions(PhaseEvents<N>::kFlight, watched, directions);
  }
  const int flag =
      restart(mem_, t, y_, root_cb,
              std::span<const int>(directions.data(), static_cast<std::size_t>(roots)));
  if (flag != CV_SUCCESS) {
    fail(flag, t);
    return;
  }
  // The extrema's first point of the phase: the state it starts from; and the points that start
  // it on the ground.
  if (!evaluate(t, y)) return;
  last_probe_ = probe_evaluated(t);
  for (std::size_t k = 0; k < points_.size(); ++k)
    ground_margin_[k] = std::abs(last_probe_.point_z[k]) <= kOnGround ? kOnGround : 0.0;
}

template <int N>
void JumpRun<N>::fail(int flag, double t) {
  // A controller of one's own that threw inside a callback: its exception ends the run.
  if (controller_error_) std::rethrow_exception(std::exchange(controller_error_, nullptr));
  auto& s = result_.summary;
  s.status = Status::error;
  std::ostringstream os;
  os << "CVODE " << flag_name(flag) << " " << where(t);
  if (!cvode_message_.empty()) os << " (" << cvode_message_ << ")";
  s.message = os.str();
  stop_requested_ = true;
}

template <int N>
void JumpRun<N>::fail_nonfinite(double t) {
  auto& s = result_.summary;
  s.status = Status::error;
  s.message = "the state or the dynamics became non-finite (NaN or Inf) " + where(t);
  stop_requested_ = true;
}

// ---------------------------------------------------------------------------------------------
// Energising at the squat's end: an impulse changes the rates at once, a pulse starts
// ---------------------------------------------------------------------------------------------

template <int N>
void JumpRun<N>::energise(double t) {
  energised_ = true;
  auto& s = result_.summary;
  s.energise_time = t;
  double* y = N_VGetArrayPointer(y_);
  Vec15 U, W;
  get_state(y, U, W);
  const auto type = sc_.energise.type;
  if (is_impulse(type)) {
    forward_kinematics(model_, data_, U, W);
    const double ke_minus = kinetic_energy(model_, data_);
    ImpulseTpl<double, N> imp;
    if (type == EnergiseType::impulse_rates) {
      Eigen::Matrix<double, 3 * N, 1> omega = W.template tail<3 * N>();
      for (int i = 0; i < N; ++i) omega(3 * i + kPitch) = sc_.energise.values(i);
      imp = impulse_from_rates(model_, data_, U, Vec15(W), omega);
    } else {
      LinkTorques<double, N> Nd = LinkTorques<double, N>::Zero();
      Nd.row(kPitch) = sc_.energise.values.transpose();
      imp = impulse_from_torques(model_, data_, U, Vec15(W), Nd);
    }
    W = imp.W_plus;
    put_state(U, W, y);
    forward_kinematics(model_, data_, U, W);
    ImpulseReport rep;
    rep.gamma_d = imp.Gamma_d;
    rep.nd_pitch = imp.Nd.row(kPitch).transpose();
    rep.v1 = W.template head<3>();
    rep.pitch_rates.resize(N);
    for (int i = 0; i < N; ++i) rep.pitch_rates(i) = W(3 + 3 * i + kPitch);
    rep.energy = kinetic_energy(model_, data_) - ke_minus;
    y[kWork] += rep.energy;  // the impulsive torques do this work
    Eigen::Map<Eigen::Vector3d>(y + kImpulse) += imp.Gamma_d;
    s.impulse = rep;
  } else if (type == EnergiseType::excitation_table) {
    t_pulse_start_ = t;
  } else if (is_pulse(type)) {
    t_pulse_start_ = t;
    t_pulse_end_ = pulse_.edge(t, pulse_.time.size() - 1);
    s.pulse_end_time = t_pulse_end_;
  }
}

// ---------------------------------------------------------------------------------------------
// Integration of a segment, and what its events do
// ---------------------------------------------------------------------------------------------

/// Integrates the current phase up to t_target (a CVODE stop time). With a trajectory CVODE
/// takes one step a call and the output grid's samples come from each step's polynomial, so
/// that the grid's times are neither CVODE returns nor root checks.
template <int N>
Event JumpRun<N>::advance(double t_target) {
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
      if (const std::optional<Event> ev = on_roots(found, t)) return *ev;
      continue;
    }
    const bool reached = flag == CV_TSTOP_RETURN || t >= t_target;
    if (!record_grid(t, /*through=*/!reached)) return Event::failed;
    if (reached) return record_once(t) ? Event::reached : Event::failed;
    if (phase_ == Phase::contact && at_rest(t)) return record_once(t) ? Event::rest : Event::failed;
    // One step a call: CVODE's step limit (per call) is the run's, per phase.
    long steps = 0;
    if (CVodeGetNumSteps(mem_, &steps) == CV_SUCCESS && steps >= sc_.integrator.max_steps) {
      cvode_message_ = std::to_string(steps) + " steps taken in the phase (integrator.max_steps)";
      fail(CV_TOO_MUCH_WORK, t);
      return Event::failed;
    }
  }
}

template <int N>
std::optional<Event> JumpRun<N>::on_roots(const int* found, double t) {
  if (compliant_contact()) return on_compliant_roots(found, t);
  if (contact_modes()) return on_landing_roots(found, t);
  const std::span<const EventEntry<N>> table =
      pinned() ? std::span<const EventEntry<N>>(PhaseEvents<N>::kContact)
               : std::span<const EventEntry<N>>(PhaseEvents<N>::kFlight);
  const int first = first_watched_point(), points = static_cast<int>(points_.size());
  for (int o = 0; o <= static_cast<int>(Outcome::none); ++o) {
    for (std::size_t i = 0; i < table.size(); ++i)
      if (found[i] && table[i].outcome == static_cast<Outcome>(o))
        if (const std::optional<Event> ev = on_root(table[i].outcome, t)) return ev;
    // The points' touchdowns follow the table.
    if (static_cast<Outcome>(o) == Outcome::touchdown)
      for (int k = first; k < points; ++k)
        if (found[table.size() + static_cast<std::size_t>(k - first)] && touchdown(k, t))
          return Event::touchdown;
  }
  return std::nullopt;
}

template <int N>
bool JumpRun<N>::touchdown(int k, double t) {
  // A point reaching the ground from above; a root where it is rising is the integration's
  // error about a point that has just left the ground, not an arrival.
  if (point_velocity(data_, points_[static_cast<std::size_t>(k)]).z() >= 0) return false;
  if (!result_.summary.touchdown) report_touchdown(k, t);
  touchdown_point_ = k;
  return true;
}

template <int N>
std::optional<Event> JumpRun<N>::on_root(Outcome outcome, double t) {
  auto& s = result_.summary;
  switch (outcome) {
    case Outcome::singular:
      return Event::singular;
    case Outcome::fall:
      return Event::fall;
    case Outcome::touchdown:       // the points' (touchdown())
    case Outcome::contact_change:  // the landing's (on_landing_roots())
      return std::nullopt;
    case Outcome::release:
      return release(t);
    case Outcome::leave:  // compliant ground's (on_compliant_roots())
      return Event::liftoff;
    case Outcome::friction:
      if (sc_.friction.mu) return Event::slip;
      if (!s.friction_ratio_above_1_time && in_friction_window(data_.Gamma1.z(), weight_))
        s.friction_ratio_above_1_time = t;
      return std::nullopt;
    case Outcome::apex:
      if (!s.apex_time) s.apex_time = t;
      if (sc_.stop.at == StopAt::apex) return Event::apex;
      return std::nullopt;
    case Outcome::none:
      return std::nullopt;
  }
  return std::nullopt;
}

template <int N>
Event JumpRun<N>::start_segment(double t, bool new_sample) {
  if (stop_requested_) return Event::failed;
  if (!(new_sample ? record(t) : record_once(t))) return Event::failed;
  if (last_com_z_ < sc_.fall.com_below || data_.X[trunk_].z() < sc_.fall.trunk_below)
    return Event::fall;
  if (!pinned()) return Event::reached;
  const double gz = data_.Gamma1.z(), gh = data_.Gamma1.template head<2>().norm();
  if (gz <= 0.0) return release(t);
  if (sc_.friction.mu && gh > *sc_.friction.mu * gz) return Event::slip;
  return Event::reached;
}

template <int N>
Event JumpRun<N>::release(double t) {
  // The contact state at t, then the same state with the toe free under the airborne command.
  Vec15 U, W;
  get_state(N_VGetArrayPointer(y_), U, W);
  pin_toe(model_, U, W);
  forward_kinematics(model_, data_, U, W);
  const Eigen::Vector3d gamma = data_.Gamma1;
  const ControllerPlanTpl<N> air = plan_at(Phase::airborne, t);
  ControllerOutputTpl<double, N> out;
  actuate_body(Phase::airborne, t, air, U, W, N_VGetArrayPointer(y_), out);
  solve_dynamics(model_, data_, out.N, Contact::flight);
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

template <int N>
void JumpRun<N>::report_touchdown(int k, double t) {
  TouchdownReport td;
  td.time = t;
  const BodyPoint& point = points_[static_cast<std::size_t>(k)];
  td.point = point.name;
  td.position = point_position(data_, point);
  td.velocity = point_velocity(data_, point);
  td.U = U_;
  td.W = W_;
  result_.summary.touchdown = td;
}

template <int N>
void JumpRun<N>::close_momentum_balance() {
  auto& s = result_.summary;
  s.contact_impulse_z = N_VGetArrayPointer(y_)[kImpulse + 2];
  s.momentum_gain_z = model_.total_mass() * last_com_v_.z() - pz0_;
}

// ---------------------------------------------------------------------------------------------
// The run: the phases in order, and the summary of how it ended
// ---------------------------------------------------------------------------------------------

template <int N>
void JumpRun<N>::run() {
  init_cvode();
  if (opts_.trajectory) {
    const double samples = sc_.stop.time / sc_.integrator.output_step + 16;
    result_.trajectory.reserve(static_cast<std::size_t>(std::min(samples, 65536.0)));
  }
  auto& s = result_.summary;
  // Initial state: the squat posture with the toe pinned.
  double* y = N_VGetArrayPointer(y_);
  {
    Vec15 U = pinned_posture<N>(model_, sc_.squat.angles()), W = Vec15::Zero();
    for (int i = 0; i < N; ++i) W.template segment<3>(3 + 3 * i) = sc_.squat.omega.col(i);
    pin_toe(model_, U, W);
    // On compliant ground the toe sinks to where the ground carries the weight.
    if (compliant_)
      U(2) -= std::pow(weight_ / compliant_ground_.stiffness, 1.0 / compliant_ground_.exponent);
    put_state(U, W, y);
    foot_z0_ = U(2);
  }
  init_muscle_states(y);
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
  // across the change of the torques' law, and where they jump (a pulse's end without a fall)
  // the edge is sampled on both sides.
  auto integrate_phase = [&] {
    while (ev == Event::reached && t < t_end && !stop_requested_) {
      const double edge = std::min(next_pulse_edge(t), t_end);
      ev = advance(edge);
      t = s.final_time;
      if (ev == Event::reached && t < t_end) {
        const bool jump = t == t_pulse_end_ && pulse_.ends_in_step();
        enter_phase(phase_, t);
        ev = start_segment(t, /*new_sample=*/jump);
      }
    }
  };
  integrate_phase();
  // The phases after the push-off, each from the event that ended the last: a lift-off into the
  // air; a slip of the pinned toe, a touchdown of a foot's point (after its impact) or the end
  // of a point's mode into contact, with the modes chosen there (choose_modes(), which gives a
  // lift-off when every point leaves the ground). Any other point on the ground is a fall.
  while (!stop_requested_) {
    t = s.final_time;
    const bool touched = ev == Event::touchdown && sc_.stop.at != StopAt::touchdown;
    if (touched && foot_index(touchdown_point_) < 0) {
      ev = Event::fall;
      fallen_point_ = touchdown_point_;
      break;
    }
    if (touched && compliant_) {
      ev = Event::reached;  // the compliant ground's force takes the point: no impact
      if (!s.landing) s.landing.emplace();
    } else if (touched) {
      ev = impact(t);
    } else if (ev == Event::contact_change ||
               (ev == Event::slip && pinned() && sc_.stop.at != StopAt::slip)) {
      // The pinned toe leaving its cone slides, from rest, against the force that held it.
      if (ev == Event::slip)
        pending_change_ = {foot_index(0), ContactMode::slide,
                           horizontal_direction(Eigen::Vector3d(-data_.Gamma1), kSlipAtRest)};
      ev = choose_modes(t);
    } else if (ev != Event::liftoff) {
      break;
    }
    if (ev == Event::liftoff) {
      if (!s.liftoff_time) {
        close_momentum_balance();
        s.liftoff_time = t;
        s.com_takeoff_velocity = last_com_v_;
        com_liftoff_z_ = last_com_z_;
      }
      enter_phase(Phase::airborne, t);
      ev = start_segment(t, /*new_sample=*/touched);  // after an impact, the state after it
    } else if (ev == Event::reached) {
      enter_phase(Phase::contact, t);
      ev = start_segment(t, /*new_sample=*/touched && !compliant_);
    } else {
      break;
    }
    integrate_phase();
  }
  if (!s.liftoff_time) close_momentum_balance();
  collect_stats();
  finish(ev);
}

template <int N>
void JumpRun<N>::finish(Event ev) {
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
      s.message = fallen_point_ >= 0
                      ? "the " + points_[static_cast<std::size_t>(fallen_point_)].name +
                            " reached the ground " + where(s.final_time)
                      : "the body fell below the bound " + where(s.final_time);
      break;
    case Event::rest:
      s.status = Status::rest;
      s.message = "at rest after the landing " + where(s.final_time);
      break;
    case Event::ambiguous:
      s.status = Status::contact_ambiguous;
      s.message = inconsistency_;
      break;
    case Event::touchdown:
      s.status = Status::touchdown;
      s.message = "the " + points_[static_cast<std::size_t>(touchdown_point_)].name +
                  " reached the ground " + where(s.final_time);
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
      if (s.liftoff_time) {
        s.status = Status::end;
        s.message = std::string("end time reached ") +
                    (phase_ == Phase::airborne ? "in the air" : "in the landing");
      } else {
        s.status = Status::no_liftoff;
        s.message = "end time reached without lift-off";
      }
  }
}

}  // namespace saltus::detail
