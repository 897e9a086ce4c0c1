#pragma once
// The events of a jump as data: for each phase with the toe pinned (contact) and in the air
// (flight) one table of entries {name, direction, root function, outcome}, followed by one
// touchdown root per watched point of the model (every point in the air, all but the contact
// point with the toe pinned). The CVODE root callback evaluates a table's root functions in its
// order, then the points' heights; the root directions are the table's and -1 for the points;
// after a root the phase machine does what the found entries' outcomes say. Adding an event is
// one entry in one table (and, for a new kind of consequence, one Outcome and its case in
// JumpRun::on_root). Not installed.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>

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
template <int N>
struct RootInputs {
  const Scenario& sc;
  const Model& model;
  const DataTpl<double, N>& data;
  const Eigen::Vector3d& com;  ///< the whole-body CoG
  double weight;               ///< N
  int trunk;                   ///< the body fall.trunk_below watches (fall_watch_body())
  double lowest_foot = 0;      ///< m, on compliant ground: the lowest of the feet's points
};

/// A root function: zero at the event.
template <int N>
using RootFn = double (*)(const RootInputs<N>& in);

/// The body whose CoG fall.trunk_below bounds: the one named "trunk", else the last body.
inline int fall_watch_body(const Model& model) {
  const int trunk = model.find("trunk");
  return trunk >= 0 ? trunk : model.size() - 1;
}

/// The body below the joint named "knee" (the thigh of the paper's body), or -1.
inline int knee_body(const Model& model) {
  for (int i = 1; i < model.size(); ++i)
    if (model.joint_name(i) == "knee") return i;
  return -1;
}

/// The CoG above its fall bound.
template <int N>
double com_above_bound(const RootInputs<N>& in) {
  return in.com.z() - in.sc.fall.com_below;
}
/// The trunk's CoG above its fall bound.
template <int N>
double trunk_above_bound(const RootInputs<N>& in) {
  return in.data.X[in.trunk].z() - in.sc.fall.trunk_below;
}
/// The attitudes' distance from the angle convention's singularity, |cos roll| = 0.
template <int N>
double regularity(const RootInputs<N>& in) {
  double regular = 1.0;
  for (int i = 0; i < N; ++i) regular = std::min(regular, std::abs(in.data.trig[i].cr));
  return regular - kMinRegularity;
}
/// The vertical contact force Gamma_z.
template <int N>
double vertical_force(const RootInputs<N>& in) {
  return in.data.Gamma1.z();
}
/// With friction.mu the distance inside the friction cone; without, where |Gamma_h| / Gamma_z
/// passes 1.
template <int N>
double inside_friction_cone(const RootInputs<N>& in) {
  const double gz = in.data.Gamma1.z(), gh = in.data.Gamma1.template head<2>().norm();
  const auto& mu = in.sc.friction.mu;
  return mu ? *mu * gz - gh : gz - gh;
}
/// Gamma_z above the friction ratio's window (kFrictionWindow of the weight).
template <int N>
double above_friction_window(const RootInputs<N>& in) {
  return in.data.Gamma1.z() - kFrictionWindow * in.weight;
}
/// On compliant ground, the lowest foot point's height above kOnGround: zero (rising) where the
/// last of the feet's points leaves the ground.
template <int N>
double feet_above_ground(const RootInputs<N>& in) {
  return in.lowest_foot - kOnGround;
}
/// The CoG's vertical velocity.
template <int N>
double com_rising(const RootInputs<N>& in) {
  return com_velocity(in.model, in.data).z();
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
  touchdown,  ///< a point moving down reached the ground (a root while it rises is not one)
  /// in the landing, a point on the ground reached the end of its mode: the modes are chosen
  /// again there
  contact_change,
  release,   ///< lift-off if the toe, freed, would not accelerate into the ground
  leave,     ///< on compliant ground, the last of the feet's points left it: lift-off
  friction,  ///< with friction.mu a slip; without, the time |Gamma_h| / Gamma_z first passed 1
  apex,      ///< the apex time; the run ends there with stop.at = apex
  none,      ///< nothing: the root only ends a step there (the extrema's window)
};

template <int N>
struct EventEntry {
  const char* name = "";
  int direction = -1;  ///< CVodeSetRootDirection's: -1 when g crosses zero downwards
  RootFn<N> g = nullptr;
  Outcome outcome = Outcome::none;
};

/// The events of the phases of a body of N bodies, before the points' touchdowns. In every
/// phase the falls and the singularity come first (CVODE's root order matters where roots
/// coincide).
template <int N>
struct PhaseEvents {
  /// With the toe pinned (the squat and the push-off).
  static constexpr std::array<EventEntry<N>, 6> kContact{{
      {"fall_com", -1, com_above_bound<N>, Outcome::fall},
      {"fall_trunk", -1, trunk_above_bound<N>, Outcome::fall},
      {"singular", -1, regularity<N>, Outcome::singular},
      {"liftoff", -1, vertical_force<N>, Outcome::release},
      {"friction", -1, inside_friction_cone<N>, Outcome::friction},
      {"friction_window", -1, above_friction_window<N>, Outcome::none},
  }};
  /// In the air.
  static constexpr std::array<EventEntry<N>, 4> kFlight{{
      {"fall_com", -1, com_above_bound<N>, Outcome::fall},
      {"fall_trunk", -1, trunk_above_bound<N>, Outcome::fall},
      {"singular", -1, regularity<N>, Outcome::singular},
      {"apex", -1, com_rising<N>, Outcome::apex},
  }};
};

