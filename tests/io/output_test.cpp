// Tests of the run outputs (saltus/io/output.hpp) and the result helpers (to_string, PhaseStats).

#include "saltus/io/output.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <locale>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "saltus/core/anthropometry.hpp"
#include "saltus/core/points.hpp"
#include "saltus/io/columns.hpp"
#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/simulator.hpp"
#include "saltus/version.hpp"

namespace fs = std::filesystem;
using namespace saltus;

namespace {

constexpr int kPairs = 6;               // paper_muscles()
constexpr std::size_t kBase = 74 + 14;  // see expected_header(): 14 for toe and heel
constexpr std::size_t kColumns = kBase + kPairs;

/// Sample r (0, 1, 2) of a run of `bodies` bodies with `points` points (`contacts` of them the
/// feet's) and `pairs` pairs, with a distinct, known number in every field.
Sample make_sample(int r, int bodies = 4, int points = 6, int pairs = kPairs, int contacts = 2) {
  Sample s;
  s.t = 0.001 * r;
  s.phase = r == 0 ? Phase::squat : (r == 1 ? Phase::liftoff : Phase::airborne);
  const double base = 10.0 * (r + 1);
  s.U.resize(3 + 3 * bodies);
  s.W.resize(3 + 3 * bodies);
  for (int k = 0; k < s.U.size(); ++k) s.U(k) = base + 0.01 * (k + 1);
  for (int k = 0; k < s.W.size(); ++k) s.W(k) = -base - 0.02 * (k + 1);
  s.gamma1 = Eigen::Vector3d(1.5 + r, -2.25, 1234.5 + r);
  s.com = Eigen::Vector3d(0.01, 0.02, 0.95 + 0.001 * r);
  s.com_v = Eigen::Vector3d(0.1, -0.2, 0.3 * r);
  s.kinetic = 12.5 + r;
  s.potential = 700.125 - r;
  s.work = 3.0 / 7.0 + r;  // not a short decimal: round-trips to 10 digits only
  s.ground_work = -2.5 * r;
  s.ground_energy = 0.125 * r;
  s.dissipated = 2.375 * r;
  s.link_torque.resize(3, bodies);
  for (int c = 0; c < bodies; ++c) {
    for (int a = 0; a < 3; ++a) s.link_torque(a, c) = 100.0 * a + c + 0.5 * r;
  }
  s.u_pitch.resize(pairs);
  for (int k = 0; k < pairs; ++k) s.u_pitch(k) = -5.0 * (k + 1) + r;
  s.joint_torque_pitch.resize(bodies);
  for (int j = 0; j < bodies; ++j) s.joint_torque_pitch(j) = 1.25 * (j + 1) + (j + 1 == bodies) * r;
  s.external_torque = Eigen::Vector3d(0.0, 42.0 + r, -1e-7);
  s.points.resize(3, points);
  for (int p = 0; p < points; ++p)
    s.points.col(p) = Eigen::Vector3d(0.1 * p, -0.05 * p, 0.25 * p + 0.001 * r);
  s.contact_velocity.resize(3, contacts);
  s.contact_force.resize(3, contacts);
  for (int c = 0; c < contacts; ++c) {
    s.contact_velocity.col(c) = Eigen::Vector3d(0.5 + c, -0.25 * c, 0.125 * r);
    s.contact_force.col(c) = Eigen::Vector3d(3.0 * c + r, 1.0 + c, 600.0 - 100.0 * c);
    s.contact_state[static_cast<std::size_t>(c)] = static_cast<PointState>((c + r) % 4);
  }
  return s;
}

/// A branched tree of 7 bodies: a foot with a heel, a leg, a trunk carrying two arms and a head,
/// and a forearm with a hand on the left arm; the right arm and the head are leaves without
/// points (drawn to their tips).
Model branched_tree() {
  Model m = make_chain_model(7);
  const auto body = [&m](int i, const char* name, int parent, const char* joint) {
    m.bodies[static_cast<std::size_t>(i)].name = name;
    m.bodies[static_cast<std::size_t>(i)].parent = parent;
    m.bodies[static_cast<std::size_t>(i)].joint = joint;
    m.bodies[static_cast<std::size_t>(i)].r = Eigen::Vector3d(0, 0, -0.2);
    m.bodies[static_cast<std::size_t>(i)].s = Eigen::Vector3d(0, 0, 0.2);
  };
  body(0, "foot", -1, "");
  body(1, "leg", 0, "ankle");
  body(2, "trunk", 1, "hip");
  body(3, "left_arm", 2, "left_shoulder");
  body(4, "right_arm", 2, "right_shoulder");
  body(5, "head", 2, "");  // joint "trunk_head"
  body(6, "left_forearm", 3, "left_elbow");
  m.bodies[2].points = {{"navel", Eigen::Vector3d(0.1, 0, 0)}};
  m.bodies[3].at = Eigen::Vector3d(0, 0.2, 0.2);
  m.bodies[4].at = Eigen::Vector3d(0, -0.2, 0.2);
  m.bodies[0].points = {{"toe", m.bodies[0].r}, {"heel", Eigen::Vector3d(-0.1, 0, -0.2)}};
  m.bodies[6].points = {{"left_hand", m.bodies[6].s}};
  return m;
}

/// Three samples (make_sample()) sized for `model` with `pairs` pairs.
JumpResult result_for(const Model& model, int pairs) {
  JumpResult res;
  const int points = static_cast<int>(body_points(model).size());
  const int contacts = static_cast<int>(model_shape(model, pairs).contact_points.size());
  for (int r = 0; r < 3; ++r)
    res.trajectory.push_back(make_sample(r, model.size(), points, pairs, contacts));
  res.summary.final_time = 0.002;
  return res;
}

/// The segments of a shape by name: {body, from, to}.
std::vector<std::vector<std::string>> named_segments(const TrajectoryShape& shape) {
  std::vector<std::vector<std::string>> out;
  for (const StickSegment& g : shape.segments) {
    out.push_back({shape.body_names[static_cast<std::size_t>(g.body)],
                   shape.points[static_cast<std::size_t>(g.from)],
                   shape.points[static_cast<std::size_t>(g.to)]});
  }
  return out;
}

JumpResult make_result() {
  JumpResult res;
  for (int r = 0; r < 3; ++r) res.trajectory.push_back(make_sample(r));
  Summary& s = res.summary;
  s.status = Status::apex;
  s.message = "reached \"apex\"\nline 2\\ tab\t";
  s.energise_time = 0.14;
  s.liftoff_time = 0.21;
  // apex_time left unset: must be written as null
  s.final_time = 0.002;
  s.foot_rise = 0.0625;
  s.com_apex = 1.125;
  s.com_takeoff_velocity = Eigen::Vector3d(0.0, 0.5, 2.75);
  s.peak_contact_force = Eigen::Vector3d(10.0, 20.0, 1500.0);
  s.max_friction_ratio = 0.375;
  s.contact_impulse_z = 120.5;
  s.momentum_gain_z = 120.25;
  s.stats.steps = 1234;
  s.stats.rhs_evals = 5678;
  s.phase_stats[0].steps = 1000;
  s.phase_stats[1].steps = 200;
  s.phase_stats[2].steps = 34;
  res.warnings = {"non-physical inertia of body 2", "second warning"};
  return res;
}

Scenario make_scenario() {
  Scenario sc = paper_impulse_scenario();
  sc.name = "unit \"test\"";
  return sc;
}

/// The header as the brief lists it, written out independently of the library.
std::vector<std::string> expected_header(int pairs) {
  std::vector<std::string> h{"t",     "phase", "foot_x", "foot_y", "foot_z", "com_x",
                             "com_y", "com_z", "com_vx", "com_vy", "com_vz"};
  for (const char* g : {"pitch", "pitch_rate", "roll", "yaw", "roll_rate", "yaw_rate"}) {
    for (int i = 1; i <= 4; ++i) h.push_back(std::string(g) + "_" + std::to_string(i));
  }
  for (const char* n : {"gamma_x", "gamma_y", "gamma_z", "kinetic", "potential", "energy", "work",
                        "ground_work", "ground_energy", "dissipated"}) {
    h.push_back(n);
  }
  for (int k = 1; k <= pairs; ++k) h.push_back("u_pitch_" + std::to_string(k));
  for (const char* n :
       {"joint_torque_toes", "joint_torque_ankle", "joint_torque_knee", "joint_torque_hip"}) {
    h.push_back(n);
  }
  for (int i = 1; i <= 4; ++i) h.push_back("n_pitch_" + std::to_string(i));
  for (const char* n : {"external_torque_x", "external_torque_y", "external_torque_z"}) {
    h.push_back(n);
  }
  for (const char* p : {"toe", "ankle", "knee", "hip", "heel", "head"}) {
    for (const char* a : {"_x", "_y", "_z"}) h.push_back(std::string(p) + a);
  }
  for (const char* p : {"toe", "heel"})
    for (const char* a : {"_vx", "_vy", "_vz"}) h.push_back(std::string(p) + a);
  for (const char* p : {"toe", "heel"})
    for (const char* a : {"_x", "_y", "_z"}) h.push_back("gamma_" + std::string(p) + a);
  for (const char* p : {"toe", "heel"}) h.push_back(std::string(p) + "_state");
  return h;
}

/// The numeric fields of one row as the brief specifies them (everything but "phase").
std::vector<double> expected_values(const Sample& s) {
  std::vector<double> v{s.t};
  for (int a = 0; a < 3; ++a) v.push_back(s.U(a));
  for (int a = 0; a < 3; ++a) v.push_back(s.com(a));
  for (int a = 0; a < 3; ++a) v.push_back(s.com_v(a));
  for (int i = 0; i < 4; ++i) v.push_back(s.U(3 + 3 * i + 1));
  for (int i = 0; i < 4; ++i) v.push_back(s.W(3 + 3 * i + 1));
  for (int i = 0; i < 4; ++i) v.push_back(s.U(3 + 3 * i));
  for (int i = 0; i < 4; ++i) v.push_back(s.U(3 + 3 * i + 2));
  for (int i = 0; i < 4; ++i) v.push_back(s.W(3 + 3 * i));
  for (int i = 0; i < 4; ++i) v.push_back(s.W(3 + 3 * i + 2));
  for (int a = 0; a < 3; ++a) v.push_back(s.gamma1(a));
  v.push_back(s.kinetic);
  v.push_back(s.potential);
  v.push_back(s.kinetic + s.potential);
  v.push_back(s.work);
  v.push_back(s.ground_work);
  v.push_back(s.ground_energy);
  v.push_back(s.dissipated);
  for (int k = 0; k < s.u_pitch.size(); ++k) v.push_back(s.u_pitch(k));
  for (int i = 0; i < 4; ++i) v.push_back(s.joint_torque_pitch(i));
  for (int i = 0; i < 4; ++i) v.push_back(s.link_torque(1, i));
  for (int a = 0; a < 3; ++a) v.push_back(s.external_torque(a));
  for (int p = 0; p < s.points.cols(); ++p) {
    for (int a = 0; a < 3; ++a) v.push_back(s.points(a, p));
  }
  for (int c = 0; c < s.contact_velocity.cols(); ++c)
    for (int a = 0; a < 3; ++a) v.push_back(s.contact_velocity(a, c));
  for (int c = 0; c < s.contact_force.cols(); ++c)
    for (int a = 0; a < 3; ++a) v.push_back(s.contact_force(a, c));
  return v;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::string csv_of(const JumpResult& r) {
  std::ostringstream os;
  write_trajectory_csv(os, r, hemami_wyman_2012(), paper_muscles());
  return os.str();
}

std::string json_of(const JumpResult& r, const Scenario& sc) {
  std::ostringstream os;
  write_summary_json(os, r, sc);
  return os.str();
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

/// Braces and brackets balance outside string literals, and strings are closed.
bool json_balanced(const std::string& s) {
  std::vector<char> stack;
  bool in_string = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        return false;  // raw control character inside a string
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      stack.push_back(c);
    } else if (c == '}' || c == ']') {
      if (stack.empty() || stack.back() != (c == '}' ? '{' : '[')) return false;
      stack.pop_back();
    }
  }
  return stack.empty() && !in_string;
}

/// A numpunct that would write 1234.5 as "1.234,5".
struct CommaDecimal : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};

class OutputDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("saltus-output-test-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(root_, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
    }
    fs::remove_all(root_, ec);
  }
  fs::path root_;
};

}  // namespace

// ---------------------------------------------------------------------------
// result.hpp helpers
// ---------------------------------------------------------------------------

TEST(ResultStrings, PhaseAndStatusNames) {
  EXPECT_STREQ(to_string(Phase::squat), "squat");
  EXPECT_STREQ(to_string(Phase::liftoff), "liftoff");
  EXPECT_STREQ(to_string(Phase::airborne), "airborne");
  EXPECT_STREQ(to_string(Phase::contact), "contact");
  EXPECT_STREQ(to_string(Status::rest), "rest");
  EXPECT_STREQ(to_string(Status::touchdown), "touchdown");
  EXPECT_STREQ(to_string(Status::contact_ambiguous), "contact_ambiguous");
  EXPECT_STREQ(to_string(Status::apex), "apex");
  EXPECT_STREQ(to_string(Status::end), "end");
  EXPECT_STREQ(to_string(Status::slip), "slip");
  EXPECT_STREQ(to_string(Status::fall), "fall");
  EXPECT_STREQ(to_string(Status::no_liftoff), "no_liftoff");
  EXPECT_STREQ(to_string(Status::error), "error");
}

// In contact the phase's name lists the feet's points on the ground; elsewhere it is the phase's.
TEST(ResultStrings, PhaseNameListsThePointsOnTheGround) {
  const std::vector<std::string> points{"toe", "heel"};
  Sample s;
  s.phase = Phase::contact;
  s.contact_state[0] = PointState::stick;
  s.contact_state[1] = PointState::slide;
  EXPECT_EQ(phase_name(s, points), "contact:toe+heel");
  s.contact_state[0] = PointState::free;
  EXPECT_EQ(phase_name(s, points), "contact:heel");
  s.contact_state[0] = PointState::pressed;
  s.contact_state[1] = PointState::free;
  EXPECT_EQ(phase_name(s, points), "contact:toe");
  s.phase = Phase::liftoff;
  EXPECT_EQ(phase_name(s, points), "liftoff");
  s.phase = Phase::airborne;
  s.contact_state[0] = PointState::free;
  EXPECT_EQ(phase_name(s, points), "airborne");
}

