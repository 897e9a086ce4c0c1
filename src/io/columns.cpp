// The names and order of trajectory.csv's columns (see saltus/io/columns.hpp).
#include "saltus/io/columns.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "saltus/core/points.hpp"

namespace saltus {

namespace {

/// What a quantity's names are made of: a stem, and how the columns are numbered.
struct QuantityInfo {
  const char* stem;
  ColumnKind kind;
};

/// Indexed by Quantity. Vector stems carry their separator ("com_v" + "x" is "com_vx").
constexpr QuantityInfo kQuantities[] = {
    {"t", ColumnKind::scalar},
    {"phase", ColumnKind::scalar},
    {"foot_", ColumnKind::vector},
    {"com_", ColumnKind::vector},
    {"com_v", ColumnKind::vector},
    {"pitch", ColumnKind::per_body},
    {"pitch_rate", ColumnKind::per_body},
    {"roll", ColumnKind::per_body},
    {"yaw", ColumnKind::per_body},
    {"roll_rate", ColumnKind::per_body},
    {"yaw_rate", ColumnKind::per_body},
    {"gamma_", ColumnKind::vector},
    {"kinetic", ColumnKind::scalar},
    {"potential", ColumnKind::scalar},
    {"energy", ColumnKind::scalar},
    {"work", ColumnKind::scalar},
    {"ground_work", ColumnKind::scalar},
    {"ground_energy", ColumnKind::scalar},
    {"dissipated", ColumnKind::scalar},
    {"u_pitch", ColumnKind::per_pair},
    {"joint_torque_", ColumnKind::per_joint},
    {"n_pitch", ColumnKind::per_body},
    {"external_torque_", ColumnKind::vector},
    {"", ColumnKind::per_point},
    {"_v", ColumnKind::per_contact_point},
    {"gamma_", ColumnKind::per_contact_point},
    {"_state", ColumnKind::per_contact_state},
    {"fiber_work", ColumnKind::muscle_total},
    {"muscle_work", ColumnKind::muscle_total},
    {"_excitation", ColumnKind::per_muscle},
    {"_activation", ColumnKind::per_muscle},
    {"_force", ColumnKind::per_muscle},
    {"_fiber_length", ColumnKind::per_muscle},
    {"_fiber_velocity", ColumnKind::per_muscle},
    {"_fiber_power", ColumnKind::per_muscle},
    {"_tendon_energy", ColumnKind::per_muscle},
};
constexpr int kQuantityCount = static_cast<int>(std::size(kQuantities));
static_assert(static_cast<int>(Quantity::tendon_energy) + 1 == kQuantityCount,
              "kQuantities lists every Quantity");

const char* const kAxes[3] = {"x", "y", "z"};

const QuantityInfo& info(Quantity q) { return kQuantities[static_cast<int>(q)]; }

/// The quantity's stem, or std::invalid_argument if it is not of kind `kind`.
std::string stem(Quantity q, ColumnKind kind, const char* what) {
  if (info(q).kind != kind) {
    throw std::invalid_argument(std::string(what) + ": quantity '" + info(q).stem +
                                "' is not of this kind");
  }
  return info(q).stem;
}

const char* axis_name(int axis) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("axis must be 0, 1 or 2");
  return kAxes[axis];
}

/// stem_<k + 1>
std::string numbered(std::string stem, int k) {
  if (k < 0) throw std::invalid_argument(stem + ": negative index " + std::to_string(k));
  return stem.append("_").append(std::to_string(k + 1));
}

}  // namespace

ColumnKind column_kind(Quantity q) { return info(q).kind; }

TrajectoryShape model_shape(const Model& model, int pairs, std::vector<std::string> muscles) {
  if (model.size() == 0) throw std::invalid_argument("model_shape: a model without bodies");
  TrajectoryShape shape;
  shape.bodies = model.size();
  shape.pairs = pairs;
  shape.muscles = std::move(muscles);
  for (const auto& b : model.bodies) shape.body_names.push_back(b.name);
  // The toe pair, then the joint of every body after the root.
  shape.joints.push_back("toes");
  for (int i = 1; i < model.size(); ++i) shape.joints.push_back(model.joint_name(i));

  // The points, and where each body's sticks start: the contact point for the root, its joint
  // (listed in body order) for the others.
  const std::vector<BodyPoint> points = body_points(model);
  std::vector<int> base(static_cast<std::size_t>(model.size()), 0);
  int child = 1;
  for (std::size_t k = 0; k < points.size(); ++k) {
    shape.points.push_back(points[k].name);
    if (is_foot_point(points[k])) shape.contact_points.push_back(points[k].name);
    if (points[k].kind == BodyPoint::Kind::contact) base[0] = static_cast<int>(k);
    if (points[k].kind == BodyPoint::Kind::joint)
      base[static_cast<std::size_t>(child++)] = static_cast<int>(k);
  }
  // Every other point is the end of a stick of the body it is on: a child's joint on its
  // parent, a named point (or a tip) on its own body.
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (points[k].kind == BodyPoint::Kind::contact) continue;
    const int body = points[k].body;
    shape.segments.push_back({body, base[static_cast<std::size_t>(body)], static_cast<int>(k)});
  }
  std::stable_sort(shape.segments.begin(), shape.segments.end(),
                   [](const StickSegment& a, const StickSegment& b) { return a.body < b.body; });
  return shape;
}