/// What a root function of a foot's point in the landing reads: the point's height, velocity and
/// ground force at the root's time, and its mode's slip direction at the segment's start.
struct PointRootInputs {
  double z = 0;  ///< m, with the point's margin while it leaves the ground
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), force = Eigen::Vector3d::Zero();
  Eigen::Vector3d slip = Eigen::Vector3d::Zero();  ///< unit, horizontal; zero unless sliding
  std::optional<double> mu;
};
using PointRootFn = double (*)(const PointRootInputs& in);

/// A free point's height.
inline double point_height(const PointRootInputs& in) { return in.z; }
/// A point's vertical ground force Gamma_z: zero where it would leave the ground.
inline double point_normal_force(const PointRootInputs& in) { return in.force.z(); }
/// A sticking point's distance inside the friction cone, mu Gamma_z - |Gamma_h| (with unbounded
/// friction, a constant).
inline double point_inside_cone(const PointRootInputs& in) {
  return in.mu ? *in.mu * in.force.z() - in.force.head<2>().norm() : 1.0;
}
/// A sliding point's speed along the slip direction it started with: zero where the slip stops
/// (or turns).
inline double point_slip_speed(const PointRootInputs& in) {
  return in.velocity.head<2>().dot(in.slip.head<2>());
}
inline double no_event(const PointRootInputs&) { return 1.0; }

struct PointEventEntry {
  const char* name = "";
  int direction = -1;
  PointRootFn g = nullptr;
  Outcome outcome = Outcome::none;
  ContactMode next = ContactMode::free;  ///< the mode the point is asked to take at the root
};

/// The landing's events: the table's, then two per foot point, by the point's mode
/// (kPointEvents[mode]), then a touchdown per other watched point (a fall).
template <int N>
struct LandingEvents {
  static constexpr std::array<EventEntry<N>, 3> kTable{{
      {"fall_com", -1, com_above_bound<N>, Outcome::fall},
      {"fall_trunk", -1, trunk_above_bound<N>, Outcome::fall},
      {"singular", -1, regularity<N>, Outcome::singular},
  }};
  static constexpr int kPerPoint = 2;
  /// Indexed by ContactMode: free, stick, slide.
  static constexpr std::array<std::array<PointEventEntry, kPerPoint>, 3> kPointEvents{{
      {{{"touchdown", -1, point_height, Outcome::touchdown, ContactMode::stick},
        {"", -1, no_event, Outcome::none}}},
      {{{"release", -1, point_normal_force, Outcome::contact_change, ContactMode::free},
        {"slip", -1, point_inside_cone, Outcome::contact_change, ContactMode::slide}}},
      {{{"release", -1, point_normal_force, Outcome::contact_change, ContactMode::free},
        {"stop_slip", -1, point_slip_speed, Outcome::contact_change, ContactMode::stick}}},
  }};
};

/// The events on compliant ground (the squat, the push-off and the landing): the table's, then a
/// touchdown per watched point that is not a foot's (a fall). The feet's points touch and leave
/// the ground without events; the last one leaving it is a lift-off.
template <int N>
struct CompliantEvents {
  static constexpr std::array<EventEntry<N>, 4> kTable{{
      {"fall_com", -1, com_above_bound<N>, Outcome::fall},
      {"fall_trunk", -1, trunk_above_bound<N>, Outcome::fall},
      {"singular", -1, regularity<N>, Outcome::singular},
      {"liftoff", +1, feet_above_ground<N>, Outcome::leave},
  }};
};

/// The largest number of roots of a phase: its table and the points.
constexpr int kMaxRoots = 6 + kMaxPoints + 2 * kMaxContacts;

/// The root directions of a table followed by `points` touchdowns, for CVodeSetRootDirection;
/// returns their number.
template <std::size_t M, typename Entry>
int root_directions(const std::array<Entry, M>& table, int points,
                    std::array<int, kMaxRoots>& out) {
  for (std::size_t i = 0; i < M; ++i) out[i] = table[i].direction;
  for (int k = 0; k < points; ++k) out[M + static_cast<std::size_t>(k)] = -1;
  return static_cast<int>(M) + points;
}

template <auto G, int N>
double call_root(const RootInputs<N>& in) {
  return G(in);
}

/// g[i] = the table's root function i at `in`. Each entry's function is a constant here, so
/// every call is direct: the flattened root callback inlines them all.
template <const auto& kTable, int N>
void evaluate_roots(const RootInputs<N>& in, double* g) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((g[I] = call_root<kTable[I].g, N>(in)), ...);
  }
  (std::make_index_sequence<kTable.size()>{});
}

}  // namespace saltus::detail