TEST(ResultStrings, PhaseStatsAccumulate) {
  PhaseStats a{1, 2, 3, 4, 5, 6};
  const PhaseStats b{10, 20, 30, 40, 50, 60};
  PhaseStats& ref = (a += b);
  EXPECT_EQ(&ref, &a);
  EXPECT_EQ(a.steps, 11);
  EXPECT_EQ(a.rhs_evals, 22);
  EXPECT_EQ(a.root_evals, 33);
  EXPECT_EQ(a.jac_evals, 44);
  EXPECT_EQ(a.error_test_failures, 55);
  EXPECT_EQ(a.nonlinear_failures, 66);
}

// ---------------------------------------------------------------------------
// CSV
// ---------------------------------------------------------------------------

TEST(TrajectoryCsv, ColumnsMatchTheSpecification) {
  const auto cols = trajectory_columns(kPairs);
  EXPECT_EQ(cols.size(), kColumns);
  EXPECT_EQ(cols, expected_header(kPairs));
  EXPECT_EQ(cols.front(), "t");
  EXPECT_EQ(cols[1], "phase");
  EXPECT_EQ(cols[11], "pitch_1");
  EXPECT_EQ(cols.back(), "heel_state");
  EXPECT_EQ(std::set<std::string>(cols.begin(), cols.end()).size(), cols.size()) << "unique";
  EXPECT_EQ(trajectory_columns(0).size(), kBase);
  EXPECT_EQ(trajectory_columns(kMaxPairs).size(), kBase + kMaxPairs);
  EXPECT_THROW(trajectory_columns(-1), std::invalid_argument);
  EXPECT_THROW(trajectory_columns(kMaxPairs + 1), std::invalid_argument);
}

TEST(TrajectoryColumns, GeneratedFromTheModelsBodiesJointsAndPoints) {
  const TrajectoryShape shape{2, {"ankle", "hip"}, {"toe", "head", "hand"}, 1, {}, {}, {}, {}};
  std::vector<std::string> names;
  for (const TrajectoryColumn& c : trajectory_layout(shape)) names.push_back(c.name);
  const std::vector<std::string> expected = {"t",
                                             "phase",
                                             "foot_x",
                                             "foot_y",
                                             "foot_z",
                                             "com_x",
                                             "com_y",
                                             "com_z",
                                             "com_vx",
                                             "com_vy",
                                             "com_vz",
                                             "pitch_1",
                                             "pitch_2",
                                             "pitch_rate_1",
                                             "pitch_rate_2",
                                             "roll_1",
                                             "roll_2",
                                             "yaw_1",
                                             "yaw_2",
                                             "roll_rate_1",
                                             "roll_rate_2",
                                             "yaw_rate_1",
                                             "yaw_rate_2",
                                             "gamma_x",
                                             "gamma_y",
                                             "gamma_z",
                                             "kinetic",
                                             "potential",
                                             "energy",
                                             "work",
                                             "ground_work",
                                             "ground_energy",
                                             "dissipated",
                                             "u_pitch_1",
                                             "joint_torque_ankle",
                                             "joint_torque_hip",
                                             "n_pitch_1",
                                             "n_pitch_2",
                                             "external_torque_x",
                                             "external_torque_y",
                                             "external_torque_z",
                                             "toe_x",
                                             "toe_y",
                                             "toe_z",
                                             "head_x",
                                             "head_y",
                                             "head_z",
                                             "hand_x",
                                             "hand_y",
                                             "hand_z"};
  EXPECT_EQ(names, expected);

  // Each column says what it holds; the single-column names agree with the layout. With two
  // musculotendons: their two totals and seven columns each after the others.
  TrajectoryShape with_muscles = chain_shape(kPairs);
  with_muscles.muscles = {"soleus", "vasti"};
  const std::vector<TrajectoryColumn> layout = trajectory_layout(with_muscles);
  EXPECT_EQ(layout.size(), kColumns + 2 + 7 * 2);
  EXPECT_EQ(trajectory_layout(chain_shape(kPairs)).size(), kColumns);
  EXPECT_EQ(layout[kColumns].name, "fiber_work");
  EXPECT_EQ(layout[kColumns + 3].name, "vasti_excitation");
  EXPECT_EQ(layout.back().name, "vasti_tendon_energy");
  for (const TrajectoryColumn& c : layout) {
    std::string name;
    switch (column_kind(c.quantity)) {
      case ColumnKind::scalar:
        name = scalar_column(c.quantity);
        break;
      case ColumnKind::vector:
        name = axis_column(c.quantity, c.axis);
        break;
      case ColumnKind::per_body:
        name = body_column(c.quantity, c.index);
        break;
      case ColumnKind::per_pair:
        name = pair_column(c.index);
        break;
      case ColumnKind::per_joint:
        name = joint_column(kJointNames[static_cast<std::size_t>(c.index)]);
        break;
      case ColumnKind::per_point:
        name = point_column(kPointNames[static_cast<std::size_t>(c.index)], c.axis);
        break;
      case ColumnKind::per_contact_point:
        name = contact_point_column(c.quantity, c.index == 0 ? "toe" : "heel", c.axis);
        break;
      case ColumnKind::per_contact_state:
        name = contact_state_column(c.index == 0 ? "toe" : "heel");
        break;
      case ColumnKind::muscle_total:
        name = scalar_column(c.quantity);
        break;
      case ColumnKind::per_muscle:
        name = muscle_column(c.quantity, with_muscles.muscles[static_cast<std::size_t>(c.index)]);
        break;
    }
    EXPECT_EQ(name, c.name);
  }
  EXPECT_EQ(body_columns(Quantity::yaw_rate, 3),
            (std::vector<std::string>{"yaw_rate_1", "yaw_rate_2", "yaw_rate_3"}));
  EXPECT_THROW(body_column(Quantity::gamma, 0), std::invalid_argument);
  EXPECT_THROW(axis_column(Quantity::pitch, 0), std::invalid_argument);
  EXPECT_THROW(axis_column(Quantity::com, 3), std::invalid_argument);
  EXPECT_THROW(muscle_column(Quantity::pitch, "vasti"), std::invalid_argument);
  EXPECT_THROW(trajectory_layout(TrajectoryShape{-1, {}, {}, 0, {}, {}, {}, {}}),
               std::invalid_argument);
}

