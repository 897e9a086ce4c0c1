#pragma once
/// The columns of trajectory.csv: their names and their order, generated from the model (its
/// number of bodies, its joints and its points), the number of muscle pairs and the
/// musculotendons' names, and the stick figure drawn through those points. The trajectory writer
/// (write_trajectory_csv()) and the figures (render_figures()) both ask these functions for the
/// names they write and read.

#include <string>
#include <string_view>
#include <vector>

#include "saltus/core/model.hpp"

namespace saltus {

/// What a trajectory column holds, in the order of the columns.
enum class Quantity {
  time,              ///< t, s
  phase,             ///< phase (its name)
  foot,              ///< foot_x..z: the foot's CoG, m
  com,               ///< com_x..z: the whole body's CoG, m
  com_velocity,      ///< com_vx..vz, m/s
  pitch,             ///< pitch_1..N, rad
  pitch_rate,        ///< pitch_rate_1..N, rad/s
  roll,              ///< roll_1..N, rad
  yaw,               ///< yaw_1..N, rad
  roll_rate,         ///< roll_rate_1..N, rad/s
  yaw_rate,          ///< yaw_rate_1..N, rad/s
  gamma,             ///< gamma_x..z: the ground's force on the toe, N
  kinetic,           ///< J
  potential,         ///< J
  energy,            ///< kinetic + potential, J
  work,              ///< the actuators' work since t = 0, J
  ground_work,       ///< the ground's work on the feet's points since t = 0, J
  ground_energy,     ///< the compliant ground's elastic energy, J
  dissipated,        ///< what the ground dissipated since t = 0, J
  u_pitch,           ///< u_pitch_1..P: the muscle pairs' pitch torques, N m
  joint_torque,      ///< joint_torque_<joint>: pitch joint torques, N m
  n_pitch,           ///< n_pitch_1..N: pitch link torques, N m
  external_torque,   ///< external_torque_x..z, N m
  point,             ///< <point>_x..z: the named points' positions, m
  contact_velocity,  ///< <point>_vx..vz: the feet's points' velocities, m/s
  contact_force,     ///< gamma_<point>_x..z: the ground's force on each of the feet's points, N
  contact_state,     ///< <point>_state: each foot point's state (free, stick, slide, pressed)
  fiber_work,        ///< the musculotendons' fibres' work since t = 0, J
  muscle_work,       ///< the musculotendons' work on the joints they cross since t = 0, J
  excitation,        ///< <muscle>_excitation, in [0, 1]
  activation,        ///< <muscle>_activation, in [0, 1]
  muscle_force,      ///< <muscle>_force: the tendon's force, N
  fiber_length,      ///< <muscle>_fiber_length, m
  fiber_velocity,    ///< <muscle>_fiber_velocity, m/s (negative shortening)
  fiber_power,       ///< <muscle>_fiber_power: the fibre's work rate, W (positive shortening)
  tendon_energy,     ///< <muscle>_tendon_energy: the tendon's elastic energy, J
};

/// How many columns a quantity has, and what numbers them.
enum class ColumnKind {
  scalar,             ///< one column
  vector,             ///< x, y, z
  per_body,           ///< one a body, 1..N
  per_pair,           ///< one a muscle pair, 1..P
  per_joint,          ///< one a joint, by its name
  per_point,          ///< x, y, z for every named point
  per_contact_point,  ///< x, y, z for each of the feet's points
  per_contact_state,  ///< one for each of the feet's points (a word, as phase)
  muscle_total,       ///< one column in a run with musculotendons, none without
  per_muscle,         ///< one a musculotendon, by its name
};
ColumnKind column_kind(Quantity q);

/// A line of the stick figure: body `body` drawn from point `from` to point `to` (indices into
/// TrajectoryShape::points).
struct StickSegment {
  int body = 0;
  int from = 0, to = 0;
  bool operator==(const StickSegment&) const = default;
};

/// What the columns depend on: the model's bodies, joints and points, the pairs and the
/// musculotendons; and what the figures draw with them: the bodies' names and the stick figure.
struct TrajectoryShape {
  int bodies = 0;                           ///< N
  std::vector<std::string> joints;          ///< in column order
  std::vector<std::string> points;          ///< in column order
  int pairs = 0;                            ///< P
  std::vector<std::string> body_names;      ///< in body order, for the legends (empty: "body k")
  std::vector<StickSegment> segments;       ///< the stick figure, in body order
  std::vector<std::string> contact_points;  ///< the feet's points (is_foot_point()), in order
  std::vector<std::string> muscles;         ///< the musculotendons, control.musculotendons' order
  bool operator==(const TrajectoryShape&) const = default;
};

/// The shape of the trajectory of a run of `model` (Sample) with `pairs` muscle pairs: its N
/// bodies and their names; the joints "toes" (the toe pair) then model.joint_name(i) of bodies
/// 2..N; the points of body_points(model), and of them the feet's; and the stick figure, every body
/// drawn from its base (the contact point for the root, its joint for the others) to each of its
/// children's joints and to each of its own named points (its tip included), the segments in body
/// order; and the musculotendons `muscles`, by name. std::invalid_argument for a model without
/// bodies.
TrajectoryShape model_shape(const Model& model, int pairs, std::vector<std::string> muscles = {});

/// The shape of the paper's four-body chain, model_shape(hemami_wyman_2012(), pairs): joints
/// kJointNames, points kPointNames, segments toe-ankle and toe-heel (foot), ankle-knee (leg),
/// knee-hip (thigh) and hip-head (trunk).
TrajectoryShape chain_shape(int pairs);

/// One column: what it holds, which body, pair, joint, point or musculotendon (from 0) and which
/// axis (x, y, z = 0, 1, 2), and its name.
struct TrajectoryColumn {
  Quantity quantity = Quantity::time;
  int index = 0;
  int axis = 0;
  std::string name;
};

/// Every column of a trajectory of this shape, in order: t, phase, foot_x..z, com_x..z,
/// com_vx..vz, pitch_1..N, pitch_rate_1..N, roll_1..N, yaw_1..N, roll_rate_1..N, yaw_rate_1..N,
/// gamma_x..z, kinetic, potential, energy, work, ground_work, ground_energy, dissipated,
/// u_pitch_1..P, joint_torque_<joint> per joint,
/// n_pitch_1..N, external_torque_x..z, <point>_x, _y, _z per point, then for the feet's points
/// <point>_vx, _vy, _vz each, gamma_<point>_x, _y, _z each and <point>_state each; then, with
/// musculotendons, fiber_work, muscle_work, and <muscle>_excitation, _activation, _force,
/// _fiber_length, _fiber_velocity, _fiber_power and _tendon_energy, each quantity for every
/// musculotendon in turn. std::invalid_argument for a negative count.
std::vector<TrajectoryColumn> trajectory_layout(const TrajectoryShape& shape);

/// The names of single columns; std::invalid_argument if the quantity is not of that kind.
std::string scalar_column(Quantity q);          ///< "t", "energy", "fiber_work" (muscle_total too)
std::string axis_column(Quantity q, int axis);  ///< "foot_x", "com_vz"
std::string body_column(Quantity q, int body);  ///< body from 0: "pitch_1"
std::string pair_column(int pair);              ///< pair from 0: "u_pitch_1"
std::string joint_column(std::string_view joint);            ///< "joint_torque_knee"
std::string point_column(std::string_view point, int axis);  ///< "toe_x"
/// The feet's points' columns: "heel_vz", "gamma_heel_z", "heel_state".
std::string contact_point_column(Quantity q, std::string_view point, int axis);
std::string contact_state_column(std::string_view point);
/// A musculotendon's column: "vasti_activation", "soleus_fiber_length".
std::string muscle_column(Quantity q, std::string_view muscle);

/// body_column(q, 0..bodies-1).
std::vector<std::string> body_columns(Quantity q, int bodies);

}  // namespace saltus
