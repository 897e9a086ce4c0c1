// The saltus command as a user runs it: exit status, messages and files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

/// 'text' for the shell (built with += : GCC 12 warns falsely on "'" + s + "'").
std::string shell_quoted(const std::string& text) {
  std::string q(1, '\'');
  q += text;
  q += '\'';
  return q;
}

struct Output {
  int status;
  std::string text;  // stdout and stderr
};

Output saltus(const std::string& args) {
  const fs::path log = fs::temp_directory_path() / ("saltus-cli-" + std::to_string(::getpid()));
  std::string cmd = shell_quoted(SALTUS_CLI);
  cmd += ' ';
  cmd += args;
  cmd += " > ";
  cmd += shell_quoted(log.string());
  cmd += " 2>&1";
  const int raw = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(log);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ss.str()};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("saltus-cli-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string scenario(const std::string& name) {
  std::string path = SALTUS_SOURCE_DIR;
  path += "/scenarios/";
  path += name;
  return shell_quoted(path);
}

/// Whether the command's library compiles the jump for n bodies: SALTUS_BODY_COUNTS, as "4,6,8"
/// (this test of the command as a user runs it includes none of the library's headers).
bool body_count_compiled(int n) {
  std::stringstream in(SALTUS_BODY_COUNTS_CSV);
  for (std::string item; std::getline(in, item, ',');)
    if (std::stoi(item) == n) return true;
  return false;
}

std::string write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return shell_quoted(p.string());
}

TEST(Cli, RunWritesTrajectoryAndSummary) {
  // A jump that flies to the end time, and the paper's, which ends where the contact force
  // reaches zero (about 0.26 s).
  const struct {
    const char* name;
    const char* status;
    int rows;
  } cases[] = {{"impulse-flight.yaml", "end", 750},
               {"paper-pulse.yaml", "contact_inconsistent", 260}};
  for (const auto& [name, status, min_rows] : cases) {
    const fs::path out = fresh_dir(name);
    const auto r = saltus("run " + scenario(name) + " --out " + shell_quoted(out.string()));
    EXPECT_EQ(r.status, 0) << r.text;
    ASSERT_TRUE(fs::exists(out / "trajectory.csv")) << r.text;
    ASSERT_TRUE(fs::exists(out / "summary.json"));
    std::ifstream csv(out / "trajectory.csv");
    std::string header;
    std::getline(csv, header);
    for (const char* col : {"t,", "phase", "foot_x", "com_vz", "pitch_rate_4", "roll_1", "yaw_4",
                            "gamma_z", "energy", "u_pitch_6", "external_torque_z"})
      EXPECT_NE(header.find(col), std::string::npos) << col;
    int rows = 0;
    for (std::string line; std::getline(csv, line);) ++rows;
    EXPECT_GT(rows, min_rows);
    std::ifstream js(out / "summary.json");
    std::stringstream ss;
    ss << js.rdbuf();
    for (const char* key : {"\"status\"", "\"liftoff_time\"", "\"apex_time\"", "\"foot_rise\"",
                            "\"com_apex\"", "\"com_takeoff_velocity\"", "\"peak_contact_force\"",
                            "\"final_time\"", "\"steps\"", "\"rhs_evals\""})
      EXPECT_NE(ss.str().find(key), std::string::npos) << key;
    EXPECT_NE(ss.str().find(std::string("\"status\": \"") + status + "\""), std::string::npos)
        << ss.str().substr(0, 200);
    fs::remove_all(out);
  }
}

TEST(Cli, RunPrintsThePaperBesideTheResults) {
  const fs::path out = fresh_dir("paper");
  const auto r = saltus("run " + scenario("paper-impulse.yaml") + " --out " +
                        shell_quoted(out.string()) + " --paper");
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("paper"), std::string::npos);
  EXPECT_NE(r.text.find("222.5888"), std::string::npos) << r.text;
  fs::remove_all(out);
}

