// Determinism: the same scenario run twice gives bit-identical trajectories and summaries, and
// the written outputs are byte-identical.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "saltus/io/output.hpp"
#include "saltus/jump/simulator.hpp"

namespace fs = std::filesystem;

namespace saltus {
namespace {

/// Every coefficient compared with == (no tolerance).
template <typename A, typename B>
void expect_bits(const A& a, const B& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      ASSERT_TRUE(a(i, j) == b(i, j))
          << what << "(" << i << "," << j << "): " << a(i, j) << " != " << b(i, j);
}

void expect_same(const PhaseStats& a, const PhaseStats& b, const std::string& what) {
  EXPECT_EQ(a.steps, b.steps) << what;
  EXPECT_EQ(a.rhs_evals, b.rhs_evals) << what;
  EXPECT_EQ(a.root_evals, b.root_evals) << what;
  EXPECT_EQ(a.jac_evals, b.jac_evals) << what;
  EXPECT_EQ(a.error_test_failures, b.error_test_failures) << what;
  EXPECT_EQ(a.nonlinear_failures, b.nonlinear_failures) << what;
}

void expect_same(const std::optional<double>& a, const std::optional<double>& b,
                 const std::string& what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (a) {
    EXPECT_TRUE(*a == *b) << what << ": " << *a << " != " << *b;
  }
}

void expect_identical(const JumpResult& a, const JumpResult& b) {
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    const Sample& x = a.trajectory[k];
    const Sample& y = b.trajectory[k];
    const std::string at = "sample " + std::to_string(k) + " ";
    ASSERT_TRUE(x.t == y.t) << at << "t";
    ASSERT_EQ(x.phase, y.phase) << at;
    expect_bits(x.U, y.U, at + "U");
    expect_bits(x.W, y.W, at + "W");
    expect_bits(x.gamma1, y.gamma1, at + "gamma1");
    expect_bits(x.com, y.com, at + "com");
    expect_bits(x.com_v, y.com_v, at + "com_v");
    ASSERT_TRUE(x.kinetic == y.kinetic) << at << "kinetic";
    ASSERT_TRUE(x.potential == y.potential) << at << "potential";
    ASSERT_TRUE(x.work == y.work) << at << "work";
    expect_bits(x.link_torque, y.link_torque, at + "link_torque");
    expect_bits(x.u_pitch, y.u_pitch, at + "u_pitch");
    expect_bits(x.joint_torque_pitch, y.joint_torque_pitch, at + "joint_torque_pitch");
    expect_bits(x.external_torque, y.external_torque, at + "external_torque");
    for (int p = 0; p < 5; ++p)
      expect_bits(Eigen::Vector3d(x.points.col(p)), Eigen::Vector3d(y.points.col(p)),
                  at + "points");
  }
  const Summary& s = a.summary;
  const Summary& t = b.summary;
  EXPECT_EQ(s.status, t.status);
  EXPECT_EQ(s.message, t.message);
  expect_same(s.energise_time, t.energise_time, "energise_time");
  expect_same(s.liftoff_time, t.liftoff_time, "liftoff_time");
  expect_same(s.apex_time, t.apex_time, "apex_time");
  expect_same(s.friction_ratio_above_1_time, t.friction_ratio_above_1_time, "friction time");
  EXPECT_TRUE(s.final_time == t.final_time);
  EXPECT_TRUE(s.foot_rise == t.foot_rise);
  EXPECT_TRUE(s.com_apex == t.com_apex);
  EXPECT_TRUE(s.max_friction_ratio == t.max_friction_ratio);
  EXPECT_TRUE(s.contact_impulse_z == t.contact_impulse_z);
  EXPECT_TRUE(s.momentum_gain_z == t.momentum_gain_z);
  ASSERT_EQ(s.com_takeoff_velocity.has_value(), t.com_takeoff_velocity.has_value());
  if (s.com_takeoff_velocity)
    expect_bits(*s.com_takeoff_velocity, *t.com_takeoff_velocity, "com_takeoff_velocity");
  expect_bits(s.peak_contact_force, t.peak_contact_force, "peak_contact_force");
  ASSERT_EQ(s.impulse.has_value(), t.impulse.has_value());
  if (s.impulse) {
    expect_bits(s.impulse->gamma_d, t.impulse->gamma_d, "gamma_d");
    expect_bits(s.impulse->nd_pitch, t.impulse->nd_pitch, "nd_pitch");
    expect_bits(s.impulse->v1, t.impulse->v1, "v1");
    expect_bits(s.impulse->pitch_rates, t.impulse->pitch_rates, "pitch_rates");
    EXPECT_TRUE(s.impulse->energy == t.impulse->energy);
  }
  for (int p = 0; p < 3; ++p) expect_same(s.phase_stats[p], t.phase_stats[p], "phase_stats");
  expect_same(s.stats, t.stats, "stats");
  EXPECT_EQ(a.warnings, b.warnings);
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in) << p;
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

class Determinism : public ::testing::TestWithParam<const char*> {
 protected:
  Scenario scenario() const {
    return std::string(GetParam()) == "impulse" ? impulse_flight_scenario()
                                                : paper_pulse_scenario();
  }
};

TEST_P(Determinism, TwoRunsAreBitIdentical) {
  const Scenario sc = scenario();
  const JumpResult a = simulate(sc);
  const JumpResult b = simulate(sc);
  ASSERT_GT(a.trajectory.size(), 100u);
  expect_identical(a, b);
}

TEST_P(Determinism, OutputsAreByteIdentical) {
  const Scenario sc = scenario();
  const fs::path root =
      fs::temp_directory_path() / ("saltus-determinism-" + std::string(GetParam()) + "-" +
                                   std::to_string(static_cast<long>(::getpid())));
  fs::remove_all(root);
  // Two separate runs (not one result written twice), into two directories.
  write_run_outputs(root / "a", simulate(sc), sc);
  write_run_outputs(root / "b", simulate(sc), sc);
  for (const char* f : {kTrajectoryFileName, kSummaryFileName, kScenarioFileName}) {
    const std::string x = read_bytes(root / "a" / f), y = read_bytes(root / "b" / f);
    EXPECT_GT(x.size(), 100u) << f;
    EXPECT_TRUE(x == y) << f << " differs between the two runs";
  }
  // The directories hold exactly the three files (no temporaries left behind).
  for (const char* d : {"a", "b"}) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(root / d)) {
      (void)e;
      ++n;
    }
    EXPECT_EQ(n, 3) << d;
  }
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(Paper, Determinism, ::testing::Values("impulse", "pulse"));

}  // namespace
}  // namespace saltus
