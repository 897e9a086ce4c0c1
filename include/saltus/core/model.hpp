#pragma once
/// ModelTpl: the constant parameters of a tree of N rigid bodies (2 <= N <= kMaxBodies), rooted at
/// the body that touches the ground (the foot). The paper's body is the chain foot, leg, thigh,
/// trunk. Nothing in a model changes during a simulation; every buffer lives in DataTpl, whose
/// size N is fixed at compile time.

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "saltus/core/math.hpp"

namespace saltus {

/// The largest model: 12 bodies (39 coordinates).
inline constexpr int kMaxBodies = 12;

/// One value per body of a model sized at run time, in body order (on the stack).
using BodyValues = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBodies, 1>;
/// A column per body [roll, pitch, yaw] of a model sized at run time, in body order.
using BodyColumns = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxBodies>;
/// U or W (3 + 3N entries) of a model sized at run time.
using StateValues = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 + 3 * kMaxBodies, 1>;

/// Thrown for a model that cannot be simulated (non-positive mass, bad inertia, zero-length link,
/// a parent that does not come before its child).
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A named point fixed on a body (toe, heel, head, hand, ...), in the body frame from its CoG.
template <typename Scalar>
struct NamedPointTpl {
  std::string name;
  Vector3<Scalar> position;
};

/// One rigid body of the tree. All vectors in the body frame (principal axes), from its CoG.
template <typename Scalar>
struct BodyTpl {
  std::string name;
  /// Index of the parent body, which comes before this one; -1 for the root (body 1).
  int parent = -1;
  /// The joint point on the parent, in the parent's frame; unset: the parent's s.
  std::optional<Vector3<Scalar>> at;
  std::string joint;        ///< name of the joint to the parent (empty: "<parent>_<name>")
  Scalar mass{1};           ///< m_i, kg
  Vector3<Scalar> inertia;  ///< principal moments (I_xx, I_yy, I_zz) about the CoG, kg m^2
  /// r_i: for the root, the contact point (the toe); for any other body, its joint point.
  Vector3<Scalar> r;
  /// s_i: the upper point, where a child joins by default (the head for the paper's trunk).
  Vector3<Scalar> s;
  std::vector<NamedPointTpl<Scalar>> points;  ///< named points on this body

  template <typename NewScalar>
  BodyTpl<NewScalar> cast() const {
    BodyTpl<NewScalar> b;
    b.name = name;
    b.parent = parent;
    if (at) b.at = at->template cast<NewScalar>();
    b.joint = joint;
    b.mass = NewScalar(mass);
    b.inertia = inertia.template cast<NewScalar>();
    b.r = r.template cast<NewScalar>();
    b.s = s.template cast<NewScalar>();
    for (const auto& p : points)
      b.points.push_back({p.name, p.position.template cast<NewScalar>()});
    return b;
  }
};

/// The tree: body 1 (index 0) touches the ground at its point r_1 (the toe); body i joins its
/// parent's point `at` (in the parent's frame) with its own r_i. Bodies are listed parent first,
/// so body order is a root-to-leaf traversal (see topology.hpp).
template <typename Scalar>
struct ModelTpl {
  std::vector<BodyTpl<Scalar>> bodies;
  Vector3<Scalar> gravity{Scalar(0), Scalar(0), Scalar(-9.81)};  ///< m/s^2, inertial frame
  /// Standing height (stature) of the body the model stands for, m; 0: the height of its highest
  /// point standing (standing_height() in squat.hpp). Anthropometric scaling divides by it.
  double stature = 0;

  int size() const { return static_cast<int>(bodies.size()); }
  /// Dimension of U and W: 3 + 3N.
  int dof() const { return 3 + 3 * size(); }
  /// Whether every body's parent is the body before it.
  bool is_chain() const {
    for (int i = 1; i < size(); ++i)
      if (bodies[i].parent != i - 1) return false;
    return true;
  }