TrajectoryShape chain_shape(int pairs) { return model_shape(hemami_wyman_2012(), pairs); }

std::string scalar_column(Quantity q) {
  // A total of the musculotendons' is one column too, where there are any.
  if (info(q).kind == ColumnKind::muscle_total) return info(q).stem;
  return stem(q, ColumnKind::scalar, "scalar_column");
}

std::string axis_column(Quantity q, int axis) {
  return stem(q, ColumnKind::vector, "axis_column") + axis_name(axis);
}

std::string body_column(Quantity q, int body) {
  return numbered(stem(q, ColumnKind::per_body, "body_column"), body);
}

std::string pair_column(int pair) { return numbered(info(Quantity::u_pitch).stem, pair); }

std::string joint_column(std::string_view joint) {
  return info(Quantity::joint_torque).stem + std::string(joint);
}

std::string point_column(std::string_view point, int axis) {
  return std::string(point) + "_" + axis_name(axis);
}

std::string contact_point_column(Quantity q, std::string_view point, int axis) {
  const std::string s = stem(q, ColumnKind::per_contact_point, "contact_point_column");
  // A velocity follows the point's name, a force precedes it.
  if (q == Quantity::contact_velocity) return std::string(point) + s + axis_name(axis);
  return s + std::string(point) + "_" + axis_name(axis);
}

std::string contact_state_column(std::string_view point) {
  return std::string(point) + info(Quantity::contact_state).stem;
}

std::string muscle_column(Quantity q, std::string_view muscle) {
  return std::string(muscle) + stem(q, ColumnKind::per_muscle, "muscle_column");
}

std::vector<std::string> body_columns(Quantity q, int bodies) {
  std::vector<std::string> names;
  for (int i = 0; i < bodies; ++i) names.push_back(body_column(q, i));
  return names;
}

std::vector<TrajectoryColumn> trajectory_layout(const TrajectoryShape& shape) {
  if (shape.bodies < 0 || shape.pairs < 0) {
    throw std::invalid_argument("trajectory_layout: negative count of bodies (" +
                                std::to_string(shape.bodies) + ") or pairs (" +
                                std::to_string(shape.pairs) + ")");
  }
  std::vector<TrajectoryColumn> c;
  const auto add = [&c](Quantity q, int index, int axis, std::string name) {
    c.push_back({q, index, axis, std::move(name)});
  };
  // Every quantity in turn, each numbered by its kind.
  for (int k = 0; k < kQuantityCount; ++k) {
    const auto q = static_cast<Quantity>(k);
    switch (column_kind(q)) {
      case ColumnKind::scalar:
        add(q, 0, 0, scalar_column(q));
        break;
      case ColumnKind::vector:
        for (int a = 0; a < 3; ++a) add(q, 0, a, axis_column(q, a));
        break;
      case ColumnKind::per_body:
        for (int i = 0; i < shape.bodies; ++i) add(q, i, 0, body_column(q, i));
        break;
      case ColumnKind::per_pair:
        for (int i = 0; i < shape.pairs; ++i) add(q, i, 0, pair_column(i));
        break;
      case ColumnKind::per_joint:
        for (std::size_t i = 0; i < shape.joints.size(); ++i)
          add(q, static_cast<int>(i), 0, joint_column(shape.joints[i]));
        break;
      case ColumnKind::per_point:
        for (std::size_t i = 0; i < shape.points.size(); ++i)
          for (int a = 0; a < 3; ++a)
            add(q, static_cast<int>(i), a, point_column(shape.points[i], a));
        break;
      case ColumnKind::per_contact_point:
        for (std::size_t i = 0; i < shape.contact_points.size(); ++i)
          for (int a = 0; a < 3; ++a)
            add(q, static_cast<int>(i), a, contact_point_column(q, shape.contact_points[i], a));
        break;
      case ColumnKind::per_contact_state:
        for (std::size_t i = 0; i < shape.contact_points.size(); ++i)
          add(q, static_cast<int>(i), 0, contact_state_column(shape.contact_points[i]));
        break;
      case ColumnKind::muscle_total:
        if (!shape.muscles.empty()) add(q, 0, 0, scalar_column(q));
        break;
      case ColumnKind::per_muscle:
        for (std::size_t i = 0; i < shape.muscles.size(); ++i)
          add(q, static_cast<int>(i), 0, muscle_column(q, shape.muscles[i]));
        break;
    }
  }
  return c;
}

}  // namespace saltus
