// The body counts this build of the library compiles (CMake option SALTUS_BODY_COUNTS, passed to
// this test as SALTUS_BODY_COUNTS_CSV): body_count_compiled(), and the ModelError of every
// public function for a model of a count the build leaves out.
#include <gtest/gtest.h>

#include <exception>
#include <set>
#include <sstream>
#include <string>

#include "saltus/core.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/plausibility.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus {
namespace {

/// The configured list, "4,6,8".
std::set<int> configured_counts() {
  std::set<int> counts;
  std::stringstream in(SALTUS_BODY_COUNTS_CSV);
  for (std::string item; std::getline(in, item, ',');) counts.insert(std::stoi(item));
  return counts;
}

/// A valid chain of n bodies, standing upright.
Scenario chain_scenario(int n) {
  Model m = make_chain_model(n);
  for (auto& b : m.bodies) {
    b.r = Eigen::Vector3d(0, 0, -0.15);
    b.s = Eigen::Vector3d(0, 0, 0.15);
  }
  return default_scenario(m);
}

/// The message of the ModelError that f() throws; a failure if it throws nothing or another type.
template <typename F>
std::string model_error_of(F&& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ModelError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "nothing thrown";
  return {};
}

TEST(BodyCounts, ExactlyTheConfiguredCountsAreCompiled) {
  // By default every count from 2 to kMaxBodies.
  const std::set<int> counts = configured_counts();
  for (int n = 0; n <= kMaxBodies + 1; ++n)
    EXPECT_EQ(body_count_compiled(n), counts.count(n) == 1) << n << " bodies";
  EXPECT_TRUE(body_count_compiled(4));
}

TEST(BodyCounts, AModelOfACountLeftOutIsRefusedNamingTheBuildsCounts) {
  const std::set<int> counts = configured_counts();
  int missing = 0;
  for (int n = 2; n <= kMaxBodies && missing == 0; ++n)
    if (counts.count(n) == 0) missing = n;
  if (missing == 0) GTEST_SKIP() << "this build compiles every body count from 2 to " << kMaxBodies;

  std::string listed;
  for (int n : counts) listed += (listed.empty() ? "" : ", ") + std::to_string(n);
  const std::string m = std::to_string(missing);
  const std::string expected = "this saltus was built for body counts " + listed +
                               " (SALTUS_BODY_COUNTS); a model of " + m +
                               " bodies needs a build that includes " + m;
  Scenario sc = chain_scenario(missing);
  Simulator simulator;
  JumpResult into;
  EXPECT_EQ(model_error_of([&] { simulate(sc); }), expected);
  EXPECT_EQ(model_error_of([&] { simulator.simulate(sc, {}, into); }), expected);
  EXPECT_EQ(model_error_of([&] { validate(sc); }), expected);
  EXPECT_EQ(model_error_of([&] { analyse_squat(sc); }), expected);
  EXPECT_EQ(model_error_of([&] { squat_posture(sc); }), expected);
  EXPECT_EQ(model_error_of([&] { standing_com_height(sc.model); }), expected);
  sc.energise.type = EnergiseType::impulse_rates;
  EXPECT_EQ(model_error_of([&] { estimate_impulse(sc); }), expected);
  // The simulator runs the paper's body after the refusal as it would have before.
  const Scenario paper = impulse_flight_scenario();
  EXPECT_EQ(simulator.simulate(paper).summary.final_time, simulate(paper).summary.final_time);
}

TEST(BodyCounts, ACountOutsideTwoToTwelveKeepsItsError) {
  Model one = chain_scenario(2).model, thirteen = chain_scenario(kMaxBodies).model;
  one.bodies.pop_back();
  thirteen.bodies.push_back(thirteen.bodies.back());
  EXPECT_EQ(model_error_of([&] { standing_com_height(one); }),
            "a model has 2 to 12 bodies (got 1)");
  EXPECT_EQ(model_error_of([&] { standing_com_height(thirteen); }),
            "a model has 2 to 12 bodies (got 13)");
}

}  // namespace
}  // namespace saltus
