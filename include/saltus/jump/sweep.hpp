#pragma once
/// Parameter sweeps: a scenario file run over a cartesian grid of values of dotted YAML keys.
///
/// Every grid point is made by editing the file's YAML tree (yaml-cpp): the node at the dotted
/// key (list elements by 0-based index) is set to the point's value, the tree is emitted as text
/// and checked with check_scenario(text, file + " [sweep point k]"), exactly as a file would be.
/// A point whose scenario has errors becomes a row with status "invalid" and the diagnostics; a
/// run that fails (Status::error, or an exception from simulate()) is a row with that status and
/// message. Nothing in a sweep aborts because of one point.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace saltus {

/// A bad sweep specification: a malformed --vary spec, a key whose path does not exist in the
/// scenario file and cannot be created, an unreadable scenario file.
class SweepError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One axis of the grid: `count` values from `start` to `stop`, both included (count 1: start).
struct SweepAxis {
  std::string key;  ///< dotted path into the scenario YAML, e.g. energise.pitch_rates.0
  double start = 0, stop = 0;
  int count = 1;
};

/// Parses "KEY=START:STOP:COUNT" (COUNT an integer >= 1, START/STOP finite numbers, KEY a
/// non-empty dotted path without empty components). Throws SweepError naming the problem.
SweepAxis parse_sweep_axis(const std::string& spec);

/// The values of one axis: start + (stop - start) * i / (count - 1), the last exactly `stop`.
std::vector<double> sweep_values(const SweepAxis& axis);

/// One grid point's outcome.
struct SweepRow {
  std::vector<double> values;  ///< one per axis, in axis order
  /// to_string(Status) of the run ("apex", "end", "slip", "fall", "no_liftoff", "error"), or
  /// "invalid" for a point whose scenario did not pass check_scenario().
  std::string status;
  std::string message;  ///< the run's message, the diagnostics, or the exception text
  std::optional<double> liftoff_time, apex_time;
  double foot_rise = 0, com_apex = 0;
  double peak_contact_force_x = 0, peak_contact_force_z = 0;
  bool operator==(const SweepRow&) const = default;
};

struct SweepResult {
  std::vector<std::string> keys;  ///< the varied keys, in axis order
  std::vector<SweepRow> rows;     ///< grid order: cartesian product, first axis slowest
  int threads = 1;                ///< threads actually used
  /// Wall time of the workers: setting each point's values in the scenario's tree, checking it
  /// and running it (the file is read, parsed and checked once before).
  double seconds = 0;
  /// Runs per second over the whole grid (rows / seconds; invalid points count as rows).
  double runs_per_second() const { return seconds > 0 ? double(rows.size()) / seconds : 0.0; }
};

/// Number of grid points (product of the counts; 1 for no axes).
std::size_t sweep_size(const std::vector<SweepAxis>& axes);

/// The YAML text of grid point `index` (grid order) of `scenario_text`. Throws SweepError if a
/// key's path does not exist and cannot be created (a missing map key is created; a list index
/// past the end, or a path through a scalar, is an error), or if the text is not YAML.
std::string sweep_point_yaml(const std::string& scenario_text, const std::vector<SweepAxis>& axes,
                             std::size_t index);

/// Runs the grid on `threads` std::threads (<= 0: std::thread::hardware_concurrency()), each
/// point independent; rows come back in grid order whatever the thread count. `progress` (may be
/// empty) is called from the calling thread with (done, total): about ten times a second while
/// points finish, and with (total, total) at the end. Throws
/// SweepError for an unreadable file, a file that check_scenario() cannot parse (not UTF-8 YAML,
/// not one mapping, over 1 MiB), or a key path that cannot be set; a point with scenario errors
/// is a row, never an exception. The file is parsed once per thread; each point sets its values
/// in its thread's tree and checks that, so its diagnostics give the file's lines.
SweepResult run_sweep(const std::string& scenario_file, const std::vector<SweepAxis>& axes,
                      int threads = 0,
                      std::function<void(std::size_t done, std::size_t total)> progress = {});

/// A numeric column of sweep.csv.
struct SweepMetric {
  const char* name;
  const char* unit;  ///< "" for a number without unit
};

/// The numeric columns of sweep.csv after the varied keys and status, in order: the one list of
/// them, which the CSV's header and `saltus sweep --metric` read.
const std::vector<SweepMetric>& sweep_metrics();

/// The metric called `name`, or nullptr.
const SweepMetric* find_sweep_metric(const std::string& name);

/// Writes the rows as CSV: the varied keys, status, the sweep_metrics() (liftoff_time,
/// apex_time, foot_rise, com_apex, peak_contact_force_x, peak_contact_force_z), message (RFC 4180
/// quoted). Numbers with 10 significant digits; absent times are empty. Atomic: a temporary next to
/// `path`, then rename. Throws std::runtime_error on an I/O error (the temporary is removed).
void write_sweep_csv(const std::filesystem::path& path, const SweepResult& result);

}  // namespace saltus
