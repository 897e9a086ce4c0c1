#pragma once
/// Parameter sweeps: a scenario file run over a cartesian grid of values of dotted YAML keys, or
/// over a sample of their ranges (a Sobol sequence or a Latin hypercube, saltus/jump/sampling.hpp).
///
/// Every point is made by editing the file's YAML tree (yaml-cpp): the node at the dotted
/// key (list elements by 0-based index) is set to the point's value, the tree is emitted as text
/// and checked with check_scenario(text, file + " [sweep point k]"), exactly as a file would be.
/// A point whose scenario has errors becomes a row with status "invalid" and the diagnostics; a
/// run that fails (Status::error, or an exception from simulate()) is a row with that status and
/// message. Nothing in a sweep aborts because of one point; but a key that no point could accept
/// (SweepKeyError) stops the sweep before any point runs.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/sampling.hpp"

namespace saltus {

/// A bad sweep specification: a malformed --vary spec, a key whose path does not exist in the
/// scenario file and cannot be created, an unreadable scenario file.
class SweepError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A --vary key that no grid point could accept, whatever its value: unknown (misspelt), not
/// allowed with the file's other keys (energise.width with an impulse), or holding a list, a
/// mapping or a choice rather than a number. diagnostics() holds the errors `saltus check`
/// gives for the key in the file; what() lists them, one to_string() per line.
class SweepKeyError : public SweepError {
 public:
  explicit SweepKeyError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const noexcept { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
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

/// One key's range for a sample: values low + (high - low) x for the design's x in [0, 1).
struct SweepRange {
  std::string key;
  double low = 0, high = 0;
};

/// Parses "KEY=LO:HI" (finite numbers, in either order; KEY as for parse_sweep_axis()). Throws
/// SweepError naming the problem.
SweepRange parse_sweep_range(const std::string& spec);

/// The values of the sample's points, one vector per point (a value per range, in range order),
/// in the design's order. Throws SweepError for no ranges or more than the design takes (a Sobol
/// sequence: kMaxSobolDimensions).
std::vector<std::vector<double>> sweep_sample_values(const std::vector<SweepRange>& ranges,
                                                     const Sampling& sampling);

/// One grid point's outcome. A value the run did not reach (no lift-off, no impulse) is absent,
/// and so is every value of a point that did not run (status "invalid", or an exception).
struct SweepRow {
  std::vector<double> values;  ///< one per axis, in axis order
  /// to_string(Status) of the run ("apex", "end", "slip", "fall", "no_liftoff", "error", ...),
  /// or "invalid" for a point whose scenario did not pass check_scenario().
  std::string status;
  std::string message;  ///< the run's message, the diagnostics, or the exception text
  std::optional<double> liftoff_time, apex_time;                     ///< s
  std::optional<double> foot_rise, com_apex;                         ///< m
  std::optional<double> peak_contact_force_x, peak_contact_force_z;  ///< N
  std::optional<double> flight_time;                                 ///< s
  std::optional<double> takeoff_rise;                                ///< m
  std::optional<double> jump_height;                                 ///< m
  std::optional<double> takeoff_velocity_z;  ///< CoG vertical velocity at lift-off, m/s
  std::optional<double> friction_max_ratio;  ///< largest |Gamma_h|/Gamma_z in contact
  std::optional<double> impulse_energy;      ///< J, impulse runs only
  bool operator==(const SweepRow&) const = default;
};

/// A numeric column of sweep.csv: its name, its unit ("" for a number without one) and the
/// row's value.
struct SweepColumn {
  const char* name;
  const char* unit;
  std::optional<double> SweepRow::*value;
};

/// The numeric columns of sweep.csv, in order: after the varied keys and `status`, before
/// `message`. The one list of the columns' names, for the writer and for readers.
inline constexpr SweepColumn kSweepColumns[] = {
    {"liftoff_time", "s", &SweepRow::liftoff_time},
    {"apex_time", "s", &SweepRow::apex_time},
    {"foot_rise", "m", &SweepRow::foot_rise},
    {"com_apex", "m", &SweepRow::com_apex},
    {"peak_contact_force_x", "N", &SweepRow::peak_contact_force_x},
    {"peak_contact_force_z", "N", &SweepRow::peak_contact_force_z},
    {"flight_time", "s", &SweepRow::flight_time},
    {"takeoff_rise", "m", &SweepRow::takeoff_rise},
    {"jump_height", "m", &SweepRow::jump_height},
    {"takeoff_velocity_z", "m/s", &SweepRow::takeoff_velocity_z},
    {"friction_max_ratio", "", &SweepRow::friction_max_ratio},
    {"impulse_energy", "J", &SweepRow::impulse_energy},
};

/// The header of sweep.csv: the varied keys, status, the kSweepColumns names, message.
std::vector<std::string> sweep_csv_header(const std::vector<std::string>& keys);

struct SweepResult {
  std::vector<std::string> keys;  ///< the varied keys, in axis order
  /// Grid order (cartesian product, first axis slowest), or the sample's order.
  std::vector<SweepRow> rows;
  std::optional<Sampling> sampling;  ///< the sample's design; none for a grid
  int threads = 1;                   ///< threads actually used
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

/// The same for `keys` set to `values` (one per key).
std::string sweep_point_yaml(const std::string& scenario_text, const std::vector<std::string>& keys,
                             const std::vector<double>& values);

/// Runs the grid on `threads` std::threads (<= 0: std::thread::hardware_concurrency()), each
/// point independent; rows come back in grid order whatever the thread count. `progress` (may be
/// empty) is called from the calling thread with (done, total): about ten times a second while
/// points finish, and with (total, total) at the end. Throws
/// SweepError for an unreadable file, a file that check_scenario() cannot parse (not UTF-8 YAML,
/// not one mapping, over 1 MiB), or a key path that cannot be set, and SweepKeyError for a key
/// no point could accept, all before any point runs; a point with scenario errors is a row,
/// never an exception. The file is parsed once per thread; each point sets its values
/// in its thread's tree and checks that, so its diagnostics give the file's lines.
SweepResult run_sweep(const std::string& scenario_file, const std::vector<SweepAxis>& axes,
                      int threads = 0,
                      std::function<void(std::size_t done, std::size_t total)> progress = {});

/// The same over the points of a sample of `ranges` (sweep_sample_values()), rows in the
/// sample's order; also throws SweepError where sweep_sample_values() does.
SweepResult run_sweep(const std::string& scenario_file, const std::vector<SweepRange>& ranges,
                      const Sampling& sampling, int threads = 0,
                      std::function<void(std::size_t done, std::size_t total)> progress = {});

/// A numeric column of sweep.csv (`saltus sweep --metric` takes any of them).
using SweepMetric = SweepColumn;

/// The numeric columns, kSweepColumns, as a range.
std::span<const SweepMetric> sweep_metrics();

/// The metric called `name`, or nullptr.
const SweepMetric* find_sweep_metric(const std::string& name);

/// Writes the rows as CSV (header sweep_csv_header(); message RFC 4180 quoted). Numbers with 10
/// significant digits (0, never -0); absent values are empty. Atomic: a temporary next to
/// `path`, then rename. Throws std::runtime_error on an I/O error (the temporary is removed).
void write_sweep_csv(const std::filesystem::path& path, const SweepResult& result);

}  // namespace saltus
