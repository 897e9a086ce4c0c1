#pragma once
/// An independent Simbody model of a saltus tree of rigid bodies (the four-body chain of Hemami &
/// Wyman (2012), its arms model, any tree saltus takes), for cross-checking saltus
/// (crosscheck/). Built only when Simbody is found.
///
/// Bodies, parent first as in saltus: the root (the foot) on a MobilizedBody::Free from Ground
/// (or on a MobilizedBody::Pin, SimbodyOptions::root_pin: the foot flat on the ground), every
/// other body on a MobilizedBody::Ball from its parent (inboard frame at the joint point
/// `at` on the parent, outboard at r_i of the child, both axis-aligned with the body frames).
/// Every body frame is the body's principal axes at its CoG, as in saltus. Contact is a
/// Constraint::Ball between Ground at the origin and the root at r_1, enabled in contact and
/// disabled in flight. Actuation is a Force::Custom that converts Simbody's state to saltus's
/// (U, W), calls a torque callback (saltus::controller_torques, see saltus_bridge.hpp, or given
/// link torques) and applies each N_i (body frame) as the Ground-frame torque A_i N_i.
///
/// Simbody 3.7's headers do not compile as C++20 (ambiguous reversed operator== of its index
/// types), and saltus needs C++20, so this header has no Simbody type in it: the Simbody side is
/// compiled as C++17 behind a pimpl, and talks to saltus only through Eigen types.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace saltus::crosscheck {

using Vec15 = Eigen::Matrix<double, 15, 1>;
using Torques = Eigen::Matrix<double, 3, 4>;  ///< N_i, one column per body, body frames

/// One body's constant parameters, copied from a saltus body (saltus_bridge.hpp: tree_params).
/// Vectors in the body frame (principal axes) from its CoG; `at` in the parent's frame.
struct BodyParams {
  int parent = -1;  ///< index of the parent body (listed before this one); -1 for the root
  double mass = 1;
  Eigen::Vector3d inertia = Eigen::Vector3d::Ones();  ///< principal moments about the CoG
  Eigen::Vector3d at = Eigen::Vector3d::Zero();       ///< the joint point on the parent (not root)
  Eigen::Vector3d r = Eigen::Vector3d::Zero();        ///< own joint point; the root's: the toe
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
};

/// The constant parameters of a tree: bodies parent first, the root (index 0) on the ground.
struct TreeParams {
  std::vector<BodyParams> bodies;
  Eigen::Vector3d gravity{0, 0, -9.81};
  int size() const { return static_cast<int>(bodies.size()); }
  /// Whether this is a four-body chain (every body's parent the body before it); the joint
  /// points may be anywhere.
  bool is_four_body_chain() const;
};
/// The four-body chain's parameters are a TreeParams with four bodies (saltus_bridge.hpp:
/// chain_params).
using ChainParams = TreeParams;

/// Link torques at saltus's state (U, W) of a four-body chain; empty = passive (no torques).
using TorqueFn = std::function<void(const Vec15& U, const Vec15& W, Torques& N)>;
/// Link torques at saltus's state (U, W) of any tree (3 + 3N entries each); N is 3 x N, zero
/// on entry, one column per body in its body frame.
using TreeTorqueFn =
    std::function<void(const Eigen::VectorXd& U, const Eigen::VectorXd& W, Eigen::Matrix3Xd& N)>;

/// saltus's attitude convention, A = Ry(pitch) Rx(roll) Rz(yaw), re-implemented here.
Eigen::Matrix3d attitude(const Eigen::Vector3d& roll_pitch_yaw);
/// Its inverse: [roll, pitch, yaw] with roll in [-pi/2, pi/2] and pitch, yaw in (-pi, pi].
/// With s = sin, c = cos: A(1,2) = -s_r, A(1,0) = s_y c_r, A(1,1) = c_y c_r, A(0,2) = s_p c_r,
/// A(2,2) = c_p c_r, so roll = atan2(-A(1,2), hypot(A(1,0), A(1,1))) (= asin(-A(1,2)) for
/// |roll| < pi/2), pitch = atan2(A(0,2), A(2,2)), yaw = atan2(A(1,0), A(1,1)).
Eigen::Vector3d angles_from_rotation(const Eigen::Matrix3d& A);

