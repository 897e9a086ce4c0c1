#pragma once
// Contact with the feet's points in their modes (a sliding push-off, or the landing): the impact
// at a foot's touchdown, the choice of the points' modes after it and at every change of mode,
// the phase's dynamics and roots, and the landing's rest and extrema.
// Included by the translation units that instantiate JumpRun<N>. Not installed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "jump_run.hpp"

namespace saltus::detail {

/// m: a free foot point this close to the ground joins an impact, or the modes' choice.
constexpr double kImpactGap = 1e-6;
/// m/s: a free foot point on the ground moving up faster than this is leaving it, and takes no
/// part in the choice of modes.
constexpr double kLeavingSpeed = 1e-9;

template <int N>
void JumpRun<N>::landing_dynamics(double t, const double* y) {
  forward_kinematics(model_, data_, U_, W_);
  actuate(phase_, t, plan_, U_, W_, ctl_);
  if (has_muscles()) apply_muscles(t, y);
  landing_solve(ctl_.N);
}

template <int N>
void JumpRun<N>::landing_solve(const LinkTorques<double, N>& Nt) {
  const std::span<const GroundPoint> points(ground_points_.data(), std::size_t(feet_));
  if (compliant_)
    compliant_dynamics(model_, data_, Nt, points, compliant_ground_, forces_);
  else
    contact_dynamics(model_, data_, Nt, points, ground_, forces_);
  data_.Gamma1.setZero();
  for (int c = 0; c < feet_; ++c) data_.Gamma1 += forces_.force[static_cast<std::size_t>(c)];
}

template <int N>
bool JumpRun<N>::landing_jacobian(double t, const double* y, const Vec15& U, const Vec15& W,
                                  double* J) {
  using Ws = ClosedLoopJacobianWorkspace<N, true>;
  using AD = typename Ws::AD;
  Ws& ws = *contact_jws_;
  ContactForcesTpl<AD> forces;
  const std::span<const GroundPoint> points(ground_points_.data(), std::size_t(feet_));
  std::array<MuscleValuesTpl<AD>, kMaxMuscles> values;
  std::array<AD, 2 * kMaxMuscles + 2> muscle_rates;
  const auto dynamics = [&](Ws & w) -> const auto& {
    forward_kinematics(w.model, w.data, w.U, w.W);
    actuate_body_ad(w, t, y, values.data(), muscle_rates.data());
    if (compliant_)
      return compliant_dynamics(w.model, w.data, w.out.N, points, compliant_ground_, forces);
    return contact_dynamics(w.model, w.data, w.out.N, points, ground_, forces);
  };
  BodyJacobian Jm(J, Eigen::OuterStride<>(states_));
  Jm.setZero();
  // The rows of the two integrals from each pass's gradients: the power as rhs_cb computes it,
  // the total ground force (its rate is that plus m g), and the ground's power.
  const auto put_row = [&](int row, int first, const typename Ws::Gradient& g) {
    for (int j = 0; j < Ws::kChunk; ++j) Jm(row, Layout::state_index(Ws::column(first + j))) = g(j);
  };
  const auto integral_rows = [&](int first) {
    AD power(0.0, Ws::Gradient::Zero());
    for (int i = 0; i < N; ++i) power += ws.data.omega[i].dot(ws.out.N.col(i));
    put_row(kWork, first, power.derivatives());
    for (int a = 0; a < 3; ++a) {
      AD total(0.0, Ws::Gradient::Zero());
      for (int c = 0; c < feet_; ++c) total += forces.force[static_cast<std::size_t>(c)](a);
      put_row(kImpulse + a, first, total.derivatives());
    }
    AD ground(0.0, Ws::Gradient::Zero());
    for (int c = 0; c < feet_; ++c) {
      const GroundPoint& gp = ground_points_[static_cast<std::size_t>(c)];
      ground += forces.force[static_cast<std::size_t>(c)].dot(
          point_velocity(ws.data, gp.body, gp.position));
    }
    put_row(kGroundWork, first, ground.derivatives());
    if (has_muscles()) muscle_rows_ad<Ws>(muscle_rates.data(), first, J);
  };
  if (user_) user_partials(t, y, U, W, Ws::kFirstVaried);  // its torques, by differences
  state_jacobian(ws, U, W, dynamics, jac_closed_loop_, integral_rows);
  for (int c = 0; c < 2 * kDof; ++c)
    for (int r = 0; r < 2 * kDof; ++r)
      Jm(Layout::state_index(r), Layout::state_index(c)) = jac_closed_loop_(r, c);
  return ws.f.allFinite() && Jm.allFinite();
}

template <int N>
double JumpRun<N>::lowest_foot() const {
  double low = std::numeric_limits<double>::infinity();
  for (int c = 0; c < feet_; ++c) {
    const GroundPoint& gp = ground_points_[static_cast<std::size_t>(c)];
    low = std::min(low, point_position(data_, gp.body, gp.position).z());
  }
  return low;
}

template <int N>
double JumpRun<N>::ground_power() const {
  double power = 0;
  for (int c = 0; c < feet_; ++c) {
    const GroundPoint& gp = ground_points_[static_cast<std::size_t>(c)];
    power +=
        forces_.force[static_cast<std::size_t>(c)].dot(point_velocity(data_, gp.body, gp.position));
  }
  return power;
}

template <int N>
double JumpRun<N>::ground_energy() const {
  if (!compliant_) return 0.0;
  const CompliantGround& g = compliant_ground_;
  double energy = 0;
  for (int c = 0; c < feet_; ++c) {
    const GroundPoint& gp = ground_points_[static_cast<std::size_t>(c)];
    const double depth = -point_position(data_, gp.body, gp.position).z();
    if (depth > 0) energy += g.stiffness * std::pow(depth, g.exponent + 1) / (g.exponent + 1);
  }
  return energy;
}

template <int N>
std::optional<Event> JumpRun<N>::on_compliant_roots(const int* found, double t) {
  // In Outcome's order: the table's singularity and falls, a point not a foot's touching (a
  // fall), then the feet leaving the ground (a lift-off).
  const auto& table = CompliantEvents<N>::kTable;
  for (const Outcome o : {Outcome::singular, Outcome::fall})
    for (std::size_t i = 0; i < table.size(); ++i)
      if (found[i] && table[i].outcome == o)
        return o == Outcome::singular ? Event::singular : Event::fall;
  std::size_t r = table.size();
  for (std::size_t k = 0; k < points_.size(); ++k) {
    if (foot_index(static_cast<int>(k)) >= 0) continue;
    if (found[r++] && point_velocity(data_, points_[k]).z() < 0) {
      fallen_point_ = static_cast<int>(k);
      return Event::fall;
    }
  }
  for (std::size_t i = 0; i < table.size(); ++i)
    if (found[i] && table[i].outcome == Outcome::leave) return Event::liftoff;
  (void)t;
  return std::nullopt;
}

template <int N>
int JumpRun<N>::foot_index(int k) const {
  for (int c = 0; c < feet_; ++c)
    if (foot_points_[static_cast<std::size_t>(c)] == k) return c;
  return -1;
}

template <int N>
int JumpRun<N>::touching_feet(bool moving_down, std::array<int, kMaxContacts>& which) const {
  int n = 0;
  for (int c = 0; c < feet_; ++c) {
    const GroundPoint& gp = ground_points_[static_cast<std::size_t>(c)];
    const double z = point_position(data_, gp.body, gp.position).z();
    const double vz = point_velocity(data_, gp.body, gp.position).z();
    const bool near = z <= kImpactGap && (moving_down ? vz < 0 : vz <= kLeavingSpeed);
    if (gp.mode != ContactMode::free || near) which[static_cast<std::size_t>(n++)] = c;
  }
  return n;
}

template <int N>
std::string JumpRun<N>::point_list(const std::array<int, kMaxContacts>& which, int n) const {
  std::string out;
  for (int i = 0; i < n; ++i) {
    const int k = foot_points_[static_cast<std::size_t>(which[static_cast<std::size_t>(i)])];
    out += (i == 0 ? "" : i + 1 == n ? " and " : ", ") + points_[static_cast<std::size_t>(k)].name;
  }
  return out;
}

template <int N>
Event JumpRun<N>::no_unique_modes(ContactModeChoice::Outcome outcome, const std::string& what,
                                  double t) {
  const bool none = outcome == ContactModeChoice::Outcome::none;
  inconsistency_ = what + " " + where(t) +
                   (none ? ": no choice of contact modes (stick, slide or leave) is consistent"
                         : ": several choices of contact modes (stick, slide or leave) are "
                           "consistent and move the body differently");
  return none ? Event::inconsistent : Event::ambiguous;
}

template <int N>
Event JumpRun<N>::impact(double t) {
  auto& s = result_.summary;
  double* y = N_VGetArrayPointer(y_);
  Vec15 U, W;
  read_state(y, U, W);
  if (pinned()) pin_toe(model_, U, W);
  forward_kinematics(model_, data_, U, W);
  // A pinned toe is on the ground, held where it is: it takes part in the impact.
  if (pinned()) {
    GroundPoint& toe = ground_points_[static_cast<std::size_t>(foot_index(0))];
    toe.mode = ContactMode::stick;
    toe.anchor = point_position(data_, toe.body, toe.position);
  }
  // Every foot point on the ground or arriving with this one.
  std::array<int, kMaxContacts> which{};
  const int n = touching_feet(/*moving_down=*/true, which);
  std::array<GroundPoint, kMaxContacts> touching{};
  for (int i = 0; i < n; ++i)
    touching[static_cast<std::size_t>(i)] = ground_points_[std::size_t(which[std::size_t(i)])];
  const ImpactLaw law{sc_.friction.mu, sc_.ground.restitution};
  const double mass = model_.total_mass();
  const ContactTolerances tol{1e-8 * mass, 1e-8};  // N s (per m/s) and m/s
  const ContactImpactTpl<N> imp = contact_impact(
      model_, data_, U, W, std::span<const GroundPoint>(touching.data(), std::size_t(n)), law, tol);
  if (imp.outcome != ContactModeChoice::Outcome::unique)
    return no_unique_modes(imp.outcome, "the impact of the " + point_list(which, n), t);
  // The velocities after it; the ground's impulse enters the contact impulse's integral. A
  // pinned toe that the impact lifts is pinned no longer: the state is not pinned again.
  W = imp.W_plus;
  write_state(U, W, y);
  if (pinned()) pin_released_ = true;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) impulse += imp.impulse[static_cast<std::size_t>(i)];
  Eigen::Map<Eigen::Vector3d>(y + kImpulse) += impulse;
  y[kGroundWork] -= imp.energy_lost;  // the ground's impulse does that work
  if (!s.landing) {
    s.landing.emplace();
    s.landing->impact_impulse = impulse;
    s.landing->impact_energy_lost = imp.energy_lost;
  }
  ++s.landing->impacts;
  return choose_modes(t);
}

