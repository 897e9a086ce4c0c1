#pragma once
/// Muscle-like actuator pairs (section 3.1, eq. 20). Per rotation axis (roll, pitch, yaw) a
/// moment-arm matrix E (bodies x pairs) and a co-activation gain per pair give the position gain
/// K = E diag(gain) E' and the velocity gain L = ratio K.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "saltus/core/model.hpp"

namespace saltus {

/// At most this many pairs per axis (so pair torques live on the stack).
inline constexpr int kMaxPairs = 16;

/// The muscle pairs of N bodies; N = Eigen::Dynamic sizes them at run time (at most kMaxBodies
/// rows), as a scenario holds them. Either converts to the other of the same size.
template <int N>
struct MusclesTpl {
  static constexpr int kMaxRows = N == Eigen::Dynamic ? kMaxBodies : N;
  using MomentArms = Eigen::Matrix<double, N, Eigen::Dynamic, 0, kMaxRows, kMaxPairs>;
  using PairVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPairs, 1>;
  using BodyMatrix = Eigen::Matrix<double, N, N, 0, kMaxRows, kMaxRows>;

  MusclesTpl() = default;
  template <int M>
  MusclesTpl(const MusclesTpl<M>& other)  // NOLINT(google-explicit-constructor): same data
      : gain(other.gain), names(other.names) {
    if (N != Eigen::Dynamic && other.bodies() != N)
      throw std::invalid_argument("muscles of " + std::to_string(other.bodies()) +
                                  " bodies where " + std::to_string(N) + " are needed");
    for (int a = 0; a < 3; ++a) E[a] = other.E[a];
  }

  /// E per axis [roll, pitch, yaw]: column k holds pair k's unit moment arms on bodies 1..N.
  std::array<MomentArms, 3> E;
  /// Co-activation stiffness of each pair per axis, N m/rad.
  std::array<PairVector, 3> gain;
  /// Names of the pairs (for outputs), e.g. "toes", "ankle".
  std::array<std::string, kMaxPairs> names;

  int pairs() const { return static_cast<int>(E[1].cols()); }
  int bodies() const { return static_cast<int>(E[1].rows()); }

  /// K = E diag(gain) E' for one axis (N x N, N m/rad).
  BodyMatrix K(int axis) const { return E[axis] * gain[axis].asDiagonal() * E[axis].transpose(); }

  /// A pair whose moment arms do not sum to zero pushes on something outside the body (the
  /// ground, for the toe pair).
  bool is_external(int axis, int k) const { return std::abs(E[axis].col(k).sum()) > 1e-12; }

