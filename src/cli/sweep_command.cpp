// saltus sweep: a scenario run over a grid of values of dotted YAML keys.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.hpp"
#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/sweep.hpp"

namespace saltus::cli {
namespace {

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string gp_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// DIR/foot_rise.png: foot rise over the two keys (x: second axis, y: first axis).
bool write_heat_map(const std::filesystem::path& dir, const SweepResult& r,
                    const std::vector<SweepAxis>& axes) {
  if (!gnuplot_available()) {
    std::fprintf(stderr,
                 "saltus sweep: gnuplot not found, %s not drawn "
                 "(install it with `apt-get install gnuplot-nox`)\n",
                 (dir / "foot_rise.png").c_str());
    return false;
  }
  const auto pid = std::to_string(::getpid());
  const auto data = dir / ("foot_rise.dat.tmp-" + pid);
  const auto script = dir / ("foot_rise.gp.tmp-" + pid);
  const auto png_tmp = dir / ("foot_rise.png.tmp-" + pid);
  const auto png = dir / "foot_rise.png";
  {
    std::ofstream d(data);
    const std::size_t n2 = static_cast<std::size_t>(axes[1].count);
    for (std::size_t k = 0; k < r.rows.size(); ++k) {
      const auto& row = r.rows[k];
      const bool ok = row.status != "invalid" && row.status != "error";
      d << row.values[1] << ' ' << row.values[0] << ' ';
      if (ok && row.foot_rise)
        d << *row.foot_rise;
      else
        d << "NaN";
      d << '\n';
      if ((k + 1) % n2 == 0) d << '\n';
    }
  }
  {
    std::ofstream g(script);
    g << "set terminal pngcairo noenhanced size 900,700\n"
      << "set output " << gp_quote(png_tmp.string()) << "\n"
      << "set title 'foot rise (m)'\n"
      << "set xlabel " << gp_quote(axes[1].key) << "\n"
      << "set ylabel " << gp_quote(axes[0].key) << "\n"
      << "set cblabel 'foot rise (m)'\n"
      << "set view map\nset palette rgbformulae 33,13,10\n"
      << "set datafile missing 'NaN'\n"
      << "set autoscale fix\n";
    if (axes[0].count > 1 && axes[1].count > 1)
      g << "plot " << gp_quote(data.string()) << " using 1:2:3 with image notitle\n";
    else
      g << "set pm3d map\nsplot " << gp_quote(data.string()) << " using 1:2:3 with pm3d notitle\n";
  }
  const std::string cmd = "gnuplot " + gp_quote(script.string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  std::filesystem::remove(data, ec);
  std::filesystem::remove(script, ec);
  if (rc != 0 || !std::filesystem::exists(png_tmp) ||
      std::filesystem::file_size(png_tmp, ec) == 0) {
    std::filesystem::remove(png_tmp, ec);
    std::fprintf(stderr, "saltus sweep: gnuplot failed, %s not drawn\n", png.c_str());
    return false;
  }
  std::filesystem::rename(png_tmp, png, ec);
  if (ec) {
    std::filesystem::remove(png_tmp, ec);
    return false;
  }
  return true;
}

}  // namespace

int sweep_command(const std::vector<std::string>& args) {
  const Args a = parse_args(args, {{"--vary", true}, {"--out", true}, {"--threads", true}});
  if (a.positional.empty()) throw UsageError("missing SCENARIO.yaml");
  if (a.positional.size() > 1) throw UsageError("one scenario file only");
  const std::string& file = a.positional.front();
  std::vector<SweepAxis> axes;
  for (const std::string& spec : a.values("--vary")) {
    try {
      axes.push_back(parse_sweep_axis(spec));
    } catch (const SweepError& e) {
      throw UsageError(e.what());
    }
  }
  const std::string out = a.value("--out");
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
  if (axes.empty()) throw UsageError("missing --vary KEY=START:STOP:COUNT");
  if (out.empty()) throw UsageError("missing --out DIR");
  for (std::size_t i = 0; i < axes.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (axes[i].key == axes[j].key) throw UsageError("--vary " + axes[i].key + " given twice");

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
    result = run_sweep(file, axes, threads, progress);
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
  std::printf("wrote %s: %zu point%s (%zu invalid, %zu failed)\n", csv.c_str(), result.rows.size(),
              result.rows.size() == 1 ? "" : "s", invalid, failed);
  if (axes.size() == 2 && write_heat_map(out, result, axes))
    std::printf("wrote %s\n", (std::filesystem::path(out) / "foot_rise.png").c_str());
  std::printf(
      "throughput: %.1f runs/s on %d thread%s (%.3f s setting, checking and running the "
      "points; %.3f s in all)\n",
      result.runs_per_second(), result.threads, result.threads == 1 ? "" : "s", result.seconds,
      total_s);
  return 0;
}

}  // namespace saltus::cli
