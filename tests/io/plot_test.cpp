// Tests of the figures (saltus/io/plot.hpp): a short paper-impulse run is simulated, written
// with write_run_outputs() and rendered with gnuplot.

#include "saltus/io/plot.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <locale>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "saltus/core/anthropometry.hpp"
#include "saltus/core/points.hpp"
#include "saltus/io/columns.hpp"
#include "saltus/io/output.hpp"
#include "saltus/jump/simulator.hpp"

namespace fs = std::filesystem;
using namespace saltus;

namespace {

const std::vector<std::string> kExpected = {
    "contact_forces.png", "pitch_angles.png",  "pitch_rates.png", "cog.png",
    "energy.png",         "joint_torques.png", "stick_strip.png", "jump.gif"};

/// gnuplot's path on PATH, or empty.
fs::path gnuplot_path() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / "gnuplot";
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

bool have_gnuplot() { return !gnuplot_path().empty(); }

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return std::move(s).str();
}

void write_bytes(const fs::path& p, const std::string& data) {
  std::ofstream out(p, std::ios::binary);
  out << data;
  ASSERT_TRUE(out.good()) << p;
}

/// A fresh, empty directory under the system temp dir.
fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("saltus-plot-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Simulates the paper-impulse scenario up to `stop_time` and writes its outputs into `dir`.
void make_run(const fs::path& dir, double stop_time) {
  Scenario s = paper_impulse_scenario();
  s.stop.time = stop_time;
  const JumpResult r = simulate(s);
  write_run_outputs(dir, r, s);
}

/// A made-up run of `scenario`'s model, 0.15 s in the sagittal plane: a squat to 0.05 s, lift-off
/// at 0.1 s; the points k apart in height, leaning with time.
JumpResult synthetic_run(const Scenario& scenario) {
  const Model& model = scenario.model;
  const int n = model.size();
  const int points = static_cast<int>(body_points(model).size());
  JumpResult res;
  for (int r = 0; r <= 15; ++r) {
    Sample s;
    s.t = 0.01 * r;
    s.phase = s.t < 0.05 ? Phase::squat : (s.t < 0.1 ? Phase::liftoff : Phase::airborne);
    s.U = StateValues::Zero(3 + 3 * n);
    s.W = StateValues::Zero(3 + 3 * n);
    for (int i = 0; i < n; ++i) {
      s.U(3 + 3 * i + 1) = 0.1 * (i + 1) + 0.01 * r;
      s.W(3 + 3 * i + 1) = 1.0;
    }
    s.gamma1 = Eigen::Vector3d(10.0 - r, 0, r < 10 ? 700.0 + 10 * r : 0.0);
    s.com = Eigen::Vector3d(0.001 * r, 0, 0.9 + 0.002 * r);
    s.com_v = Eigen::Vector3d(0.1, 0, 0.2);
    s.kinetic = 1.0 * r;
    s.potential = 700.0 - r;
    s.link_torque = BodyColumns::Zero(3, n);
    s.u_pitch = Eigen::VectorXd::Constant(scenario.control.muscles.pairs(), 2.0);
    s.joint_torque_pitch = BodyValues::LinSpaced(n, 1.0, 2.0);
    s.external_torque.setZero();
    s.points.resize(3, points);
    for (int k = 0; k < points; ++k)
      s.points.col(k) = Eigen::Vector3d(0.02 * k + 0.003 * r, 0.0, 0.15 * k + 0.002 * r);
    // The feet's points share the ground's force.
    const auto feet = static_cast<int>(model_shape(model, 0).contact_points.size());
    s.contact_velocity = ContactColumns::Zero(3, feet);
    s.contact_force = ContactColumns::Zero(3, feet);
    if (feet > 0) s.contact_force.col(0) = s.gamma1;
    s.contact_state[0] = r < 10 ? PointState::stick : PointState::free;
    res.trajectory.push_back(s);
  }
  res.summary.status = Status::end;
  res.summary.energise_time = 0.05;
  res.summary.liftoff_time = 0.1;
  res.summary.final_time = 0.15;
  return res;
}

/// A branched tree of 6 bodies: a foot, a leg, a trunk with two arms and a head (leaves without
/// points, drawn to their tips), the trunk with a named point.
Model branched_tree() {
  Model m = make_chain_model(6);
  const char* names[6] = {"foot", "leg", "trunk", "left_arm", "right_arm", "head"};
  const int parents[6] = {-1, 0, 1, 2, 2, 2};
  for (std::size_t i = 0; i < 6; ++i) {
    m.bodies[i].name = names[i];
    m.bodies[i].parent = parents[i];
    m.bodies[i].r = Eigen::Vector3d(0, 0, -0.2);
    m.bodies[i].s = Eigen::Vector3d(0, 0, 0.2);
  }
  m.bodies[3].at = Eigen::Vector3d(0, 0.2, 0.2);
  m.bodies[4].at = Eigen::Vector3d(0, -0.2, 0.2);
  m.bodies[2].points = {{"navel", Eigen::Vector3d(0.1, 0, 0)}};
  return m;
}

std::uint32_t be32(const std::string& b, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3]));
}

