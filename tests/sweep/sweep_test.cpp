// Sweeps: --vary parsing, grid order and values, thread-count independence (and so
// determinism), invalid grid points, and a small `saltus sweep` run.
#include "saltus/jump/sweep.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "saltus/io/scenario_yaml.hpp"

namespace fs = std::filesystem;
using saltus::SweepAxis;
using saltus::SweepError;

namespace {

const std::string kImpulse = std::string(SALTUS_SOURCE_DIR) + "/scenarios/paper-impulse.yaml";

fs::path temp_dir(const std::string& tag) {
  const fs::path d =
      fs::temp_directory_path() / ("saltus-sweep-test-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A fast scenario file: the impulse jump of scenarios/impulse-flight.yaml at a loose tolerance,
/// stopping at the apex.
fs::path fast_scenario(const fs::path& dir) {
  const fs::path p = dir / "fast.yaml";
  std::ofstream(p) << "name: fast\n"
                      "energise: {type: impulse, pitch_rates: [4.0, 0.0, 6.0, -2.70]}\n"
                      "stop: {at: apex, time: 0.75}\n"
                      "integrator: {method: bdf, rtol: 1.0e-6, atol: 1.0e-8, output_step: 0.005}\n";
  return p;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(SweepSpec, ParsesGoodSpecs) {
  SweepAxis a = saltus::parse_sweep_axis("energise.pitch_rates.0=2.0:3.0:20");
  EXPECT_EQ(a.key, "energise.pitch_rates.0");
  EXPECT_DOUBLE_EQ(a.start, 2.0);
  EXPECT_DOUBLE_EQ(a.stop, 3.0);
  EXPECT_EQ(a.count, 20);
  a = saltus::parse_sweep_axis("squat.duration=-1e-2:+0.5:1");
  EXPECT_DOUBLE_EQ(a.start, -0.01);
  EXPECT_DOUBLE_EQ(a.stop, 0.5);
  EXPECT_EQ(a.count, 1);
  a = saltus::parse_sweep_axis("x=3:1:2");  // decreasing is fine
  EXPECT_DOUBLE_EQ(a.start, 3);
  EXPECT_DOUBLE_EQ(a.stop, 1);
}

TEST(SweepSpec, RejectsBadSpecs) {
  for (const char* bad :
       {"", "energise.pitch_rates.0", "=1:2:3", "a..b=1:2:3", ".a=1:2:3", "a.=1:2:3", "a=1:2",
        "a=1:2:3:4", "a=x:2:3", "a=1:y:3", "a=1:2:0", "a=1:2:-1", "a=1:2:2.5", "a=1:2:", "a=:2:3",
        "a=nan:2:3", "a=1:inf:3", "a=1:2:3x", "a=1 :2:3"}) {
    EXPECT_THROW(saltus::parse_sweep_axis(bad), SweepError) << "spec '" << bad << "'";
  }
}

TEST(SweepGrid, ValuesIncludeBothEnds) {
  const auto v = saltus::sweep_values({"k", 2.0, 3.0, 11});
  ASSERT_EQ(v.size(), 11u);
  EXPECT_EQ(v.front(), 2.0);
  EXPECT_EQ(v.back(), 3.0);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(v[i], 2.0 + 0.1 * double(i), 1e-15);
  EXPECT_EQ(saltus::sweep_values({"k", 5.0, 9.0, 1}), std::vector<double>{5.0});
  EXPECT_EQ(saltus::sweep_values({"k", 1.0, 0.0, 2}), (std::vector<double>{1.0, 0.0}));
}

TEST(SweepGrid, FirstAxisSlowestAndYamlEdited) {
  const std::vector<SweepAxis> axes{{"squat.duration", 0.1, 0.2, 2},
                                    {"energise.pitch_rates.2", 3.0, 4.0, 3}};
  EXPECT_EQ(saltus::sweep_size(axes), 6u);
  std::ifstream in(kImpulse);
  std::stringstream ss;
  ss << in.rdbuf();
  const double dur[] = {0.1, 0.1, 0.1, 0.2, 0.2, 0.2};
  const double pr[] = {3.0, 3.5, 4.0, 3.0, 3.5, 4.0};
  for (std::size_t k = 0; k < 6; ++k) {
    saltus::Scenario sc;
    const auto diags =
        saltus::check_scenario(saltus::sweep_point_yaml(ss.str(), axes, k), "point", &sc);
    for (const auto& d : diags)
      EXPECT_NE(d.severity, saltus::Diagnostic::Severity::error) << saltus::to_string(d);
    EXPECT_EQ(sc.squat.duration, dur[k]) << k;
    EXPECT_EQ(sc.energise.values(2), pr[k]) << k;
    EXPECT_EQ(sc.energise.values(0), 2.70);  // the rest of the list is untouched
    EXPECT_EQ(sc.energise.values(3), -2.70);
  }
}

TEST(SweepGrid, MissingMapKeyIsCreatedBadPathsAreErrors) {
  const std::string text = "name: x\nenergise: {type: impulse, pitch_rates: [1, 2, 3, 4]}\n";
  saltus::Scenario sc;
  const auto y = saltus::sweep_point_yaml(text, {{"friction.mu", 0.7, 0.7, 1}}, 0);
  for (const auto& d : saltus::check_scenario(y, "p", &sc))  // the paper model warns; no errors
    ASSERT_NE(d.severity, saltus::Diagnostic::Severity::error) << saltus::to_string(d) << "\n" << y;
  ASSERT_TRUE(sc.friction.mu.has_value());
  EXPECT_EQ(*sc.friction.mu, 0.7);
  EXPECT_THROW(saltus::sweep_point_yaml(text, {{"energise.pitch_rates.4", 1, 1, 1}}, 0),
               SweepError);
  EXPECT_THROW(saltus::sweep_point_yaml(text, {{"energise.pitch_rates.x", 1, 1, 1}}, 0),
               SweepError);
  EXPECT_THROW(saltus::sweep_point_yaml(text, {{"name.sub", 1, 1, 1}}, 0), SweepError);
  EXPECT_THROW(saltus::run_sweep("/nonexistent/file.yaml", {{"squat.duration", 0, 0, 1}}, 1),
               SweepError);
}

// Also covers determinism: the same grid run twice (on different thread counts) gives the same
// rows, every field compared exactly.
TEST(SweepRun, OneAndTwoThreadsGiveIdenticalRows) {
  const auto dir = temp_dir("threads");
  const auto file = fast_scenario(dir).string();
  const std::vector<SweepAxis> axes{{"energise.pitch_rates.0", 3.5, 4.5, 3},
                                    {"energise.pitch_rates.2", 5.0, 6.0, 2}};
  std::size_t calls = 0, last = 0;
  const auto r1 = saltus::run_sweep(file, axes, 1, [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(total, 6u);
    EXPECT_GT(done, last);  // each call reports more points done
    last = done;
  });
  EXPECT_GE(calls, 1u);
  EXPECT_EQ(last, 6u);
  const auto r2 = saltus::run_sweep(file, axes, 2);
  EXPECT_EQ(r1.threads, 1);
  EXPECT_EQ(r2.threads, 2);
  ASSERT_EQ(r1.rows.size(), 6u);
  ASSERT_EQ(r2.rows.size(), 6u);
  EXPECT_EQ(r1.keys, r2.keys);
  for (std::size_t k = 0; k < 6; ++k) {
    const auto &a = r1.rows[k], &b = r2.rows[k];
    EXPECT_EQ(a.values, b.values) << k;
    EXPECT_EQ(a.status, b.status) << k;
    EXPECT_EQ(a.message, b.message) << k;
    EXPECT_EQ(a.liftoff_time, b.liftoff_time) << k;
    EXPECT_EQ(a.apex_time, b.apex_time) << k;
    EXPECT_EQ(a.foot_rise, b.foot_rise) << k;
    EXPECT_EQ(a.com_apex, b.com_apex) << k;
    EXPECT_EQ(a.peak_contact_force_x, b.peak_contact_force_x) << k;
    EXPECT_EQ(a.peak_contact_force_z, b.peak_contact_force_z) << k;
    EXPECT_EQ(a, b) << k;
    EXPECT_EQ(a.status, "apex") << a.message;
  }
  EXPECT_EQ(r1.rows[0].values, (std::vector<double>{3.5, 5.0}));
  EXPECT_EQ(r1.rows[1].values, (std::vector<double>{3.5, 6.0}));
  EXPECT_EQ(r1.rows[5].values, (std::vector<double>{4.5, 6.0}));
  // A larger first pitch rate makes a higher jump here.
  EXPECT_GT(r1.rows[4].foot_rise, r1.rows[0].foot_rise);
  fs::remove_all(dir);
}

TEST(SweepRun, InvalidGridPointIsARow) {
  const auto dir = temp_dir("invalid");
  const auto file = fast_scenario(dir).string();
  const auto r = saltus::run_sweep(file, {{"integrator.rtol", 1e-6, 1e3, 2}}, 2);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].status, "apex") << r.rows[0].message;
  EXPECT_EQ(r.rows[1].status, "invalid");
  EXPECT_NE(r.rows[1].message.find("integrator.rtol"), std::string::npos) << r.rows[1].message;
  EXPECT_NE(r.rows[1].message.find("[sweep point 1]"), std::string::npos) << r.rows[1].message;
  fs::remove_all(dir);
}

// Each point's values are set in its worker's parsed tree: a point's diagnostics give the line of
// the file's value, a created key works at every point on every thread, and a file that cannot
// be parsed fails the sweep before it runs.
TEST(SweepRun, PointsEditTheParsedFile) {
  const auto dir = temp_dir("tree");
  const auto file = fast_scenario(dir).string();
  // integrator.rtol is on line 4 of the file.
  const auto r = saltus::run_sweep(file, {{"integrator.rtol", 1e-6, 1e3, 2}}, 1);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[1].status, "invalid");
  EXPECT_NE(r.rows[1].message.find("[sweep point 1]:4:"), std::string::npos) << r.rows[1].message;

  // fall is not in the file: created on each tree, the same rows on one or two threads.
  const std::vector<SweepAxis> mu{{"fall.com_below", 0.30, 0.35, 3}};
  const auto m1 = saltus::run_sweep(file, mu, 1), m2 = saltus::run_sweep(file, mu, 2);
  ASSERT_EQ(m1.rows.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(m1.rows[k].status, "apex") << m1.rows[k].message;
    EXPECT_EQ(m1.rows[k], m2.rows[k]) << k;
  }

  // A quoted value (a string, an error in a file) becomes the point's plain number.
  saltus::Scenario sc;
  const auto y = saltus::sweep_point_yaml("squat: {duration: \"0.1\"}\n",
                                          {{"squat.duration", 0.12, 0.12, 1}}, 0);
  for (const auto& d : saltus::check_scenario(y, "p", &sc))
    ASSERT_NE(d.severity, saltus::Diagnostic::Severity::error) << saltus::to_string(d) << "\n" << y;
  EXPECT_EQ(sc.squat.duration, 0.12);

  for (const std::string& text :
       {std::string("stop: [1, 2\n"), std::string("- 1\n- 2\n"), std::string("name: a\0b\n", 10),
        std::string("a: 1\n---\nb: 2\n")}) {
    const auto bad = dir / "bad.yaml";
    std::ofstream(bad, std::ios::binary) << text;
    EXPECT_THROW(saltus::run_sweep(bad.string(), {{"squat.duration", 0.1, 0.1, 1}}, 1), SweepError)
        << text;
  }
  fs::remove_all(dir);
}

TEST(SweepCli, WritesCsvWithOneRowPerPoint) {
  const auto dir = temp_dir("cli");
  const auto file = fast_scenario(dir);
  const auto out = dir / "out";
  const std::string cmd = std::string("'") + SALTUS_CLI + "' sweep '" + file.string() +
                          "' --vary energise.pitch_rates.0=3.5:4.5:3 --vary squat.duration=0.1:"
                          "0.14:2 --out '" +
                          out.string() + "' --threads 2 > '" + (dir / "stdout").string() +
                          "' 2> '" + (dir / "stderr").string() + "'";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  ASSERT_EQ(WEXITSTATUS(rc), 0) << lines_of(dir / "stderr").size();
  const auto lines = lines_of(out / "sweep.csv");
  ASSERT_EQ(lines.size(), 1u + 6u);
  EXPECT_EQ(lines[0],
            "energise.pitch_rates.0,squat.duration,status,liftoff_time,apex_time,foot_rise,"
            "com_apex,peak_contact_force_x,peak_contact_force_z,flight_time,takeoff_rise,"
            "jump_height,takeoff_velocity_z,friction_max_ratio,impulse_energy,message");
  EXPECT_EQ(lines[1].rfind("3.5,0.1,apex,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[6].rfind("4.5,0.14,apex,", 0), 0u) << lines[6];
  std::ifstream so(dir / "stdout");
  std::stringstream ss;
  ss << so.rdbuf();
  EXPECT_NE(ss.str().find("runs/s"), std::string::npos) << ss.str();
  // stderr is not a terminal here: no progress bar.
  EXPECT_EQ(lines_of(dir / "stderr").size() <= 1u, true);

  // Bad arguments: exit 2, nothing written.
  const auto out2 = dir / "out2";
  const std::string bad = std::string("'") + SALTUS_CLI + "' sweep '" + file.string() +
                          "' --vary a=1:2 --out '" + out2.string() + "' 2>/dev/null";
  const int rc2 = std::system(bad.c_str());
  ASSERT_TRUE(WIFEXITED(rc2));
  EXPECT_EQ(WEXITSTATUS(rc2), 2);
  EXPECT_FALSE(fs::exists(out2));

  // A scenario file with errors: exit 2, nothing written.
  const auto broken = dir / "broken.yaml";
  std::ofstream(broken) << "stop: {time: -1}\n";
  const std::string bad2 = std::string("'") + SALTUS_CLI + "' sweep '" + broken.string() +
                           "' --vary squat.duration=0.1:0.2:2 --out '" + out2.string() +
                           "' 2>/dev/null";
  const int rc3 = std::system(bad2.c_str());
  ASSERT_TRUE(WIFEXITED(rc3));
  EXPECT_EQ(WEXITSTATUS(rc3), 2);
  EXPECT_FALSE(fs::exists(out2));
  fs::remove_all(dir);
}

namespace {

/// The fields of a CSV line (no quoted commas before the message).
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == '"') break;  // the quoted message: last
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return f;
}

/// Runs `saltus ARGS`; returns the exit status, stdout and stderr together in *text.
int saltus_cli(const std::string& args, std::string* text) {
  const auto log = fs::temp_directory_path() / ("saltus-sweep-cli-" + std::to_string(::getpid()));
  const std::string cmd =
      std::string("'") + SALTUS_CLI + "' " + args + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// Runs `saltus sweep FILE ARGS --out OUT` quietly; returns its exit status.
int run_sweep_cli(const fs::path& file, const std::string& args, const fs::path& out) {
  const std::string cmd = std::string("'") + SALTUS_CLI + "' sweep '" + file.string() + "' " +
                          args + " --out '" + out.string() + "' --threads 2 >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string head(8, '\0');
  in.read(head.data(), 8);
  return in && head == std::string("\x89PNG\r\n\x1a\n", 8);
}

}  // namespace

// Rows of points that did not run leave every numeric column empty; a run's columns come from
// the one list kSweepColumns, new summary values included.
TEST(SweepCsv, InvalidRowsHaveEmptyColumnsAndRunsTheNewValues) {
  const auto dir = temp_dir("csv");
  const auto file = fast_scenario(dir).string();
  const auto r = saltus::run_sweep(file, {{"integrator.rtol", 1e-6, 1e3, 2}}, 1);
  saltus::write_sweep_csv(dir / "sweep.csv", r);
  const auto lines = lines_of(dir / "sweep.csv");
  ASSERT_EQ(lines.size(), 3u);
  const auto header = saltus::sweep_csv_header(r.keys);
  std::string joined;
  for (const auto& h : header) joined += (joined.empty() ? "" : ",") + h;
  EXPECT_EQ(lines[0], joined);
  const auto ran = fields_of(lines[1]), invalid = fields_of(lines[2]);
  ASSERT_EQ(ran.size(), header.size() - 1) << lines[1];
  ASSERT_EQ(invalid.size(), header.size() - 1) << lines[2];
  EXPECT_EQ(invalid[1], "invalid");
  for (std::size_t c = 2; c < invalid.size(); ++c)
    EXPECT_EQ(invalid[c], "") << header[c] << ": " << lines[2];
  // the run: a column is empty exactly when the run did not reach its value
  for (std::size_t k = 0; k < std::size(saltus::kSweepColumns); ++k) {
    const auto& c = saltus::kSweepColumns[k];
    EXPECT_EQ(ran[2 + k].empty(), !(r.rows[0].*c.value).has_value()) << c.name << ": " << lines[1];
  }
  const auto col = [&](const char* name) {
    return ran[static_cast<std::size_t>(std::find(header.begin(), header.end(), name) -
                                        header.begin())];
  };
  EXPECT_NEAR(std::stod(col("impulse_energy")), *r.rows[0].impulse_energy, 1e-6);
  EXPECT_GT(*r.rows[0].impulse_energy, 300.0);
  EXPECT_NEAR(std::stod(col("friction_max_ratio")), *r.rows[0].friction_max_ratio,
              1e-9 * *r.rows[0].friction_max_ratio);
  EXPECT_NE(col("jump_height"), "");
  if (r.rows[0].liftoff_time) {
    EXPECT_GT(std::stod(col("takeoff_velocity_z")), 2.0);
  }
  EXPECT_FALSE(r.rows[1].foot_rise.has_value());
  fs::remove_all(dir);
}

TEST(SweepCsv, NoNegativeZero) {
  const auto dir = temp_dir("zero");
  saltus::SweepResult r;
  r.keys = {"squat.duration"};
  saltus::SweepRow row;
  row.values = {-0.0};
  row.status = "apex";
  row.foot_rise = -0.0;
  r.rows.push_back(row);
  saltus::write_sweep_csv(dir / "sweep.csv", r);
  const auto lines = lines_of(dir / "sweep.csv");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].rfind("0,apex,,,0,", 0), 0u) << lines[1];
  fs::remove_all(dir);
}

