#pragma once
/// ModelTpl: the constant parameters of a serial chain of N rigid bodies (feet, legs, thighs,
/// trunk for the paper's N = 4). Nothing in a model changes during a simulation; every buffer
/// lives in DataTpl.

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "saltus/core/math.hpp"

namespace saltus {

/// Thrown for a model that cannot be simulated (non-positive mass, bad inertia, zero-length link).
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One rigid body i of the chain. All vectors in the body frame (principal axes), from its CoG.
template <typename Scalar>
struct BodyTpl {
  std::string name;
  Scalar mass{1};           ///< m_i, kg
  Vector3<Scalar> inertia;  ///< principal moments (I_xx, I_yy, I_zz) about the CoG, kg m^2
  Vector3<Scalar> r;        ///< r_i: lower connection point (toe for i = 1), m
  Vector3<Scalar> s;        ///< s_i: upper connection point, m

  template <typename NewScalar>
  BodyTpl<NewScalar> cast() const {
    BodyTpl<NewScalar> b;
    b.name = name;
    b.mass = NewScalar(mass);
    b.inertia = inertia.template cast<NewScalar>();
    b.r = r.template cast<NewScalar>();
    b.s = s.template cast<NewScalar>();
    return b;
  }
};

/// The chain: body 1 touches the ground at its point r_1 (the toe); joint i/i+1 joins s_i of
/// body i to r_{i+1} of body i+1.
template <typename Scalar, int N>
struct ModelTpl {
  static_assert(N >= 2, "a chain has at least two bodies");
  static constexpr int kBodies = N;
  static constexpr int kDof = 3 + 3 * N;  ///< dimension of U and W (15 for N = 4)

  std::array<BodyTpl<Scalar>, N> bodies;
  Vector3<Scalar> gravity{Scalar(0), Scalar(0), Scalar(-9.81)};  ///< m/s^2, inertial frame

  Scalar total_mass() const {
    Scalar m(0);
    for (const auto& b : bodies) m += b.mass;
    return m;
  }
  /// Total weight, N (magnitude of m g).
  Scalar weight() const { return total_mass() * gravity.norm(); }

  template <typename NewScalar>
  ModelTpl<NewScalar, N> cast() const {
    ModelTpl<NewScalar, N> m;
    for (int i = 0; i < N; ++i) m.bodies[i] = bodies[i].template cast<NewScalar>();
    m.gravity = gravity.template cast<NewScalar>();
    return m;
  }
};

using Model = ModelTpl<double, 4>;

/// Checks a model. Throws ModelError for what cannot be simulated; returns warnings for what is
/// legal but not physical (principal moments that break the triangle inequality, as the paper's
/// leg and trunk do).
template <int N>
std::vector<std::string> validate(const ModelTpl<double, N>& model) {
  std::vector<std::string> warnings;
  auto fail = [](int i, const std::string& name, const std::string& what) {
    std::ostringstream os;
    os << "body " << (i + 1) << (name.empty() ? "" : " (" + name + ")") << ": " << what;
    throw ModelError(os.str());
  };
  if (!model.gravity.allFinite()) throw ModelError("gravity must be finite");
  for (int i = 0; i < N; ++i) {
    const auto& b = model.bodies[i];
    if (!std::isfinite(b.mass) || b.mass <= 0.0)
      fail(i, b.name, "mass must be finite and > 0 kg (got " + std::to_string(b.mass) + ")");
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(b.inertia(k)) || b.inertia(k) <= 0.0)
        fail(i, b.name, "principal moments of inertia must be finite and > 0 kg m^2");
    if (!b.r.allFinite() || !b.s.allFinite())
      fail(i, b.name, "connection points r and s must be finite");
    if ((b.s - b.r).norm() <= 1e-12) fail(i, b.name, "zero-length link (r == s)");
    const auto& I = b.inertia;
    for (int k = 0; k < 3; ++k) {
      const double other = I((k + 1) % 3) + I((k + 2) % 3);
      if (I(k) > other * (1.0 + 1e-12)) {
        std::ostringstream os;
        os << "body " << (i + 1) << (b.name.empty() ? "" : " (" + b.name + ")")
           << ": principal moments break the triangle inequality (I_"
           << "xyz"[k] << "=" << I(k) << " > " << other << "); no real body has them";
        warnings.push_back(os.str());
        break;
      }
    }
  }
  return warnings;
}

/// Table 1 of Hemami & Wyman (2012): feet, legs, thighs, trunk.
inline Model hemami_wyman_2012() {
  Model m;
  auto set = [&](int i, const char* name, double mass, Vector3<double> inertia, double r,
                 double s) {
    m.bodies[i].name = name;
    m.bodies[i].mass = mass;
    m.bodies[i].inertia = inertia;
    m.bodies[i].r = Vector3<double>(0, 0, r);
    m.bodies[i].s = Vector3<double>(0, 0, s);
  };
  set(0, "foot", 2, {0.0193, 0.0154, 0.0047}, -0.15, 0.15);
  set(1, "leg", 6, {0.2411, 0.21, 0.567}, -0.27, 0.24);
  set(2, "thigh", 16, {0.2963, 0.18, 0.1735}, -0.25, 0.20);
  set(3, "trunk", 46, {2.35, 0.900, 0.4570}, -0.28, 0.28);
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