/// The number of image descriptors in a GIF (-1 if it is malformed); `delays`, if given, gets
/// the delay of every graphic control extension (hundredths of a second), in order.
int gif_frames(const std::string& b, std::vector<int>* delays = nullptr) {
  const auto u8 = [&b](std::size_t i) { return static_cast<unsigned char>(b[i]); };
  if (b.size() < 13 || b.compare(0, 6, "GIF89a") != 0) return -1;
  std::size_t i = 13;
  if (u8(10) & 0x80) i += 3u * (1u << ((u8(10) & 7) + 1));
  const auto skip_sub_blocks = [&](std::size_t& k) {
    while (k < b.size() && u8(k) != 0) k += u8(k) + 1u;
    ++k;
  };
  int frames = 0;
  while (i < b.size()) {
    const unsigned char tag = u8(i);
    if (tag == 0x3B) return frames;  // trailer
    if (tag == 0x21) {               // extension: label, then sub-blocks
      if (delays && i + 6 < b.size() && u8(i + 1) == 0xF9)
        delays->push_back(u8(i + 4) | u8(i + 5) << 8);
      i += 2;
      skip_sub_blocks(i);
    } else if (tag == 0x2C) {  // image descriptor
      if (i + 10 > b.size()) return -1;
      ++frames;
      const unsigned char flags = u8(i + 9);
      i += 10;
      if (flags & 0x80) i += 3u * (1u << ((flags & 7) + 1));
      ++i;  // LZW minimum code size
      skip_sub_blocks(i);
    } else {
      return -1;
    }
  }
  return -1;
}

/// Replaces every value v of the CSV column `name` by f(v, t) (t: the row's first cell).
void transform_column(const fs::path& csv, const std::string& name,
                      const std::function<double(double, double)>& f) {
  std::istringstream in(read_bytes(csv));
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::setprecision(10);
  std::string line;
  std::getline(in, line);
  out << line << '\n';
  std::vector<std::string> header;
  {
    std::stringstream h(line);
    std::string cell;
    while (std::getline(h, cell, ',')) header.push_back(cell);
  }
  std::size_t col = header.size();
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) col = k;
  ASSERT_LT(col, header.size()) << "no column " << name;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::string cell, t;
    std::size_t k = 0;
    while (std::getline(r, cell, ',')) {
      if (k == 0) t = cell;
      if (k) out << ',';
      if (k == col)
        out << f(std::stod(cell), std::stod(t));
      else
        out << cell;
      ++k;
    }
    out << '\n';
  }
  write_bytes(csv, out.str());
}

/// Multiplies every value of the CSV column `name` by `factor`.
void scale_column(const fs::path& csv, const std::string& name, double factor) {
  transform_column(csv, name, [factor](double v, double) { return v * factor; });
}

/// Options whose gnuplot copies the script it is given to `dir`/figures.gp and the script's
/// directory (its data files) to `dir`/work, then runs it.
PlotOptions capturing_gnuplot(const fs::path& dir) {
  const fs::path wrapper = dir / "gnuplot-wrapper.sh";
  std::ofstream(wrapper) << "#!/bin/sh\ncp \"$1\" '" << (dir / "figures.gp").string()
                         << "' || exit 1\nrm -rf '" << (dir / "work").string()
                         << "'\ncp -r \"$(dirname \"$1\")\" '" << (dir / "work").string()
                         << "' || exit 1\nexec '" << gnuplot_path().string() << "' \"$1\"\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  PlotOptions options;
  options.gnuplot = wrapper;
  return options;
}