// A key that no value could make valid is refused before anything runs, with check's message.
TEST(SweepCli, KeyNoPointCouldTakeIsAUsageError) {
  const auto dir = temp_dir("keys");
  const auto file = fast_scenario(dir).string();
  const auto out = dir / "out";
  const std::pair<const char*, const char*> cases[] = {
      {"energise.width", "energise.width: only allowed with type pulse (type is impulse)"},
      {"squat.durration", "squat.durration: unknown key \"durration\""},
      {"stop.at", "stop.at: must be one of end, apex"},
      {"squat.pitch", "squat.pitch: must be a list of 4 numbers in rad"},
      {"bodies.0.mass", "'bodies' is not in the scenario file"},
  };
  for (const auto& [key, message] : cases) {
    std::string text;
    const int rc = saltus_cli(
        "sweep '" + file + "' --vary " + key + "=0.01:0.05:3 --out '" + out.string() + "'", &text);
    EXPECT_EQ(rc, 2) << key << "\n" << text;
    EXPECT_NE(text.find(message), std::string::npos) << key << "\n" << text;
    EXPECT_FALSE(fs::exists(out)) << key;
  }
  // the library refuses it too, naming the file's line
  try {
    saltus::run_sweep(file, {{"energise.width", 0.01, 0.05, 3}}, 1);
    FAIL() << "no SweepKeyError";
  } catch (const saltus::SweepKeyError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
    EXPECT_EQ(e.diagnostics()[0].key, "energise.width");
    EXPECT_EQ(e.diagnostics()[0].file, file);
    EXPECT_EQ(e.diagnostics()[0].line, 2) << e.what();
  }
  fs::remove_all(dir);
}