template <int N>
Event JumpRun<N>::choose_modes(double t) {
  double* y = N_VGetArrayPointer(y_);
  Vec15 U, W;
  read_state(y, U, W);
  if (pinned() && !pin_released_) pin_toe(model_, U, W);
  forward_kinematics(model_, data_, U, W);
  // The candidates: the feet's points on the ground and not leaving it. A candidate moving
  // along the ground can only slide (or leave).
  std::array<ContactMode, kMaxContacts> before{};
  for (int c = 0; c < feet_; ++c) {
    before[static_cast<std::size_t>(c)] = ground_points_[static_cast<std::size_t>(c)].mode;
    ground_points_[static_cast<std::size_t>(c)].mode = ContactMode::free;
  }
  const ModeChange change = pending_change_;
  pending_change_ = {};
  std::array<int, kMaxContacts> which{};
  const int n = touching_feet(/*moving_down=*/false, which);
  std::array<GroundPoint, kMaxContacts> candidates{};
  // The change the event asks for: the point whose mode ended takes its next mode, the others
  // keep theirs.
  std::array<ContactMode, kMaxContacts> asked{};
  for (int i = 0; i < n; ++i) {
    const int c = which[static_cast<std::size_t>(i)];
    GroundPoint gp = ground_points_[static_cast<std::size_t>(c)];
    const Eigen::Vector3d v = point_velocity(data_, gp.body, gp.position);
    gp.anchor = point_position(data_, gp.body, gp.position);
    gp.anchor.z() = 0;
    gp.slip_direction = horizontal_direction(v, kSlipAtRest);
    gp.mode = gp.slip_direction.squaredNorm() > 0 ? ContactMode::slide : ContactMode::stick;
    asked[static_cast<std::size_t>(i)] = before[static_cast<std::size_t>(c)];
    if (c == change.point) {
      asked[static_cast<std::size_t>(i)] = change.to;
      // A slide from the cone's edge starts against the force that stuck.
      if (change.to == ContactMode::slide && !(gp.slip_direction.squaredNorm() > 0)) {
        gp.mode = ContactMode::slide;
        gp.slip_direction = change.slip;
      }
    }
    candidates[static_cast<std::size_t>(i)] = gp;
  }
  if (n == 0) return Event::liftoff;  // every point free: the body has left the ground
  // The acceleration-level problem under the landing's command.
  const ControllerPlanTpl<N> plan = plan_at(Phase::contact, t);
  ControllerOutputTpl<double, N> out;
  actuate_body(Phase::contact, t, plan, U, W, y, out);
  const std::span<const GroundPoint> on_ground(candidates.data(), std::size_t(n));
  detail::factor_for_points(model_, data_, out.N, on_ground, "choose_modes");
  const Vec15 Minv_rhs = data_.llt.solve(data_.rhs);
  Eigen::Matrix<double, 3 + 3 * N, Eigen::Dynamic, 0, 3 + 3 * N, 3 * kMaxContacts> JT, LinvJT;
  const ContactProblemTpl<double> pb =
      acceleration_problem(model_, data_, on_ground, ground_, Minv_rhs, JT, LinvJT);
  const ContactTolerances tol{1e-8 * weight_, 1e-8 * model_.gravity.norm()};
  // The asked change if it is consistent; otherwise every choice (choose_contact_modes()).
  ContactModeChoice choice;
  bool asked_holds = false;
  if (change.point >= 0) {
    const std::span<const ContactMode> modes(asked.data(), static_cast<std::size_t>(n));
    const ContactSolutionTpl<double> s = solve_contact_problem(pb, modes);
    if (s.converged && contact_margin(pb, modes, s, tol) >= -1) {
      choice.outcome = ContactModeChoice::Outcome::unique;
      choice.modes = asked;
      choice.solution = s;
      choice.consistent = 1;
      asked_holds = true;
    }
  }
  if (!asked_holds) choice = choose_contact_modes(pb, tol);
  if (choice.outcome != ContactModeChoice::Outcome::unique)
    return no_unique_modes(choice.outcome, "the " + point_list(which, n) + " on the ground", t);
  for (int i = 0; i < n; ++i) {
    GroundPoint gp = candidates[static_cast<std::size_t>(i)];
    gp.mode = choice.modes[static_cast<std::size_t>(i)];
    // A slide from rest takes the direction its motion takes.
    if (gp.mode == ContactMode::slide && !(gp.slip_direction.squaredNorm() > 0))
      gp.slip_direction = choice.solution.slip[static_cast<std::size_t>(i)];
    if (gp.mode != ContactMode::slide) gp.slip_direction.setZero();
    ground_points_[static_cast<std::size_t>(which[static_cast<std::size_t>(i)])] = gp;
  }
  for (int i = 0; i < n; ++i)
    if (choice.modes[static_cast<std::size_t>(i)] != ContactMode::free) return Event::reached;
  // Every point leaves the ground, and the air's command takes over: the points, free under it,
  // must not accelerate into the ground.
  const ControllerPlanTpl<N> air = plan_at(Phase::airborne, t);
  actuate_body(Phase::airborne, t, air, U, W, y, out);
  solve_dynamics(model_, data_, out.N, Contact::flight);
  for (int i = 0; i < n; ++i) {
    const GroundPoint& gp = candidates[static_cast<std::size_t>(i)];
    const double az = (point_jacobian(model_, data_, gp.body, gp.position) * data_.Wdot +
                       point_bias_acceleration(data_, gp.body, gp.position))
                          .z();
    if (az < -tol.motion) {
      char numbers[96];
      std::snprintf(numbers, sizeof numbers, " at %.3g m/s^2", -az);
      inconsistency_ = "every foot point would leave the ground " + where(t) +
                       ", but freed under " + "the air's command the " +
                       points_[std::size_t(foot_points_[std::size_t(which[std::size_t(i)])])].name +
                       " would accelerate into it" + numbers;
      return Event::inconsistent;
    }
  }
  return Event::liftoff;
}

