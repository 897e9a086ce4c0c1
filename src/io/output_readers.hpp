#pragma once
// Reading outputs back for the figures: a run's trajectory.csv and summary.json (as
// write_run_outputs() writes them) and a sweep's sweep.csv. Errors are PlotError, naming the
// file and, where there is one, the line.

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saltus/io/columns.hpp"

namespace saltus::detail {

/// The cell as a finite number ('+' allowed in front), or NaN (empty, text, non-finite).
double cell_number(std::string_view cell);

// ---------------------------------------------------------------------------
// trajectory.csv
// ---------------------------------------------------------------------------

/// trajectory.csv as columns of numbers (non-numeric cells are NaN and rejected when the column
/// is used), plus the phase column as text if there is one. Cells and names are trimmed of
/// spaces.
class Trajectory {
 public:
  explicit Trajectory(const std::filesystem::path& file);

  std::size_t rows() const { return lines_.size(); }
  bool has(const std::string& name) const { return index_.count(name) != 0; }
  const std::vector<std::string>& phase() const { return phase_; }

  /// The column `name`; PlotError if it is missing or holds a non-finite or non-numeric cell.
  const std::vector<double>& get(const std::string& name) const;

 private:
  std::filesystem::path file_;
  std::vector<std::string> names_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::vector<double>> values_;
  std::vector<std::string> phase_;
  std::vector<std::size_t> lines_;  ///< the file's line number of each row
};

// ---------------------------------------------------------------------------
// summary.json
// ---------------------------------------------------------------------------

/// An event drawn on the time axes.
struct Event {
  std::string name;
  double t;
};

/// What summary.json says about a run, for the figures (as written, not yet escaped).
struct RunInfo {
  std::string title;          ///< the scenario's name and "(status)"
  std::vector<Event> events;  ///< energise, pulse end, lift-off, apex, touchdown: those it has
  std::vector<std::string> pair_names;  ///< in the order of u_pitch_1..P; may be empty
  TrajectoryShape shape;                ///< the model's (its pairs left 0)
};

/// The title, event times, pair names and the model's shape (its `model`, or the paper's body
/// without one) from `dir`/summary.json; without one, the directory's name, the events of the
/// trajectory's phase column and the paper's body. PlotError if the trajectory does not hold
/// the shape's bodies.
RunInfo read_run_info(const std::filesystem::path& dir, const Trajectory& tr);

// ---------------------------------------------------------------------------
// sweep.csv
// ---------------------------------------------------------------------------

/// An RFC 4180 CSV file as rows of cells (quoted cells unquoted; a quoted cell may hold commas,
/// quotes and line breaks).
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file);

}  // namespace saltus::detail