TEST(Cli, BadScenarioIsRejectedWithFileLineKeyAndNoFiles) {
  const fs::path dir = fresh_dir("bad");
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const std::string bad = write_file(dir / "bad.yaml",
                                     "squat: {duration: 0.14}\n"
                                     "energise: {type: pulse, torques: [1, 2, 3, 4], width: -1}\n"
                                     "colour: blue\n");
  const auto r = saltus("run " + bad + " --out " + shell_quoted(out.string()));
  EXPECT_EQ(r.status, 2) << r.text;
  EXPECT_NE(r.text.find("bad.yaml:2"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("energise.width"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("colour"), std::string::npos) << r.text;  // unknown keys are errors
  EXPECT_FALSE(fs::exists(out)) << "no output may be left behind";
  fs::remove_all(dir);
}

TEST(Cli, MissingScenarioAndUsageErrors) {
  EXPECT_EQ(saltus("run /nonexistent.yaml --out /tmp/x-saltus-none").status, 2);
  EXPECT_FALSE(fs::exists("/tmp/x-saltus-none"));
  EXPECT_EQ(saltus("run").status, 2);
  EXPECT_EQ(saltus("run " + scenario("paper-impulse.yaml")).status, 2);  // no --out
  EXPECT_EQ(saltus("frobnicate").status, 2);
  EXPECT_EQ(saltus("--version").status, 0);
}

TEST(Cli, CheckReportsEveryProblemAtOnce) {
  const fs::path dir = fresh_dir("check");
  fs::create_directories(dir);
  const std::string bad = write_file(dir / "bad.yaml",
                                     "stop: {at: sometime, time: -2}\n"
                                     "integrator: {rtol: 5}\n");
  const auto r = saltus("check " + bad);
  EXPECT_EQ(r.status, 2) << r.text;
  EXPECT_NE(r.text.find("stop.at"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("stop.time"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("integrator.rtol"), std::string::npos) << r.text;
  const auto ok = saltus("check " + scenario("paper-impulse.yaml"));
  EXPECT_EQ(ok.status, 0) << ok.text;
  EXPECT_NE(ok.text.find("triangle inequality"), std::string::npos) << ok.text;  // a warning
  fs::remove_all(dir);
}

TEST(Cli, DescribePrintsTheModelAndTheGains) {
  const auto r = saltus("describe " + scenario("paper-impulse.yaml"));
  EXPECT_EQ(r.status, 0) << r.text;
  for (const char* s : {"foot", "trunk", "70.000", "-0.0837", "0.7174", "450.0", "-250.0", "550.0"})
    EXPECT_NE(r.text.find(s), std::string::npos) << s << "\n" << r.text;
}

TEST(Cli, EventScenariosEndWithTheirStatus) {
  const std::pair<const char*, const char*> cases[] = {
      {"tests/apex.yaml", "apex"},           {"tests/slip.yaml", "slip"},
      {"tests/fall.yaml", "fall"},           {"tests/no-liftoff.yaml", "no_liftoff"},
      {"tests/touchdown.yaml", "touchdown"}, {"paper-impulse.yaml", "contact_inconsistent"},
      {"jump-and-land.yaml", "rest"},        {"paper-impulse-mu.yaml", "end"}};
  for (const auto& [file, status] : cases) {
    const fs::path out = fresh_dir("event");
    const auto r = saltus("run " + scenario(file) + " --out " + shell_quoted(out.string()));
    EXPECT_EQ(r.status, 0) << file << "\n" << r.text;
    std::ifstream js(out / "summary.json");
    std::stringstream ss;
    ss << js.rdbuf();
    EXPECT_NE(ss.str().find(std::string("\"status\": \"") + status + "\""), std::string::npos)
        << file << "\n"
        << ss.str().substr(0, 300);
    fs::remove_all(out);
  }
}

}  // namespace

namespace {

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// DIR/scenario.yaml is the resolved scenario: running it gives the same outputs, byte for byte.
TEST(Cli, RunFolderReproducesItself) {
  for (const char* name : {"paper-pulse.yaml", "tests/slip.yaml"}) {
    const fs::path first = fresh_dir("first"), second = fresh_dir("second");
    auto r = saltus("run " + scenario(name) + " --out " + shell_quoted(first.string()));
    ASSERT_EQ(r.status, 0) << r.text;
    ASSERT_TRUE(fs::exists(first / "scenario.yaml")) << r.text;
    r = saltus("run " + shell_quoted((first / "scenario.yaml").string()) + " --out " +
               shell_quoted(second.string()));
    ASSERT_EQ(r.status, 0) << r.text;
    const std::string summary = file_text(first / "summary.json");
    EXPECT_EQ(file_text(second / "summary.json"), summary) << name;
    EXPECT_EQ(file_text(second / "trajectory.csv"), file_text(first / "trajectory.csv")) << name;
    EXPECT_EQ(file_text(second / "scenario.yaml"), file_text(first / "scenario.yaml")) << name;
    EXPECT_NE(summary.find("\"saltus_version\": \""), std::string::npos);
    EXPECT_NE(summary.find("\"resolved_scenario\": {"), std::string::npos);
    fs::remove_all(first);
    fs::remove_all(second);
  }
}

// A tree given in full in the scenario file (a head and the arms on the trunk) through every
// command: check, describe, run (with the figures), plot, the resolved scenario run again, sweep.
// A build without its 6 bodies refuses it, naming the build's body counts.
TEST(Cli, ACustomTreeRunsThroughEveryCommand) {
  const std::string file = scenario("custom-tree.yaml");
  if (!body_count_compiled(6)) {
    for (const char* command : {"check ", "run --out /nonexistent/tree "}) {
      std::string args = command;  // += : see shell_quoted()
      args += file;
      const Output r = saltus(args);
      EXPECT_EQ(r.status, 2) << r.text;
      EXPECT_NE(r.text.find("(SALTUS_BODY_COUNTS); a model of 6 bodies needs a build that "
                            "includes 6"),
                std::string::npos)
          << r.text;
    }
    GTEST_SKIP() << "needs 6 bodies, which this build does not compile (SALTUS_BODY_COUNTS)";
  }
  auto r = saltus("check " + file);
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("(stable)"), std::string::npos) << r.text;
  r = saltus("describe " + file);
  EXPECT_EQ(r.status, 0) << r.text;
  for (const char* word : {"model: 6 bodies", "neck", "shoulders", "crown", "hands"})
    EXPECT_NE(r.text.find(word), std::string::npos) << word << "\n" << r.text;

  const fs::path out = fresh_dir("tree"), again = fresh_dir("tree-again");
  r = saltus("run " + file + " --out " + shell_quoted(out.string()) + " --plot");
  ASSERT_EQ(r.status, 0) << r.text;
  std::ifstream csv(out / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* column : {"pitch_6", "yaw_rate_6", "crown_z", "hands_x", "shoulders_z"})
    EXPECT_NE(header.find(column), std::string::npos) << column << "\n" << header;
  EXPECT_TRUE(fs::exists(out / "figures" / "stick_strip.png")) << r.text;
  fs::remove_all(out / "figures");
  r = saltus("plot " + shell_quoted(out.string()));
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_TRUE(fs::exists(out / "figures" / "pitch_angles.png")) << r.text;
  // The resolved scenario (model: custom, every body in full) runs the same jump.
  r = saltus("run " + shell_quoted((out / "scenario.yaml").string()) + " --out " +
             shell_quoted(again.string()));
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_EQ(file_text(again / "trajectory.csv"), file_text(out / "trajectory.csv"));

  const fs::path sweep = fresh_dir("tree-sweep");
  r = saltus("sweep " + file + " --vary energise.pitch_rates.5=-3:0:3 --out " +
             shell_quoted(sweep.string()));
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_TRUE(fs::exists(sweep / "sweep.csv")) << r.text;
  for (const fs::path& d : {out, again, sweep}) fs::remove_all(d);
}

// Figures of an older run never stay beside a new run's CSV.
TEST(Cli, RunRemovesAnOlderRunsFigures) {
  const fs::path out = fresh_dir("figures");
  fs::create_directories(out / "figures");
  std::ofstream(out / "figures" / "cog.png") << "older run";
  const auto r =
      saltus("run " + scenario("tests/apex.yaml") + " --out " + shell_quoted(out.string()));
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(out / "figures")) << r.text;
  fs::remove_all(out);
}

// A pulse longer than the push-off: `run` warns after the run, and summary.json carries it.
TEST(Cli, RunWarnsAboutAPulseStillOnAtLiftOff) {
  const fs::path dir = fresh_dir("long-pulse");
  fs::create_directories(dir);
  const std::string file = write_file(dir / "long.yaml",
                                      "energise: {type: pulse, torques: [1500, -700, 2000, -800], "
                                      "width: 0.3}\nstop: {at: apex, time: 0.75}\n");
  const auto r = saltus("run " + file + " --out " + shell_quoted((dir / "out").string()));
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("warning: energise.width: the pulse (0.3 s) is still on at the end of the "
                        "contact"),
            std::string::npos)
      << r.text;
  EXPECT_NE(file_text(dir / "out" / "summary.json").find("is still on at the end of the contact"),
            std::string::npos);
  fs::remove_all(dir);
}

// check lists the warnings of a file with errors too, and counts with plurals.
TEST(Cli, CheckListsWarningsWithErrors) {
  const fs::path dir = fresh_dir("check-warnings");
  fs::create_directories(dir);
  const std::string bad =
      write_file(dir / "bad.yaml", "squat: {pitch: [-1.2, 0.8, -1, 6.5]}\nstop: {at: sometime}\n");
  auto r = saltus("check " + bad);
  EXPECT_EQ(r.status, 2) << r.text;
  EXPECT_NE(r.text.find("squat.pitch.3: 6.5 rad is more than a full turn"), std::string::npos)
      << r.text;
  EXPECT_NE(r.text.find(": 1 error, 3 warnings\n"), std::string::npos) << r.text;
  // the error is outside the keys the squat analysis reads: the squat is analysed
  EXPECT_NE(r.text.find(": squat: CoG x "), std::string::npos) << r.text;
  const std::string squat_error =
      write_file(dir / "squat.yaml", "squat: {pitch: [-1.2, 0.8, -1, 6.5], duration: -1}\n");
  r = saltus("check " + squat_error);
  EXPECT_NE(r.text.find("squat.pitch.3: 6.5 rad is more than a full turn"), std::string::npos)
      << r.text;
  EXPECT_NE(r.text.find(": squat not analysed: error in squat.duration\n"), std::string::npos)
      << r.text;
  r = saltus("check " + scenario("paper-impulse.yaml"));
  EXPECT_NE(r.text.find(": 0 errors, 2 warnings\n"), std::string::npos) << r.text;
  const std::string one = write_file(dir / "one.yaml",
                                     "model: hemami_wyman_2012_physical\n"
                                     "squat: {pitch: [-1.2, 0.8, -1, 6.5]}\n");
  r = saltus("check " + one);
  EXPECT_NE(r.text.find(": 0 errors, 1 warning\n"), std::string::npos) << r.text;
  fs::remove_all(dir);
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* command : {"run", "check", "describe", "plot", "sweep"}) {
    const auto r = saltus(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command << "\n" << r.text;
    EXPECT_EQ(r.text.rfind(std::string("usage: saltus ") + command, 0), 0u) << r.text;
  }
  // a usage error prints the command's usage
  const auto r = saltus("run");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("usage: saltus run SCENARIO.yaml"), std::string::npos) << r.text;
  EXPECT_EQ(r.text.find("usage: saltus <command>"), std::string::npos) << r.text;
}

