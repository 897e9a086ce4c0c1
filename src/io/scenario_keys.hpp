#pragma once
// The scenario's keys and named choices, section by section: what the reader accepts
// (scenario_yaml.cpp) and the order and the names the resolved scenario is written with
// (resolved_scenario.cpp). Not installed.

#include <span>
#include <string_view>
#include <utility>

#include "saltus/jump/scenario.hpp"

namespace saltus::detail::keys {

template <typename E>
using Choices = std::span<const std::pair<std::string_view, E>>;

inline constexpr std::string_view kTopKeys[] = {"name",     "model", "bodies",   "scale",
                                                "gravity",  "squat", "energise", "control",
                                                "friction", "fall",  "stop",     "integrator"};
inline constexpr std::string_view kBodyKeys[] = {"name", "mass", "inertia", "r", "s"};
inline constexpr std::string_view kScaleKeys[] = {"mass", "height"};
inline constexpr std::string_view kSquatKeys[] = {"pitch", "roll", "yaw", "omega", "duration"};
inline constexpr std::string_view kEnergiseKeys[] = {"type", "pitch_rates", "torques",
                                                     "joint_torques", "width"};
inline constexpr std::string_view kControlKeys[] = {"gravity_compensation",
                                                    "gain_scale_squat",
                                                    "gain_scale_after_squat",
                                                    "velocity_gain_ratio",
                                                    "flight",
                                                    "desired_after_squat",
                                                    "muscles"};
inline constexpr std::string_view kAxisKeys[] = {"roll", "pitch",
                                                 "yaw"};  // rows kRoll, kPitch, kYaw
inline constexpr std::string_view kMusclesKeys[] = {"E", "gains", "names"};
inline constexpr std::string_view kFrictionKeys[] = {"mu"};
inline constexpr std::string_view kFallKeys[] = {"com_below", "trunk_below"};
inline constexpr std::string_view kStopKeys[] = {"at", "time"};
inline constexpr std::string_view kIntegratorKeys[] = {
    "method", "jacobian", "rtol", "atol", "output_step", "max_steps", "max_step"};

enum class ModelBase { paper, physical };
inline constexpr std::pair<std::string_view, ModelBase> kModelBases[] = {
    {"hemami_wyman_2012", ModelBase::paper}, {"hemami_wyman_2012_physical", ModelBase::physical}};
inline constexpr std::pair<std::string_view, GravityCompensation> kGravityCompensations[] = {
    {"pinned", GravityCompensation::pinned},
    {"literal", GravityCompensation::literal},
    {"none", GravityCompensation::none}};
inline constexpr std::pair<std::string_view, FlightControl> kFlightControls[] = {
    {"paper", FlightControl::paper}, {"internal", FlightControl::internal}};
inline constexpr std::pair<std::string_view, StopAt> kStopAts[] = {{"end", StopAt::end},
                                                                   {"apex", StopAt::apex}};
inline constexpr std::pair<std::string_view, IntegratorMethod> kIntegratorMethods[] = {
    {"bdf", IntegratorMethod::bdf},
    {"adams", IntegratorMethod::adams},
    {"adams_bdf", IntegratorMethod::adams_bdf}};
inline constexpr std::pair<std::string_view, JacobianKind> kJacobianKinds[] = {
    {"exact", JacobianKind::exact}, {"difference", JacobianKind::difference}};

/// The energising forms: each EnergiseType as `type` and the key of its four values.
struct EnergiseForm {
  EnergiseType type;
  std::string_view type_name;   ///< energise.type
  std::string_view values_key;  ///< empty for none
};
inline constexpr EnergiseForm kEnergiseForms[] = {
    {EnergiseType::impulse_rates, "impulse", "pitch_rates"},
    {EnergiseType::impulse_torques, "impulse", "torques"},
    {EnergiseType::pulse_link, "pulse", "torques"},
    {EnergiseType::pulse_joint, "pulse", "joint_torques"},
    {EnergiseType::none, "none", ""}};

inline Model base_model(ModelBase b) {
  return b == ModelBase::paper ? hemami_wyman_2012() : hemami_wyman_2012_physical();
}

}  // namespace saltus::detail::keys
