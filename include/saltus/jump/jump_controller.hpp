#pragma once
/// A controller of one's own. saltus::simulate calls a JumpController (SimulateOptions::
/// controller) for the link torques wherever it would evaluate the scenario's controller; the
/// phase logic (squat, energising impulse, push-off, flight, landing), the contact and the
/// integration stay the library's. ScenarioController is the scenario's own controller written
/// through the same interface.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <span>

#include "saltus/control/controller.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus {

/// How the body touches the ground at a controller's evaluation.
enum class GroundContact {
  none,        ///< in the air
  toe_pinned,  ///< rigid ground, the toe pinned (the squat and the push-off)
  points,      ///< rigid ground, the feet's points in their modes (ControllerInput::modes)
  compliant,   ///< compliant ground: the feet's points pushed where they are below it
};

/// What a controller sees at one evaluation: the time, the phase, the state and the contact.
struct ControllerInput {
  double t = 0;                ///< s
  Phase phase = Phase::squat;  ///< the phase whose torques are asked for (see torques())
  GroundContact contact = GroundContact::none;
  /// With contact == points: the mode of each of the feet's points (the root body's contact
  /// point, then its named points, as Sample::contact_state); empty otherwise.
  std::span<const ContactMode> modes;
  /// When the energising started (the squat's end), or NaN before it.
  double t_energise = std::numeric_limits<double>::quiet_NaN();
  /// The run's first touchdown (the state there), or null before one.
  const TouchdownReport* touchdown = nullptr;
  const Model* model = nullptr;
  /// The body's attitudes A_i (body to inertial), one per body.
  std::span<const Eigen::Matrix3d> attitudes;
  /// [X_1; Theta_1 .. Theta_N] and [V_1; Omega_1 .. Omega_N] (m, rad; m/s, rad/s): the
  /// trajectory's U and W (Sample::U, Sample::W), 3 + 3N entries each.
  const double* u = nullptr;
  const double* w = nullptr;
  int dofs = 0;

  Eigen::Map<const Eigen::VectorXd> U() const { return {u, dofs}; }
  Eigen::Map<const Eigen::VectorXd> W() const { return {w, dofs}; }
  int bodies() const { return dofs / 3 - 1; }
};

/// What a controller returns. The run zeroes N and gravity_compensation (3 x bodies) and
/// empties pairs and excitations before each call.
struct ControllerTorques {
  /// The link torques N_i (body frames, columns per body [roll, pitch, yaw]), N m.
  BodyColumns N;
  /// The part of N that holds the posture against gravity (reported apart, as the scenario
  /// controller's Nc); may stay zero.
  BodyColumns gravity_compensation;
  /// The pair torques for the outputs (3 x pairs of the scenario's muscles); left empty, the
  /// outputs take the single-joint pairs' share of N (E_N^-1 N per axis) and zero for the others.
  PairTorques pairs;
  /// With control.musculotendons: the muscles' excitations, one each in that order, clamped to
  /// [0, 1]. Given, they drive the muscles, in place of the excitations the run makes of the
  /// joint torques in N (the co-activation feedback) and of the energising's excitation table;
  /// left empty, the run makes them. Either way the muscles' torques replace N's in pitch on the
  /// joints they cross.
  Eigen::VectorXd excitations;
};

/// The torques of a jump, in place of the scenario's controller. The run calls torques() at
/// every evaluation of the dynamics (right-hand side, root search, sample); between two calls of
/// begin_segment() they must be a smooth function of (t, U, W) for the integrator. With
/// integrator.jacobian: exact the body's dynamics are differentiated exactly and the torques (and
/// excitations) by central differences of torques() (twice per state variable at each
/// Jacobian); the input holds no muscle state, so excitations depend on (t, U, W) alone. An
/// exception from either function ends the run and leaves simulate(), with no partial result.
class JumpController {
 public:
  virtual ~JumpController() = default;
  /// Called where the integration starts or restarts at in.t: each phase's start and each of
  /// the run's stop times (the energising pulse's edges), with the state there.
  virtual void begin_segment(const ControllerInput& in) { (void)in; }
  /// The torques at `in`. Besides the current phase's, the run asks for another phase's at the
  /// same state when it decides a transition: the air's where the toe's force reaches zero (can
  /// it lift off?) or every foot point would leave the ground, the landing's where it chooses
  /// the contact modes at a touchdown; in.phase says which. With musculotendons the run also
  /// asks once before the first begin_segment(), for the squat's at t = 0, where it sets the
  /// muscles' starting states.
  virtual void torques(const ControllerInput& in, ControllerTorques& out) = 0;
};

/// The scenario's own controller (the paper's co-activation feedback, its posture holding, the
/// energising pulse and the landing's command) through the JumpController interface: a run
/// with it gives the same results, bit for bit, as the run without a controller of one's own
/// at the same Jacobian (integrator.jacobian: difference). Copies what it needs of the
/// scenario. Throws ScenarioValueError for a scenario validate() refuses, and ModelError if the
/// library does not compile its body count.
class ScenarioController final : public JumpController {
 public:
  explicit ScenarioController(const Scenario& scenario);
  ~ScenarioController() override;
  ScenarioController(ScenarioController&&) noexcept;
  ScenarioController& operator=(ScenarioController&&) noexcept;

  void begin_segment(const ControllerInput& in) override;
  void torques(const ControllerInput& in, ControllerTorques& out) override;

  /// The body-count-sized implementation (src/jump/scenario_controller.hpp).
  struct Impl {
    virtual ~Impl() = default;
    virtual void begin_segment(const ControllerInput& in) = 0;
    virtual void torques(const ControllerInput& in, ControllerTorques& out) = 0;
  };

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace saltus
