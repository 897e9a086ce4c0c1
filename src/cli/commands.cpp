// saltus run, check and describe.
#include "cli/commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "saltus/core.hpp"
#include "saltus/io/output.hpp"
#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/analysis.hpp"
#include "saltus/jump/plausibility.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus::cli {
namespace {

/// Loads a scenario, printing every diagnostic to stderr. Returns nothing on errors.
std::optional<Scenario> load(const std::string& file) {
  Scenario sc;
  const auto diags = check_scenario_file(file, &sc);
  bool error = false;
  for (const auto& d : diags) {
    std::fprintf(stderr, "%s\n", to_string(d).c_str());
    error = error || d.severity == Diagnostic::Severity::error;
  }
  if (error) return std::nullopt;
  return sc;
}

/// printf of one number, never "-0" ("-0.0000" is written "0.0000").
std::string num(double v, const char* fmt = "%.4f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  std::string s = buf;
  const auto digit = s.find_first_of("123456789");
  const auto minus = s.find('-');
  if (minus != std::string::npos && (digit == std::string::npos || s.find_first_of("eE") < digit))
    s.erase(minus, 1);
  return s;
}

std::string opt(const std::optional<double>& v, const char* fmt = "%.4f") {
  return v ? num(*v, fmt) : "-";
}

std::string vec(const Eigen::VectorXd& v, const char* fmt = "%.4f") {
  std::string s = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i), fmt);
  return s + ")";
}