// The paper's body: its shape is the chain's, drawn toe to head.
TEST(TrajectoryColumns, PaperShapeIsTheChain) {
  const TrajectoryShape shape = chain_shape(kPairs);
  EXPECT_EQ(shape, model_shape(hemami_wyman_2012(), kPairs));
  EXPECT_EQ(shape.bodies, 4);
  EXPECT_EQ(shape.body_names, (std::vector<std::string>{"foot", "leg", "thigh", "trunk"}));
  EXPECT_EQ(shape.joints, std::vector<std::string>(kJointNames.begin(), kJointNames.end()));
  EXPECT_EQ(shape.points, std::vector<std::string>(kPointNames.begin(), kPointNames.end()));
  EXPECT_EQ(named_segments(shape),
            (std::vector<std::vector<std::string>>{{"foot", "toe", "ankle"},
                                                   {"foot", "toe", "heel"},
                                                   {"leg", "ankle", "knee"},
                                                   {"thigh", "knee", "hip"},
                                                   {"trunk", "hip", "head"}}));
  EXPECT_EQ(trajectory_columns(hemami_wyman_2012(), kPairs), expected_header(kPairs));
  EXPECT_EQ(model_shape(hemami_wyman_2012_physical(), 0), chain_shape(0));
}

// The body with arms: six bodies, the shoulder and the elbow, the hand; the trunk drawn to the
// shoulder and to the head.
TEST(TrajectoryColumns, ArmsModel) {
  const Model arms = hemami_wyman_2012_arms();
  const TrajectoryShape shape = model_shape(arms, 8);
  EXPECT_EQ(shape.bodies, 6);
  EXPECT_EQ(shape.body_names,
            (std::vector<std::string>{"foot", "leg", "thigh", "trunk", "upper_arm", "forearm"}));
  EXPECT_EQ(shape.joints,
            (std::vector<std::string>{"toes", "ankle", "knee", "hip", "shoulder", "elbow"}));
  EXPECT_EQ(shape.points, (std::vector<std::string>{"toe", "ankle", "knee", "hip", "shoulder",
                                                    "elbow", "heel", "head", "hand"}));
  EXPECT_EQ(named_segments(shape),
            (std::vector<std::vector<std::string>>{{"foot", "toe", "ankle"},
                                                   {"foot", "toe", "heel"},
                                                   {"leg", "ankle", "knee"},
                                                   {"thigh", "knee", "hip"},
                                                   {"trunk", "hip", "shoulder"},
                                                   {"trunk", "hip", "head"},
                                                   {"upper_arm", "shoulder", "elbow"},
                                                   {"forearm", "elbow", "hand"}}));

  // The header: the paper's, with six bodies, eight pairs, two more joints and three more points
  // (the feet's two with 7 columns each).
  const std::vector<std::string> cols = trajectory_columns(arms, 8);
  EXPECT_EQ(cols.size(), 11u + 6 * 6 + 7 + 8 + 6 + 6 + 3 + 3 * 9 + 3 + 2 * 7);
  const auto index = [&cols](const std::string& name) {
    return std::find(cols.begin(), cols.end(), name) - cols.begin();
  };
  EXPECT_EQ(index("pitch_6") + 1, index("pitch_rate_1"));
  EXPECT_EQ(index("yaw_rate_6") + 1, index("gamma_x"));
  EXPECT_EQ(index("u_pitch_8") + 1, index("joint_torque_toes"));
  EXPECT_EQ(index("joint_torque_elbow") + 1, index("n_pitch_1"));
  EXPECT_EQ(index("n_pitch_6") + 1, index("external_torque_x"));
  EXPECT_EQ(index("external_torque_z") + 1, index("toe_x"));
  EXPECT_EQ(index("shoulder_x"), index("hip_z") + 1);
  EXPECT_EQ(index("hand_z") + 1, index("toe_vx"));
  EXPECT_EQ(cols.back(), "heel_state");
  EXPECT_EQ(std::set<std::string>(cols.begin(), cols.end()).size(), cols.size()) << "unique";
}

// A branched tree: every body drawn from its joint (the toe for the root) to its children's
// joints and its own points, leaves without points to their tips.
TEST(TrajectoryColumns, BranchedTree) {
  const TrajectoryShape shape = model_shape(branched_tree(), 0);
  EXPECT_EQ(shape.bodies, 7);
  EXPECT_EQ(shape.joints, (std::vector<std::string>{"toes", "ankle", "hip", "left_shoulder",
                                                    "right_shoulder", "trunk_head", "left_elbow"}));
  EXPECT_EQ(shape.points,
            (std::vector<std::string>{"toe", "ankle", "hip", "left_shoulder", "right_shoulder",
                                      "trunk_head", "left_elbow", "heel", "navel", "right_arm_tip",
                                      "head_tip", "left_hand"}));
  EXPECT_EQ(named_segments(shape),
            (std::vector<std::vector<std::string>>{{"foot", "toe", "ankle"},
                                                   {"foot", "toe", "heel"},
                                                   {"leg", "ankle", "hip"},
                                                   {"trunk", "hip", "left_shoulder"},
                                                   {"trunk", "hip", "right_shoulder"},
                                                   {"trunk", "hip", "trunk_head"},
                                                   {"trunk", "hip", "navel"},
                                                   {"left_arm", "left_shoulder", "left_elbow"},
                                                   {"right_arm", "right_shoulder", "right_arm_tip"},
                                                   {"head", "trunk_head", "head_tip"},
                                                   {"left_forearm", "left_elbow", "left_hand"}}));
  // Every point but the contact ends exactly one segment: the figure is connected.
  std::vector<int> ends(shape.points.size(), 0);
  for (const StickSegment& g : shape.segments) ++ends[static_cast<std::size_t>(g.to)];
  EXPECT_EQ(ends[0], 0);
  for (std::size_t k = 1; k < ends.size(); ++k) EXPECT_EQ(ends[k], 1) << shape.points[k];

  const std::vector<std::string> cols = trajectory_columns(branched_tree(), 0);
  EXPECT_EQ(cols.size(), 11u + 6 * 7 + 7 + 7 + 7 + 3 + 3 * 12 + 3 + 2 * 7);
  EXPECT_NE(std::find(cols.begin(), cols.end(), "joint_torque_trunk_head"), cols.end());
  EXPECT_NE(std::find(cols.begin(), cols.end(), "right_arm_tip_y"), cols.end());
  EXPECT_THROW(model_shape(Model{}, 0), std::invalid_argument);
}

