#pragma once
/// An independent Simbody model of the four-body chain of Hemami & Wyman (2012), for
/// cross-checking saltus (crosscheck/). Built only when Simbody is found.
///
/// Bodies: the foot on a MobilizedBody::Free from Ground, the leg, thigh and trunk each on a
/// MobilizedBody::Ball from the previous body (inboard frame at s_i of the parent, outboard at
/// r_{i+1} of the child, both axis-aligned with the body frames). Every body frame is the body's
/// principal axes at its CoG, as in saltus. Contact is a Constraint::Ball between Ground at the
/// origin and the foot at r_1, enabled in contact and disabled in flight. Actuation is a
/// Force::Custom that converts Simbody's state to saltus's (U, W), calls a torque callback
/// (saltus::controller_torques, see saltus_bridge.hpp) and applies each N_i (body frame) as the
/// Ground-frame torque A_i N_i.
///
/// Simbody 3.7's headers do not compile as C++20 (ambiguous reversed operator== of its index
/// types), and saltus needs C++20, so this header has no Simbody type in it: the Simbody side is
/// compiled as C++17 behind a pimpl, and talks to saltus only through Eigen types.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>

namespace saltus::crosscheck {

using Vec15 = Eigen::Matrix<double, 15, 1>;
using Torques = Eigen::Matrix<double, 3, 4>;  ///< N_i, one column per body, body frames

/// The constant parameters, copied from a saltus::Model (saltus_bridge.hpp: chain_params).
struct ChainParams {
  std::array<double, 4> mass{};
  std::array<Eigen::Vector3d, 4> inertia, r, s;  ///< principal moments; r_i, s_i from the CoG
  Eigen::Vector3d gravity{0, 0, -9.81};
};

/// Link torques at saltus's state (U, W); empty = passive (no torques).
using TorqueFn = std::function<void(const Vec15& U, const Vec15& W, Torques& N)>;

/// saltus's attitude convention, A = Ry(pitch) Rx(roll) Rz(yaw), re-implemented here.
Eigen::Matrix3d attitude(const Eigen::Vector3d& roll_pitch_yaw);
/// Its inverse: [roll, pitch, yaw] with roll in [-pi/2, pi/2] and pitch, yaw in (-pi, pi].
/// With s = sin, c = cos: A(1,2) = -s_r, A(1,0) = s_y c_r, A(1,1) = c_y c_r, A(0,2) = s_p c_r,
/// A(2,2) = c_p c_r, so roll = atan2(-A(1,2), hypot(A(1,0), A(1,1))) (= asin(-A(1,2)) for
/// |roll| < pi/2), pitch = atan2(A(0,2), A(2,2)), yaw = atan2(A(1,0), A(1,1)).
Eigen::Vector3d angles_from_rotation(const Eigen::Matrix3d& A);

enum class SimbodyIntegrator { runge_kutta_merson, cpodes };

struct SimbodyOptions {
  TorqueFn torques;            ///< empty: passive
  bool liftoff_event = false;  ///< disable the contact when Gamma_z falls through zero
  SimbodyIntegrator integrator = SimbodyIntegrator::runge_kutta_merson;
  double accuracy = 1e-12;
  double constraint_tolerance = 1e-12;
  bool allow_interpolation = false;  ///< false: the integrator stops exactly at stepTo times
};

class SimbodyChain {
 public:
  SimbodyChain(const ChainParams& params, SimbodyOptions options);
  ~SimbodyChain();
  SimbodyChain(const SimbodyChain&) = delete;
  SimbodyChain& operator=(const SimbodyChain&) = delete;

  /// Sets the state to saltus's (U, W) at time t (contact enabled or disabled) and initializes
  /// the integrator from it. (U, W) should satisfy the pin when contact (saltus::pin_toe).
  void reset(const Vec15& U, const Vec15& W, bool contact, double t = 0);
  /// Integrates to t (events handled by a SimTK::TimeStepper).
  void step_to(double t);

  // --- the current state (after reset or step_to) ---
  double time() const;
  bool in_contact() const;
  /// saltus's (U, W): A_i -> angles, Omega_i = A_i' w_i, X_1 and V_1 = foot CoG location and
  /// velocity.
  void to_saltus(Vec15& U, Vec15& W) const;
  Eigen::Vector3d body_cog(int i) const;  ///< i = 0..3, inertial, m
  Eigen::Vector3d body_cog_velocity(int i) const;
  Eigen::Vector3d system_cog() const;
  Eigen::Matrix3d body_rotation(int i) const;
  /// Gamma_1: force of the ground on the toe, inertial, N (zero when the contact is disabled).
  Eigen::Vector3d gamma1() const;
  /// Constraint::Ball::getBallReactionForceOnBody2, re-expressed in Ground (zero if disabled).
  Eigen::Vector3d raw_reaction_on_foot_ground() const;
  Eigen::Vector3d contact_position_error() const;
  double max_abs_udot() const;
  Torques applied_link_torques() const;  ///< what the custom force applies now (body frames)
  long steps_taken() const;
  /// Time the lift-off event fired (liftoff_event), or a negative number.
  double liftoff_time() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace saltus::crosscheck
