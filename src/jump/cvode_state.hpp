#pragma once
// The CVODE state of a jump of N bodies: where U and W (and the two integrals) sit in y, and the
// packing of [U; W] into it and back. Not installed.

#include <Eigen/Core>

#include "saltus/core.hpp"

namespace saltus::detail {

/// The body count whose jump runs hand-tuned code, the paper's: the Newton systems solved by a
/// fixed-size block LU (make_chain_newton_lu), the vector operations in Eigen at a fixed size,
/// and the callbacks compiled per instruction set (SALTUS_JUMP_DISPATCH). Every other body
/// count runs the plain code: SUNDIALS' dense matrix and LU, its serial vector operations and
/// the callbacks as the build compiles them.
constexpr int kTunedBodies = 4;

// y: the angles of U (3N), the angle rates of W (3N), X_1 (3), V_1 (3), the actuator work (1),
// the integral of (Gamma_1 + m g) over contact (3) and the ground's work on the feet's points (1).
// The order is the Newton solver's (make_chain_newton_lu): the kinematic rows, the dynamic rows,
// then the states nothing depends on. In the air the X_1 and V_1 slots hold the whole-body CoG and
// its velocity instead: their motion is a parabola, which the integrator follows exactly, so only
// the internal motion limits the step; X_1 and V_1 follow from them and the angles and rates.
template <int N>
struct StateLayout {
  static constexpr int kN = N;
  static constexpr int kDof = 3 + 3 * N;
  static constexpr int kAngles = 0;
  static constexpr int kRates = 3 * N;
  static constexpr int kX1 = 6 * N;
  static constexpr int kV1 = kX1 + 3;
  static constexpr int kWork = kV1 + 3;
  static constexpr int kImpulse = kWork + 1;
  static constexpr int kGroundWork = kImpulse + 3;
  static constexpr int kStates = kGroundWork + 1;

  using Vec15 = VectorU<double, N>;  ///< U or W (15 entries for the paper's four bodies)
  using VecA = Eigen::Matrix<double, 3 * N, 1>;

  /// U and W from the CVODE state y.
  static void get_state(const double* y, Vec15& U, Vec15& W) {
    U.template head<3>() = Eigen::Map<const Eigen::Vector3d>(y + kX1);
    U.template tail<3 * N>() = Eigen::Map<const VecA>(y + kAngles);
    W.template head<3>() = Eigen::Map<const Eigen::Vector3d>(y + kV1);
    W.template tail<3 * N>() = Eigen::Map<const VecA>(y + kRates);
  }

  /// Writes U and W (or their rates) into the CVODE state y.
  static void put_state(const Vec15& U, const Vec15& W, double* y) {
    Eigen::Map<Eigen::Vector3d>(y + kX1) = U.template head<3>();
    Eigen::Map<VecA>(y + kAngles) = U.template tail<3 * N>();
    Eigen::Map<Eigen::Vector3d>(y + kV1) = W.template head<3>();
    Eigen::Map<VecA>(y + kRates) = W.template tail<3 * N>();
  }

  /// The index in the CVODE state of entry k of [U; W].
  static constexpr int state_index(int k) {
    return k < 3          ? kX1 + k
           : k < kDof     ? kAngles + k - 3
           : k < kDof + 3 ? kV1 + k - kDof
                          : kRates + k - kDof - 3;
  }
};

}  // namespace saltus::detail