template <int N>
std::optional<Event> JumpRun<N>::on_landing_roots(const int* found, double t) {
  // In Outcome's order: the table's (falls, singularity), a point not a foot's touching (a
  // fall), then the feet's: touchdowns, then the ends of modes.
  const auto& table = LandingEvents<N>::kTable;
  for (std::size_t i = 0; i < table.size(); ++i)
    if (found[i] && table[i].outcome == Outcome::singular) return Event::singular;
  for (std::size_t i = 0; i < table.size(); ++i)
    if (found[i] && table[i].outcome == Outcome::fall) return Event::fall;
  const std::size_t feet_roots = table.size(), per = LandingEvents<N>::kPerPoint;
  std::size_t r = feet_roots + per * static_cast<std::size_t>(feet_);
  for (std::size_t k = 0; k < points_.size(); ++k) {
    if (foot_index(static_cast<int>(k)) >= 0) continue;
    if (found[r++] && point_velocity(data_, points_[k]).z() < 0) {
      fallen_point_ = static_cast<int>(k);
      return Event::fall;
    }
  }
  for (const Outcome o : {Outcome::touchdown, Outcome::contact_change})
    for (int c = 0; c < feet_; ++c) {
      const auto& entries =
          LandingEvents<N>::kPointEvents[std::size_t(ground_points_[std::size_t(c)].mode)];
      for (std::size_t e = 0; e < per; ++e) {
        if (!found[feet_roots + per * static_cast<std::size_t>(c) + e] || entries[e].outcome != o)
          continue;
        if (o == Outcome::contact_change) {
          const Eigen::Vector3d f = forces_.force[static_cast<std::size_t>(c)];
          pending_change_ = {c, entries[e].next,
                             horizontal_direction(Eigen::Vector3d(-f), kSlipAtRest)};
          return Event::contact_change;
        }
        if (touchdown(foot_points_[static_cast<std::size_t>(c)], t)) return Event::touchdown;
      }
    }
  return std::nullopt;
}