// A run of the body with arms: its columns, each value from its body, joint or point.
TEST(TrajectoryCsv, ArmsModelRows) {
  const Model arms = hemami_wyman_2012_arms();
  const Muscles muscles = paper_arms_muscles(arms);
  const JumpResult res = result_for(arms, muscles.pairs());
  std::ostringstream os;
  write_trajectory_csv(os, res, arms, muscles);
  const auto lines = lines_of(os.str());
  ASSERT_EQ(lines.size(), 4u);
  const std::vector<std::string> cols = trajectory_columns(arms, muscles.pairs());
  EXPECT_EQ(split(lines[0], ','), cols);
  const auto row = split(lines[3], ',');
  ASSERT_EQ(row.size(), cols.size());
  const auto at = [&](const std::string& name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    EXPECT_NE(it, cols.end()) << name;
    return std::stod(row[static_cast<std::size_t>(it - cols.begin())]);
  };
  const Sample& s = res.trajectory[2];
  EXPECT_DOUBLE_EQ(at("pitch_6"), s.U(3 + 3 * 5 + 1));
  EXPECT_DOUBLE_EQ(at("roll_5"), s.U(3 + 3 * 4));
  EXPECT_DOUBLE_EQ(at("yaw_rate_6"), s.W(3 + 3 * 5 + 2));
  EXPECT_DOUBLE_EQ(at("u_pitch_8"), s.u_pitch(7));
  EXPECT_DOUBLE_EQ(at("joint_torque_shoulder"), s.joint_torque_pitch(4));
  EXPECT_DOUBLE_EQ(at("joint_torque_elbow"), s.joint_torque_pitch(5));
  EXPECT_DOUBLE_EQ(at("n_pitch_6"), s.link_torque(1, 5));
  EXPECT_DOUBLE_EQ(at("shoulder_x"), s.points(0, 4));
  EXPECT_DOUBLE_EQ(at("heel_z"), s.points(2, 6));
  EXPECT_DOUBLE_EQ(at("head_z"), s.points(2, 7));
  EXPECT_DOUBLE_EQ(at("hand_z"), s.points(2, 8));

  // Samples of another body are refused, naming what does not fit.
  std::ostringstream paper;
  try {
    write_trajectory_csv(paper, make_result(), arms, muscles);
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(paper.str().empty());
  JumpResult short_points = res;
  short_points.trajectory[1].points.resize(3, 8);
  try {
    write_trajectory_csv(paper, short_points, arms, muscles);
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("8 points, expected 9"), std::string::npos) << e.what();
  }
}