enum class SimbodyIntegrator { runge_kutta_merson, cpodes };

/// The root on a pin (revolute) joint to Ground instead of the free joint: about the line
/// through its points a and b (body frame, from its CoG), held where the reference pose (root
/// CoG `cog`, rotation `rotation`) puts them. A foot held on the ground at two sticking points.
struct RootPin {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d cog = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

struct SimbodyOptions {
  TorqueFn torques;            ///< four-body chains only; empty: passive
  TreeTorqueFn tree_torques;   ///< any tree (not with `torques`); empty: passive
  bool liftoff_event = false;  ///< disable the contact when Gamma_z falls through zero
  SimbodyIntegrator integrator = SimbodyIntegrator::runge_kutta_merson;
  double accuracy = 1e-12;
  double constraint_tolerance = 1e-12;
  bool allow_interpolation = false;  ///< false: the integrator stops exactly at stepTo times
  std::optional<RootPin> root_pin;   ///< empty: the root on a free joint
};

/// The Simbody model of a tree of any size; states are saltus's (U, W), 3 + 3N entries each.
class SimbodyTree {
 public:
  /// Throws std::invalid_argument for a parent that is not listed before its child, or
  /// options.torques on a tree that is not a four-body chain, and what Simbody throws for
  /// inertias it refuses (principal moments breaking the triangle inequality).
  SimbodyTree(const TreeParams& params, SimbodyOptions options);
  ~SimbodyTree();
  SimbodyTree(const SimbodyTree&) = delete;
  SimbodyTree& operator=(const SimbodyTree&) = delete;

  int size() const;  ///< N, the number of bodies

  /// Sets the state to saltus's (U, W) at time t (contact enabled or disabled) and initializes
  /// the integrator from it. (U, W) should satisfy the pin when contact (saltus::pin_toe), and
  /// the root pin when there is one (then contact must be false: throws std::invalid_argument).
  void reset(const Eigen::VectorXd& U, const Eigen::VectorXd& W, bool contact, double t = 0);
  /// Integrates to t (events handled by a SimTK::TimeStepper).
  void step_to(double t);

  // --- the current state (after reset or step_to) ---
  double time() const;
  bool in_contact() const;
  /// saltus's (U, W): A_i -> angles, Omega_i = A_i' w_i, X_1 and V_1 = root CoG location and
  /// velocity.
  void to_saltus(Eigen::VectorXd& U, Eigen::VectorXd& W) const;
  /// saltus's dW/dt: dV_1/dt = the root CoG's acceleration, dOmega_i/dt = A_i' dw_i/dt (the
  /// Omega_i x Omega_i term of d(A_i' w_i)/dt vanishes).
  void accelerations(Eigen::VectorXd& Wdot) const;
  Eigen::Vector3d body_cog(int i) const;  ///< i = 0..N-1, inertial, m
  Eigen::Vector3d body_cog_velocity(int i) const;
  Eigen::Vector3d system_cog() const;
  Eigen::Matrix3d body_rotation(int i) const;
  /// Gamma_1: force of the ground on the toe, inertial, N (zero when the contact is disabled).
  Eigen::Vector3d gamma1() const;
  /// With a root pin: the ground's force on the root through it (inertial, N) and its moment
  /// about the pin's point a (N m); zero without one.
  Eigen::Vector3d pin_force() const;
  Eigen::Vector3d pin_moment() const;
  /// Constraint::Ball::getBallReactionForceOnBody2, re-expressed in Ground (zero if disabled).
  Eigen::Vector3d raw_reaction_on_foot_ground() const;
  Eigen::Vector3d contact_position_error() const;
  double max_abs_udot() const;
  Eigen::Matrix3Xd applied_link_torques() const;  ///< what the custom force applies now
  long steps_taken() const;
  /// Time the lift-off event fired (liftoff_event), or a negative number.
  double liftoff_time() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The four-body chain, with saltus's fixed-size state (Vec15) and torques (Torques).
class SimbodyChain : public SimbodyTree {
 public:
  /// Throws std::invalid_argument unless params is a four-body chain.
  SimbodyChain(const ChainParams& params, SimbodyOptions options);
  using SimbodyTree::to_saltus;
  void to_saltus(Vec15& U, Vec15& W) const;
  Torques applied_link_torques() const;
};

}  // namespace saltus::crosscheck
