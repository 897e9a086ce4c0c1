#pragma once
/// The points of a body that outputs draw and the ground watches: the contact point, every joint
/// and every named point, with their positions and velocities.

#include <string>
#include <vector>

#include "saltus/core/kinematics.hpp"

namespace saltus {

/// A point fixed on body `body`, at `position` in its frame (from its CoG).
struct BodyPoint {
  enum class Kind { contact, joint, named };
  std::string name;
  Kind kind = Kind::named;
  int body = 0;
  Vector3<double> position;
};

/// The model's points, in this order: the contact point r_1 (named by the root's named point
/// there, else "toe"); the joint of every body after the root, in body order, placed on the
/// parent (at); every other named point, in body order; and for a body with neither children nor
/// named points, its top s, named "<body>_tip". For the paper's body: toe, ankle, knee, hip,
/// head.
inline std::vector<BodyPoint> body_points(const Model& model) {
  std::vector<BodyPoint> out;
  const auto& root = model.bodies[0];
  std::string contact = "toe";
  for (const auto& p : root.points)
    if (p.position == root.r) {
      contact = p.name;
      break;
    }
  out.push_back({contact, BodyPoint::Kind::contact, 0, root.r});
  for (int i = 1; i < model.size(); ++i)
    out.push_back({model.joint_name(i), BodyPoint::Kind::joint, model.bodies[i].parent,
                   model.joint_on_parent(i)});
  for (int i = 0; i < model.size(); ++i) {
    const auto& b = model.bodies[i];
    for (const auto& p : b.points)
      if (!(i == 0 && p.name == contact))
        out.push_back({p.name, BodyPoint::Kind::named, i, p.position});
    bool leaf = true;
    for (int c = i + 1; c < model.size(); ++c) leaf = leaf && model.bodies[c].parent != i;
    if (leaf && b.points.empty()) out.push_back({b.name + "_tip", BodyPoint::Kind::named, i, b.s});
  }
  return out;
}

/// Whether a point (body_points()) is one of the feet's, which can stand on the ground: the root
/// body's contact point and named points (not the joints placed on it).
inline bool is_foot_point(const BodyPoint& p) {
  return p.body == 0 && p.kind != BodyPoint::Kind::joint;
}

/// Position of point p (inertial, m): X_b + A_b p (needs position_kinematics).
template <typename Scalar, int N>
Vector3<Scalar> point_position(const DataTpl<Scalar, N>& data, const BodyPoint& p) {
  return data.X[p.body] + data.A[p.body] * p.position.template cast<Scalar>();
}

/// Velocity of point p (inertial, m/s): V_b + A_b (Omega_b x p).
template <typename Scalar, int N>
Vector3<Scalar> point_velocity(const DataTpl<Scalar, N>& data, const BodyPoint& p) {
  return data.V[p.body] +
         data.A[p.body] * data.omega[p.body].cross(p.position.template cast<Scalar>());
}

}  // namespace saltus
