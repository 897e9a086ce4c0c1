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

template <int N>
struct MusclesTpl {
  using MomentArms = Eigen::Matrix<double, N, Eigen::Dynamic, 0, N, kMaxPairs>;
  using PairVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPairs, 1>;

  /// E per axis [roll, pitch, yaw]: column k holds pair k's unit moment arms on bodies 1..N.
  std::array<MomentArms, 3> E;
  /// Co-activation stiffness of each pair per axis, N m/rad.
  std::array<PairVector, 3> gain;
  /// Names of the pairs (for outputs), e.g. "toes", "ankle".
  std::array<std::string, kMaxPairs> names;

  int pairs() const { return static_cast<int>(E[1].cols()); }

  /// K = E diag(gain) E' for one axis (N x N, N m/rad).
  Eigen::Matrix<double, N, N> K(int axis) const {
    return E[axis] * gain[axis].asDiagonal() * E[axis].transpose();
  }

  /// A pair whose moment arms do not sum to zero pushes on something outside the body (the
  /// ground, for the toe pair).
  bool is_external(int axis, int k) const { return std::abs(E[axis].col(k).sum()) > 1e-12; }

  /// The N single-joint pairs' block of E (its first N columns): joint torques u from link
  /// torques by u = E_N^-1 N.
  Eigen::Matrix<double, N, N> single_joint_block(int axis) const {
    if (pairs() < N) throw std::invalid_argument("fewer pairs than bodies: no single-joint block");
    return E[axis].template leftCols<N>();
  }
};

using Muscles = MusclesTpl<4>;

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
/// at which the joint alone holds the subtree against gravity); for the toe pair, a tenth of the
/// same for the whole body about the toe. With the gravity compensation Nc any positive gains hold
/// a posture; these set the scale of the response by the weight each joint carries.
template <int N>
MusclesTpl<N> default_muscles(const Model& model) {
  if (model.size() != N)
    throw std::invalid_argument("default_muscles: the model has " + std::to_string(model.size()) +
                                " bodies, not " + std::to_string(N));
  if (N > kMaxPairs) throw std::invalid_argument("default_muscles: too many bodies");
  // CoGs upright (every attitude the identity), and each subtree's weight and first moment.
  std::array<Eigen::Vector3d, N> x, moment;
  std::array<double, N> mass;
  x[0] = Eigen::Vector3d::Zero();
  for (int c = 1; c < N; ++c)
    x[c] = x[model.bodies[c].parent] + model.joint_on_parent(c) - model.bodies[c].r;
  for (int c = 0; c < N; ++c) {
    mass[c] = model.bodies[c].mass;
    moment[c] = mass[c] * x[c];
  }
  for (int c = N - 1; c > 0; --c) {
    mass[model.bodies[c].parent] += mass[c];
    moment[model.bodies[c].parent] += moment[c];
  }
  const double g = model.gravity.norm();
  MusclesTpl<N> m;
  typename MusclesTpl<N>::MomentArms E = MusclesTpl<N>::MomentArms::Zero(N, N);
  typename MusclesTpl<N>::PairVector gain(N);
  const Eigen::Vector3d toe = model.bodies[0].r;
  E(0, 0) = 1;
  gain(0) = std::max(1.0, 0.1 * mass[0] * g * (moment[0] / mass[0] - toe).norm());
  m.names[0] = "toes";
  for (int c = 1; c < N; ++c) {
    E(model.bodies[c].parent, c) = -1;
    E(c, c) = 1;
    const Eigen::Vector3d joint = x[c] + model.bodies[c].r;
    gain(c) = std::max(1.0, mass[c] * g * (moment[c] / mass[c] - joint).norm());
    m.names[c] = model.joint_name(c);
  }
  for (int a = 0; a < 3; ++a) {
    m.E[a] = E;
    m.gain[a] = gain;
  }
  return m;
}

}  // namespace saltus