  /// The joint point of body i (i >= 1) on its parent, in the parent's frame.
  const Vector3<Scalar>& joint_on_parent(int i) const {
    const auto& b = bodies[i];
    return b.at ? *b.at : bodies[b.parent].s;
  }
  /// l_i: from the parent's velocity reference to body i's joint, in the parent's frame:
  /// at_i - r_p, or at_i for the root's children (the root's reference is its CoG).
  Vector3<Scalar> lever(int i) const {
    const int p = bodies[i].parent;
    return p == 0 ? Vector3<Scalar>(joint_on_parent(i))
                  : Vector3<Scalar>(joint_on_parent(i) - bodies[p].r);
  }
  /// The name of body i's joint to its parent.
  std::string joint_name(int i) const {
    const auto& b = bodies[i];
    return b.joint.empty() ? bodies[b.parent].name + "_" + b.name : b.joint;
  }
  /// The index of the body called name, or -1.
  int find(const std::string& name) const {
    for (int i = 0; i < size(); ++i)
      if (bodies[i].name == name) return i;
    return -1;
  }

  Scalar total_mass() const {
    Scalar m(0);
    for (const auto& b : bodies) m += b.mass;
    return m;
  }
  /// Total weight, N (magnitude of m g).
  Scalar weight() const { return total_mass() * gravity.norm(); }

  template <typename NewScalar>
  ModelTpl<NewScalar> cast() const {
    ModelTpl<NewScalar> m;
    for (const auto& b : bodies) m.bodies.push_back(b.template cast<NewScalar>());
    m.gravity = gravity.template cast<NewScalar>();
    m.stature = stature;
    return m;
  }
};

using Model = ModelTpl<double>;

/// A chain of N bodies with unit masses and inertias, every body's parent the one before it, for
/// code that fills in the parameters.
inline Model make_chain_model(int n) {
  Model m;
  m.bodies.resize(n);
  for (int i = 0; i < n; ++i) {
    m.bodies[i].parent = i - 1;
    m.bodies[i].inertia = Vector3<double>::Ones();
  }
  return m;
}

/// Checks a model. Throws ModelError for what cannot be simulated; returns warnings for what is
/// legal but not physical (principal moments that break the triangle inequality, as the paper's
/// leg and trunk do).
inline std::vector<std::string> validate(const Model& model) {
  std::vector<std::string> warnings;
  const int n = model.size();
  auto label = [&](int i) {
    const std::string& name = model.bodies[i].name;
    return "body " + std::to_string(i + 1) + (name.empty() ? "" : " (" + name + ")");
  };
  auto fail = [&](int i, const std::string& what) { throw ModelError(label(i) + ": " + what); };
  if (n < 2 || n > kMaxBodies)
    throw ModelError("a model has 2 to " + std::to_string(kMaxBodies) + " bodies (got " +
                     std::to_string(n) + ")");
  if (!model.gravity.allFinite()) throw ModelError("gravity must be finite");
  constexpr double kMinRatio = 1e-9;
  double heaviest = 0;
  for (const auto& b : model.bodies) heaviest = std::max(heaviest, b.mass);
  for (int i = 0; i < n; ++i) {
    const auto& b = model.bodies[i];
    if (i == 0 && b.parent != -1) fail(i, "the root (the body on the ground) has no parent");
    if (i > 0 && (b.parent < 0 || b.parent >= i))
      fail(i, "its parent must be a body listed before it (got index " + std::to_string(b.parent) +
                  ")");
    for (int j = 0; j < i; ++j)
      if (!b.name.empty() && model.bodies[j].name == b.name)
        fail(i, "the name is already used by body " + std::to_string(j + 1));
    if (!std::isfinite(b.mass) || b.mass <= 0.0)
      fail(i, "mass must be finite and > 0 kg (got " + std::to_string(b.mass) + ")");
    if (b.mass < kMinRatio * heaviest)
      fail(i, "its mass must be at least 1e-9 times the heaviest body's");
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(b.inertia(k)) || b.inertia(k) <= 0.0)
        fail(i, "principal moments of inertia must be finite and > 0 kg m^2");
    // Thinner or lighter than this, the mass matrix is singular in double.
    if (b.inertia.minCoeff() < kMinRatio * b.inertia.maxCoeff())
      fail(i, "its smallest principal moment of inertia must be at least 1e-9 times its largest");
    if (!b.r.allFinite() || !b.s.allFinite() || (b.at && !b.at->allFinite()))
      fail(i, "connection points r, s and at must be finite");
    if ((b.s - b.r).norm() <= 1e-12) fail(i, "zero-length link (r == s)");
    for (const auto& p : b.points) {
      if (p.name.empty()) fail(i, "a named point has an empty name");
      if (!p.position.allFinite()) fail(i, "point " + p.name + " must be finite");
    }
    const auto& I = b.inertia;
    for (int k = 0; k < 3; ++k) {
      const double other = I((k + 1) % 3) + I((k + 2) % 3);
      if (I(k) > other * (1.0 + 1e-12)) {
        std::ostringstream os;
        os << label(i) << ": principal moments break the triangle inequality (I_"
           << "xyz"[k] << "=" << I(k) << " > " << other << "); no real body has them";
        warnings.push_back(os.str());
        break;
      }
    }
  }
  return warnings;
}