  /// The N single-joint pairs' block of E (its first N columns): joint torques u from link
  /// torques by u = E_N^-1 N.
  BodyMatrix single_joint_block(int axis) const {
    if (pairs() < bodies())
      throw std::invalid_argument("fewer pairs than bodies: no single-joint block");
    return E[axis].leftCols(bodies());
  }
};

/// Muscles sized at run time (a scenario's).
using Muscles = MusclesTpl<Eigen::Dynamic>;

/// The paper's six pairs per axis, gains [50 250 150 150 150 150] N m/rad on every axis. Four
/// single-joint pairs: toes (ground-foot), ankle (foot-leg), knee (leg-thigh), hip
/// (thigh-trunk); and two two-joint pairs: gastrocnemius (foot-thigh, across ankle and knee) and
/// rectus_femoris_hamstrings (leg-trunk, across knee and hip).
///
/// Signs (pitch; relative angles ankle = pitch_leg - pitch_foot, knee = pitch_thigh - pitch_leg,
/// hip = pitch_trunk - pitch_thigh): the single-joint pair k's torque u_k is the torque conjugate
/// to its joint's angle (E_4 = D' for q = D pitch), so u > 0 turns the foot's ankle end up about
/// the toe (heel up) at the toes, dorsiflexes the ankle, extends the knee and flexes the hip.
/// Column 5 = -(ankle + knee): u_5 > 0 plantar-flexes the ankle and flexes the knee, as the
/// gastrocnemius does. Column 6 = knee + hip: u_6 > 0 extends the knee and flexes the hip (rectus
/// femoris), u_6 < 0 flexes the knee and extends the hip (hamstrings).
inline Muscles paper_muscles() {
  Muscles m;
  Muscles::MomentArms E(4, 6);
  E << 1, -1, 0, 0, 1, 0,  //
      0, 1, -1, 0, 0, -1,  //
      0, 0, 1, -1, -1, 0,  //
      0, 0, 0, 1, 0, 1;
  Muscles::PairVector g(6);
  g << 50, 250, 150, 150, 150, 150;
  for (int a = 0; a < 3; ++a) {
    m.E[a] = E;
    m.gain[a] = g;
  }
  const char* names[6] = {"toes", "ankle",         "knee",
                          "hip",  "gastrocnemius", "rectus_femoris_hamstrings"};
  for (int k = 0; k < 6; ++k) m.names[k] = names[k];
  return m;
}

/// The default muscles of a model of N bodies: per axis, a toe pair (ground-root, moment arm 1
/// on the root) and one single-joint pair per joint (moment arms -1 on the parent, +1 on the
/// child, as the paper's ankle, knee and hip pairs), named after the joints. Gains, the same on
/// every axis: for the joint of body c, the weight of the subtree rooted at c times the distance
/// from the joint to that subtree's CoG with every body upright, at least 1 N m/rad (the stiffness
/// at which the joint alone holds the subtree against gravity); for the toe pair, the same for the
/// whole body about the toe. These set the scale of the response by the weight each joint
/// carries. The toe pair must not be much weaker than the ankle's: the light foot between the two
/// then has a fast out-of-plane mode that the velocity feedback destabilises (with the paper's
/// squat and a toe pair at a tenth of this, the linearised squat grows at about 4000 1/s).
inline Muscles default_muscles(const Model& model) {
  const int n = model.size();
  if (n < 1 || n > kMaxBodies) throw std::invalid_argument("default_muscles: too many bodies");
  // CoGs upright (every attitude the identity), and each subtree's weight and first moment.
  BodyColumns x(3, n), moment(3, n);
  BodyValues mass(n);
  x.col(0).setZero();
  for (int c = 1; c < n; ++c)
    x.col(c) = x.col(model.bodies[c].parent) + model.joint_on_parent(c) - model.bodies[c].r;
  for (int c = 0; c < n; ++c) {
    mass(c) = model.bodies[c].mass;
    moment.col(c) = mass(c) * x.col(c);
  }
  for (int c = n - 1; c > 0; --c) {
    mass(model.bodies[c].parent) += mass(c);
    moment.col(model.bodies[c].parent) += moment.col(c);
  }
  // One pair per joint, -1 on the parent and +1 on the child, after the toe pair.
  const double g = model.gravity.norm();
  Muscles m;
  Muscles::MomentArms E = Muscles::MomentArms::Zero(n, n);
  Muscles::PairVector gain(n);
  const Eigen::Vector3d toe = model.bodies[0].r;
  E(0, 0) = 1;
  gain(0) = std::max(1.0, mass(0) * g * (moment.col(0) / mass(0) - toe).norm());
  m.names[0] = "toes";
  for (int c = 1; c < n; ++c) {
    E(model.bodies[c].parent, c) = -1;
    E(c, c) = 1;
    const Eigen::Vector3d joint = x.col(c) + model.bodies[c].r;
    gain(c) = std::max(1.0, mass(c) * g * (moment.col(c) / mass(c) - joint).norm());
    m.names[c] = model.joint_name(c);
  }
  for (int a = 0; a < 3; ++a) {
    m.E[a] = E;
    m.gain[a] = gain;
  }
  return m;
}

/// default_muscles(model) sized at compile time; throws std::invalid_argument unless the model
/// has N bodies.
template <int N>
MusclesTpl<N> default_muscles(const Model& model) {
  if (model.size() != N)
    throw std::invalid_argument("default_muscles: the model has " + std::to_string(model.size()) +
                                " bodies, not " + std::to_string(N));
  return MusclesTpl<N>(default_muscles(model));
}

}  // namespace saltus
