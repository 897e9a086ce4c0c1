#pragma once
// The CVODE callbacks of a jump run: the right-hand side, the root functions (the phase's event
// table, jump_events.hpp), the exact Jacobian and the error handler. The first three are
// compiled for two instruction sets (src/dispatch.hpp). Included by the translation units that
// instantiate JumpRun<N>. Not installed.
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

#include "../dispatch.hpp"
#include "jacobian_probe.hpp"
#include "jump_run.hpp"

namespace saltus::detail {

// ---------------------------------------------------------------------------------------------
// Right-hand side: [U; W]' from the dynamics, the CoG's parabola in the air, the power, and
// Gamma_1 + m g in contact
// ---------------------------------------------------------------------------------------------

template <int N>
SALTUS_JUMP_DISPATCH int JumpRun<N>::rhs_cb(double t, N_Vector y, N_Vector ydot, void* self) {
  auto* run = static_cast<JumpRun*>(self);
  const double* yv = N_VGetArrayPointer(y);
  double* dv = N_VGetArrayPointer(ydot);
  bool finite = false;
  try {
    finite = run->rates(t, yv, dv);
  } catch (...) {  // a controller of one's own threw: fail() rethrows it
    run->controller_error_ = std::current_exception();
    return -1;
  }
  return finite ? 0 : 1;  // recoverable: CVODE retries with a smaller step
}

template <int N>
bool JumpRun<N>::rates(double t, const double* y, double* f) {
  if (!evaluate(t, y)) return false;
  body_rates(y, f);
  if (has_muscles())  // the musculotendons' states and work integrals
    std::copy_n(muscle_rates_.begin(), states_ - kStates, f + kStates);
  return std::isfinite(f[kWork]) && U_.allFinite();
}

// ---------------------------------------------------------------------------------------------
// Roots: the phase's event table at the evaluated state
// ---------------------------------------------------------------------------------------------

template <int N>
SALTUS_JUMP_DISPATCH int JumpRun<N>::root_cb(double t, N_Vector y, double* g, void* self) {
  auto* run = static_cast<JumpRun*>(self);
  try {
    return run->root_values(t, N_VGetArrayPointer(y), g);
  } catch (...) {  // a controller of one's own threw: fail() rethrows it
    run->controller_error_ = std::current_exception();
    return -1;
  }
}

template <int N>
int JumpRun<N>::root_values(double t, const double* yv, double* g) {
  bool step_end = true;
  if (pinned()) {
    // The contact force: at a step's end from the step's polynomial, elsewhere (in a root
    // search) from the dynamics, so that a root is where the dynamics' force crosses.
    step_end = contact_step_end(t, yv);
    if (!step_end && !evaluate(t, yv)) return 1;
  } else if (feet_on_ground()) {
    // Each point's force from the dynamics, which the landing's roots read.
    if (!evaluate(t, yv)) return 1;
    double tn = 0;
    step_end = CVodeGetCurrentTime(mem_, &tn) == CV_SUCCESS && t == tn;
  } else {
    flight_positions(yv);  // in the air every root function needs only these
    double tn = 0;
    step_end = CVodeGetCurrentTime(mem_, &tn) == CV_SUCCESS && t == tn;
  }
  const Eigen::Vector3d com = center_of_mass(model_, data_);
  // CVODE evaluates the roots first at every step's end: keep what the extrema need there.
  step_end_valid_ = step_end;
  if (step_end) step_end_probe_ = probe_evaluated(t);
  const RootInputs<N> in{
      sc_, model_, data_, com, weight_, trunk_, compliant_contact() ? lowest_foot() : 0.0};
  std::size_t roots = 0;
  const auto& points = points_;
  const auto height = [&](std::size_t k) {  // with its margin while it leaves the ground
    return point_position(data_, points[k]).z() + ground_margin_[k];
  };
  if (compliant_contact()) {
    // The table, then the heights of the points that are not the feet's.
    evaluate_roots<CompliantEvents<N>::kTable>(in, g);
    roots = CompliantEvents<N>::kTable.size();
    for (std::size_t k = 0; k < points.size(); ++k)
      if (foot_index(static_cast<int>(k)) < 0) g[roots++] = height(k);
    return 0;
  }
  if (contact_modes()) {
    // The table, then two roots per foot point by its mode, then the other points' heights.
    evaluate_roots<LandingEvents<N>::kTable>(in, g);
    roots = LandingEvents<N>::kTable.size();
    for (int c = 0; c < feet_; ++c) {
      const GroundPoint& gp = ground_points_[static_cast<std::size_t>(c)];
      const auto k = static_cast<std::size_t>(foot_points_[static_cast<std::size_t>(c)]);
      const PointRootInputs pin{height(k), point_velocity(data_, points[k]),
                                forces_.force[static_cast<std::size_t>(c)], gp.slip_direction,
                                ground_.mu};
      for (const PointEventEntry& e : LandingEvents<N>::kPointEvents[std::size_t(gp.mode)])
        g[roots++] = e.g(pin);
    }
    for (std::size_t k = 0; k < points.size(); ++k)
      if (foot_index(static_cast<int>(k)) < 0) g[roots++] = height(k);
    return 0;
  }
  if (pinned()) {
    evaluate_roots<PhaseEvents<N>::kContact>(in, g);
    roots = PhaseEvents<N>::kContact.size();
  } else {
    evaluate_roots<PhaseEvents<N>::kFlight>(in, g);
    roots = PhaseEvents<N>::kFlight.size();
  }
  // Then each watched point's height.
  for (std::size_t k = static_cast<std::size_t>(first_watched_point()); k < points.size(); ++k)
    g[roots++] = height(k);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Jacobian
// ---------------------------------------------------------------------------------------------

/// df/dy of the whole CVODE state: the closed loop's [U; W] block by automatic differentiation,
/// and the rows of the integrals, power = sum_i Omega_i . N_i and Gamma_1 + m g in contact,
/// from the same passes (nothing depends on the integrals, so their columns are zero). With the
/// toe pinned or in the air the ground does no work: its row is zero. The paper's controller
/// takes the tuned passes; a controller of one's own or musculotendons take plain_jacobian().
template <int N>
SALTUS_JUMP_DISPATCH int JumpRun<N>::jac_cb(double t, N_Vector y, N_Vector /*fy*/, SUNMatrix J,
                                            void* self, N_Vector, N_Vector, N_Vector) {
  auto* run = static_cast<JumpRun*>(self);
  const double* yv = N_VGetArrayPointer(y);
  double* Jd = SUNDenseMatrix_Data(J);
  const bool muscles = run->has_muscles();
  if (muscles) std::fill_n(Jd, std::size_t(run->states_) * std::size_t(run->states_), 0.0);
  run->plan_.feedforward_scale = run->plan_.ramp_share(t);
  Vec15 U, W;
  get_state(yv, U, W);
  if (run->feet_on_ground()) {
    if (!run->landing_jacobian(t, yv, U, W, Jd)) return 1;
    if (muscles) run->muscle_columns(t, yv, Jd);
    if (jacobian_probe) run->show_jacobian(t, yv, Jd);
    return 0;
  }
  auto& ws = *run->jws_;
  const Contact contact = run->pinned() ? Contact::pinned : Contact::flight;
  BodyJacobian Jm(Jd, Eigen::OuterStride<>(run->states_));
  Jm.setZero();
  if (run->user_ || muscles) {
    run->plain_jacobian(t, yv, U, W, contact, Jd);
  } else {
    using Ws = ClosedLoopJacobianWorkspace<N>;
    closed_loop_jacobian(ws, run->plan_, U, W, contact, run->jac_closed_loop_, [&](int first) {
      run->template integral_rows<Ws>(contact, first, nullptr, Jd);
    });
  }
  for (int c = 0; c < 2 * kDof; ++c)
    for (int r = 0; r < 2 * kDof; ++r)
      Jm(Layout::state_index(r), Layout::state_index(c)) = run->jac_closed_loop_(r, c);
  // In the air the X_1 and V_1 slots hold the CoG: d/dt (c, v_c) = (v_c, g), whose Jacobian rows
  // are [0 I] (as for X_1) and zero; nothing depends on c or v_c (their columns are zero).
  if (contact == Contact::flight) Jm.template block<3, kStates>(kV1, 0).setZero();
  if (!ws.f.allFinite() || !Jm.allFinite()) return 1;
  if (muscles) run->muscle_columns(t, yv, Jd);
  if (jacobian_probe) run->show_jacobian(t, yv, Jd);
  return 0;
}

template <int N>
void JumpRun<N>::show_jacobian(double t, const double* y, const double* J) {
  jacobian_probe->jacobian(t, y, J, states_,
                           [&](const double* x, double* f) { return rates(t, x, f); });
  evaluate(t, y);  // the evaluation back at the state
}

template <int N>
template <typename Ws>
void JumpRun<N>::integral_rows(Contact contact, int first, const typename Ws::AD* muscle_rates,
                               double* Jd) const {
  const Ws& ws = *jws_;
  BodyJacobian Jm(Jd, Eigen::OuterStride<>(states_));
  using Grad = typename Ws::Gradient;
  constexpr int V = 3 * N;
  const auto put_row = [&](int row, const Grad& g) {
    for (int j = 0; j < Ws::kChunk; ++j) {
      const int var = first + j;
      Jm(row, var < V ? kAngles + var : kRates + var - V) = g(j);
    }
  };
  typename Ws::AD power(0.0, Grad::Zero());
  for (int i = 0; i < N; ++i) power += ws.data.omega[i].dot(ws.out.N.col(i));
  put_row(kWork, power.derivatives());
  if (contact == Contact::pinned)
    for (int a = 0; a < 3; ++a) put_row(kImpulse + a, ws.data.Gamma1(a).derivatives());
  if (muscle_rates) muscle_rows_ad<Ws>(muscle_rates, first, Jd);
}

template <int N>
void JumpRun<N>::plain_jacobian(double t, const double* yv, const Vec15& U, const Vec15& W,
                                Contact contact, double* Jd) {
  // The body's dynamics differentiated exactly, the run's own controller by differences, and
  // the musculotendons at their states.
  using Ws = ClosedLoopJacobianWorkspace<N>;
  auto& ws = *jws_;
  const bool muscles = has_muscles();
  if (user_) user_partials(t, yv, U, W, Ws::kFirstVaried);
  std::array<MuscleValuesTpl<typename Ws::AD>, kMaxMuscles> values;
  std::array<typename Ws::AD, 2 * kMaxMuscles + 2> muscle_rates;
  const auto dynamics = [&](Ws & w) -> const auto& {
    if (contact == Contact::pinned) pin_toe(w.model, w.U, w.W);
    forward_kinematics(w.model, w.data, w.U, w.W);
    actuate_body_ad(w, t, yv, values.data(), muscle_rates.data());
    return solve_dynamics(w.model, w.data, w.out.N, contact);
  };
  state_jacobian(ws, U, W, dynamics, jac_closed_loop_, [&](int first) {
    integral_rows<Ws>(contact, first, muscles ? muscle_rates.data() : nullptr, Jd);
  });
  if (contact == Contact::flight) jac_closed_loop_.template block<3, 3>(0, kDof).setIdentity();
}

// ---------------------------------------------------------------------------------------------
// Errors: CVODE's message, for the run's status
// ---------------------------------------------------------------------------------------------

template <int N>
void JumpRun<N>::err_cb(int /*code*/, const char* /*module*/, const char* fn, char* msg,
                        void* self) {
  auto* run = static_cast<JumpRun*>(self);
  run->cvode_message_ = std::string(fn) + ": " + msg;
}

}  // namespace saltus::detail