/// The part of a captured script that draws `file`.
std::string script_of(const fs::path& dir, const std::string& file) {
  const std::string script = read_bytes(dir / "figures.gp");
  const std::size_t begin = script.find("# ---- " + file + " ----");
  if (begin == std::string::npos) return {};
  const std::size_t end = script.find("# ---- ", begin + 8);
  return script.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

/// The numbers of CSV column `name` (empty if there is no such column).
std::vector<double> csv_column(const fs::path& csv, const std::string& name) {
  std::istringstream in(read_bytes(csv));
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  std::size_t col = 0;
  bool found = false;
  for (std::string cell; std::getline(h, cell, ',') && !found;) found = cell == name || !++col;
  std::vector<double> out;
  while (found && std::getline(in, line)) {
    std::stringstream r(line);
    std::string cell;
    for (std::size_t k = 0; k <= col; ++k) std::getline(r, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}

void expect_valid_figure(const fs::path& p) {
  ASSERT_TRUE(fs::is_regular_file(p)) << p;
  const std::string b = read_bytes(p);
  EXPECT_GT(b.size(), 5u * 1024u) << p;
  if (p.extension() == ".png") {
    ASSERT_GE(b.size(), 24u) << p;
    EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
    EXPECT_EQ(b.substr(12, 4), "IHDR") << p;
    EXPECT_GE(be32(b, 16), 400u) << p << " width";
    EXPECT_GE(be32(b, 20), 300u) << p << " height";
  } else {
    EXPECT_EQ(b.substr(0, 6), "GIF89a") << p;
  }
}

class PlotTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!have_gnuplot()) return;
    run_ = new fs::path(fresh_dir("run04"));
    make_run(*run_, 0.4);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("saltus-plot-test-" + std::to_string(::getpid())),
                   ec);
    delete run_;
    run_ = nullptr;
  }
  void SetUp() override {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  }
  /// A copy of the 0.4 s run's data files in a fresh directory.
  static fs::path copy_run(const std::string& name) {
    const fs::path d = fresh_dir(name);
    fs::copy_file(*run_ / kTrajectoryFileName, d / kTrajectoryFileName);
    fs::copy_file(*run_ / kSummaryFileName, d / kSummaryFileName);
    return d;
  }
  static fs::path* run_;
};

fs::path* PlotTest::run_ = nullptr;

TEST_F(PlotTest, RendersEveryFigure) {
  const fs::path dir = copy_run("all");
  const std::vector<fs::path> files = render_figures(dir);
  std::set<std::string> names;
  for (const fs::path& p : files) {
    EXPECT_EQ(p.parent_path(), dir / "figures");
    names.insert(p.filename().string());
  }
  for (const std::string& f : kExpected) {
    EXPECT_EQ(names.count(f), 1u) << f;
    expect_valid_figure(dir / "figures" / f);
  }
  // A planar run has no frontal strip.
  EXPECT_FALSE(fs::exists(dir / "figures" / "frontal_strip.png"));
  EXPECT_EQ(files.size(), kExpected.size());
  // The GIF is an animation.
  EXPECT_GT(gif_frames(read_bytes(dir / "figures" / "jump.gif")), 10);
  // No temporaries are left behind.
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find("figures."), std::string::npos) << e.path();
  }
}

TEST_F(PlotTest, LongerRunGivesLargerAnimation) {
  const fs::path short_dir = fresh_dir("run02");
  make_run(short_dir, 0.2);
  render_figures(short_dir);
  const fs::path long_dir = copy_run("long");
  render_figures(long_dir);
  const std::string a = read_bytes(short_dir / "figures" / "jump.gif");
  const std::string b = read_bytes(long_dir / "figures" / "jump.gif");
  EXPECT_GT(gif_frames(b), gif_frames(a));
  EXPECT_GT(b.size(), a.size());
}