TEST(Cli, OptionsTakeTheirValueAfterAnEqualsSign) {
  const fs::path out = fresh_dir("equals");
  auto r = saltus("run " + scenario("tests/apex.yaml") + " --out=" + shell_quoted(out.string()));
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  r = saltus("run " + scenario("tests/apex.yaml") + " --out=");
  EXPECT_EQ(r.status, 2) << r.text;
  EXPECT_NE(r.text.find("--out needs a value"), std::string::npos) << r.text;
  r = saltus("run " + scenario("tests/apex.yaml") + " --paper=yes --out " +
             shell_quoted(out.string()));
  EXPECT_EQ(r.status, 2) << r.text;
  const fs::path sweep = out / "sweep";
  r = saltus("sweep " + scenario("tests/apex.yaml") +
             " --vary=squat.duration=0.1:0.14:2 --threads=1 --out=" + shell_quoted(sweep.string()));
  EXPECT_EQ(r.status, 0) << r.text;
  EXPECT_TRUE(fs::exists(sweep / "sweep.csv")) << r.text;
  fs::remove_all(out);
}

TEST(Cli, OneCommandPrefixInMessages) {
  const fs::path dir = fresh_dir("prefix");
  fs::create_directories(dir);
  write_file(dir / "file", "not a directory");
  const auto r = saltus("run " + scenario("tests/apex.yaml") + " --out " +
                        shell_quoted((dir / "file").string()));
  EXPECT_EQ(r.status, 1) << r.text;
  EXPECT_NE(r.text.find("saltus run: output path"), std::string::npos) << r.text;
  EXPECT_EQ(r.text.find("saltus run: saltus"), std::string::npos) << r.text;
  fs::remove_all(dir);
}

