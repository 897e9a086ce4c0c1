#pragma once
/// A compliant ground: every point below z = 0 feels a force that depends on its depth and
/// velocity alone, so there are no contact modes and no events. With the depth d = -p_z > 0 and
/// its rate dd = -v_z, the normal force is Hunt and Crossley's (J. Appl. Mech. 42, 1975),
///   F_z = k d^n (1 + 3/2 c dd),   clamped at F_z >= 0 (the ground never pulls),
/// and the friction a regularised Coulomb force opposing the slip,
///   F_h = -mu F_z v_h / sqrt(|v_h|^2 + v_s^2),
/// which is mu F_z in magnitude when the slip is well above the transition speed v_s. These are
/// the forms of OpenSim's HuntCrossleyForce and SmoothSphereHalfSpaceForce (Marhefka and Orin,
/// IEEE Trans. SMC-A 29, 1999, on the dissipation).

#include <cmath>
#include <span>

#include "saltus/core/contact.hpp"

namespace saltus {

/// The compliant ground's parameters.
struct CompliantGround {
  double stiffness = 0.0;          ///< k, N / m^n
  double exponent = 1.5;           ///< n (1.5: Hertz's sphere)
  double dissipation = 0.0;        ///< c, s/m
  double mu = 0.8;                 ///< friction coefficient
  double transition_speed = 0.01;  ///< v_s, m/s
};

/// The ground's force on a point at position p moving at v (inertial), zero above the ground.
template <typename Scalar>
Vector3<Scalar> hunt_crossley_force(const Vector3<Scalar>& p, const Vector3<Scalar>& v,
                                    const CompliantGround& ground) {
  using std::pow;
  using std::sqrt;
  Vector3<Scalar> F = Vector3<Scalar>::Zero();
  const Scalar depth = -p.z();
  if (!(depth > Scalar(0))) return F;
  const Scalar rate = -v.z();
  const Scalar fz = ground.stiffness * pow(depth, ground.exponent) *
                    (Scalar(1) + 1.5 * ground.dissipation * rate);
  if (!(fz > Scalar(0))) return F;
  const Scalar vs2 = Scalar(ground.transition_speed * ground.transition_speed);
  const Scalar slip = sqrt(v.x() * v.x() + v.y() * v.y() + vs2);
  F.x() = -ground.mu * fz * v.x() / slip;
  F.y() = -ground.mu * fz * v.y() / slip;
  F.z() = fz;
  return F;
}

/// dW/dt for the state whose kinematics data holds (forward_kinematics), under link torques N_i
/// (3 x N, body frames), with every point of `points` (GroundPoint::mode and anchor are not
/// read) pushed by the compliant ground: M dW/dt = rhs + sum_c J_c' F_c. The forces go to
/// `forces` (zero for a point above the ground). Fills data.M, data.rhs and data.llt; returns
/// data.Wdot.
template <typename MScalar, typename Scalar, int N, typename DN>
const typename DataTpl<Scalar, N>::VectorW& compliant_dynamics(const ModelTpl<MScalar>& model,
                                                               DataTpl<Scalar, N>& data,
                                                               const Eigen::MatrixBase<DN>& Ni,
                                                               std::span<const GroundPoint> points,
                                                               const CompliantGround& ground,
                                                               ContactForcesTpl<Scalar>& forces) {
  const int k = detail::factor_for_points(model, data, Ni, points, "compliant_dynamics");
  VectorU<Scalar, N> b = data.rhs;
  forces.count = k;
  for (int c = 0; c < k; ++c) {
    const GroundPoint& gp = points[c];
    const Vector3<Scalar> F =
        hunt_crossley_force<Scalar>(point_position(data, gp.body, gp.position),
                                    point_velocity(data, gp.body, gp.position), ground);
    forces.force[c] = F;
    if (!(F.z() > Scalar(0))) continue;  // above the ground
    b.noalias() += point_jacobian(model, data, gp.body, gp.position).transpose() * F;
  }
  data.Wdot = data.llt.solve(b);
  return data.Wdot;
}

}  // namespace saltus