TEST(SweepCsv, HeaderIsTheKeysStatusMetricsAndMessage) {
  const auto dir = temp_dir("header");
  saltus::SweepResult r;
  r.keys = {"squat.duration"};
  write_sweep_csv(dir / "sweep.csv", r);
  std::string expected = "squat.duration,status,";
  for (const auto& m : saltus::sweep_metrics()) expected += std::string(m.name) + ",";
  EXPECT_EQ(lines_of(dir / "sweep.csv").at(0), expected + "message");
  EXPECT_NE(saltus::find_sweep_metric("foot_rise"), nullptr);
  EXPECT_EQ(saltus::find_sweep_metric("status"), nullptr);
  EXPECT_EQ(saltus::find_sweep_metric("message"), nullptr);
  fs::remove_all(dir);
}

TEST(SweepCli, OneKeyGetsALinePlot) {
  const auto dir = temp_dir("line");
  const auto file = fast_scenario(dir);
  ASSERT_EQ(run_sweep_cli(file, "--vary energise.pitch_rates.0=2.0:3.0:3", dir / "out"), 0);
  EXPECT_TRUE(is_png(dir / "out" / "foot_rise.png"));
  fs::remove_all(dir);
}

TEST(SweepCli, MetricNamesTheFigure) {
  const auto dir = temp_dir("metric");
  const auto file = fast_scenario(dir);
  const std::string vary =
      "--vary energise.pitch_rates.0=2.0:3.0:2 --vary squat.duration=0.1:0.14:2";
  ASSERT_EQ(run_sweep_cli(file, vary + " --metric apex_time", dir / "out"), 0);
  EXPECT_TRUE(is_png(dir / "out" / "apex_time.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "foot_rise.png"));
  // Not a numeric column, or no column at all: a usage error before anything runs.
  for (const char* bad : {"status", "message", "squat.duration", "no_such_metric"}) {
    EXPECT_EQ(run_sweep_cli(file, vary + " --metric " + bad, dir / bad), 2) << bad;
    EXPECT_FALSE(fs::exists(dir / bad)) << bad;
  }
  EXPECT_EQ(run_sweep_cli(file, vary + " --metric", dir / "none"), 2);
  fs::remove_all(dir);
}

// --- samples of ranges (--sample) ------------------------------------------------------------

TEST(SweepSpec, ParsesRangesAndRefusesOtherForms) {
  const saltus::SweepRange r = saltus::parse_sweep_range("energise.pitch_rates.0=3.5:-1e-1");
  EXPECT_EQ(r.key, "energise.pitch_rates.0");
  EXPECT_EQ(r.low, 3.5);
  EXPECT_EQ(r.high, -0.1);
  for (const char* bad : {"", "a", "=1:2", "a..b=1:2", "a=1", "a=1:2:3", "a=x:2", "a=1:nan",
                          "a=1:", "a=:2", "a=1 :2"})
    EXPECT_THROW(saltus::parse_sweep_range(bad), SweepError) << "spec '" << bad << "'";
  // A grid's spec says a range needs --sample.
  try {
    saltus::parse_sweep_axis("a=1:2");
    ADD_FAILURE() << "a range parsed as a grid axis";
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("--sample"), std::string::npos) << e.what();
  }
}

// A sample's values are its design's points scaled to the ranges, in the design's order.
TEST(SweepSample, ValuesAreTheDesignScaledToTheRanges) {
  const std::vector<saltus::SweepRange> ranges = {{"a", 2.0, 3.0}, {"b", 10.0, 0.0}};
  for (const char* spec : {"sobol:16", "lhs:16"}) {
    saltus::Sampling s = saltus::parse_sampling(spec);
    s.seed = 4;
    const auto unit = saltus::unit_points(s, 2);
    const auto values = saltus::sweep_sample_values(ranges, s);
    ASSERT_EQ(values.size(), 16u) << spec;
    for (std::size_t i = 0; i < 16; ++i) {
      EXPECT_EQ(values[i][0], 2.0 + 1.0 * unit[i][0]) << spec << " " << i;
      EXPECT_EQ(values[i][1], 10.0 - 10.0 * unit[i][1]) << spec << " " << i;
    }
  }
  EXPECT_THROW(saltus::sweep_sample_values({}, saltus::parse_sampling("lhs:4")), SweepError);
  const std::vector<saltus::SweepRange> many(saltus::kMaxSobolDimensions + 1, {"k", 0, 1});
  EXPECT_THROW(saltus::sweep_sample_values(many, saltus::parse_sampling("sobol:4")), SweepError);
  EXPECT_EQ(saltus::sweep_sample_values(many, saltus::parse_sampling("lhs:4")).size(), 4u);
}

// `saltus sweep --sample` writes one row per point of the design, in its order, every value in
// its range and in its own interval of it; the same seed writes the same file again; its figure
// is drawn; a grid's spec with --sample, a range without it, --seed without --sample, and a bad
// design or seed are usage errors that write nothing.
TEST(SweepCli, SampleWritesTheDesignsPoints) {
  const auto dir = temp_dir("sample");
  const auto file = fast_scenario(dir);
  const std::string vary =
      "--vary energise.pitch_rates.0=3.5:4.5 --vary squat.duration=0.1:0.14 --metric apex_time";
  ASSERT_EQ(run_sweep_cli(file, vary + " --sample lhs:6 --seed 3", dir / "a"), 0);
  ASSERT_EQ(run_sweep_cli(file, vary + " --sample lhs:6 --seed 3", dir / "b"), 0);
  const auto lines = lines_of(dir / "a" / "sweep.csv");
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines, lines_of(dir / "b" / "sweep.csv"));
  EXPECT_TRUE(is_png(dir / "a" / "apex_time.png"));
  std::vector<int> rate_interval(6, 0), squat_interval(6, 0);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = fields_of(lines[i]);
    ASSERT_GE(f.size(), 3u) << lines[i];
    const double rate = std::stod(f[0]), squat = std::stod(f[1]);
    EXPECT_EQ(f[2], "apex") << lines[i];
    ASSERT_TRUE(rate >= 3.5 && rate < 4.5) << lines[i];
    ASSERT_TRUE(squat >= 0.1 && squat < 0.14) << lines[i];
    ++rate_interval[static_cast<std::size_t>((rate - 3.5) / 1.0 * 6)];
    ++squat_interval[static_cast<std::size_t>((squat - 0.1) / 0.04 * 6)];
  }
  EXPECT_EQ(rate_interval, std::vector<int>(6, 1));
  EXPECT_EQ(squat_interval, std::vector<int>(6, 1));
  // The rows are the library's sample, in its order.
  saltus::Sampling s = saltus::parse_sampling("lhs:6");
  s.seed = 3;
  const auto values = saltus::sweep_sample_values(
      {{"energise.pitch_rates.0", 3.5, 4.5}, {"squat.duration", 0.1, 0.14}}, s);
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(std::stod(fields_of(lines[i + 1])[0]), values[i][0], 1e-9) << i;

  ASSERT_EQ(run_sweep_cli(file, "--vary squat.duration=0.1:0.14 --sample sobol:4", dir / "c"), 0);
  EXPECT_EQ(lines_of(dir / "c" / "sweep.csv").size(), 5u);
  EXPECT_EQ(lines_of(dir / "c" / "sweep.csv").at(1).rfind("0.1,", 0), 0u);  // Sobol's origin

  for (const char* bad :
       {"--vary squat.duration=0.1:0.14:3 --sample lhs:4", "--vary squat.duration=0.1:0.14",
        "--vary squat.duration=0.1:0.14:3 --seed 2",
        "--vary squat.duration=0.1:0.14 --sample "
        "lhs:0",
        "--vary squat.duration=0.1:0.14 --sample grid:4",
        "--vary squat.duration=0.1:0.14 --sample lhs:4 --seed -1",
        "--vary squat.duration=0.1:0.14 --sample lhs:4 --seed x"}) {
    EXPECT_EQ(run_sweep_cli(file, bad, dir / "bad"), 2) << bad;
    EXPECT_FALSE(fs::exists(dir / "bad")) << bad;
  }
  fs::remove_all(dir);
}