// The run's table: columns aligned with and without --paper, no "-0" anywhere.
TEST(Cli, RunTableColumnsLineUpWithoutNegativeZero) {
  for (const bool paper : {false, true}) {
    const fs::path out = fresh_dir("table");
    const auto r = saltus("run " + scenario("paper-impulse.yaml") + " --out " +
                          shell_quoted(out.string()) + (paper ? " --paper" : ""));
    ASSERT_EQ(r.status, 0) << r.text;
    EXPECT_EQ(r.text.find("-0.0000"), std::string::npos) << r.text;
    EXPECT_EQ(r.text.find("(-0,"), std::string::npos) << r.text;
    // the value column starts where "0.1400" does on the first row, on every row
    std::istringstream lines(r.text);
    std::size_t value_col = std::string::npos, paper_col = std::string::npos;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("  ", 0) != 0) continue;  // a table row
      if (line.find("saltus") != std::string::npos && line.find("paper") != std::string::npos) {
        paper_col = line.find("paper");
        continue;
      }
      if (line.rfind("  energise at (s)", 0) == 0) value_col = line.find("0.1400");
      ASSERT_NE(value_col, std::string::npos) << line;
      EXPECT_EQ(line[value_col - 1], ' ') << line;
      EXPECT_NE(line[value_col], ' ') << line;
      if (paper && line.find("Nd, pitch") != std::string::npos) {
        EXPECT_EQ(line.find("(59.6840"), paper_col) << r.text;
      }
    }
    if (paper) {
      EXPECT_NE(paper_col, std::string::npos) << r.text;
    }
    std::ifstream csv(out / "trajectory.csv");
    std::stringstream ss;
    ss << csv.rdbuf();
    EXPECT_EQ(ss.str().find(",-0,"), std::string::npos);
    EXPECT_EQ(ss.str().find(",-0\n"), std::string::npos);
    fs::remove_all(out);
  }
}