TEST_F(PlotTest, FigureFollowsTheData) {
  const fs::path dir = copy_run("changed");
  render_figures(dir);
  const std::string before = read_bytes(dir / "figures" / "contact_forces.png");
  scale_column(dir / kTrajectoryFileName, "gamma_z", 2.0);
  render_figures(dir);  // replaces the older figures/
  const std::string after = read_bytes(dir / "figures" / "contact_forces.png");
  EXPECT_FALSE(before.empty());
  EXPECT_NE(before, after);
  for (const std::string& f : kExpected) expect_valid_figure(dir / "figures" / f);
}

TEST_F(PlotTest, MissingGnuplotLeavesTheRunIntact) {
  const fs::path dir = copy_run("nognuplot");
  const std::string csv = read_bytes(dir / kTrajectoryFileName);
  const std::string json = read_bytes(dir / kSummaryFileName);
  PlotOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  try {
    render_figures(dir, options);
    FAIL() << "expected PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("apt-get install gnuplot-nox"), std::string::npos)
        << e.what();
  }
  options.gnuplot = "saltus-no-such-gnuplot";  // looked up on PATH
  EXPECT_THROW(render_figures(dir, options), PlotError);
  EXPECT_EQ(read_bytes(dir / kTrajectoryFileName), csv);
  EXPECT_EQ(read_bytes(dir / kSummaryFileName), json);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2u);  // no figures directory, no temporaries
}

