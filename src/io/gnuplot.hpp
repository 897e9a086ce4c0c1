#pragma once
// Running gnuplot for the figures (run_figures.cpp, sweep_figure.cpp): finding the executable,
// the temporary work directory that holds a script and its data, running a script and checking
// what it wrote, and writing script text (quoting, numbers, the palette). Errors are PlotError.

#include <filesystem>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace saltus::detail {

// ---------------------------------------------------------------------------
// The executable and its runs
// ---------------------------------------------------------------------------

/// The executable to run (PlotOptions::gnuplot: a name looked up on PATH, or a path), or
/// PlotError ("gnuplot not found: install it with ...") if there is none.
std::filesystem::path find_gnuplot(const std::filesystem::path& configured);

/// Runs `gnuplot script`, its stdout and stderr captured into files next to the script, then
/// checks that every one of `outputs` exists and is not empty. PlotError on failure, with
/// gnuplot's stderr or the output missing.
void run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script,
                 const std::vector<std::filesystem::path>& outputs);

/// This process's id as text: the tag of temporary names.
std::string process_tag();

// ---------------------------------------------------------------------------
// Temporary directories
// ---------------------------------------------------------------------------

/// Removes a directory tree on scope exit (best effort), unless released.
class TreeGuard {
 public:
  explicit TreeGuard(std::filesystem::path p) : p_(std::move(p)) {}
  ~TreeGuard();
  void release() { p_.clear(); }
  TreeGuard(const TreeGuard&) = delete;
  TreeGuard& operator=(const TreeGuard&) = delete;

 private:
  std::filesystem::path p_;
};

/// A fresh directory for one run of gnuplot (TMPDIR/saltus-plot-<pid>-<n>), removed with it.
class WorkDir {
 public:
  WorkDir();  ///< PlotError if it cannot be created
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
  TreeGuard guard_;
};

// ---------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------

/// The whole file; PlotError if it cannot be opened or read.
std::string read_text_file(const std::filesystem::path& p);
/// Creates or truncates p with `data`; PlotError if that fails.
void write_text_file(const std::filesystem::path& p, const std::string& data);

// ---------------------------------------------------------------------------
// Script text
// ---------------------------------------------------------------------------

/// A gnuplot single-quoted string literal (no escapes inside; ' doubles).
std::string gq(const std::string& s);
std::string gq(const std::filesystem::path& p);
/// A gnuplot double-quoted string literal (enhanced text; \n is a line break).
std::string dq(const std::string& s);
/// Text shown literally in a dq() string: enhanced text's control characters escaped.
std::string literal_text(const std::string& s);

/// v with `precision` significant digits, classic locale.
std::string num(double v, int precision = 10);
/// v with `decimals` decimals, classic locale.
std::string fixed(double v, int decimals);

/// Line colours: foot, leg, thigh, trunk, then more series (one a body of the largest model).
inline constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                           "#9467bd", "#8c564b", "#e377c2", "#17becf",
                                           "#bcbd22", "#7f7f7f", "#393b79", "#e7969c"};
inline constexpr int kColourCount = static_cast<int>(std::size(kColours));

}  // namespace saltus::detail
