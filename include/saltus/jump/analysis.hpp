#pragma once
/// Checks of a scenario that need the dynamics but no integration: the controller command of
/// each phase, and the squat as an equilibrium (is the CoG over the foot, can the gains hold it).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "saltus/control/controller.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus {

/// The controller command of a phase, before any pulse: squat gains and the squat as desired
/// posture while squatting; after-squat gains and desired posture after; in the air with the
/// "internal" flight mode, no external pair and no Nc.
ControllerCommand phase_command(const Scenario& scenario, Phase phase);

/// The index of the single-joint pair named `joint` among the scenario's muscles (their first N
/// pairs, N the model's bodies), or -1: where control.joint_limits puts a joint's limits.
int joint_limit_index(const Scenario& scenario, const std::string& joint);

struct SquatAnalysis {
  Eigen::Vector3d com;                    ///< whole-body CoG in the squat, m
  double base_min_x = 0, base_max_x = 0;  ///< the foot's ground projection, toe to ankle, m
  bool com_over_base = true;
  Eigen::Vector3d contact_force;     ///< Gamma_1 at rest in the squat, N
  double residual_acceleration = 0;  ///< max |dW/dt| at rest: 0 when the squat is an equilibrium
  /// Eigenvalues of the squat linearised about the posture (6N states: Theta, Omega; toe pinned,
  /// squat gains), 1/s.
  Eigen::VectorXcd eigenvalues;
  double max_real_part = 0;  ///< 1/s; > 0: the gains cannot hold the squat
};

/// The squat posture's positions: each body's CoG, the model's points (body_points()) and the
/// whole-body CoG, with the toe pinned at the origin.
struct SquatPosture {
  BodyColumns body_com;   ///< m, a column per body
  PointPositions points;  ///< m, a column per point
  Eigen::Vector3d com;    ///< m
};
SquatPosture squat_posture(const Scenario& scenario);

/// The squat's points (body_points(): the contact point, the joints, the named points) and
/// whole-body CoG that lie below the ground, as one sentence with their heights; empty when none
/// does.
std::string squat_below_ground(const Scenario& scenario);

/// The whole-body CoG height of the scenario's body standing (standing_posture()), m: the
/// reference of Summary::jump_height.
double standing_com_height(const Model& model);

/// Linearises the squat phase by central differences of the closed loop at rest.
SquatAnalysis analyse_squat(const Scenario& scenario);

/// Warnings for a legal but suspicious squat (CoG outside the base, not an equilibrium,
/// unstable gains), each a sentence with the numbers.
std::vector<std::string> squat_warnings(const SquatAnalysis& a);

}  // namespace saltus
