#pragma once
/// Figures of a run: reads DIR/trajectory.csv and DIR/summary.json (as written by
/// write_run_outputs()) and renders PNG figures and an animated GIF into DIR/figures/ with
/// gnuplot (pngcairo and gif terminals).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace saltus {

/// Rendering the figures failed: gnuplot missing or failing (the message carries its stderr),
/// the run's data missing or malformed, or the figures directory could not be written.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlotOptions {
  /// The gnuplot executable: a name looked up on PATH, or a path (anything with a '/').
  std::filesystem::path gnuplot = "gnuplot";
};

/// The directory inside a run's directory that render_figures() fills.
inline constexpr const char* kFiguresDirName = "figures";

/// Renders the figures of the run in `run_dir` and returns their paths (inside
/// run_dir/figures/), in this order: contact_forces.png, pitch_angles.png, pitch_rates.png,
/// [roll_yaw.png,] cog.png, energy.png, joint_torques.png, [muscles.png,] stick_strip.png,
/// [frontal_strip.png,] jump.gif. roll_yaw.png and frontal_strip.png only for a run with
/// out-of-plane motion (any |roll_i| or |yaw_i| > 1e-6); muscles.png (each musculotendon's
/// excitation, activation, force, fibre length, velocity and power) only for a run with
/// musculotendons (summary.json's `musculotendons`, and their columns in trajectory.csv).
///
/// gnuplot is checked first: if it cannot be found, PlotError("gnuplot not found: install it
/// with `apt-get install gnuplot-nox`") is thrown before anything is read or written. Columns are
/// found by their header names. summary.json provides the event times (energise, the pulse's
/// end when `pulse_end_time` is a number, lift-off, apex), drawn as dashed lines on the time
/// axes with the pulse's span shaded, the pair names (`pair_names`) for the legends, and for a
/// model other than the paper's body its shape (`model`, see write_summary_json()): the bodies
/// (one panel each in the pitch figures, named in the legends), the joints, the points and the
/// stick figure's segments. Without `model` the run is of the paper's body (foot, leg, thigh,
/// trunk; PlotError if the trajectory's pitch columns are not its four); without summary.json
/// the events are taken from the phase column (no pulse end or apex then) and the pairs are
/// "pair k". Repeated times (a phase boundary or a pulse edge is sampled twice) are fine.
///
/// The key-frame strips and jump.gif draw every body as its segments: from its joint (the
/// contact point for the root) to its children's joints and to its named points, so that any
/// tree is drawn, arms included.
///
/// jump.gif shows one frame per 10 ms of simulated time (more if the samples are farther apart)
/// for 40 ms each, and says on every frame how much slower than real time it runs.
///
/// All or nothing: the figures are rendered into run_dir/figures.tmp-<pid>, checked (every
/// expected file exists and is non-empty), and only then renamed to run_dir/figures, replacing
/// an older one. On failure PlotError is thrown, the temporaries are removed and an older
/// run_dir/figures stays untouched; the run's data files are never modified.
std::vector<std::filesystem::path> render_figures(const std::filesystem::path& run_dir,
                                                  const PlotOptions& options = {});

/// A figure of a sweep over one or two keys, drawn from its sweep.csv (write_sweep_csv()).
struct SweepFigure {
  std::filesystem::path csv;           ///< sweep.csv
  std::vector<std::string> keys;       ///< the varied keys: 1 (a line plot) or 2 (a heat map)
  std::vector<std::string> key_units;  ///< per key; "" for none
  std::string metric;                  ///< a numeric column of the CSV
  std::string metric_unit;             ///< "" for none
  std::filesystem::path png;           ///< the figure to write
  bool sampled = false;                ///< the points are a sample (sweep --sample), not a grid
};

/// Renders figure.png: for one key the metric against it (a line with points), for two a heat
/// map of the metric (x: the second key, y: the first) in the viridis palette. The axes say
/// their units. A cell that is empty or not a number (a point without the metric: invalid,
/// failed) is left out: a gap in the line, a grey cell in the map. A sample's points are drawn
/// as points (no line; for two keys each point in its metric's colour, grey without one). Throws
/// PlotError if gnuplot is missing or fails, the CSV cannot be read or lacks a column, no point has
/// the metric, or there are not 1 or 2 keys. Atomic: a temporary next to figure.png, then renamed.
void render_sweep_figure(const SweepFigure& figure, const PlotOptions& options = {});

}  // namespace saltus
