// The figure of a sweep (render_sweep_figure(), saltus/io/plot.hpp): a line plot of a metric
// over one key or a heat map over two, drawn from sweep.csv.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "gnuplot.hpp"
#include "output_readers.hpp"
#include "saltus/io/plot.hpp"

namespace saltus {

namespace fs = std::filesystem;

namespace {

using namespace detail;

/// The viridis palette, sampled at 0, 0.1, ..., 1.
constexpr const char* kViridis =
    "set palette defined (0 '#440154', 1 '#482475', 2 '#414487', 3 '#355f8d', 4 '#2a788e', "
    "5 '#21918c', 6 '#22a884', 7 '#44bf70', 8 '#7ad151', 9 '#bddf26', 10 '#fde725')\n";

/// "name (unit)", or the name alone.
std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " (" + unit + ")";
}

/// The columns of the figure's keys then its metric, as numbers (NaN where a cell is empty).
std::vector<std::vector<double>> sweep_columns(const SweepFigure& f) {
  const auto rows = read_csv(f.csv);
  if (rows.empty()) throw PlotError(f.csv.string() + ": empty file (no header)");
  std::vector<std::string> names = f.keys;
  names.push_back(f.metric);
  std::vector<std::vector<double>> cols;
  for (const std::string& name : names) {
    const auto at = std::find(rows[0].begin(), rows[0].end(), name);
    if (at == rows[0].end()) throw PlotError(f.csv.string() + ": no column '" + name + "'");
    const auto k = static_cast<std::size_t>(at - rows[0].begin());
    std::vector<double> col;
    for (std::size_t r = 1; r < rows.size(); ++r)
      col.push_back(k < rows[r].size() ? cell_number(rows[r][k]) : std::nan(""));
    cols.push_back(std::move(col));
  }
  return cols;
}

/// The start of a sweep figure's script: the terminal, writing `output`, and the grid.
std::string figure_start(const fs::path& output) {
  return "set terminal pngcairo noenhanced size 900,700 font 'DejaVu Sans,11'\nset output " +
         gq(output) + "\nset grid lc rgb '#dddddd'\n";
}

/// The data files and the script of a sample's figure, writing `output`: the points with the
/// metric in `data`, for two keys those without it in `missing`.
void sample_script(const SweepFigure& f, const std::vector<std::vector<double>>& cols,
                   const fs::path& data, const fs::path& missing, const fs::path& script,
                   const fs::path& output) {
  std::ostringstream d, m;
  for (std::ostringstream* s : {&d, &m}) {
    s->imbue(std::locale::classic());
    *s << std::setprecision(10);
  }
  const std::size_t metric = f.keys.size();
  std::size_t without = 0;
  for (std::size_t r = 0; r < cols[0].size(); ++r) {
    const bool has = std::isfinite(cols[metric][r]);
    if (f.keys.size() == 1) {
      if (has) d << cols[0][r] << ' ' << cols[1][r] << '\n';
    } else if (has) {
      d << cols[1][r] << ' ' << cols[0][r] << ' ' << cols[2][r] << '\n';
    } else {
      m << cols[1][r] << ' ' << cols[0][r] << '\n';
      ++without;
    }
  }
  write_text_file(data, d.str());
  write_text_file(missing, m.str());

  const std::string name = with_unit(f.metric, f.metric_unit);
  std::ostringstream g;
  g << figure_start(output);
  if (f.keys.size() == 1) {
    g << "set title " << gq(name + " against " + f.keys[0] + " (a sample)") << "\n"
      << "set xlabel " << gq(with_unit(f.keys[0], f.key_units[0])) << "\n"
      << "set ylabel " << gq(name) << "\n"
      << "plot " << gq(data) << " using 1:2 with points pt 7 ps 0.9 lc rgb '" << kColours[0]
      << "' notitle\n";
  } else {
    g << "set title "
      << gq(name + " over " + f.keys[0] + " and " + f.keys[1] + " (a sample" +
            (without ? "; grey: no value)" : ")"))
      << "\n"
      << "set xlabel " << gq(with_unit(f.keys[1], f.key_units[1])) << "\n"
      << "set ylabel " << gq(with_unit(f.keys[0], f.key_units[0])) << "\n"
      << "set cblabel " << gq(name) << "\n"
      << kViridis << "plot " << gq(data) << " using 1:2:3 with points pt 7 ps 1.2 palette notitle";
    if (without)
      g << ", " << gq(missing) << " using 1:2 with points pt 6 ps 1.2 lc rgb '#a0a0a0' notitle";
    g << "\n";
  }
  g << "set output\n";
  write_text_file(script, g.str());
}

/// The data file and the script of a sweep figure, writing `output`.
void sweep_script(const SweepFigure& f, const std::vector<std::vector<double>>& cols,
                  const fs::path& data, const fs::path& script, const fs::path& output) {
  std::ostringstream d;
  d.imbue(std::locale::classic());
  d << std::setprecision(10);
  const std::size_t n = cols[0].size();
  for (std::size_t r = 0; r < n; ++r) {
    // Two keys: x is the second key, y the first; a blank line after each value of the first.
    if (f.keys.size() == 2) {
      if (r > 0 && cols[0][r] != cols[0][r - 1]) d << '\n';
      d << cols[1][r] << ' ' << cols[0][r] << ' ' << cols[2][r] << '\n';
    } else {
      d << cols[0][r] << ' ' << cols[1][r] << '\n';
    }
  }
  write_text_file(data, d.str());

  const std::string metric = with_unit(f.metric, f.metric_unit);
  std::ostringstream g;
  g << figure_start(output);
  if (f.keys.size() == 1) {
    g << "set title " << gq(metric + " against " + f.keys[0]) << "\n"
      << "set xlabel " << gq(with_unit(f.keys[0], f.key_units[0])) << "\n"
      << "set ylabel " << gq(metric) << "\n"
      << "plot " << gq(data) << " using 1:2 with linespoints lw 1.5 pt 7 ps 0.8 lc rgb '"
      << kColours[0] << "' notitle\n";
  } else {
    const bool grid = n > 1 && cols[0].front() != cols[0].back() && cols[1][0] != cols[1][1];
    // Points without a value show the grey background.
    const bool gaps =
        std::any_of(cols[2].begin(), cols[2].end(), [](double v) { return std::isnan(v); });
    g << "set title "
      << gq(metric + " over " + f.keys[0] + " and " + f.keys[1] +
            (gaps ? "  (grey: no value)" : ""))
      << "\n"
      << "set object 1 rect from graph 0, graph 0 to graph 1, graph 1 behind fc rgb '#c8c8c8' "
         "fs solid noborder\n"
      << "set xlabel " << gq(with_unit(f.keys[1], f.key_units[1])) << "\n"
      << "set ylabel " << gq(with_unit(f.keys[0], f.key_units[0])) << "\n"
      << "set cblabel " << gq(metric) << "\n"
      << kViridis << "set autoscale fix\n";
    // An image needs a grid of at least 2 x 2; a single row or column is a pm3d map.
    if (grid)
      g << "plot " << gq(data) << " using 1:2:3 with image notitle\n";
    else
      g << "set view map\nsplot " << gq(data) << " using 1:2:3 with pm3d notitle\n";
  }
  g << "set output\n";
  write_text_file(script, g.str());
}

}  // namespace

