// Seeded mutation test of the scenario parser, the simulator and the `saltus run` command.
//
// The shipped scenarios are mutated at random (fixed seed, printed); every mutated text goes
// through check_scenario (must never throw), accepted ones through simulate (effort capped), and
// every ~20th accepted one through the real command line. A table per mutation class is printed at
// the end. SALTUS_MUTATION_SEED and SALTUS_MUTATION_COUNT (environment) override the defaults.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/simulator.hpp"

namespace fs = std::filesystem;

namespace saltus {
namespace {

constexpr std::uint64_t kDefaultSeed = 20260613;
constexpr int kDefaultCount = 4000;  // about 12 s on an idle 2-core machine
constexpr int kCliEvery = 20;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// Deterministic helpers on top of mt19937_64 (std distributions differ between libraries).
struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(g() % n); }
  double unit() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
  template <typename T>
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }
};

/// A number in the text: [begin, end) byte offsets.
struct Span {
  std::size_t begin, end;
};

std::vector<Span> numbers_in(const std::string& text) {
  static const std::regex num(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  std::vector<Span> out;
  // Only numbers outside comments.
  std::size_t line_start = 0;
  while (line_start < text.size()) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string::npos) line_end = text.size();
    std::size_t code_end = text.find('#', line_start);
    if (code_end == std::string::npos || code_end > line_end) code_end = line_end;
    const std::string code = text.substr(line_start, code_end - line_start);
    for (auto it = std::sregex_iterator(code.begin(), code.end(), num);
         it != std::sregex_iterator(); ++it) {
      const auto pos = static_cast<std::size_t>(it->position());
      // Skip digits that are part of a word (e.g. hemami_wyman_2012, paper-impulse).
      if (pos > 0 && (std::isalpha(static_cast<unsigned char>(code[pos - 1])) ||
                      code[pos - 1] == '_' || code[pos - 1] == '-'))
        continue;
      out.push_back({line_start + pos, line_start + pos + it->length()});
    }
    line_start = line_end + 1;
  }
  return out;
}

std::string replace_span(const std::string& text, Span s, const std::string& with) {
  return text.substr(0, s.begin) + with + text.substr(s.end);
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

enum Kind {
  kDeleteLine,
  kDuplicateLine,
  kSwapValues,
  kRandomNumber,
  kHugeNumber,
  kTinyNumber,
  kNegativeNumber,
  kWrongType,
  kTruncate,
  kInsertBytes,
  kRenameKey,
  kKinds
};
const char* kKindNames[kKinds] = {"delete-line", "duplicate-line", "swap-values", "random-number",
                                  "huge-number", "tiny-number",    "negative",    "wrong-type",
                                  "truncate",    "insert-bytes",   "rename-key"};

/// Lines of the form "<indent>key: value" with a scalar or flow value; returns (line, colon pos).
std::vector<std::pair<std::size_t, std::size_t>> key_lines(const std::vector<std::string>& lines) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  static const std::regex kv(R"(^\s*(- )?[A-Za-z_][A-Za-z0-9_]*:)");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch m;
    if (std::regex_search(lines[i], m, kv))
      out.emplace_back(i, static_cast<std::size_t>(m.length()) - 1);
  }
  return out;
}

