#pragma once
/// Bodies from anthropometric tables: the paper's body with arms, and scaling a model to a body
/// mass and stature.
///
/// Segment fractions from D. A. Winter, Biomechanics and Motor Control of Human Movement, 4th ed.
/// (Wiley, 2009), Table 4.1 (mass as a fraction of body mass, CoG from the proximal end and
/// radius of gyration about the CoG as fractions of the segment length) and Fig. 4.1 (segment
/// lengths as fractions of stature H). Winter gives no axial radii; those are de Leva's (J.
/// Biomech. 29, 1996, Table 4, males: upper arm 15.8 %, forearm 12.1 % of the segment length).

#include <algorithm>
#include <stdexcept>
#include <string>

#include "saltus/core/model.hpp"
#include "saltus/core/points.hpp"
#include "saltus/core/squat.hpp"

namespace saltus {

/// One segment of a table: fractions of body mass, of stature, and of its own length.
struct SegmentFractions {
  double mass;          ///< of body mass
  double length;        ///< of stature
  double com_proximal;  ///< CoG from the proximal joint, of the segment length
  double gyration;      ///< transverse radius of gyration about the CoG, of the segment length
  double axial;         ///< axial radius of gyration about the CoG, of the segment length
};

/// Winter's upper arm (glenohumeral axis to elbow axis).
inline constexpr SegmentFractions kWinterUpperArm{0.028, 0.186, 0.436, 0.322, 0.158};
/// Winter's forearm and hand (elbow axis to ulnar styloid, the hand's mass included).
inline constexpr SegmentFractions kWinterForearmHand{0.022, 0.146, 0.682, 0.468, 0.121};
/// Winter's hand length (wrist axis to the tip of the middle finger), of stature.
inline constexpr double kWinterHandLength = 0.108;

/// The stature a model stands for: model.stature if set, else the height of its highest point
/// standing (standing_posture).
template <int N>
double stature(const Model& model) {
  if (model.stature > 0) return model.stature;
  DataTpl<double, N> data;
  const VectorU<double, N> U = standing_posture<N>(model);
  position_kinematics(model, data, U, VectorU<double, N>::Zero());
  double top = 0;
  for (const auto& p : body_points(model)) top = std::max(top, point_position(data, p).z());
  return top;
}

/// The paper's body (hemami_wyman_2012) with both arms, lumped as the paper lumps both legs: an
/// upper arm on the shoulder (the top of the trunk, s_4) and a forearm with the hand on the
/// elbow, from Winter's fractions for a body of the model's mass and stature (70 kg, 1.955 m).
/// Hanging along the trunk (the arms' attitudes equal to the trunk's), the arms sit on the
/// trunk's axis; the trunk keeps the rest: its mass, CoG and inertia are reduced so that the
/// whole body's mass, CoG and inertia are the paper's in any posture with the arms hanging, the
/// squat among them. Joints shoulder and elbow; named points toe, head and hand (the fingertip).
inline Model hemami_wyman_2012_arms() {
  Model m = hemami_wyman_2012();
  const double mass = m.total_mass(), H = m.stature;
  auto segment = [&](const char* name, const char* joint, const SegmentFractions& f) {
    BodyTpl<double> b;
    b.name = name;
    b.joint = joint;
    b.parent = m.size() - 1;
    const double L = f.length * H;
    b.mass = 2 * f.mass * mass;                       // both sides
    b.r = Vector3<double>(0, 0, f.com_proximal * L);  // the proximal joint above the CoG
    b.s = Vector3<double>(0, 0, -(1 - f.com_proximal) * L);
    const double It = b.mass * f.gyration * L * f.gyration * L;
    b.inertia = Vector3<double>(It, It, b.mass * f.axial * L * f.axial * L);
    m.bodies.push_back(b);
  };
  segment("upper_arm", "shoulder", kWinterUpperArm);
  segment("forearm", "elbow", kWinterForearmHand);
  auto& forearm = m.bodies[5];
  forearm.points = {{"hand", forearm.s - Vector3<double>(0, 0, kWinterHandLength * H)}};
  // The arms' CoGs along the trunk's axis (trunk frame, from the trunk's CoG), and what they
  // take from the trunk: mass, first moment and transverse and axial inertia.
  auto& trunk = m.bodies[3];
  const auto& upper = m.bodies[4];
  const double z_upper = trunk.s.z() - upper.r.z();
  const double z_fore = z_upper + upper.s.z() - forearm.r.z();
  const double arms = upper.mass + forearm.mass;
  const double moment = upper.mass * z_upper + forearm.mass * z_fore;
  const double transverse = upper.inertia.x() + upper.mass * z_upper * z_upper +
                            forearm.inertia.x() + forearm.mass * z_fore * z_fore;
  const double axial = upper.inertia.z() + forearm.inertia.z();
  // The reduced trunk: its CoG moves by d along its axis so that the first moment is kept.
  trunk.mass -= arms;
  const double d = -moment / trunk.mass;
  const Vector3<double> shift(0, 0, d);
  trunk.inertia -=
      Vector3<double>(transverse + trunk.mass * d * d, transverse + trunk.mass * d * d, axial);
  trunk.r -= shift;
  trunk.s -= shift;
  for (auto& p : trunk.points) p.position -= shift;
  return m;
}

/// The paper's squat with the arms hanging along the trunk: one pitch per body of
/// hemami_wyman_2012_arms().
inline Eigen::Matrix<double, 6, 1> paper_arms_squat_pitch() {
  const Eigen::Vector4d p = paper_squat_pitch();
  Eigen::Matrix<double, 6, 1> out;
  out << p, p(3), p(3);
  return out;
}

/// The model scaled to a body of `mass` kg and `height` m: masses by mass / model mass, lengths
/// (r, s, at, the named points) by height / stature(model), inertias by both (mass ratio times
/// the length ratio squared). Throws ModelError for a mass or height that is not finite and > 0.
template <int N>
Model scaled(const Model& model, double mass, double height) {
  if (!(std::isfinite(mass) && mass > 0))
    throw ModelError("scale.mass must be finite and > 0 kg (got " + std::to_string(mass) + ")");
  if (!(std::isfinite(height) && height > 0))
    throw ModelError("scale.height must be finite and > 0 m (got " + std::to_string(height) + ")");
  const double km = mass / model.total_mass(), kl = height / stature<N>(model);
  Model m = model;
  for (auto& b : m.bodies) {
    b.mass *= km;
    b.inertia *= km * kl * kl;
    b.r *= kl;
    b.s *= kl;
    if (b.at) *b.at *= kl;
    for (auto& p : b.points) p.position *= kl;
  }
  m.stature = height;
  return m;
}

}  // namespace saltus