template <int N>
bool JumpRun<N>::at_rest(double t) {
  // Every velocity: V_1 and each body's angular velocity.
  Vec15 U, W;
  get_state(N_VGetArrayPointer(y_), U, W);
  if (W.cwiseAbs().maxCoeff() >= sc_.landing.rest_speed) {
    slow_since_.reset();
    return false;
  }
  if (!slow_since_) slow_since_ = t;
  if (t - *slow_since_ < sc_.landing.rest_time) return false;
  auto& s = result_.summary;
  if (s.landing && s.touchdown && !s.landing->time_to_rest)
    s.landing->time_to_rest = *slow_since_ - s.touchdown->time;
  return sc_.stop.at == StopAt::rest;
}

template <int N>
void JumpRun<N>::track_landing(const Probe& p) {
  auto& s = result_.summary;
  if (!s.landing || !s.touchdown) return;
  LandingReport& L = *s.landing;
  if (p.gamma.z() > L.peak_gamma_z) {
    L.peak_gamma_z = p.gamma.z();
    L.peak_gamma_z_bw = p.gamma.z() / weight_;
    L.peak_gamma_z_after = p.t - s.touchdown->time;
  }
  L.lowest_com_z = L.lowest_com_z ? std::min(*L.lowest_com_z, p.com_z) : p.com_z;
  if (knee_ >= 0)
    L.max_knee_flexion =
        L.max_knee_flexion ? std::max(*L.max_knee_flexion, p.knee_flexion) : p.knee_flexion;
}

}  // namespace saltus::detail