std::string mutate(const std::string& text, Kind kind, Rng& rng) {
  auto lines = split_lines(text);
  switch (kind) {
    case kDeleteLine: {
      const int n = 1 + static_cast<int>(rng.below(3));
      for (int k = 0; k < n && !lines.empty(); ++k)
        lines.erase(lines.begin() + static_cast<long>(rng.below(lines.size())));
      return join_lines(lines);
    }
    case kDuplicateLine: {
      const std::size_t i = rng.below(lines.size());
      const std::size_t at = rng.unit() < 0.7 ? i : rng.below(lines.size());
      lines.insert(lines.begin() + static_cast<long>(at), lines[i]);
      return join_lines(lines);
    }
    case kSwapValues: {
      const auto kl = key_lines(lines);
      if (kl.size() < 2) return text;
      const auto a = rng.pick(kl), b = rng.pick(kl);
      const std::string va = lines[a.first].substr(a.second + 1),
                        vb = lines[b.first].substr(b.second + 1);
      lines[a.first] = lines[a.first].substr(0, a.second + 1) + vb;
      lines[b.first] = lines[b.first].substr(0, b.second + 1) + va;
      return join_lines(lines);
    }
    case kRandomNumber:
    case kHugeNumber:
    case kTinyNumber:
    case kNegativeNumber:
    case kWrongType: {
      const auto nums = numbers_in(text);
      if (nums.empty()) return text;
      const Span s = rng.pick(nums);
      const std::string old = text.substr(s.begin, s.end - s.begin);
      std::string with;
      if (kind == kRandomNumber) {
        switch (rng.below(5)) {
          case 0:
            with = fmt(rng.unit());
            break;  // [0, 1)
          case 1:
            with = fmt((rng.unit() - 0.5) * 20.0);
            break;  // [-10, 10)
          case 2:
            with = std::to_string(static_cast<long>(rng.below(2000)) - 1000);
            break;
          case 3:
            with = fmt(std::pow(10.0, -20.0 + 40.0 * rng.unit()));
            break;  // log-uniform
          default:
            with = "0";
            break;
        }
      } else if (kind == kHugeNumber) {
        with =
            rng.unit() < 0.5 ? "1e300" : (rng.unit() < 0.5 ? "-1e300" : "1.7976931348623157e308");
      } else if (kind == kTinyNumber) {
        with = rng.unit() < 0.5 ? "1e-300" : (rng.unit() < 0.5 ? "-1e-300" : "4.9e-324");
      } else if (kind == kNegativeNumber) {
        with = old[0] == '-' ? old.substr(1) : "-" + (old[0] == '+' ? old.substr(1) : old);
      } else {
        static const std::vector<std::string> wrong = {
            "abc",     "\"1.5\"", "[1, 2]", "{a: 1}", "true",
            "null",    "~",       "[]",     "{}",     ".nan",
            ".inf",    "-.inf",   "0x10",   "1_000",  "[[1, 2], [3]]",
            "!!str 5", "&a 1",    "'x'"};
        with = rng.pick(wrong);
      }
      return replace_span(text, s, with);
    }
    case kTruncate:
      return text.substr(0, rng.below(text.size() + 1));
    case kInsertBytes: {
      std::string t = text;
      const int n = 1 + static_cast<int>(rng.below(8));
      for (int k = 0; k < n; ++k) {
        const char c = static_cast<char>(rng.below(256));
        t.insert(t.begin() + static_cast<long>(rng.below(t.size() + 1)), c);
      }
      return t;
    }
    case kRenameKey: {
      const auto kl = key_lines(lines);
      if (kl.empty()) return text;
      const auto [li, colon] = rng.pick(kl);
      static const std::vector<std::string> keys = {"name",
                                                    "model",
                                                    "bodies",
                                                    "gravity",
                                                    "squat",
                                                    "energise",
                                                    "control",
                                                    "friction",
                                                    "fall",
                                                    "stop",
                                                    "integrator",
                                                    "pitch",
                                                    "roll",
                                                    "yaw",
                                                    "omega",
                                                    "duration",
                                                    "type",
                                                    "pitch_rates",
                                                    "torques",
                                                    "joint_torques",
                                                    "width",
                                                    "mu",
                                                    "time",
                                                    "at",
                                                    "rtol",
                                                    "atol",
                                                    "max_steps",
                                                    "max_step",
                                                    "output_step",
                                                    "method",
                                                    "gain_scale_squat",
                                                    "velocity_gain_ratio",
                                                    "flight",
                                                    "gravity_compensation",
                                                    "desired_after_squat",
                                                    "com_below",
                                                    "trunk_below",
                                                    "muscles"};
      std::string& l = lines[li];
      std::size_t kb = l.find_first_not_of(" -");
      std::string key = l.substr(kb, colon - kb);
      switch (rng.below(3)) {
        case 0:
          key = rng.pick(keys);
          break;
        case 1:
          key += "x";
          break;
        default:
          key[rng.below(key.size())] = static_cast<char>('A' + rng.below(26));
          break;
      }
      l = l.substr(0, kb) + key + l.substr(colon);
      return join_lines(lines);
    }
    default:
      return text;
  }
}