/// "1 error", "2 errors".
std::string count(long n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

/// Rows of text printed as aligned columns, two spaces in front.
class Table {
 public:
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  void print() const {
    std::vector<std::size_t> width;
    for (const auto& r : rows_)
      for (std::size_t c = 0; c < r.size(); ++c) {
        if (width.size() <= c) width.push_back(0);
        width[c] = std::max(width[c], r[c].size());
      }
    for (const auto& r : rows_) {
      std::string line = " ";
      for (std::size_t c = 0; c < r.size(); ++c) {
        line += ' ';
        line += r[c];
        if (c + 1 < r.size()) line.append(width[c] - r[c].size(), ' ');
      }
      while (!line.empty() && line.back() == ' ') line.pop_back();
      std::printf("%s\n", line.c_str());
    }
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

/// The summary of a run, optionally beside the values the paper reports (sections 4.1, 4.2).
void print_summary(const Scenario& sc, const JumpResult& r, bool paper) {
  const auto& s = r.summary;
  const bool impulse = is_impulse(sc.energise.type);
  Table t;
  auto row = [&](const std::string& what, const std::string& value, const char* impulse_value = "",
                 const char* pulse_value = "") {
    if (paper)
      t.row({what, value, impulse ? impulse_value : pulse_value});
    else
      t.row({what, value});
  };
  std::printf("%s: %s (%s)\n", sc.name.empty() ? "run" : sc.name.c_str(), to_string(s.status),
              s.message.c_str());
  if (paper) t.row({"", "saltus", "paper"});
  std::optional<double> after;
  if (s.liftoff_time && s.energise_time) after = *s.liftoff_time - *s.energise_time;
  row("energise at (s)", opt(s.energise_time), "0.14", "0.14");
  row("lift-off at (s)", opt(s.liftoff_time), "~0.26", "-");
  row("lift-off after energising (s)", opt(after), "~0.12", "-");
  row("apex at (s)", opt(s.apex_time), "~0.6", "~0.6");
  row("foot rise (m)", num(s.foot_rise), "~0.30", "-");
  row("CoG apex height (m)", num(s.com_apex), "-", "-");
  row("CoG take-off velocity (m/s)",
      s.com_takeoff_velocity ? vec(*s.com_takeoff_velocity) : std::string("-"), "-", "-");
  row("peak contact force |x|, |z| (N)",
      num(s.peak_contact_force.x(), "%.1f") + ", " + num(s.peak_contact_force.z(), "%.1f"),
      "100-140, 1100-1200", "-, ~4 x weight (2750)");
  if (s.impulse) {
    const auto& i = *s.impulse;
    row("foot CoG velocity after impulse (m/s)", vec(i.v1), "(0.1560, 0, 0.3737)");
    row("impulsive contact force Gamma_d (N s)", vec(i.gamma_d), "(-14.8850, 0, 222.5888)");
    row("impulsive torques Nd, pitch (N m s)", vec(i.nd_pitch),
        "(59.6840, -84.1700, 74.9272, -45.9776)");
    row("energy of the impulse (J)", num(i.energy, "%.2f"), "-");
  }
  if (s.touchdown)
    row("touchdown at (s), point", num(s.touchdown->time) + ", " + s.touchdown->point);
  if (s.landing) {
    const auto& l = *s.landing;
    row("impact impulse (N s), energy lost (J)",
        vec(l.impact_impulse) + ", " + num(l.impact_energy_lost, "%.2f"));
    row("peak landing Gamma_z (N, body weights)",
        num(l.peak_gamma_z, "%.1f") + ", " + num(l.peak_gamma_z_bw, "%.2f"));
    row("lowest CoG after touchdown (m)", opt(l.lowest_com_z));
    row("touchdown to rest (s)", opt(l.time_to_rest));
  }
  row("max |Gamma_h|/Gamma_z in contact", num(s.max_friction_ratio, "%.3f"));
  row("|Gamma_h| first exceeds Gamma_z at (s)", opt(s.friction_ratio_above_1_time));
  row("CVODE steps, rhs evaluations",
      std::to_string(s.stats.steps) + ", " + std::to_string(s.stats.rhs_evals));
  t.print();
}

}  // namespace

int run_command(const std::vector<std::string>& args) {
  const Args a = parse_args(args, {{"--out", true}, {"--paper"}, {"--plot"}});
  if (a.positional.empty()) throw UsageError("missing SCENARIO.yaml");
  if (a.positional.size() > 1) throw UsageError("one scenario file only");
  const std::string& file = a.positional.front();
  const std::string out = a.value("--out");
  if (out.empty()) throw UsageError("missing --out DIR");
  const auto sc = load(file);
  if (!sc) return 2;
  JumpResult result;
  try {
    result = simulate(*sc);
  } catch (const std::invalid_argument& e) {  // ScenarioValueError, ModelError
    std::fprintf(stderr, "%s: error: %s\n", file.c_str(), e.what());
    return 2;
  }
  // what the run shows to be implausible goes with the model's warnings
  for (const auto& w : run_plausibility_warnings(*sc, result.summary)) {
    std::fprintf(stderr, "%s: warning: %s\n", file.c_str(), w.c_str());
    result.warnings.push_back(w);
  }
  try {
    write_run_outputs(out, result, *sc);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "saltus run: %s\n", e.what());
    return 1;
  }
  print_summary(*sc, result, a.has("--paper"));
  std::printf("wrote %s/%s, %s/%s and %s/%s\n", out.c_str(), kTrajectoryFileName, out.c_str(),
              kSummaryFileName, out.c_str(), kScenarioFileName);
  int status = result.summary.status == Status::error ? 1 : 0;
  if (a.has("--plot") && plot_command({out}) != 0) status = 1;
  return status;
}

namespace {

/// The first error on a key the squat analysis reads (the model, the squat, the control), or on
/// the file as a whole; nullptr if there is none.
const Diagnostic* error_under_squat(const std::vector<Diagnostic>& diags) {
  static constexpr std::string_view kSquatKeys[] = {"model", "bodies", "gravity", "squat",
                                                    "control"};
  for (const auto& d : diags) {
    if (d.severity != Diagnostic::Severity::error) continue;
    if (d.key.empty()) return &d;
    const std::string_view top = std::string_view(d.key).substr(0, d.key.find('.'));
    if (std::find(std::begin(kSquatKeys), std::end(kSquatKeys), top) != std::end(kSquatKeys))
      return &d;
  }
  return nullptr;
}

}  // namespace

int check_command(const std::vector<std::string>& args) {
  const Args a = parse_args(args, {});
  if (a.positional.size() != 1) throw UsageError("check takes one SCENARIO.yaml");
  const std::string& file = a.positional.front();
  Scenario sc;
  const auto diags = check_scenario_file(file, nullptr, &sc);
  int errors = 0, warnings = 0;
  for (const auto& d : diags) {
    std::printf("%s\n", to_string(d).c_str());
    (d.severity == Diagnostic::Severity::error ? errors : warnings)++;
  }
  // the squat analysis needs good model, squat and control keys; errors elsewhere do not matter
  if (const Diagnostic* bad = error_under_squat(diags)) {
    std::printf("%s: squat not analysed: error in %s\n", file.c_str(),
                bad->key.empty() ? "the file" : bad->key.c_str());
  } else {
    try {
      const SquatAnalysis an = analyse_squat(sc);
      for (const auto& w : squat_warnings(an)) {
        std::printf("%s: warning: squat: %s\n", file.c_str(), w.c_str());
        ++warnings;
      }
      std::printf(
          "%s: squat: CoG x %s m over the base [%s, %s] m; linearised squat: "
          "largest eigenvalue real part %s 1/s (%s)\n",
          file.c_str(), num(an.com.x()).c_str(), num(an.base_min_x).c_str(),
          num(an.base_max_x).c_str(), num(an.max_real_part, "%.4g").c_str(),
          an.max_real_part > 1e-6 ? "unstable" : "stable");
    } catch (const std::invalid_argument& e) {
      std::printf("%s: error: %s\n", file.c_str(), e.what());
      ++errors;
    }
  }
  std::printf("%s: %s, %s\n", file.c_str(), count(errors, "error").c_str(),
              count(warnings, "warning").c_str());
  return errors ? 2 : 0;
}

int describe_command(const std::vector<std::string>& args) {
  const Args a = parse_args(args, {});
  if (a.positional.size() != 1) throw UsageError("describe takes one SCENARIO.yaml");
  const auto sc = load(a.positional.front());
  if (!sc) return 2;
  const Model& m = sc->model;
  const int n = m.size();
  std::printf("model: %d bodies, total mass %.3f kg, weight %.2f N, g = %s m/s^2\n", n,
              m.total_mass(), m.weight(), vec(m.gravity, "%.3f").c_str());
  std::printf("\n  %-6s %8s  %-28s %-22s %-22s %8s\n", "body", "mass kg", "inertia kg m^2", "r (m)",
              "s (m)", "length m");
  for (const auto& b : m.bodies)
    std::printf("  %-6s %8.3f  %-28s %-22s %-22s %8.3f\n", b.name.c_str(), b.mass,
                vec(b.inertia).c_str(), vec(b.r, "%.3f").c_str(), vec(b.s, "%.3f").c_str(),
                (b.s - b.r).norm());
  // A tree: each joint, its parent and where it sits on the parent.
  if (!m.is_chain()) {
    std::printf("\n  %-10s %-10s %-10s %s\n", "joint", "body", "parent", "at (m, parent frame)");
    for (int i = 1; i < n; ++i)
      std::printf("  %-10s %-10s %-10s %s\n", m.joint_name(i).c_str(), m.bodies[i].name.c_str(),
                  m.bodies[m.bodies[i].parent].name.c_str(),
                  vec(m.joint_on_parent(i), "%.3f").c_str());
  }
  for (const auto& w : validate(m)) std::printf("  warning: %s\n", w.c_str());

  const BodyColumns theta = sc->squat.angles();
  std::printf("\nsquat (held %.3f s), angles rad [roll, pitch, yaw]:\n", sc->squat.duration);
  const SquatPosture posture = squat_posture(*sc);
  for (int i = 0; i < n; ++i)
    std::printf("  %-6s angles %-28s CoG %s m\n", m.bodies[i].name.c_str(),
                vec(theta.col(i)).c_str(), vec(posture.body_com.col(i)).c_str());
  const std::vector<BodyPoint> points = body_points(m);
  for (std::size_t k = 0; k < points.size(); ++k)
    std::printf("  %-6s at %s m\n", points[k].name.c_str(),
                vec(posture.points.col(static_cast<Eigen::Index>(k))).c_str());
  std::printf("  whole-body CoG %s m\n", vec(posture.com).c_str());

  const auto& ms = sc->control.muscles;
  const char* axes[3] = {"roll", "pitch", "yaw"};
  std::printf("\nmuscle pairs (%d per axis):", ms.pairs());
  for (int k = 0; k < ms.pairs(); ++k) std::printf(" %s", ms.names[k].c_str());
  std::printf("\n");
  for (int c = 0; c < 3; ++c) {
    const Eigen::MatrixXd K = ms.K(c);
    std::printf("  %s: gains %s N m/rad\n", axes[c], vec(ms.gain[c], "%.0f").c_str());
    std::printf("    K = E diag(gain) E' (N m/rad)          L = %.3f K (N m s/rad)\n",
                sc->control.velocity_gain_ratio);
    for (int i = 0; i < n; ++i) {
      std::printf("    ");
      for (int j = 0; j < n; ++j) std::printf("%8s", num(K(i, j), "%.1f").c_str());
      std::printf("    ");
      for (int j = 0; j < n; ++j)
        std::printf("%8s", num(sc->control.velocity_gain_ratio * K(i, j), "%.2f").c_str());
      std::printf("\n");
    }
  }
  std::printf("  gain scale: %.3f in the squat, %.3f after\n", sc->control.gain_scale_squat,
              sc->control.gain_scale_after_squat);
  return 0;
}

}  // namespace saltus::cli
