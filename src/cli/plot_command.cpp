// `saltus plot DIR`: render the figures of a run written by `saltus run`.
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.hpp"
#include "saltus/io/plot.hpp"

namespace saltus::cli {

int plot_command(const std::vector<std::string>& args) {
  if (args.size() != 1 || args[0].empty() || args[0].front() == '-') {
    const std::string what = args.empty()      ? "missing the run directory"
                             : args.size() > 1 ? "expected exactly one argument, the run directory"
                                               : "unknown option '" + args[0] + "'";
    throw UsageError(what);
  }
  const std::filesystem::path dir = args[0];
  std::error_code ec;
  if (!std::filesystem::is_regular_file(dir / "trajectory.csv", ec)) {
    std::fprintf(stderr,
                 "saltus plot: '%s' holds no run (no trajectory.csv); write one with "
                 "`saltus run SCENARIO.yaml --out %s`\n",
                 dir.string().c_str(), dir.string().c_str());
    return 2;
  }
  try {
    for (const std::filesystem::path& p : render_figures(dir)) std::printf("%s\n", p.c_str());
  } catch (const PlotError& e) {
    std::fprintf(stderr, "saltus plot: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace saltus::cli
