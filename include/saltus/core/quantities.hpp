#pragma once
/// Whole-body quantities: centre of gravity, momenta, energies. Need forward_kinematics.

#include "saltus/core/kinematics.hpp"

namespace saltus {

/// Whole-body CoG, inertial, m.
template <typename Scalar, int N>
Vector3<Scalar> center_of_mass(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data) {
  Vector3<Scalar> c = Vector3<Scalar>::Zero();
  for (int i = 0; i < N; ++i) c += model.bodies[i].mass * data.X[i];
  return c / model.total_mass();
}

/// Total linear momentum sum m_i V_i, inertial, N s.
template <typename Scalar, int N>
Vector3<Scalar> linear_momentum(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data) {
  Vector3<Scalar> p = Vector3<Scalar>::Zero();
  for (int i = 0; i < N; ++i) p += model.bodies[i].mass * data.V[i];
  return p;
}

/// Velocity of the whole-body CoG, inertial, m/s.
template <typename Scalar, int N>
Vector3<Scalar> com_velocity(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data) {
  return linear_momentum(model, data) / model.total_mass();
}

/// Total angular momentum about the inertial point c, inertial, N m s.
template <typename Scalar, int N>
Vector3<Scalar> angular_momentum(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data,
                                 const Vector3<Scalar>& c) {
  Vector3<Scalar> h = Vector3<Scalar>::Zero();
  for (int i = 0; i < N; ++i) {
    const auto& b = model.bodies[i];
    h += b.mass * (data.X[i] - c).cross(data.V[i]);
    h += data.A[i] * b.inertia.cwiseProduct(data.omega[i]);
  }
  return h;
}

/// Kinetic energy, J.
template <typename Scalar, int N>
Scalar kinetic_energy(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data) {
  Scalar t(0);
  for (int i = 0; i < N; ++i) {
    const auto& b = model.bodies[i];
    t +=
        b.mass * data.V[i].squaredNorm() + data.omega[i].dot(b.inertia.cwiseProduct(data.omega[i]));
  }
  return t / Scalar(2);
}

/// Potential energy of gravity, -sum m_i g . X_i (zero at the ground for g along -z), J.
template <typename Scalar, int N>
Scalar potential_energy(const ModelTpl<Scalar>& model, const DataTpl<Scalar, N>& data) {
  Scalar v(0);
  for (int i = 0; i < N; ++i) v -= model.bodies[i].mass * model.gravity.dot(data.X[i]);
  return v;
}

}  // namespace saltus
