#pragma once
/// Limits of a joint's pitch torque: what its actuators can give at an angle and a speed (a
/// torque-angle-velocity limit), and the passive torque that keeps it within its range (a range
/// limit, as a stiff one-sided spring and damper). Both act on the joint torques tau = E_N^-1 N
/// of the single-joint pairs (pitch), after the controller: the torque limit clamps tau, then
/// the range limit adds its torque.
///
/// The torque limit per direction is T0 f_A(q) f_V(w): f_A(q) = exp(-((q - q_opt)/width)^2)
/// (1 without a width), and with w the joint's speed in the torque's direction (w > 0 where the
/// torque does positive work: a concentric action) Hill's hyperbola
///   f_V(w) = (1 - w/w_max) / (1 + w/(k w_max))           for 0 <= w (0 from w_max on),
///   f_V(w) = e - (e - 1) / (1 - s w),  s = (1 + k) / (k w_max (e - 1))   for w < 0,
/// which is continuous with its slope at w = 0 and tends to the eccentric ratio e for fast
/// lengthening (the form of the joint torque models of, e.g., Anderson et al. 2007, J Biomech
/// 40:3105, and King and Yeadon 2002, J Appl Biomech 18:207).

#include <cmath>
#include <limits>
#include <string>

namespace saltus {

/// The torque a joint's actuators can give, in one direction (positive or negative torque).
struct JointTorqueLimit {
  double max_torque = 0;         ///< T0: the isometric maximum at the optimal angle, N m, > 0
  double max_velocity = 0;       ///< w_max: the concentric speed where it falls to zero, rad/s
  double curvature = 0.25;       ///< k = a/T0 of Hill's hyperbola, in (0, 1]
  double eccentric_ratio = 1.5;  ///< e: the maximum for fast lengthening, times T0, >= 1
  double optimal_angle = 0;      ///< q_opt, rad
  double angle_width = 0;        ///< rad; 0: no fall with the angle
};

/// The passive torque at a joint's range: beyond [lower, upper] (rad, both finite) a spring of
/// `stiffness` (N m/rad) with Hunt and Crossley's damping (s/rad): tau = -k e (1 + d de/dt) for a
/// depth e, never pulling the joint further out.
struct JointRangeLimit {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double stiffness = 1e4;
  double damping = 1.0;
};

/// The limits of one joint (a single-joint pair's), each optional.
struct JointLimits {
  bool has_torque = false;    ///< positive and negative torque limited
  JointTorqueLimit positive;  ///< for tau > 0
  JointTorqueLimit negative;  ///< for tau < 0 (its speed w = -dq/dt)
  bool has_range = false;
  JointRangeLimit range;
};

/// T0 f_A(q) f_V(w): the largest torque in one direction at angle q and speed w in that
/// direction (rad, rad/s).
template <typename Scalar>
Scalar max_joint_torque(const JointTorqueLimit& L, const Scalar& q, const Scalar& w) {
  using std::exp;
  Scalar angle_factor = Scalar(1.0);
  if (L.angle_width > 0) {
    const Scalar x = (q - L.optimal_angle) / L.angle_width;
    angle_factor = exp(-x * x);
  }
  const double k = L.curvature, wm = L.max_velocity, e = L.eccentric_ratio;
  Scalar speed_factor;
  if (w >= 0) {
    speed_factor = w >= wm ? Scalar(0.0) : Scalar((1.0 - w / wm) / (1.0 + w / (k * wm)));
  } else if (e > 1) {
    const double s = (1 + k) / (k * wm * (e - 1));
    speed_factor = e - (e - 1) / (1.0 - s * w);
  } else {
    speed_factor = Scalar(1.0);
  }
  return L.max_torque * angle_factor * speed_factor;
}

/// The range limit's torque at angle q and rate dq (rad, rad/s); zero within the range.
template <typename Scalar>
Scalar range_torque(const JointRangeLimit& R, const Scalar& q, const Scalar& dq) {
  if (q > R.upper) {
    const Scalar depth = q - R.upper;
    const Scalar t = -R.stiffness * depth * (1.0 + R.damping * dq);
    return t < 0.0 ? t : Scalar(0.0);
  }
  if (q < R.lower) {
    const Scalar depth = R.lower - q;
    const Scalar t = R.stiffness * depth * (1.0 - R.damping * dq);
    return t > 0.0 ? t : Scalar(0.0);
  }
  return Scalar(0.0);
}

/// "" if L is usable, else why not (for `name`'s messages).
inline std::string joint_torque_limit_error(const JointTorqueLimit& L) {
  if (!(L.max_torque > 0) || !std::isfinite(L.max_torque)) return "max_torque must be > 0 N m";
  if (!(L.max_velocity > 0) || !std::isfinite(L.max_velocity))
    return "max_velocity must be > 0 rad/s";
  if (!(L.curvature > 0 && L.curvature <= 1)) return "curvature must be in (0, 1]";
  if (!(L.eccentric_ratio >= 1 && L.eccentric_ratio <= 3))
    return "eccentric_ratio must be in [1, 3]";
  if (!std::isfinite(L.optimal_angle)) return "optimal_angle must be finite";
  if (!(L.angle_width >= 0) || !std::isfinite(L.angle_width)) return "angle_width must be >= 0 rad";
  return "";
}

inline std::string joint_range_limit_error(const JointRangeLimit& R) {
  if (!std::isfinite(R.lower) || !std::isfinite(R.upper) || !(R.lower < R.upper))
    return "range must be two finite angles, lower < upper (rad)";
  if (!(R.stiffness > 0) || !std::isfinite(R.stiffness))
    return "range_stiffness must be > 0 N m/rad";
  if (!(R.damping >= 0) || !std::isfinite(R.damping)) return "range_damping must be >= 0 s/rad";
  return "";
}

}  // namespace saltus