TEST_F(PlotTest, DirectoryWithoutDataIsAnError) {
  const fs::path dir = fresh_dir("empty");
  EXPECT_THROW(render_figures(dir), PlotError);
  EXPECT_THROW(render_figures(dir / "does-not-exist"), PlotError);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST_F(PlotTest, MalformedDataIsAnErrorAndKeepsOldFigures) {
  const fs::path dir = copy_run("malformed");
  render_figures(dir);
  const std::string old = read_bytes(dir / "figures" / "cog.png");
  write_bytes(dir / kTrajectoryFileName, "t,phase,gamma_x\n0,squat,1\n");  // columns missing
  EXPECT_THROW(render_figures(dir), PlotError);
  EXPECT_EQ(read_bytes(dir / "figures" / "cog.png"), old);
}

TEST_F(PlotTest, OutOfPlaneRunHasRollAndYawFigure) {
  const fs::path dir = fresh_dir("spatial");
  Scenario s = paper_impulse_scenario();
  s.stop.time = 0.3;
  s.squat.roll << 0.05, 0.0, -0.05, 0.02;
  write_run_outputs(dir, simulate(s), s);
  const std::vector<fs::path> files = render_figures(dir, capturing_gnuplot(dir));
  std::vector<std::string> names;
  for (const fs::path& p : files) names.push_back(p.filename().string());
  const std::vector<std::string> expected = {"contact_forces.png",
                                             "pitch_angles.png",
                                             "pitch_rates.png",
                                             "roll_yaw.png",
                                             "cog.png",
                                             "energy.png",
                                             "joint_torques.png",
                                             "stick_strip.png",
                                             "frontal_strip.png",
                                             "jump.gif"};
  EXPECT_EQ(names, expected);
  expect_valid_figure(dir / "figures" / "roll_yaw.png");
  // Two panels of the four bodies: roll_1..4, then yaw_1..4.
  const std::string gp = script_of(dir, "roll_yaw.png");
  std::size_t curves = 0;
  for (std::size_t at = 0; (at = gp.find(" with lines ", at)) != std::string::npos; ++at) ++curves;
  EXPECT_EQ(curves, 8u) << gp;
  for (const char* body : {"foot", "leg", "thigh", "trunk"})
    EXPECT_NE(gp.find(std::string("title \"") + body + "\""), std::string::npos) << body;
}

TEST_F(PlotTest, AnimationSaysHowMuchSlowerThanRealTime) {
  // Each frame's delay over the simulated time between frames is the factor the frames print.
  for (const double output_step : {0.001, 0.02}) {
    const fs::path dir = fresh_dir("gif" + std::to_string(output_step));
    Scenario s = impulse_flight_scenario();
    s.stop.time = 0.4;
    s.integrator.output_step = output_step;
    write_run_outputs(dir, simulate(s), s);
    render_figures(dir, capturing_gnuplot(dir));
    std::vector<int> delays;
    const int frames = gif_frames(read_bytes(dir / "figures" / "jump.gif"), &delays);
    ASSERT_GT(frames, 10) << output_step;
    ASSERT_EQ(delays.size(), static_cast<std::size_t>(frames));
    const std::vector<double> t = csv_column(dir / kTrajectoryFileName, "t");
    const double frame_step = (t.back() - t.front()) / (frames - 1);
    for (int d : delays) EXPECT_EQ(d, delays.front());
    const double slowdown = delays.front() / 100.0 / frame_step;
    const std::string label = std::to_string(std::lround(slowdown)) + "x slower than real time";
    EXPECT_NEAR(slowdown, std::round(slowdown), 1e-6) << output_step;
    EXPECT_NE(script_of(dir, "jump.gif").find("set label \"" + label + "\""), std::string::npos)
        << label;
  }
}

TEST_F(PlotTest, DriftAxisFitsTheDrift) {
  // The run's own drift (rounding-sized), then an added drift of 0.05 J/s.
  for (const double added : {0.0, 0.05}) {
    const fs::path dir = copy_run("drift" + std::to_string(added));
    const fs::path csv = dir / kTrajectoryFileName;
    transform_column(csv, "work", [added](double v, double t) { return v + added * t; });
    render_figures(dir, capturing_gnuplot(dir));
    const std::vector<double> e = csv_column(csv, "energy"), w = csv_column(csv, "work");
    double lo = 0, hi = 0, scale = 0;
    for (std::size_t r = 0; r < e.size(); ++r) {
      const double drift = (e[r] - w[r]) - (e[0] - w[0]);
      lo = std::min(lo, drift);
      hi = std::max(hi, drift);
      scale = std::max({scale, std::abs(e[r]), std::abs(w[r])});
    }
    // The drift panel's range: the last yrange of the energy figure.
    const std::string gp = script_of(dir, "energy.png");
    const std::size_t at = gp.rfind("set yrange [");
    ASSERT_NE(at, std::string::npos) << gp;
    double axis_lo = 0, axis_hi = 0;
    char colon = 0;
    std::istringstream(gp.substr(at + 12)) >> axis_lo >> colon >> axis_hi;
    EXPECT_LE(axis_lo, lo) << added;
    EXPECT_GE(axis_hi, hi) << added;
    // It fits: the data fill most of it, less the CSV's rounding (10 significant digits).
    EXPECT_LT(axis_hi - axis_lo, 1.5 * (hi - lo) + 1e-9 * std::max(scale, 1.0))
        << added << ": [" << axis_lo << ", " << axis_hi << "]";
  }
}

TEST_F(PlotTest, TitlesShowNamesAndStatusesAsWritten) {
  const fs::path dir = copy_run("title");
  write_bytes(dir / kSummaryFileName,
              "{\"status\": \"contact_inconsistent\", \"scenario\": \"my_run\", "
              "\"energise_time\": 0.14}\n");
  render_figures(dir, capturing_gnuplot(dir));
  const std::string gp = script_of(dir, "contact_forces.png");
  EXPECT_NE(gp.find("my\\\\_run (contact\\\\_inconsistent)"), std::string::npos) << gp;
}

TEST_F(PlotTest, PulseEdgesAreMarked) {
  const fs::path dir = copy_run("pulse");
  // A pulse edge is sampled twice, like a phase boundary.
  {
    std::istringstream in(read_bytes(dir / kTrajectoryFileName));
    std::ostringstream out;
    for (std::string line; std::getline(in, line);) {
      out << line << '\n';
      if (line.rfind("0.19,", 0) == 0) out << line << '\n';
    }
    write_bytes(dir / kTrajectoryFileName, out.str());
  }
  const auto summary = [&](const std::string& pulse_end) {
    write_bytes(dir / kSummaryFileName,
                "{\"status\": \"end\", \"scenario\": \"hand-written\", \"energise_time\": 0.14, "
                "\"pulse_end_time\": " +
                    pulse_end + ", \"liftoff_time\": 0.26, \"apex_time\": null}\n");
  };
  summary("0.19");
  render_figures(dir, capturing_gnuplot(dir));
  for (const char* file : {"contact_forces.png", "pitch_angles.png", "energy.png"}) {
    const std::string gp = script_of(dir, file);
    EXPECT_NE(gp.find("set arrow from first 0.14, graph 0 to first 0.14, graph 1"),
              std::string::npos)
        << file;
    EXPECT_NE(gp.find("set arrow from first 0.19, graph 0 to first 0.19, graph 1"),
              std::string::npos)
        << file;
    EXPECT_NE(gp.find("set label \"pulse end\" at first 0.19"), std::string::npos) << file;
  }
  for (const std::string& f : kExpected) expect_valid_figure(dir / "figures" / f);

  // No pulse: no pulse end.
  summary("null");
  render_figures(dir, capturing_gnuplot(dir));
  EXPECT_EQ(script_of(dir, "contact_forces.png").find("pulse end"), std::string::npos);
  EXPECT_EQ(script_of(dir, "contact_forces.png").find("set arrow from first 0.19"),
            std::string::npos);
}

TEST_F(PlotTest, PairLegendsUseThePairNames) {
  const fs::path dir = copy_run("pairs");
  render_figures(dir, capturing_gnuplot(dir));
  std::string gp = script_of(dir, "joint_torques.png");
  EXPECT_NE(gp.find("title \"5 gastrocnemius\""), std::string::npos) << gp;
  // Enhanced text would make the underscores subscripts.
  EXPECT_NE(gp.find("title \"6 rectus\\\\_femoris\\\\_hamstrings\""), std::string::npos) << gp;

  // A summary without the names: the pairs' numbers.
  write_bytes(dir / kSummaryFileName, "{\"status\": \"end\", \"energise_time\": 0.14}\n");
  render_figures(dir, capturing_gnuplot(dir));
  gp = script_of(dir, "joint_torques.png");
  EXPECT_NE(gp.find("title \"5\""), std::string::npos) << gp;
}

/// The rows of a whitespace-separated data file's first block (up to its first blank line).
std::vector<std::vector<double>> first_block(const fs::path& dat) {
  std::istringstream in(read_bytes(dat));
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line) && !line.empty();) {
    if (line[0] == '#') continue;
    std::istringstream cells(line);
    std::vector<double> row;
    for (double v; cells >> v;) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

/// The stick figure of the first frame (row 0, not shifted) in the data file `dat` of a run in
/// `dir`, its first rows: a row "x z dx dz colour" for each segment of the model's shape, in
/// order, from its first point to its second (their columns in trajectory.csv) in its body's
/// colour.
void expect_first_frame_sticks(const fs::path& dir, const fs::path& dat, const Model& model) {
  const TrajectoryShape shape = model_shape(model, 0);
  const std::vector<std::vector<double>> rows = first_block(dat);
  ASSERT_GE(rows.size(), shape.segments.size()) << dat;
  EXPECT_EQ(rows.size() % shape.segments.size(), 0u) << dat << ": whole figures";
  const fs::path csv = dir / kTrajectoryFileName;
  for (std::size_t k = 0; k < shape.segments.size(); ++k) {
    const StickSegment& g = shape.segments[k];
    const std::string& from = shape.points[static_cast<std::size_t>(g.from)];
    const std::string& to = shape.points[static_cast<std::size_t>(g.to)];
    const double x0 = csv_column(csv, from + "_x").at(0), z0 = csv_column(csv, from + "_z").at(0);
    const double x1 = csv_column(csv, to + "_x").at(0), z1 = csv_column(csv, to + "_z").at(0);
    ASSERT_EQ(rows[k].size(), 5u) << dat << " row " << k;
    EXPECT_NEAR(rows[k][0], x0, 1e-9) << from << "-" << to;
    EXPECT_NEAR(rows[k][1], z0, 1e-9) << from << "-" << to;
    EXPECT_NEAR(rows[k][2], x1 - x0, 1e-9) << from << "-" << to;
    EXPECT_NEAR(rows[k][3], z1 - z0, 1e-9) << from << "-" << to;
    EXPECT_EQ(rows[k][4], g.body + 1) << from << "-" << to;
  }
}

// The body with arms, from its files alone: a pitch panel and a legend entry per body, and the
// stick figures drawn through its shoulder, elbow and hand.
TEST_F(PlotTest, ArmsRunDrawsEveryBody) {
  const fs::path dir = fresh_dir("arms");
  const Scenario sc = paper_arms_scenario();
  write_run_outputs(dir, synthetic_run(sc), sc);
  const std::vector<fs::path> files = render_figures(dir, capturing_gnuplot(dir));
  EXPECT_EQ(files.size(), kExpected.size());
  for (const std::string& f : kExpected) expect_valid_figure(dir / "figures" / f);

  const std::string pitch = script_of(dir, "pitch_angles.png");
  EXPECT_NE(pitch.find("layout 2,3"), std::string::npos) << pitch;
  EXPECT_NE(pitch.find("\"upper\\\\_arm (body 5)\""), std::string::npos) << pitch;
  EXPECT_NE(pitch.find("\"forearm (body 6)\""), std::string::npos) << pitch;
  const std::string series = read_bytes(dir / "work" / "series.dat");
  EXPECT_NE(series.substr(0, series.find('\n')).find(" pitch_6 "), std::string::npos);
  const std::string torques = script_of(dir, "joint_torques.png");
  EXPECT_NE(torques.find("E_6^{-1}"), std::string::npos) << torques;
  EXPECT_NE(torques.find("title \"elbow\""), std::string::npos) << torques;
  const std::string strip = script_of(dir, "stick_strip.png");
  EXPECT_NE(strip.find("title 'upper\\_arm'"), std::string::npos) << strip;
  EXPECT_NE(strip.find("lc 6 title 'forearm'"), std::string::npos) << strip;

  expect_first_frame_sticks(dir, dir / "work" / "strip_sticks.dat", sc.model);
  expect_first_frame_sticks(dir, dir / "work" / "anim_sticks.dat", sc.model);
}

// A run with musculotendons has muscles.png after joint_torques.png: each muscle in every
// panel, its columns in series.dat.
TEST_F(PlotTest, MuscleRunDrawsEveryMuscle) {
  const fs::path dir = fresh_dir("muscles");
  const Scenario sc = muscle_jump_scenario();
  write_run_outputs(dir, simulate(sc), sc);
  const std::vector<fs::path> files = render_figures(dir, capturing_gnuplot(dir));
  ASSERT_EQ(files.size(), kExpected.size() + 1);
  for (const fs::path& p : files) expect_valid_figure(p);
  EXPECT_EQ(files[6].filename(), "muscles.png");
  EXPECT_EQ(files[5].filename(), "joint_torques.png");

  const std::string script = script_of(dir, "muscles.png");
  EXPECT_NE(script.find("layout 3,2"), std::string::npos) << script;
  const std::string series = read_bytes(dir / "work" / "series.dat");
  const std::string header = series.substr(0, series.find('\n'));
  for (const JointMuscle& m : sc.control.musculotendons) {
    for (const char* q : {"_excitation", "_activation", "_force", "_fiber_length",
                          "_fiber_velocity", "_fiber_power"})
      EXPECT_NE(header.find(" " + m.name + q), std::string::npos) << m.name << q;
    // In each of the six panels' legends.
    std::string shown;  // as the script quotes it: gnuplot's enhanced text escapes '_'
    for (char c : m.name) shown += c == '_' ? std::string("\\\\_") : std::string(1, c);
    const std::string legend = "title \"" + shown + "\"";
    std::size_t count = 0;
    for (std::size_t at = script.find(legend); at != std::string::npos;
         at = script.find(legend, at + 1))
      ++count;
    EXPECT_EQ(count, 6u) << m.name;
  }
  // A run without them has none.
  const fs::path plain = copy_run("no-muscles");
  for (const fs::path& p : render_figures(plain)) EXPECT_NE(p.filename(), "muscles.png");
}

// A branched tree: every branch drawn from the trunk's hip joint, the leaves to their tips.
TEST_F(PlotTest, BranchedTreeRunDrawsEveryBranch) {
  const fs::path dir = fresh_dir("tree");
  const Scenario sc = default_scenario(branched_tree());
  write_run_outputs(dir, synthetic_run(sc), sc);
  render_figures(dir, capturing_gnuplot(dir));
  for (const std::string& f : kExpected) expect_valid_figure(dir / "figures" / f);
  expect_first_frame_sticks(dir, dir / "work" / "strip_sticks.dat", sc.model);
  expect_first_frame_sticks(dir, dir / "work" / "anim_sticks.dat", sc.model);
  const std::string pitch = script_of(dir, "pitch_angles.png");
  EXPECT_NE(pitch.find("\"right\\\\_arm (body 5)\""), std::string::npos) << pitch;
}

// Without summary.json a run is taken for the paper's body: another body's trajectory is refused,
// saying so.
TEST_F(PlotTest, OtherBodyWithoutSummaryIsAnError) {
  const fs::path dir = fresh_dir("arms-nosummary");
  const Scenario sc = paper_arms_scenario();
  write_run_outputs(dir, synthetic_run(sc), sc);
  fs::remove(dir / kSummaryFileName);
  try {
    render_figures(dir);
    FAIL() << "no PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "figures"));
}

// A sweep's CSV as write_sweep_csv() writes it, with a point whose cells are empty (invalid) and
// a quoted message holding a comma, a quote and a line break.
const char* const kSweepCsv =
    "energise.pitch_rates.0,squat.duration,status,foot_rise,apex_time,message\n"
    "2,0.1,apex,0.29,0.55,\"\"\n"
    "2,0.2,apex,0.30,0.56,\"\"\n"
    "2.5,0.1,invalid,,,\"bad, \"\"very\"\"\nbad\"\n"
    "2.5,0.2,apex,0.32,0.57,\"\"\n"
    "3,0.1,apex,0.33,0.58,\"\"\n"
    "3,0.2,apex,0.34,0.59,\"\"\n";

TEST_F(PlotTest, SweepHeatMapSkipsEmptyCells) {
  const fs::path dir = fresh_dir("sweep2");
  write_bytes(dir / "sweep.csv", kSweepCsv);
  SweepFigure f;
  f.csv = dir / "sweep.csv";
  f.keys = {"energise.pitch_rates.0", "squat.duration"};
  f.key_units = {"rad/s", "s"};
  f.metric = "foot_rise";
  f.metric_unit = "m";
  f.png = dir / "foot_rise.png";
  render_sweep_figure(f, capturing_gnuplot(dir));
  expect_valid_figure(f.png);
  // x: the second key, y: the first; the invalid point is not a number; rows per first key.
  EXPECT_EQ(read_bytes(dir / "work" / "sweep.dat"),
            "0.1 2 0.29\n0.2 2 0.3\n\n0.1 2.5 nan\n0.2 2.5 0.32\n\n0.1 3 0.33\n0.2 3 0.34\n");
  const std::string gp = read_bytes(dir / "figures.gp");
  EXPECT_NE(gp.find("set xlabel 'squat.duration (s)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set ylabel 'energise.pitch_rates.0 (rad/s)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set cblabel 'foot_rise (m)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("'#440154'"), std::string::npos) << "viridis";
  // No temporaries are left beside the figure.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(PlotTest, SweepLinePlotOfOneKey) {
  const fs::path dir = fresh_dir("sweep1");
  write_bytes(dir / "sweep.csv", kSweepCsv);  // the second key's column is simply not used
  SweepFigure f;
  f.csv = dir / "sweep.csv";
  f.keys = {"energise.pitch_rates.0"};
  f.key_units = {"rad/s"};
  f.metric = "apex_time";
  f.metric_unit = "s";
  f.png = dir / "apex_time.png";
  render_sweep_figure(f, capturing_gnuplot(dir));
  expect_valid_figure(f.png);
  EXPECT_EQ(read_bytes(dir / "work" / "sweep.dat"),
            "2 0.55\n2 0.56\n2.5 nan\n2.5 0.57\n3 0.58\n3 0.59\n");
  const std::string gp = read_bytes(dir / "figures.gp");
  EXPECT_NE(gp.find("set xlabel 'energise.pitch_rates.0 (rad/s)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set ylabel 'apex_time (s)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("with linespoints"), std::string::npos) << gp;

  // A column without a value is an error, as is one that is not there; nothing is written.
  f.metric = "status";
  f.png = dir / "status.png";
  EXPECT_THROW(render_sweep_figure(f), PlotError);
  EXPECT_FALSE(fs::exists(f.png));
  f.metric = "no_such_column";
  f.png = dir / "no_such_column.png";
  EXPECT_THROW(render_sweep_figure(f), PlotError);
  EXPECT_FALSE(fs::exists(f.png));
}

}  // namespace
