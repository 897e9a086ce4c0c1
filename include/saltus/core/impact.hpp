#pragma once
/// Impacts of points on the rigid ground. Over an impact the configuration is fixed and the
/// velocities jump by impulses Lambda_c at the touching points, with no impulsive torques
/// (impulse.hpp's Case 1 with the impulse at the contact points):
///   M (W+ - W-) = sum_c J_c' Lambda_c.
/// The compression is the velocity-level contact problem of contact.hpp (q = J W+, q0 = J W-,
/// targets zero): each point sticks (v_c+ = 0, Lambda inside the cone mu Lambda_z), slides (v_cz+
/// = 0, Lambda_h = -mu Lambda_z along its post-impact slip, Moreau's law at the velocity level)
/// or leaves (Lambda_c = 0, v_cz+ >= 0), all points at once, the consistent choice kept
/// (choose_contact_modes). The restitution repeats the compression's impulse scaled by e
/// (Poisson's hypothesis on the whole impulse): for one point without slip v_cz+ = -e v_cz-.
///
/// Such an impact never adds energy: with the compression's jump dW0 and its post-impact point
/// velocities q+ (q+_z = 0 where Lambda_z > 0, Lambda_h opposite q+_h),
/// W0+' M dW0 = q+ . Lambda <= 0, so the kinetic energy along W- + s dW0,
/// KE(s) - KE(0) = s W-' M dW0 + s^2/2 dW0' M dW0 <= s (s/2 - 1) dW0' M dW0, is not above KE(0)
/// for s = 1 + e in [1, 2].

#include <stdexcept>

#include "saltus/core/contact.hpp"

namespace saltus {

/// The law of an impact.
struct ImpactLaw {
  std::optional<double> mu;  ///< Coulomb's friction coefficient; absent: unbounded
  double restitution = 0.0;  ///< e in [0, 1]; 0: perfectly inelastic
};

/// An impact's outcome.
template <int N>
struct ContactImpactTpl {
  VectorU<double, N> W_plus;                          ///< velocities after the impact
  VectorU<double, N> dW;                              ///< their jump
  int count = 0;                                      ///< the points
  std::array<Eigen::Vector3d, kMaxContacts> impulse;  ///< Lambda_c, ground on body, N s
  std::array<ContactMode, kMaxContacts> modes{};      ///< each point's in the compression
  double energy_lost = 0.0;                           ///< KE- - KE+, J (never negative)
  ContactModeChoice::Outcome outcome = ContactModeChoice::Outcome::none;
  int consistent = 0;  ///< the number of consistent choices of modes
};

/// The impact of the points (GroundPoint::mode is not read) on the state (U, W-): the points
/// should be on the ground (the configuration is not checked). When no choice of modes is
/// consistent, or several differ (outcome), W_plus = W- and the impulses are zero.
template <int N, typename DU, typename DW>
ContactImpactTpl<N> contact_impact(const Model& model, DataTpl<double, N>& data,
                                   const Eigen::MatrixBase<DU>& U,
                                   const Eigen::MatrixBase<DW>& W_minus,
                                   std::span<const GroundPoint> points, const ImpactLaw& law,
                                   const ContactTolerances& tol = {}) {
  detail::require_bodies(model, N, "contact_impact");
  const int k = static_cast<int>(points.size());
  detail::require_contacts(k, "contact_impact");
  if (!(law.restitution >= 0.0 && law.restitution <= 1.0))
    throw std::invalid_argument("contact_impact: the restitution must lie in [0, 1]");
  // The velocity-level problem: q = J W+ = J W- + D Lambda, held at zero.
  forward_kinematics(model, data, U, W_minus);
  mass_matrix(model, data);
  data.llt.compute(data.M);
  const VectorU<double, N> Wm = W_minus;
  Eigen::Matrix<double, 3 + 3 * N, Eigen::Dynamic, 0, 3 + 3 * N, 3 * kMaxContacts> JT(3 + 3 * N,
                                                                                      3 * k);
  ContactProblemTpl<double> pb;
  pb.count = k;
  pb.mu = law.mu;
  pb.q0.resize(3 * k);
  pb.target = ContactVector<double>::Zero(3 * k);
  for (int c = 0; c < k; ++c) {
    const auto J = point_jacobian(model, data, points[c].body, points[c].position);
    JT.template middleCols<3>(3 * c) = J.transpose();
    pb.q0.segment<3>(3 * c) = J * Wm;
    pb.slip[c].setZero();  // the slides follow their post-impact slip
  }
  const Eigen::Matrix<double, 3 + 3 * N, Eigen::Dynamic, 0, 3 + 3 * N, 3 * kMaxContacts> MinvJT =
      data.llt.solve(JT);
  pb.D = JT.transpose() * MinvJT;
  const ContactModeChoice choice = choose_contact_modes(pb, tol);

  ContactImpactTpl<N> out;
  out.count = k;
  out.outcome = choice.outcome;
  out.consistent = choice.consistent;
  out.modes = choice.modes;
  out.W_plus = Wm;
  out.dW.setZero();
  for (int c = 0; c < k; ++c) out.impulse[c].setZero();
  if (choice.outcome != ContactModeChoice::Outcome::unique) return out;
  // Compression and restitution: the compression's impulse, (1 + e) times.
  const double s = 1.0 + law.restitution;
  for (int c = 0; c < k; ++c) out.impulse[c] = s * choice.solution.f.segment<3>(3 * c);
  out.dW = s * (MinvJT * choice.solution.f);
  out.W_plus = Wm + out.dW;
  out.energy_lost = 0.5 * (Wm.dot(data.M * Wm) - out.W_plus.dot(data.M * out.W_plus));
  return out;
}

}  // namespace saltus