/// Table 1 of Hemami & Wyman (2012): feet, legs, thighs, trunk, a chain joined at the ankle, knee
/// and hip; named points toe (r_1), heel and head (the top of the trunk, s_4).
/// The paper's foot is the segment from the toe to the ankle; its heel (which the paper does not
/// give) is placed 6 cm below that line and 2 cm behind the ankle, at (-0.06, 0, 0.17) in the
/// foot's frame: 0.33 m from the toe, about the 0.152 H of Winter's foot length, and flat on the
/// ground, with the toe, at a foot pitch of atan2(-0.32, 0.06) = -79.4 deg. In the paper's squat
/// (foot pitch -67.5 deg) it is 6.7 cm above the ground.
inline Model hemami_wyman_2012() {
  Model m = make_chain_model(4);
  m.stature = 1.955;  // the legs' 0.96 m at Winter's 0.491 H (leg 0.246 H, thigh 0.245 H)
  auto set = [&](int i, const char* name, const char* joint, double mass, Vector3<double> inertia,
                 double r, double s) {
    m.bodies[i].name = name;
    m.bodies[i].joint = joint;
    m.bodies[i].mass = mass;
    m.bodies[i].inertia = inertia;
    m.bodies[i].r = Vector3<double>(0, 0, r);
    m.bodies[i].s = Vector3<double>(0, 0, s);
  };
  set(0, "foot", "", 2, {0.0193, 0.0154, 0.0047}, -0.15, 0.15);
  set(1, "leg", "ankle", 6, {0.2411, 0.21, 0.567}, -0.27, 0.24);
  set(2, "thigh", "knee", 16, {0.2963, 0.18, 0.1735}, -0.25, 0.20);
  set(3, "trunk", "hip", 46, {2.35, 0.900, 0.4570}, -0.28, 0.28);
  m.bodies[0].points = {{"toe", m.bodies[0].r}, {"heel", Vector3<double>(-0.06, 0, 0.17)}};
  m.bodies[3].points = {{"head", m.bodies[3].s}};
  return m;
}

/// The paper's model with leg I_zz = 0.40 and trunk I_xx = 1.30, so every body is physical.
/// Pure pitch motion (which depends only on I_yy) is the same as in hemami_wyman_2012().
inline Model hemami_wyman_2012_physical() {
  Model m = hemami_wyman_2012();
  m.bodies[1].inertia(2) = 0.40;
  m.bodies[3].inertia(0) = 1.30;
  return m;
}

}  // namespace saltus
