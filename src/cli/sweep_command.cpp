// saltus sweep: a scenario run over a grid of values of dotted YAML keys, or over a sample of
// their ranges.
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.hpp"
#include "saltus/io/plot.hpp"
#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/sweep.hpp"

namespace saltus::cli {
namespace {

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// DIR/METRIC.png: the metric against the key, or a map over the two keys (a heat map of a
/// grid, the points of a sample coloured). The keys' units are those of the scenario's values at
/// the first point. A figure that cannot be drawn is a message, not a failure of the sweep.
bool write_sweep_figure(const std::filesystem::path& dir, const std::string& file,
                        const SweepResult& result, const SweepMetric& metric) {
  SweepFigure f;
  f.csv = dir / "sweep.csv";
  f.metric = metric.name;
  f.metric_unit = metric.unit;
  f.png = dir / (f.metric + ".png");
  f.sampled = result.sampling.has_value();
  std::map<std::string, std::string> units;
  try {
    if (!result.rows.empty())
      units = scenario_units(sweep_point_yaml(read_text(file), result.keys, result.rows[0].values));
  } catch (const SweepError&) {  // the run has set these keys already: not expected
  }
  for (const std::string& key : result.keys) {
    f.keys.push_back(key);
    const auto it = units.find(key);
    f.key_units.push_back(it == units.end() ? "" : it->second);
  }
  try {
    render_sweep_figure(f);
  } catch (const PlotError& e) {
    std::fprintf(stderr, "saltus sweep: %s; %s not drawn\n", e.what(), f.png.c_str());
    return false;
  }
  std::printf("wrote %s\n", f.png.c_str());
  return true;
}

/// The metric called `name`; a usage error naming the metrics if there is none.
const SweepMetric& metric_named(const std::string& name) {
  if (const SweepMetric* m = find_sweep_metric(name)) return *m;
  std::string names;
  for (const SweepMetric& m : sweep_metrics())
    names += std::string(names.empty() ? "" : ", ") + m.name;
  throw UsageError("--metric '" + name + "' is not a numeric column of sweep.csv (" + names + ")");
}

}  // namespace

int sweep_command(const std::vector<std::string>& args) {
  const Args a = parse_args(args, {{"--vary", true},
                                   {"--out", true},
                                   {"--threads", true},
                                   {"--metric", true},
                                   {"--sample", true},
                                   {"--seed", true}});
  if (a.positional.empty()) throw UsageError("missing SCENARIO.yaml");
  if (a.positional.size() > 1) throw UsageError("one scenario file only");
  const std::string& file = a.positional.front();

  // A grid (--vary KEY=START:STOP:COUNT) or, with --sample, a sample of ranges (KEY=LO:HI).
  std::optional<Sampling> sampling;
  if (a.has("--sample")) {
    try {
      sampling = parse_sampling(a.value("--sample"));
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  if (a.has("--seed")) {
    if (!sampling) throw UsageError("--seed needs --sample (a grid has no random numbers)");
    const std::string v = a.value("--seed");
    std::uint64_t seed = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), seed);
    if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size())
      throw UsageError("--seed must be an integer in [0, 2^64 - 1] (got '" + v + "')");
    sampling->seed = seed;
  }
  std::vector<SweepAxis> axes;
  std::vector<SweepRange> ranges;
  std::vector<std::string> keys;
  for (const std::string& spec : a.values("--vary")) {
    try {
      if (sampling) {
        ranges.push_back(parse_sweep_range(spec));
        keys.push_back(ranges.back().key);
      } else {
        axes.push_back(parse_sweep_axis(spec));
        keys.push_back(axes.back().key);
      }
    } catch (const SweepError& e) {
      throw UsageError(e.what());
    }
  }
  const std::string out = a.value("--out");
  const SweepMetric* metric =
      a.has("--metric") ? &metric_named(a.value("--metric")) : find_sweep_metric("foot_rise");
  int threads = 0;
  if (a.has("--threads")) {
    const std::string v = a.value("--threads");
    char* end = nullptr;
    errno = 0;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno != 0 || n < 1 || n > 1024)
      throw UsageError("--threads must be an integer in [1, 1024] (got '" + v + "')");
    threads = static_cast<int>(n);
  }
  if (keys.empty())
    throw UsageError(sampling ? "missing --vary KEY=LO:HI" : "missing --vary KEY=START:STOP:COUNT");
  if (out.empty()) throw UsageError("missing --out DIR");
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (keys[i] == keys[j]) throw UsageError("--vary " + keys[i] + " given twice");
  if (sampling && sampling->design == SamplingDesign::sobol &&
      static_cast<int>(keys.size()) > kMaxSobolDimensions)
    throw UsageError("--sample sobol takes at most " + std::to_string(kMaxSobolDimensions) +
                     " keys (got " + std::to_string(keys.size()) + ")");

  // The file itself must be clean: its diagnostics go to stderr, nothing is written.
  {
    const auto diags = check_scenario_file(file);
    bool error = false;
    for (const auto& d : diags) {
      if (d.severity != Diagnostic::Severity::error) continue;
      std::fprintf(stderr, "%s\n", to_string(d).c_str());
      error = true;
    }
    if (error) return 2;
  }

  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto progress = [&](std::size_t done, std::size_t total) {
    if (!tty) return;
    const int width = 40;
    const int filled = static_cast<int>(width * done / (total ? total : 1));
    std::fprintf(stderr, "\r[%s%s] %zu/%zu", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), done, total);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  };

  SweepResult result;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    result = sampling ? run_sweep(file, ranges, *sampling, threads, progress)
                      : run_sweep(file, axes, threads, progress);
  } catch (const SweepKeyError& e) {
    throw UsageError(e.what());  // a key no point could take: nothing has run
  } catch (const SweepError& e) {
    std::fprintf(stderr, "saltus sweep: %s\n", e.what());
    return 2;
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "saltus sweep: cannot create '%s': %s\n", out.c_str(),
                 ec.message().c_str());
    return 1;
  }
  const auto csv = std::filesystem::path(out) / "sweep.csv";
  write_sweep_csv(csv, result);

  std::size_t invalid = 0, failed = 0;
  for (const auto& r : result.rows) {
    invalid += r.status == "invalid";
    failed += r.status == "error";
  }
  std::printf("wrote %s: %zu point%s (%zu invalid, %zu failed)", csv.c_str(), result.rows.size(),
              result.rows.size() == 1 ? "" : "s", invalid, failed);
  if (sampling) {
    std::printf(", sampled by %s", to_string(sampling->design));
    if (sampling->seed)
      std::printf(", seed %llu", static_cast<unsigned long long>(*sampling->seed));
  }
  std::printf("\n");
  if (keys.size() <= 2) write_sweep_figure(out, file, result, *metric);
  std::printf(
      "throughput: %.1f runs/s on %d thread%s (%.3f s setting, checking and running the "
      "points; %.3f s in all)\n",
      result.runs_per_second(), result.threads, result.threads == 1 ? "" : "s", result.seconds,
      total_s);
  return 0;
}

}  // namespace saltus::cli