void render_sweep_figure(const SweepFigure& figure, const PlotOptions& options) {
  const fs::path gnuplot = find_gnuplot(options.gnuplot);
  if (figure.keys.empty() || figure.keys.size() > 2 ||
      figure.key_units.size() != figure.keys.size())
    throw PlotError("a sweep figure needs one or two keys, each with its unit");
  const std::vector<std::vector<double>> cols = sweep_columns(figure);
  if (std::none_of(cols.back().begin(), cols.back().end(),
                   [](double v) { return std::isfinite(v); }))
    throw PlotError(figure.csv.string() + ": no point has a value of " + figure.metric);

  // Rendered next to figure.png, then renamed over it.
  const WorkDir work;
  fs::path tmp = figure.png;
  tmp += ".tmp-" + process_tag();
  if (figure.sampled)
    sample_script(figure, cols, work / "sweep.dat", work / "missing.dat", work / "sweep.gp", tmp);
  else
    sweep_script(figure, cols, work / "sweep.dat", work / "sweep.gp", tmp);
  std::error_code ec;
  try {
    run_gnuplot(gnuplot, work / "sweep.gp", {tmp});
  } catch (const PlotError&) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, figure.png, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw PlotError("cannot rename '" + tmp.string() + "' to '" + figure.png.string() +
                    "': " + ec.message());
  }
}

}  // namespace saltus
