#pragma once
/// Musculotendon units (saltus/core/musculotendon.hpp) acting on a body's joints. A muscle
/// crosses one or more joints, each with a moment arm r_j(q_j) about the joint's pitch angle q_j
/// (q = E_N' Theta, E_N the single-joint pairs' pitch block of E: the knee's angle is thigh pitch
/// less leg pitch). A moment arm is positive where the muscle's tension increases the angle.
///
///   path length     l_MT(q) = l_ref - sum_j integral from q_ref,j to q_j of r_j
///   path velocity   v_MT = -sum_j r_j(q_j) dq_j/dt
///   joint torque    tau_j = r_j(q_j) F_T
///
/// so that the joints' power tau' dq/dt is the tendon's -F_T v_MT: the muscle does on the body
/// exactly the work the path takes from it. A moment arm is constant, r_j = r0, or after Geyer and
/// Herr (2010, IEEE Trans. Neural Syst. Rehabil. Eng. 18:263-273) r0 cos(q_j - q_max), largest at
/// q_max. l_ref is the path's length with every crossed joint at its reference angle.

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "saltus/core/musculotendon.hpp"

namespace saltus {

/// A muscle's moment arm about one joint.
struct MomentArm {
  int joint = 0;     ///< the joint's single-joint pair (0 the toes, 1 the ankle, ...)
  double r0 = 0.05;  ///< m; positive where the muscle's tension increases the joint angle
  /// rad: r(q) = r0 cos(q - q_max) when set, largest at q_max; r0 at every angle when unset.
  std::optional<double> peak_angle;
  double reference_angle = 0.0;  ///< rad: the angle at which the joint adds nothing to l_MT
};

/// A musculotendon unit on the joints it crosses.
struct JointMuscle {
  std::string name;
  MusculotendonParameters unit;
  std::vector<MomentArm> arms;  ///< one per joint crossed, each joint once
  /// l_MT (m) with every crossed joint at its reference angle; unset: l_slack + l_opt
  /// cos(alpha_opt), the fibre at its optimal length with the tendon slack.
  std::optional<double> reference_length;
};

/// r(q), m.
template <typename Scalar>
Scalar moment_arm(const MomentArm& arm, const Scalar& q) {
  using std::cos;
  if (!arm.peak_angle) return Scalar(arm.r0);
  return arm.r0 * cos(q - *arm.peak_angle);
}

/// The integral of r from the reference angle to q: how much the joint at q shortens the path
/// (m).
template <typename Scalar>
Scalar path_shortening(const MomentArm& arm, const Scalar& q) {
  using std::sin;
  if (!arm.peak_angle) return arm.r0 * (q - arm.reference_angle);
  const double q_max = *arm.peak_angle;
  return arm.r0 * (sin(q - q_max) - std::sin(arm.reference_angle - q_max));
}

/// l_ref, m.
inline double reference_length(const JointMuscle& m) {
  if (m.reference_length) return *m.reference_length;
  return m.unit.tendon_slack_length +
         m.unit.optimal_fiber_length * std::cos(m.unit.pennation_at_optimal);
}

/// l_MT at the joint angles q (indexed by joint), m.
template <typename Angles>
auto path_length(const JointMuscle& m, const Angles& q) {
  using Scalar = std::decay_t<decltype(q(0))>;
  Scalar l = Scalar(reference_length(m));
  for (const MomentArm& arm : m.arms) l -= path_shortening(arm, Scalar(q(arm.joint)));
  return l;
}

/// v_MT at the joint angles q and rates dq, m/s (positive lengthening).
template <typename Angles>
auto path_velocity(const JointMuscle& m, const Angles& q, const Angles& dq) {
  using Scalar = std::decay_t<decltype(q(0))>;
  Scalar v = Scalar(0.0);
  for (const MomentArm& arm : m.arms) v -= moment_arm(arm, Scalar(q(arm.joint))) * dq(arm.joint);
  return v;
}

/// Adds the joint torques r_j(q_j) F_T of tendon force `force` (N) into tau (indexed by joint).
template <typename Angles, typename Scalar, typename Torques>
void add_joint_torques(const JointMuscle& m, const Angles& q, const Scalar& force, Torques& tau) {
  for (const MomentArm& arm : m.arms) tau(arm.joint) += moment_arm(arm, q(arm.joint)) * force;
}

/// The unit of m with a rigid tendon at joint angles q and rates dq, activation a; its joint
/// torques added into tau.
template <typename Angles, typename Scalar, typename Torques>
MusculotendonStateTpl<Scalar> joint_muscle_rigid(const JointMuscle& m, const Scalar& activation,
                                                 const Angles& q, const Angles& dq, Torques& tau) {
  const MusculotendonStateTpl<Scalar> s =
      musculotendon_rigid<Scalar>(m.unit, activation, path_length(m, q), path_velocity(m, q, dq));
  add_joint_torques(m, q, s.force, tau);
  return s;
}

/// The unit of m with an elastic tendon at joint angles q, fibre length l_M (its state) and
/// activation a; its joint torques added into tau. The state's fiber_velocity is dl_M/dt.
template <typename Angles, typename Scalar, typename Torques>
MusculotendonStateTpl<Scalar> joint_muscle_elastic(const JointMuscle& m, const Scalar& activation,
                                                   const Scalar& fiber_length, const Angles& q,
                                                   Torques& tau) {
  const MusculotendonStateTpl<Scalar> s =
      musculotendon_elastic<Scalar>(m.unit, activation, path_length(m, q), fiber_length);
  add_joint_torques(m, q, s.force, tau);
  return s;
}

/// Throws std::invalid_argument naming the muscle and what is wrong: its unit's parameters
/// (validate(MusculotendonParameters)), its arms (at least one, joints in [0, joints), each
/// once, finite numbers, |r0| in (0, 0.5] m) and a reference length above the tendon's slack.
inline void validate(const JointMuscle& m, int joints) {
  const auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("muscle " + m.name + ": " + what);
  };
  validate(m.unit, m.name);
  require(!m.arms.empty(), "crosses no joint (arms is empty)");
  for (std::size_t a = 0; a < m.arms.size(); ++a) {
    const MomentArm& arm = m.arms[a];
    const std::string at = "arm " + std::to_string(a) + ": ";
    require(arm.joint >= 0 && arm.joint < joints, at + "joint " + std::to_string(arm.joint) +
                                                      " is not one of the " +
                                                      std::to_string(joints) + " joints");
    for (std::size_t b = 0; b < a; ++b)
      require(m.arms[b].joint != arm.joint,
              at + "crosses joint " + std::to_string(arm.joint) + " a second time");
    require(std::isfinite(arm.r0) && std::abs(arm.r0) > 0 && std::abs(arm.r0) <= 0.5,
            at + "r0 must be finite with 0 < |r0| <= 0.5 m");
    require(
        std::isfinite(arm.reference_angle) && (!arm.peak_angle || std::isfinite(*arm.peak_angle)),
        at + "angles must be finite");
  }
  const double l_ref = reference_length(m);
  require(std::isfinite(l_ref) && l_ref > m.unit.tendon_slack_length,
          "reference_length must be finite and longer than the tendon's slack length");
}

}  // namespace saltus
