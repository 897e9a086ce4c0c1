#pragma once
/// Plausibility: values a scenario may legally hold but that are almost surely a mistake. They
/// give warnings, never errors. The scenario reader warns about the first four before a run
/// (`saltus check`); a finished run is checked by run_plausibility_warnings().

#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus {

/// rad: an angle beyond a full turn means nothing for a posture: likely given in degrees.
inline constexpr double kPlausibleAngleMax = 2 * std::numbers::pi;
/// rad/s: beyond any body segment's pitch rate (a kicking shank reaches about 30 rad/s).
inline constexpr double kPlausiblePitchRateMax = 50;
/// J: the energy an impulse adds; the paper's impulse jump takes about 390 J.
inline constexpr double kPlausibleImpulseEnergyMax = 5000;
/// m: the CoG apex; the paper's jumps reach 1.53 and 1.62 m.
inline constexpr double kPlausibleComApexMax = 5;

/// An impulse at the squat as the run would apply it, the squat at rest (impulse runs only).
struct ImpulseEstimate {
  double energy = 0;  ///< kinetic energy added, J
  double com_z = 0;   ///< CoG height in the squat, m
  double com_vz = 0;  ///< CoG vertical velocity just after the impulse, m/s
  double apex = 0;    ///< ballistic CoG apex, com_z + com_vz^2 / 2g (com_z if com_vz <= 0), m
};

/// The impulse of an impulse scenario at its squat (core impulse_from_rates / _from_torques);
/// nothing for a pulse or no energising. The model must be valid (saltus::validate()).
std::optional<ImpulseEstimate> estimate_impulse(const Scenario& scenario);

/// The warnings of a finished run: the pulse still on at lift-off, or where Gamma_z reaches zero
/// in a contact that cannot lift off (the pulse is longer than the push-off), a CoG apex above
/// kPlausibleComApexMax.
std::vector<std::string> run_plausibility_warnings(const Scenario& scenario, const Summary& s);

}  // namespace saltus