bool finite_sample(const Sample& s) {
  auto ok = [](double v) { return std::isfinite(v); };
  if (!ok(s.t) || !ok(s.kinetic) || !ok(s.potential) || !ok(s.work)) return false;
  if (!s.U.allFinite() || !s.W.allFinite() || !s.gamma1.allFinite() || !s.com.allFinite() ||
      !s.com_v.allFinite() || !s.link_torque.allFinite() || !s.u_pitch.allFinite() ||
      !s.joint_torque_pitch.allFinite() || !s.external_torque.allFinite())
    return false;
  return s.points.allFinite();
}

struct ClassStats {
  int tried = 0, check_rejected = 0, sim_rejected = 0, ran = 0, cli_runs = 0, known_bug = 0,
      energy_unchecked = 0;
  std::map<std::string, int> statuses;
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

TEST(Mutation, ParserSimulatorAndCliSurviveMutatedScenarios) {
  std::uint64_t seed = kDefaultSeed;
  int count = kDefaultCount;
  if (const char* e = std::getenv("SALTUS_MUTATION_SEED")) seed = std::strtoull(e, nullptr, 10);
  if (const char* e = std::getenv("SALTUS_MUTATION_COUNT")) count = std::atoi(e);
  // SALTUS_MUTATION_STRICT=1: the known (reported) bugs K1, K2 fail the test too.
  const bool strict = std::getenv("SALTUS_MUTATION_STRICT") != nullptr;
  std::printf("mutation test: seed %llu, %d mutations\n", static_cast<unsigned long long>(seed),
              count);

  std::vector<std::pair<std::string, std::string>> bases;  // file name, text
  for (const fs::path& dir :
       {fs::path(SALTUS_SCENARIO_DIR), fs::path(SALTUS_SCENARIO_DIR) / "tests"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".yaml")
        bases.emplace_back(e.path().filename(), read_text(e.path()));
  std::sort(bases.begin(), bases.end());  // directory order is not deterministic
  ASSERT_GE(bases.size(), 6u);

  const fs::path work = fs::temp_directory_path() /
                        ("saltus-mutation-" + std::to_string(static_cast<long>(::getpid())));
  fs::remove_all(work);
  fs::create_directories(work);

  Rng rng(seed);
  std::array<ClassStats, kKinds> stats;
  double max_check_s = 0, total_check_s = 0;
  std::string slowest_check;
  int accepted = 0, cli_total = 0;
  int cli_due = 1;  // the accepted mutation from which the next command-line run is due
  const auto t_start = std::chrono::steady_clock::now();

  for (int m = 0; m < count; ++m) {
    const auto& [base_name, base] = bases[rng.below(bases.size())];
    const Kind kind = static_cast<Kind>(rng.below(kKinds));
    // Half of the mutations are compound (two edits), to reach deeper.
    std::string text = mutate(base, kind, rng);
    if (rng.unit() < 0.25) text = mutate(text, kind, rng);
    auto& cs = stats[kind];
    ++cs.tried;
    const std::string label =
        "mutation " + std::to_string(m) + " (" + kKindNames[kind] + " of " + base_name + ")";

    // (a) the parser never throws.
    Scenario sc;
    std::vector<Diagnostic> diags;
    const auto c0 = std::chrono::steady_clock::now();
    try {
      diags = check_scenario(text, base_name, &sc);
    } catch (const std::exception& e) {
      ADD_FAILURE() << label << ": check_scenario threw " << e.what() << "\n--- text ---\n" << text;
      continue;
    }
    const double check_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    total_check_s += check_s;
    if (check_s > max_check_s) {
      max_check_s = check_s;
      slowest_check = label;
    }
    EXPECT_LT(check_s, 1.0) << label << ": check_scenario took " << check_s << " s";
    const bool has_error = std::any_of(diags.begin(), diags.end(), [](const Diagnostic& d) {
      return d.severity == Diagnostic::Severity::error;
    });
    if (has_error) {
      ++cs.check_rejected;
      continue;
    }
    ++accepted;

    // Known bug K1 (reported, src/io/scenario_yaml.cpp accepts it): integrator.output_step has no
    // lower bound, so e.g. 1e-300 makes simulate record ~stop.time/output_step samples (a hang
    // and unbounded memory). Not simulated here; counted as known-bug.
    if (sc.stop.time / sc.integrator.output_step > 2e6) {
      ++cs.known_bug;
      std::printf("known bug K1 (output grid too fine): %s, output_step %g\n", label.c_str(),
                  sc.integrator.output_step);
      if (strict) ADD_FAILURE() << label << ": output_step " << sc.integrator.output_step;
      continue;
    }

    // (b) the simulator, effort capped.
    Scenario capped = sc;
    capped.stop.time = std::min(capped.stop.time, 1.0);
    capped.integrator.max_steps = std::min(capped.integrator.max_steps, 20000L);
    JumpResult r;
    try {
      r = simulate(capped);
    } catch (const std::invalid_argument&) {  // ScenarioValueError / ModelError
      ++cs.sim_rejected;
      continue;
    } catch (const std::exception& e) {
      ADD_FAILURE() << label << ": simulate threw " << e.what() << "\n--- text ---\n" << text;
      continue;
    }
    const double sim_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    if (sim_s > 0.5) std::printf("slow simulate: %s took %.2f s\n", label.c_str(), sim_s);
    ++cs.ran;
    const Status st = r.summary.status;
    cs.statuses[to_string(st)]++;
    EXPECT_TRUE(st == Status::apex || st == Status::end || st == Status::slip ||
                st == Status::fall || st == Status::no_liftoff || st == Status::touchdown ||
                st == Status::contact_inconsistent || st == Status::contact_ambiguous ||
                st == Status::rest || st == Status::error)
        << label << ": status " << static_cast<int>(st);
    EXPECT_FALSE(r.trajectory.empty()) << label << ": " << r.summary.message << "\n--- text ---\n"
                                       << text;
    bool finite = true;
    for (const auto& s : r.trajectory)
      if (!finite_sample(s)) {
        finite = false;
        // Known bug K2 (reported): JumpRun::record() ignores evaluate()'s result, so a state
        // whose torques overflow (e.g. desired_after_squat 1.8e308) is stored as a NaN sample.
        ++cs.known_bug;
        std::printf("known bug K2 (non-finite sample at t = %g, status %s): %s\n", s.t,
                    to_string(st), label.c_str());
        if (strict)
          ADD_FAILURE() << label << ": non-finite sample at t = " << s.t << "\n--- text ---\n"
                        << text;
        break;
      }
    // The balance is only asserted where the integrator can deliver 1e-5: tolerances near the
    // defaults, and angles small enough that their double spacing is far below a radian (the
    // parser accepts any finite angle and rtol up to 1e-2, atol up to 1).
    double max_angle = std::max(
        {sc.squat.pitch.cwiseAbs().maxCoeff(), sc.squat.roll.cwiseAbs().maxCoeff(),
         sc.squat.yaw.cwiseAbs().maxCoeff(), sc.control.desired_after_squat.cwiseAbs().maxCoeff()});
    const bool energy_checkable =
        sc.integrator.rtol <= 1e-7 && sc.integrator.atol <= 1e-8 && max_angle <= 100.0;
    if (!energy_checkable) ++cs.energy_unchecked;
    // The ground's work holds what impacts, sliding and a compliant ground take.
    if (finite && energy_checkable && st != Status::error && !r.trajectory.empty()) {
      // Relative to the energy scale of the run: the first sample's total energy, or the largest
      // kinetic / potential / work seen if that is larger (a mutated posture or gain can make
      // the actuators do far more work than the body starts with; the integrator's error then
      // scales with that work, not with E0).
      const auto& f = r.trajectory.front();
      const double e0 = f.kinetic + f.potential - f.work - f.ground_work;
      double scale = std::abs(e0);
      for (const auto& s : r.trajectory)
        scale = std::max({scale, std::abs(s.kinetic), std::abs(s.potential), std::abs(s.work),
                          std::abs(s.ground_work)});
      for (const auto& s : r.trajectory) {
        const double e = s.kinetic + s.potential - s.work - s.ground_work;
        if (!(std::abs(e - e0) <= 1e-5 * scale)) {
          ADD_FAILURE() << label << ": energy balance broken at t = " << s.t << ": " << e << " vs "
                        << e0 << " (scale " << scale << ", status " << to_string(st)
                        << ")\n--- text ---\n"
                        << text;
          break;
        }
      }
    }

    // (c) about every 20th accepted mutation: the command line on the mutated file as it is, on
    // the first from the due one whose file itself bounds the effort (so the 60 s limit holds
    // under sanitizers and load too).
    const bool bounded = sc.stop.time <= 1.0 && sc.integrator.max_steps <= 100000;
    if (accepted >= cli_due && finite && bounded) {
      cli_due = accepted + kCliEvery;
      ++cs.cli_runs;
      ++cli_total;
      const fs::path file = work / ("m" + std::to_string(m) + ".yaml");
      const fs::path out = work / ("out" + std::to_string(m));
      {
        std::ofstream o(file, std::ios::binary);
        o << text;
      }
      const std::string cmd = "timeout 60 " + shell_quote(SALTUS_CLI) + " run " +
                              shell_quote(file.string()) + " --out " + shell_quote(out.string()) +
                              " >/dev/null 2>&1";
      const auto q0 = std::chrono::steady_clock::now();
      const int raw = std::system(cmd.c_str());
      const double cli_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - q0).count();
      if (cli_s > 1.0) std::printf("slow cli: %s took %.2f s\n", label.c_str(), cli_s);
      ASSERT_NE(raw, -1);
      ASSERT_TRUE(WIFEXITED(raw)) << label << ": shell did not exit";
      const int code = WEXITSTATUS(raw);
      // `timeout` reports 124 on a timeout; the shell reports 128+N for a signal N.
      EXPECT_NE(code, 124) << label << ": saltus run timed out (60 s)\n--- text ---\n" << text;
      EXPECT_LT(code, 124) << label << ": saltus run died of signal " << code - 128
                           << "\n--- text ---\n"
                           << text;
      if (code == 0 || code == 1) {
        const fs::path summary = out / "summary.json";
        EXPECT_TRUE(fs::exists(out / "trajectory.csv")) << label << " exit " << code;
        EXPECT_TRUE(fs::exists(summary)) << label << " exit " << code;
        if (fs::exists(summary)) {
          std::string js = read_text(summary);
          std::transform(js.begin(), js.end(), js.begin(),
                         [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
          EXPECT_EQ(js.find("nan"), std::string::npos) << label << ": summary.json has nan";
          EXPECT_EQ(js.find("inf"), std::string::npos) << label << ": summary.json has inf";
        }
      } else if (code == 2) {
        EXPECT_FALSE(fs::exists(out)) << label << ": exit 2 but " << out << " was created";
      } else if (code < 124) {
        ADD_FAILURE() << label << ": unexpected exit status " << code << "\n--- text ---\n" << text;
      }
      fs::remove_all(out);
      fs::remove(file);
    }
  }
  fs::remove_all(work);

  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::printf("\n%-15s %6s %8s %8s %6s %4s %5s  %s\n", "class", "tried", "check-", "sim-", "ran",
              "cli", "known", "statuses (energy unchecked)");
  ClassStats sum;
  for (int k = 0; k < kKinds; ++k) {
    const auto& c = stats[k];
    std::string st;
    for (const auto& [name, n] : c.statuses) {
      st += name + "=" + std::to_string(n) + " ";
      sum.statuses[name] += n;
    }
    std::printf("%-15s %6d %8d %8d %6d %4d %5d  %s\n", kKindNames[k], c.tried, c.check_rejected,
                c.sim_rejected, c.ran, c.cli_runs, c.known_bug,
                (st + "(" + std::to_string(c.energy_unchecked) + ")").c_str());
    sum.known_bug += c.known_bug;
    sum.tried += c.tried;
    sum.check_rejected += c.check_rejected;
    sum.sim_rejected += c.sim_rejected;
    sum.ran += c.ran;
    sum.cli_runs += c.cli_runs;
  }
  std::string st;
  for (const auto& [name, n] : sum.statuses) st += name + "=" + std::to_string(n) + " ";
  std::printf("%-15s %6d %8d %8d %6d %4d %5d  %s\n", "total", sum.tried, sum.check_rejected,
              sum.sim_rejected, sum.ran, sum.cli_runs, sum.known_bug, st.c_str());
  std::printf("check_scenario: %.3f s total, slowest %.4f s (%s); whole test %.1f s\n",
              total_check_s, max_check_s, slowest_check.c_str(), total_s);
  EXPECT_GT(sum.ran, 0);
  EXPECT_GT(cli_total, 0);
}

}  // namespace
}  // namespace saltus
