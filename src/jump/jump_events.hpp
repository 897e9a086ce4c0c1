#pragma once
// The events of a jump as data: for each phase with the toe pinned (contact) and in the air
// (flight) one table of entries {name, direction, root function, outcome}. The CVODE root
// callback evaluates a table's root functions in its order, the root directions are its
// directions, and after a root the phase machine does what the found entries' outcomes say.
// Adding an event is one entry in one table (and, for a new kind of consequence, one Outcome
// and its case in JumpRun::on_root). Not installed.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "cvode_state.hpp"
#include "saltus/core.hpp"
#include "saltus/jump/result.hpp"
#include "saltus/jump/scenario.hpp"

namespace saltus::detail {

/// The friction ratio |Gamma_h|/Gamma_z is reported while Gamma_z is at least this share of the
/// weight (it grows without bound as Gamma_z goes to zero at lift-off).
constexpr double kFrictionWindow = 0.05;
/// |cos(roll)| below this ends the run: the angle rates blow up at roll = +-pi/2.
constexpr double kMinRegularity = 1e-2;
/// m: a point this close to the ground at a phase's start (the toe at lift-off) is on it. Until
/// it has risen above this height its touchdown is where it reaches -kOnGround: rounding in its
/// height (about 1e-16 m) must not read as a touchdown the instant it leaves.
constexpr double kOnGround = 1e-9;

/// Whether the friction ratio is reported at vertical force gz: the window's end is a root,
/// found where Gamma_z has just crossed, so allow for that.
inline bool in_friction_window(double gz, double weight) {
  return gz >= (1 - 1e-6) * kFrictionWindow * weight;
}

// ---------------------------------------------------------------------------------------------
// Root functions
// ---------------------------------------------------------------------------------------------

/// What a root function reads: the state evaluated at the root's time (in contact with Gamma_1,
/// in the air positions and velocities only).
struct RootInputs {
  const Scenario& sc;
  const Model& model;
  const Data& data;
  const Eigen::Vector3d& com;  ///< the whole-body CoG
  double weight;               ///< N
  /// Added to each chain point's height: kOnGround while a point that started the phase on the
  /// ground has not yet risen above it, else 0.
  const std::array<double, kN + 1>& ground_margin;
};

/// A root function: zero at the event. `point` is the chain point of a per-point entry.
using RootFn = double (*)(const RootInputs& in, int point);

/// The CoG above its fall bound.
inline double com_above_bound(const RootInputs& in, int) {
  return in.com.z() - in.sc.fall.com_below;
}
/// The trunk's CoG above its fall bound.
inline double trunk_above_bound(const RootInputs& in, int) {
  return in.data.X[kN - 1].z() - in.sc.fall.trunk_below;
}
/// The attitudes' distance from the angle convention's singularity, |cos roll| = 0.
inline double regularity(const RootInputs& in, int) {
  double regular = 1.0;
  for (int i = 0; i < kN; ++i) regular = std::min(regular, std::abs(in.data.trig[i].cr));
  return regular - kMinRegularity;
}
/// The vertical contact force Gamma_z.
inline double vertical_force(const RootInputs& in, int) { return in.data.Gamma1.z(); }
/// With friction.mu the distance inside the friction cone; without, where |Gamma_h| / Gamma_z
/// passes 1.
inline double inside_friction_cone(const RootInputs& in, int) {
  const double gz = in.data.Gamma1.z(), gh = in.data.Gamma1.head<2>().norm();
  const auto& mu = in.sc.friction.mu;
  return mu ? *mu * gz - gh : gz - gh;
}
/// Gamma_z above the friction ratio's window (kFrictionWindow of the weight).
inline double above_friction_window(const RootInputs& in, int) {
  return in.data.Gamma1.z() - kFrictionWindow * in.weight;
}
/// The CoG's vertical velocity.
inline double com_rising(const RootInputs& in, int) { return com_velocity(in.model, in.data).z(); }
/// The height of chain point `point` above the ground.
inline double point_height(const RootInputs& in, int point) {
  return chain_point(in.model, in.data, point).z() + in.ground_margin[point];
}

// ---------------------------------------------------------------------------------------------
// Events
// ---------------------------------------------------------------------------------------------

/// What the phase machine does at a found root (JumpRun::on_root). When several roots are found
/// at once, their outcomes act in this order; an outcome that does not end the segment lets the
/// next act.
enum class Outcome {
  singular,   ///< the run ends: the angles reached the singularity
  fall,       ///< the run ends: the body fell below a bound
  touchdown,  ///< the run ends if the point is moving down (a root while it rises is not one)
  release,    ///< lift-off if the toe, freed, would not accelerate into the ground
  friction,   ///< with friction.mu a slip; without, the time |Gamma_h| / Gamma_z first passed 1
  apex,       ///< the apex time; the run ends there with stop.at = apex
  none,       ///< nothing: the root only ends a step there (the extrema's window)
};

struct EventEntry {
  const char* name = "";
  int direction = -1;  ///< CVodeSetRootDirection's: -1 when g crosses zero downwards
  RootFn g = nullptr;
  Outcome outcome = Outcome::none;
  int point = -1;  ///< the chain point of a per-point entry, else -1
};

/// Each chain point First..Last reaching the ground: one touchdown entry a point.
template <int First, int Last>
constexpr std::array<EventEntry, Last - First + 1> touchdown_entries() {
  std::array<EventEntry, Last - First + 1> out{};
  for (int k = First; k <= Last; ++k)
    out[k - First] = {kPointNames[k], -1, point_height, Outcome::touchdown, k};
  return out;
}

template <std::size_t A, std::size_t B>
constexpr std::array<EventEntry, A + B> join(const std::array<EventEntry, A>& a,
                                             const std::array<EventEntry, B>& b) {
  std::array<EventEntry, A + B> out{};
  for (std::size_t i = 0; i < A; ++i) out[i] = a[i];
  for (std::size_t i = 0; i < B; ++i) out[A + i] = b[i];
  return out;
}

// In every phase, first (CVODE's root order matters where roots coincide).
inline constexpr EventEntry kFallCoG{"fall_com", -1, com_above_bound, Outcome::fall};
inline constexpr EventEntry kFallTrunk{"fall_trunk", -1, trunk_above_bound, Outcome::fall};
inline constexpr EventEntry kSingular{"singular", -1, regularity, Outcome::singular};

/// With the toe pinned (the squat and the push-off); the touchdowns of the points above the toe.
inline constexpr auto kContactEvents =
    join(std::to_array<EventEntry>({
             kFallCoG,
             kFallTrunk,
             kSingular,
             {"liftoff", -1, vertical_force, Outcome::release},
             {"friction", -1, inside_friction_cone, Outcome::friction},
             {"friction_window", -1, above_friction_window, Outcome::none},
         }),
         touchdown_entries<1, kN>());

/// In the air; the touchdowns of every point, the toe included.
inline constexpr auto kFlightEvents = join(std::to_array<EventEntry>({
                                               kFallCoG,
                                               kFallTrunk,
                                               kSingular,
                                               {"apex", -1, com_rising, Outcome::apex},
                                           }),
                                           touchdown_entries<0, kN>());

constexpr std::size_t kMaxRoots = std::max(kContactEvents.size(), kFlightEvents.size());

/// A table's directions, for CVodeSetRootDirection.
template <std::size_t M>
constexpr std::array<int, M> root_directions(const std::array<EventEntry, M>& table) {
  std::array<int, M> out{};
  for (std::size_t i = 0; i < M; ++i) out[i] = table[i].direction;
  return out;
}

template <RootFn G, int Point>
double call_root(const RootInputs& in) {
  return G(in, Point);
}

/// g[i] = the table's root function i at `in`. Each entry's function and point are constants
/// here, so every call is direct: the flattened root callback inlines them all.
template <const auto& kTable>
void evaluate_roots(const RootInputs& in, double* g) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((g[I] = call_root<kTable[I].g, kTable[I].point>(in)), ...);
  }
  (std::make_index_sequence<kTable.size()>{});
}

}  // namespace saltus::detail