// A run with musculotendons: after the model's columns the two work totals and every muscle's
// values, each from its sample; the summary names the muscles; the writer without the scenario
// refuses the muscles' samples.
TEST(TrajectoryCsv, MusculotendonColumnsHoldEachMusclesValues) {
  const Scenario sc = muscle_jump_scenario();
  const JumpResult res = simulate(sc);
  ASSERT_GT(res.trajectory.size(), 10u);
  const std::vector<std::string> cols = trajectory_columns(sc);
  const std::vector<std::string> model_cols =
      trajectory_columns(sc.model, sc.control.muscles.pairs());
  const std::size_t muscles = sc.control.musculotendons.size();
  ASSERT_EQ(cols.size(), model_cols.size() + 2 + 7 * muscles);
  EXPECT_TRUE(std::equal(model_cols.begin(), model_cols.end(), cols.begin()));
  EXPECT_EQ(cols[model_cols.size()], "fiber_work");
  EXPECT_EQ(cols[model_cols.size() + 1], "muscle_work");
  EXPECT_EQ(cols[model_cols.size() + 2], sc.control.musculotendons[0].name + "_excitation");
  EXPECT_EQ(cols.back(), sc.control.musculotendons.back().name + "_tendon_energy");

  std::ostringstream os;
  write_trajectory_csv(os, res, sc);
  const auto lines = lines_of(os.str());
  ASSERT_EQ(lines.size(), 1 + res.trajectory.size());
  EXPECT_EQ(split(lines[0], ','), cols);
  const std::size_t r = res.trajectory.size() / 3;  // in the push-off
  const auto row = split(lines[r + 1], ',');
  ASSERT_EQ(row.size(), cols.size());
  const auto at = [&](const std::string& name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    EXPECT_NE(it, cols.end()) << name;
    return std::stod(row[static_cast<std::size_t>(it - cols.begin())]);
  };
  const Sample& s = res.trajectory[r];
  const auto near = [](double written, double value) {
    EXPECT_NEAR(written, value, 1e-9 * std::max(1.0, std::abs(value)));
  };
  near(at("fiber_work"), s.fiber_work);
  near(at("muscle_work"), s.muscle_work);
  for (std::size_t m = 0; m < muscles; ++m) {
    const std::string& name = sc.control.musculotendons[m].name;
    const MuscleSample& v = s.muscles[m];
    near(at(name + "_excitation"), v.excitation);
    near(at(name + "_activation"), v.activation);
    near(at(name + "_force"), v.force);
    near(at(name + "_fiber_length"), v.fiber_length);
    near(at(name + "_fiber_velocity"), v.fiber_velocity);
    near(at(name + "_fiber_power"), v.fiber_power);
    near(at(name + "_tendon_energy"), v.tendon_energy);
  }
  EXPECT_GT(at("vasti_force"), 100.0);  // the extensors pull in the push-off

  // The summary names the muscles in their columns' order.
  std::ostringstream json;
  write_summary_json(json, res, sc);
  EXPECT_NE(json.str().find("\"musculotendons\": [\"soleus\", \"tibialis_anterior\", "
                            "\"gastrocnemius\", \"vasti\", \"hamstrings\", \"gluteus_maximus\", "
                            "\"iliopsoas\"]"),
            std::string::npos)
      << json.str().substr(0, 600);
  EXPECT_EQ(json_of(make_result(), make_scenario()).find("musculotendons"), std::string::npos);

  // Without the scenario the writer knows of no muscles, and refuses their samples.
  std::ostringstream refused;
  try {
    write_trajectory_csv(refused, res, sc.model, sc.control.muscles);
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("7 musculotendons, expected 0"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(refused.str().empty());
}

// A musculotendon's name heads columns: one that would break the CSV is refused.
TEST(TrajectoryCsv, MusculotendonNamesAreColumnNames) {
  for (const char* bad : {"a,b", "two words", "quote\"d", ""}) {
    Scenario sc = muscle_jump_scenario();
    sc.control.musculotendons[2].name = bad;
    sc.energise.excitations.muscles.erase(
        std::remove_if(sc.energise.excitations.muscles.begin(),
                       sc.energise.excitations.muscles.end(),
                       [](const MuscleExcitationColumn& c) { return c.muscle == "gastrocnemius"; }),
        sc.energise.excitations.muscles.end());
    try {
      validate(sc);
      FAIL() << "accepted \"" << bad << "\"";
    } catch (const ScenarioValueError& e) {
      EXPECT_NE(std::string(e.what()).find("control.musculotendons"), std::string::npos)
          << e.what();
    }
  }
  Scenario ok = muscle_jump_scenario();
  ok.control.musculotendons[6].name = "Ilio-psoas.2";
  EXPECT_NO_THROW(validate(ok));
}

TEST(TrajectoryCsv, BranchedTreeRows) {
  const Model tree = branched_tree();
  const Muscles muscles = default_muscles(tree);
  const JumpResult res = result_for(tree, muscles.pairs());
  std::ostringstream os;
  write_trajectory_csv(os, res, tree, muscles);
  const auto lines = lines_of(os.str());
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(split(lines[0], ','), trajectory_columns(tree, muscles.pairs()));
  EXPECT_EQ(split(lines[1], ',').size(), split(lines[0], ',').size());
}

TEST(TrajectoryCsv, HeaderRowsAndValuesRoundTrip) {
  const JumpResult res = make_result();
  const auto lines = lines_of(csv_of(res));
  ASSERT_EQ(lines.size(), 1 + res.trajectory.size());
  EXPECT_EQ(split(lines[0], ','), expected_header(kPairs));

  const char* phases[3] = {"squat", "liftoff", "airborne"};
  for (std::size_t r = 0; r < res.trajectory.size(); ++r) {
    const auto fields = split(lines[r + 1], ',');
    ASSERT_EQ(fields.size(), kColumns) << "row " << r;
    EXPECT_EQ(fields[1], phases[r]);
    const auto expected = expected_values(res.trajectory[r]);
    ASSERT_EQ(expected.size() + 3, kColumns);  // the words: phase, toe_state, heel_state
    EXPECT_EQ(fields[kColumns - 2], to_string(res.trajectory[r].contact_state[0]));
    EXPECT_EQ(fields[kColumns - 1], to_string(res.trajectory[r].contact_state[1]));
    for (std::size_t c = 0, e = 0; c + 2 < fields.size(); ++c) {
      if (c == 1) continue;  // phase
      const double x = expected[e++];
      const double parsed = std::stod(fields[c]);
      EXPECT_NEAR(parsed, x, 1e-9 * std::max(1.0, std::abs(x)))
          << "row " << r << " column " << lines[0] << " #" << c << " = " << fields[c];
    }
  }
}

// A contact sample's phase cell names the points on the ground, in the state columns' order.
TEST(TrajectoryCsv, ContactPhaseNamesThePointsOnTheGround) {
  JumpResult res = make_result();
  Sample& s = res.trajectory[2];
  s.phase = Phase::contact;
  s.contact_state[0] = PointState::free;
  s.contact_state[1] = PointState::stick;
  const auto lines = lines_of(csv_of(res));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(split(lines[3], ',')[1], "contact:heel");
  EXPECT_EQ(split(lines[2], ',')[1], "liftoff");
}

TEST(TrajectoryCsv, SpotChecksByName) {
  const JumpResult res = make_result();
  const auto lines = lines_of(csv_of(res));
  const auto cols = trajectory_columns(kPairs);
  const auto at = [&](const std::vector<std::string>& row, const std::string& name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    EXPECT_NE(it, cols.end()) << name;
    return std::stod(row[static_cast<std::size_t>(it - cols.begin())]);
  };
  const Sample& s = res.trajectory[2];
  const auto row = split(lines[3], ',');
  EXPECT_DOUBLE_EQ(at(row, "t"), 0.002);
  EXPECT_DOUBLE_EQ(at(row, "foot_y"), s.U(1));
  EXPECT_DOUBLE_EQ(at(row, "pitch_2"), s.U(7));
  EXPECT_DOUBLE_EQ(at(row, "pitch_rate_3"), s.W(10));
  EXPECT_DOUBLE_EQ(at(row, "roll_4"), s.U(12));
  EXPECT_DOUBLE_EQ(at(row, "yaw_1"), s.U(5));
  EXPECT_DOUBLE_EQ(at(row, "roll_rate_2"), s.W(6));
  EXPECT_DOUBLE_EQ(at(row, "yaw_rate_4"), s.W(14));
  EXPECT_DOUBLE_EQ(at(row, "gamma_z"), 1236.5);
  EXPECT_DOUBLE_EQ(at(row, "energy"), s.kinetic + s.potential);
  EXPECT_DOUBLE_EQ(at(row, "u_pitch_6"), s.u_pitch(5));
  EXPECT_DOUBLE_EQ(at(row, "joint_torque_hip"), 7.0);
  EXPECT_DOUBLE_EQ(at(row, "n_pitch_2"), s.link_torque(1, 1));
  EXPECT_DOUBLE_EQ(at(row, "external_torque_z"), -1e-7);
  EXPECT_DOUBLE_EQ(at(row, "knee_x"), 0.2);
  EXPECT_DOUBLE_EQ(at(row, "heel_z"), 1.002);
  EXPECT_DOUBLE_EQ(at(row, "head_z"), 1.252);
  EXPECT_DOUBLE_EQ(at(row, "heel_vx"), 1.5);
  EXPECT_DOUBLE_EQ(at(row, "gamma_heel_x"), 5.0);
  EXPECT_DOUBLE_EQ(at(row, "gamma_toe_z"), 600.0);
  // 10 significant digits, default float format
  const auto fields = split(lines[1], ',');
  const auto work = std::find(cols.begin(), cols.end(), "work") - cols.begin();
  EXPECT_EQ(fields[static_cast<std::size_t>(work)], "0.4285714286");
}

TEST(TrajectoryCsv, ClassicLocaleAndStreamStateRestored) {
  const JumpResult res = make_result();
  std::ostringstream os;
  os.imbue(std::locale(std::locale::classic(), new CommaDecimal));
  os << std::fixed << std::setprecision(3);
  write_trajectory_csv(os, res, hemami_wyman_2012(), paper_muscles());
  const auto lines = lines_of(os.str());
  ASSERT_EQ(lines.size(), 4u);
  for (std::size_t r = 1; r < lines.size(); ++r) EXPECT_EQ(split(lines[r], ',').size(), kColumns);
  EXPECT_NE(lines[1].find(",1234.5,"), std::string::npos) << lines[1];
  // the caller's formatting is back
  EXPECT_EQ(std::use_facet<std::numpunct<char>>(os.getloc()).decimal_point(), ',');
  EXPECT_EQ(os.precision(), 3);
  EXPECT_TRUE(os.flags() & std::ios_base::fixed);
}

TEST(TrajectoryCsv, EmptyTrajectoryWritesHeaderOnly) {
  JumpResult res;
  const auto lines = lines_of(csv_of(res));
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(split(lines[0], ','), expected_header(kPairs));
}

TEST(TrajectoryCsv, RejectsNonFiniteAndRaggedSamples) {
  JumpResult res = make_result();
  res.trajectory[1].W(7) = std::numeric_limits<double>::quiet_NaN();  // pitch_rate_2
  std::ostringstream os;
  try {
    write_trajectory_csv(os, res, hemami_wyman_2012(), paper_muscles());
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("pitch_rate_2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t = 0.001"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(os.str().empty()) << "nothing written before the check";

  JumpResult ragged = make_result();
  ragged.trajectory[2].u_pitch.resize(kPairs - 1);
  EXPECT_THROW(csv_of(ragged), OutputError);
}

// ---------------------------------------------------------------------------
// JSON
// ---------------------------------------------------------------------------

TEST(SummaryJson, KeysNullsAndEscaping) {
  const std::string j = json_of(make_result(), make_scenario());
  EXPECT_TRUE(json_balanced(j)) << j;
  EXPECT_EQ(j.front(), '{');
  for (const char* key : {"status",
                          "message",
                          "scenario",
                          "energise_time",
                          "liftoff_time",
                          "apex_time",
                          "final_time",
                          "foot_rise",
                          "com_apex",
                          "com_takeoff_velocity",
                          "peak_contact_force",
                          "friction",
                          "max_ratio",
                          "ratio_above_1_time",
                          "momentum_balance",
                          "contact_impulse_z",
                          "momentum_gain_z",
                          "stats",
                          "steps",
                          "rhs_evals",
                          "root_evals",
                          "jac_evals",
                          "error_test_failures",
                          "nonlinear_failures",
                          "phases",
                          "squat",
                          "liftoff",
                          "airborne",
                          "warnings"}) {
    std::string quoted("\"");  // not "\"" + std::string(key): GCC 12 -Wrestrict false positive
    quoted.append(key).append("\": ");
    EXPECT_NE(j.find(quoted), std::string::npos) << key;
  }
  EXPECT_NE(j.find("\"status\": \"apex\""), std::string::npos);
  EXPECT_NE(j.find("\"apex_time\": null"), std::string::npos);
  EXPECT_NE(j.find("\"ratio_above_1_time\": null"), std::string::npos);
  EXPECT_NE(j.find("\"energise_time\": 0.14,"), std::string::npos);
  EXPECT_NE(j.find("\"com_takeoff_velocity\": [0, 0.5, 2.75]"), std::string::npos) << j;
  EXPECT_NE(j.find("\"steps\": 1234"), std::string::npos);
  EXPECT_NE(j.find("\"scenario\": \"unit \\\"test\\\"\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"message\": \"reached \\\"apex\\\"\\nline 2\\\\ tab\\t\""), std::string::npos)
      << j;
  EXPECT_NE(j.find("\"non-physical inertia of body 2\""), std::string::npos);
  EXPECT_EQ(j.find("\"impulse\": "), std::string::npos) << "no impulse report: no key";
  EXPECT_EQ(j.find("nonfinite"), std::string::npos);
  // phases in order, each with its own steps
  const auto squat = j.find("\"squat\"");
  const auto liftoff = j.find("\"liftoff\"");
  const auto airborne = j.find("\"airborne\"");
  EXPECT_LT(squat, liftoff);
  EXPECT_LT(liftoff, airborne);
  EXPECT_NE(j.find("\"steps\": 1000", squat), std::string::npos);
  EXPECT_NE(j.find("\"steps\": 34", airborne), std::string::npos);
}

TEST(SummaryJson, ImpulseAndTwelveDigits) {
  JumpResult res = make_result();
  res.summary.apex_time = 0.4;
  res.summary.foot_rise = 1.0 / 3.0;
  ImpulseReport im;
  im.gamma_d = Eigen::Vector3d(1, 2, 3);
  im.nd_pitch = Eigen::Vector4d(4, 5, 6, 7);
  im.v1 = Eigen::Vector3d(0, 0, 1.5);
  im.pitch_rates = Eigen::Vector4d(2.7, -2.7, 3.6, -2.7);
  im.energy = 81.25;
  res.summary.impulse = im;
  res.warnings.clear();
  const std::string j = json_of(res, make_scenario());
  EXPECT_TRUE(json_balanced(j)) << j;
  EXPECT_NE(j.find("\"apex_time\": 0.4,"), std::string::npos);
  EXPECT_NE(j.find("\"foot_rise\": 0.333333333333,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"impulse\": {"), std::string::npos);
  EXPECT_NE(j.find("\"nd_pitch\": [4, 5, 6, 7]"), std::string::npos);
  EXPECT_NE(j.find("\"pitch_rates\": [2.7, -2.7, 3.6, -2.7]"), std::string::npos);
  EXPECT_NE(j.find("\"energy\": 81.25"), std::string::npos);
  EXPECT_NE(j.find("\"warnings\": []"), std::string::npos) << j;
}

TEST(SummaryJson, NonFiniteWrittenAsNullAndFlagged) {
  JumpResult res = make_result();
  res.summary.foot_rise = std::numeric_limits<double>::quiet_NaN();
  res.summary.peak_contact_force(1) = std::numeric_limits<double>::infinity();
  const std::string j = json_of(res, make_scenario());
  EXPECT_TRUE(json_balanced(j)) << j;
  EXPECT_NE(j.find("\"foot_rise\": null"), std::string::npos);
  EXPECT_NE(j.find("\"peak_contact_force\": [10, null, 1500]"), std::string::npos) << j;
  EXPECT_NE(j.find("\"nonfinite\": true"), std::string::npos);
  EXPECT_EQ(j.find("nan"), std::string::npos);
  EXPECT_EQ(j.find("inf"), std::string::npos);
}

TEST(SummaryJson, InvalidUtf8AndControlCharactersEscaped) {
  JumpResult res = make_result();
  res.summary.message = std::string("ok \xc3\xa9 bad \xff\x01 end");
  const std::string j = json_of(res, make_scenario());
  EXPECT_TRUE(json_balanced(j));
  EXPECT_NE(j.find("\"ok \xc3\xa9 bad \\ufffd\\u0001 end\""), std::string::npos) << j;
}

// ---------------------------------------------------------------------------
// write_run_outputs
// ---------------------------------------------------------------------------

TEST_F(OutputDir, WritesBothFilesCreatingParents) {
  const JumpResult res = make_result();
  const Scenario sc = make_scenario();
  const fs::path dir = root_ / "a" / "b";
  write_run_outputs(dir, res, sc);
  EXPECT_EQ(entries(dir),
            (std::set<std::string>{"trajectory.csv", "summary.json", "scenario.yaml"}));
  EXPECT_EQ(read_file(dir / kTrajectoryFileName), csv_of(res));
  EXPECT_EQ(read_file(dir / kSummaryFileName), json_of(res, sc));
  EXPECT_EQ(read_file(dir / kScenarioFileName), resolved_scenario_yaml(sc));
  // overwriting works too
  JumpResult res2 = make_result();
  res2.trajectory.pop_back();
  write_run_outputs(dir, res2, sc);
  EXPECT_EQ(read_file(dir / kTrajectoryFileName), csv_of(res2));
  EXPECT_EQ(entries(dir).size(), 3u);
}

TEST_F(OutputDir, RegularFileAsDirectoryThrowsAndWritesNothing) {
  const fs::path file = root_ / "not-a-dir";
  std::ofstream(file) << "keep me";
  try {
    write_run_outputs(file, make_result(), make_scenario());
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(root_), std::set<std::string>{"not-a-dir"});
  EXPECT_EQ(read_file(file), "keep me");
  // ... and a regular file as a parent of the directory
  EXPECT_THROW(write_run_outputs(file / "sub", make_result(), make_scenario()), OutputError);
  EXPECT_EQ(entries(root_), std::set<std::string>{"not-a-dir"});
}

// A NaN is reported before anything is touched: an earlier run's outputs stay as they were
// (nothing was renamed), and a new directory is not even created.
TEST_F(OutputDir, NonFiniteSampleThrowsAndLeavesEarlierOutputsUntouched) {
  const Scenario sc = make_scenario();
  const fs::path dir = root_ / "run";
  const JumpResult good = make_result();
  write_run_outputs(dir, good, sc);
  const std::string csv_before = read_file(dir / kTrajectoryFileName);
  const std::string json_before = read_file(dir / kSummaryFileName);

  JumpResult bad = make_result();
  bad.trajectory[2].points(1, 3) = std::numeric_limits<double>::quiet_NaN();  // hip_y
  try {
    write_run_outputs(dir, bad, sc);
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("hip_y"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t = 0.002"), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(dir),
            (std::set<std::string>{"trajectory.csv", "summary.json", "scenario.yaml"}));
  EXPECT_EQ(read_file(dir / kTrajectoryFileName), csv_before);
  EXPECT_EQ(read_file(dir / kSummaryFileName), json_before);

  const fs::path fresh = root_ / "fresh";
  EXPECT_THROW(write_run_outputs(fresh, bad, sc), OutputError);
  EXPECT_FALSE(fs::exists(fresh));
}

TEST_F(OutputDir, NonFiniteSummaryThrowsNamingTheKey) {
  JumpResult bad = make_result();
  ImpulseReport im;
  im.gamma_d = Eigen::Vector3d(1, 2, std::numeric_limits<double>::infinity());
  im.nd_pitch.setZero();
  im.v1.setZero();
  im.pitch_rates.setZero();
  bad.summary.impulse = im;
  const fs::path dir = root_ / "run";
  try {
    write_run_outputs(dir, bad, make_scenario());
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("impulse.gamma_d[2]"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
}

// The second rename fails (summary.json is a directory): the trajectory already renamed in this
// call is removed again and no temporary remains. Works as root too.
TEST_F(OutputDir, FailureAfterFirstRenameRollsBack) {
  const fs::path dir = root_ / "run";
  fs::create_directories(dir / kSummaryFileName);
  std::ofstream(dir / kSummaryFileName / "inside") << "x";  // non-empty: rename cannot replace it
  EXPECT_THROW(write_run_outputs(dir, make_result(), make_scenario()), OutputError);
  EXPECT_EQ(entries(dir), std::set<std::string>{"summary.json"});
  EXPECT_TRUE(fs::is_directory(dir / kSummaryFileName));
  EXPECT_EQ(read_file(dir / kSummaryFileName / "inside"), "x");
}

// An older run's figures would sit beside the new CSV: they are removed with the new outputs
// written, and kept when the new outputs cannot be written.
TEST_F(OutputDir, OlderFiguresAreRemoved) {
  const fs::path dir = root_ / "run";
  const auto old_figures = [&] {
    fs::create_directories(dir / "figures");
    std::ofstream(dir / "figures" / "cog.png") << "older run";
  };
  old_figures();
  write_run_outputs(dir, make_result(), make_scenario());
  EXPECT_EQ(entries(dir),
            (std::set<std::string>{"trajectory.csv", "summary.json", "scenario.yaml"}));

  old_figures();
  JumpResult bad = make_result();
  bad.trajectory[1].kinetic = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(write_run_outputs(dir, bad, make_scenario()), OutputError);
  EXPECT_EQ(read_file(dir / "figures" / "cog.png"), "older run");

  // A failing rename restores them beside the untouched older outputs.
  fs::remove(dir / kScenarioFileName);
  fs::remove(dir / kTrajectoryFileName);
  fs::create_directories(dir / kTrajectoryFileName / "inside");
  fs::remove(dir / kSummaryFileName);
  EXPECT_THROW(write_run_outputs(dir, make_result(), make_scenario()), OutputError);
  EXPECT_EQ(read_file(dir / "figures" / "cog.png"), "older run");
  EXPECT_EQ(entries(dir), (std::set<std::string>{"trajectory.csv", "figures"}));
  EXPECT_TRUE(fs::is_directory(dir / kTrajectoryFileName));
}

TEST(SummaryJson, VersionAndResolvedScenario) {
  Scenario sc = make_scenario();
  sc.squat.duration = 0.1 + 0.2;  // 0.30000000000000004: written exactly, not to 12 digits
  const std::string j = json_of(make_result(), sc);
  EXPECT_NE(j.find(std::string("\"saltus_version\": \"") + version_string() + "\""),
            std::string::npos)
      << j;
  const auto resolved = j.find("\"resolved_scenario\": {");
  ASSERT_NE(resolved, std::string::npos) << j;
  EXPECT_NE(j.find("\"duration\": 0.30000000000000004", resolved), std::string::npos) << j;
  EXPECT_NE(j.find("\"method\": \"adams_bdf\"", resolved), std::string::npos) << j;
  EXPECT_NE(j.find("\"pitch\": [-1.1780972450961724, 0.7853981633974483", resolved),
            std::string::npos)
      << j;
  EXPECT_TRUE(json_balanced(j)) << j;
}

TEST_F(OutputDir, UnwritableDirectoryThrows) {
  if (::geteuid() == 0) GTEST_SKIP() << "root bypasses permissions";
  const fs::path dir = root_ / "locked";
  fs::create_directories(dir);
  ASSERT_EQ(::chmod(dir.c_str(), 0500), 0);
  try {
    write_run_outputs(dir, make_result(), make_scenario());
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ermission denied"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(entries(dir).empty());
  EXPECT_THROW(write_run_outputs(dir / "sub", make_result(), make_scenario()), OutputError);
  EXPECT_TRUE(entries(dir).empty());
}

// The paper's body is not described (its outputs stay as they were); any other is, by name.
TEST(SummaryJson, ModelShapeForAnyBodyButThePapers) {
  EXPECT_EQ(json_of(make_result(), make_scenario()).find("\"model\": {"), std::string::npos);
  const Scenario arms = paper_arms_scenario();
  const std::string j = json_of(result_for(arms.model, arms.control.muscles.pairs()), arms);
  EXPECT_TRUE(json_balanced(j)) << j;
  const auto model = j.find("\"model\": {");
  ASSERT_NE(model, std::string::npos) << j;
  EXPECT_LT(model, j.find("\"resolved_scenario\": {"));
  EXPECT_NE(j.find("\"bodies\": [\"foot\", \"leg\", \"thigh\", \"trunk\", \"upper_arm\", "
                   "\"forearm\"]",
                   model),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"joints\": [\"toes\", \"ankle\", \"knee\", \"hip\", \"shoulder\", "
                   "\"elbow\"]",
                   model),
            std::string::npos);
  EXPECT_NE(j.find("\"points\": [\"toe\", \"ankle\", \"knee\", \"hip\", \"shoulder\", "
                   "\"elbow\", \"heel\", \"head\", \"hand\"]",
                   model),
            std::string::npos);
  EXPECT_NE(j.find("[\"trunk\", \"hip\", \"head\"]", model), std::string::npos) << j;
  EXPECT_NE(j.find("[\"forearm\", \"elbow\", \"hand\"]", model), std::string::npos) << j;
}

// The pairs' names, for the figures' legends: one per pair, in E's column order.
TEST(SummaryJson, PairNames) {
  Scenario sc = make_scenario();
  EXPECT_NE(json_of(make_result(), sc)
                .find("\"pair_names\": [\"toes\", \"ankle\", \"knee\", \"hip\", \"gastrocnemius\", "
                      "\"rectus_femoris_hamstrings\"],"),
            std::string::npos);
  sc.control.muscles.names[1] = "a \"quoted\" name";
  EXPECT_NE(json_of(make_result(), sc).find(", \"a \\\"quoted\\\" name\", "), std::string::npos);
}
