#include "saltus/io/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <locale>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>

#include "saltus/jump/result.hpp"

extern char** environ;

namespace saltus {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGnuplotMissing =
    "gnuplot not found: install it with `apt-get install gnuplot-nox`";

// ---------------------------------------------------------------------------
// Finding gnuplot
// ---------------------------------------------------------------------------

bool is_executable_file(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

/// The executable to run, or PlotError if there is none.
fs::path find_gnuplot(const fs::path& configured) {
  const std::string name = configured.string();
  if (name.empty()) throw PlotError(kGnuplotMissing);
  if (name.find('/') != std::string::npos) {
    if (is_executable_file(configured)) return configured;
    throw PlotError(std::string(kGnuplotMissing) + " (no executable '" + name + "')");
  }
  const char* path_env = std::getenv("PATH");
  const std::string path = path_env ? path_env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find(':', begin);
    if (end == std::string::npos) end = path.size();
    const std::string dir = path.substr(begin, end - begin);
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (is_executable_file(candidate)) return candidate;
    begin = end + 1;
  }
  throw PlotError(std::string(kGnuplotMissing) + " ('" + name + "' is not on PATH)");
}

// ---------------------------------------------------------------------------
// Reading the run
// ---------------------------------------------------------------------------

std::string read_text_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw PlotError("cannot open '" + p.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw PlotError("cannot read '" + p.string() + "'");
  return std::move(s).str();
}

/// trajectory.csv as columns of numbers (non-numeric cells are NaN and rejected when the column
/// is used), plus the phase column as text if there is one.
class Trajectory {
 public:
  explicit Trajectory(const fs::path& file) : file_(file) {
    const std::string text = read_text_file(file);
    std::size_t pos = 0;
    std::size_t line_no = 0;
    bool header_done = false;
    while (pos < text.size()) {
      std::size_t eol = text.find('\n', pos);
      if (eol == std::string::npos) eol = text.size();
      std::string_view line(text.data() + pos, eol - pos);
      pos = eol + 1;
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.empty()) continue;
      std::vector<std::string_view> cells;
      std::size_t b = 0;
      while (true) {
        const std::size_t c = line.find(',', b);
        cells.push_back(line.substr(b, c == std::string_view::npos ? line.size() - b : c - b));
        if (c == std::string_view::npos) break;
        b = c + 1;
      }
      if (!header_done) {
        for (std::string_view cell : cells) {
          while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
          while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
          index_.emplace(std::string(cell), names_.size());
          names_.emplace_back(cell);
        }
        values_.resize(names_.size());
        header_done = true;
        continue;
      }
      if (cells.size() != names_.size()) {
        throw PlotError(file_.string() + ":" + std::to_string(line_no) + ": " +
                        std::to_string(cells.size()) + " cells, the header has " +
                        std::to_string(names_.size()));
      }
      lines_.push_back(line_no);
      for (std::size_t k = 0; k < cells.size(); ++k) {
        std::string_view cell = cells[k];
        while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
        while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
        double v = std::nan("");
        const char* first = cell.data();
        const char* last = cell.data() + cell.size();
        if (!cell.empty() && *first == '+') ++first;
        const auto r = std::from_chars(first, last, v);
        if (r.ec != std::errc() || r.ptr != last) v = std::nan("");
        values_[k].push_back(v);
        if (names_[k] == "phase") phase_.emplace_back(cell);
      }
    }
    if (!header_done) throw PlotError(file_.string() + ": empty file (no header)");
    if (rows() == 0) throw PlotError(file_.string() + ": no data rows");
  }

  std::size_t rows() const { return lines_.size(); }
  bool has(const std::string& name) const { return index_.count(name) != 0; }
  const std::vector<std::string>& phase() const { return phase_; }

  /// The column `name`; PlotError if it is missing or holds a non-finite or non-numeric cell.
  const std::vector<double>& get(const std::string& name) const {
    const auto it = index_.find(name);
    if (it == index_.end()) throw PlotError(file_.string() + ": no column '" + name + "'");
    const std::vector<double>& v = values_[it->second];
    for (std::size_t r = 0; r < v.size(); ++r) {
      if (!std::isfinite(v[r])) {
        throw PlotError(file_.string() + ":" + std::to_string(lines_[r]) + ": column '" + name +
                        "' is not a finite number");
      }
    }
    return v;
  }

 private:
  fs::path file_;
  std::vector<std::string> names_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::vector<double>> values_;
  std::vector<std::string> phase_;
  std::vector<std::size_t> lines_;
};

/// The top-level members of summary.json that are numbers, null or strings; nested objects and
/// arrays are skipped. A deliberately small reader: enough for write_summary_json()'s output.
class SummaryReader {
 public:
  SummaryReader(std::string text, std::string file) : s_(std::move(text)), file_(std::move(file)) {
    ws();
    expect('{');
    ws();
    if (peek() == '}') return;
    while (true) {
      ws();
      const std::string key = string();
      ws();
      expect(':');
      ws();
      const char c = peek();
      if (c == '"') {
        strings_[key] = string();
      } else if (c == 'n') {
        literal("null");
        numbers_[key] = std::nullopt;
      } else if (c == '-' || (c >= '0' && c <= '9')) {
        numbers_[key] = number();
      } else if (c == '[') {
        if (auto list = string_list()) string_lists_[key] = std::move(*list);
      } else {
        skip_value(0);
      }
      ws();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      expect('}');
      break;
    }
  }

  /// The member's number; nullopt for null or absent.
  std::optional<double> number(const std::string& key) const {
    const auto it = numbers_.find(key);
    return it == numbers_.end() ? std::nullopt : it->second;
  }
  std::string text(const std::string& key) const {
    const auto it = strings_.find(key);
    return it == strings_.end() ? std::string() : it->second;
  }
  /// The member's strings if it is an array of strings; empty otherwise.
  std::vector<std::string> texts(const std::string& key) const {
    const auto it = string_lists_.find(key);
    return it == string_lists_.end() ? std::vector<std::string>() : it->second;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw PlotError(file_ + ": malformed JSON at byte " + std::to_string(i_) + ": " + what);
  }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t'))
      ++i_;
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  void literal(std::string_view word) {
    if (s_.compare(i_, word.size(), word) != 0) fail("expected " + std::string(word));
    i_ += word.size();
  }
  std::string string() {
    expect('"');
    std::string out;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return out;
      if (c == '\\') {
        if (i_ >= s_.size()) fail("unterminated string");
        const char e = s_[i_++];
        switch (e) {
          case 'n':
            out += '\n';
            break;
          case 't':
            out += '\t';
            break;
          case 'r':
            out += '\r';
            break;
          case 'b':
            out += '\b';
            break;
          case 'f':
            out += '\f';
            break;
          case 'u':  // keep it simple: non-ASCII escapes become '?'
            if (i_ + 4 > s_.size()) fail("bad \\u escape");
            i_ += 4;
            out += '?';
            break;
          default:
            out += e;
        }
      } else {
        out += c;
      }
    }
  }
  double number() {
    const char* first = s_.data() + i_;
    const char* last = s_.data() + s_.size();
    double v = 0;
    const auto r = std::from_chars(first, last, v);
    if (r.ec != std::errc()) fail("bad number");
    i_ += static_cast<std::size_t>(r.ptr - first);
    return v;
  }
  /// An array; its strings, or nullopt if an element is not a string.
  std::optional<std::vector<std::string>> string_list() {
    expect('[');
    std::vector<std::string> out;
    bool strings = true;
    ws();
    if (peek() == ']') {
      ++i_;
      return out;
    }
    while (true) {
      ws();
      if (peek() == '"') {
        out.push_back(string());
      } else {
        skip_value(1);
        strings = false;
      }
      ws();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      expect(']');
      break;
    }
    if (!strings) return std::nullopt;
    return out;
  }
  void skip_value(int depth) {
    if (depth > 64) fail("nested too deeply");
    ws();
    const char c = peek();
    if (c == '"') {
      string();
    } else if (c == '{' || c == '[') {
      const char close = c == '{' ? '}' : ']';
      ++i_;
      ws();
      if (peek() == close) {
        ++i_;
        return;
      }
      while (true) {
        ws();
        if (c == '{') {
          string();
          ws();
          expect(':');
        }
        skip_value(depth + 1);
        ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect(close);
        return;
      }
    } else if (c == 't') {
      literal("true");
    } else if (c == 'f') {
      literal("false");
    } else if (c == 'n') {
      literal("null");
    } else {
      number();
    }
  }

  std::string s_;
  std::string file_;
  std::size_t i_ = 0;
  std::map<std::string, std::optional<double>> numbers_;
  std::map<std::string, std::string> strings_;
  std::map<std::string, std::vector<std::string>> string_lists_;
};

// ---------------------------------------------------------------------------
// Script helpers
// ---------------------------------------------------------------------------

/// A gnuplot single-quoted string literal (no escapes inside; ' doubles).
std::string gq(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}
std::string gq(const fs::path& p) { return gq(p.string()); }

/// A gnuplot double-quoted string literal (enhanced text; \n is a line break).
std::string dq(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// Text shown literally in a dq() string: enhanced text's control characters escaped.
std::string literal_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::strchr("^_@&~{}", c) != nullptr) out += '\\';
    out += c;
  }
  return out;
}

std::string num(double v, int precision = 10) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(precision) << v;
  return s.str();
}

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

/// Colours: foot, leg, thigh, trunk, then more series.
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#17becf"};

/// Relative rounding of the numbers in trajectory.csv (10 significant digits).
constexpr double kCsvResolution = 1e-9;

/// The GIF: each frame shows for kGifDelay hundredths of a second, and the frames are
/// kGifFrameStep of simulated time apart (or more, see frame_step()): 4x slower than real time.
constexpr int kGifDelay = 4;
constexpr double kGifFrameStep = 0.01;

/// The four bodies, foot to trunk.
const char* const kBodies[4] = {"foot", "leg", "thigh", "trunk"};

struct Event {
  std::string name;
  double t;
};

/// What summary.json says about a run, for the figures.
struct RunInfo {
  std::string title;
  std::vector<Event> events;
  std::vector<std::string> pair_names;  ///< in the order of u_pitch_1..P; may be empty
};

struct KeyFrame {
  std::string name;
  std::size_t row;
};

/// A data file of whitespace-separated columns; col(name) is its 1-based gnuplot column.
class DataFile {
 public:
  void add(std::string name, std::vector<double> values) {
    names_.push_back(std::move(name));
    cols_.push_back(std::move(values));
  }
  int col(const std::string& name) const {
    for (std::size_t k = 0; k < names_.size(); ++k)
      if (names_[k] == name) return static_cast<int>(k) + 1;
    throw std::logic_error("plot: internal: no data column " + name);
  }
  void write(const fs::path& p) const {
    std::ofstream out(p, std::ios::binary);
    out.imbue(std::locale::classic());
    out << std::setprecision(10);
    out << '#';
    for (const std::string& n : names_) out << ' ' << n;
    out << '\n';
    const std::size_t rows = cols_.empty() ? 0 : cols_.front().size();
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t k = 0; k < cols_.size(); ++k) out << (k ? " " : "") << cols_[k][r];
      out << '\n';
    }
    out.flush();
    if (!out) throw PlotError("cannot write '" + p.string() + "'");
  }

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> cols_;
};

void write_string_file(const fs::path& p, const std::string& data) {
  std::ofstream out(p, std::ios::binary);
  out << data;
  out.flush();
  if (!out) throw PlotError("cannot write '" + p.string() + "'");
}

/// Removes a directory tree on scope exit (best effort).
class TreeGuard {
 public:
  explicit TreeGuard(fs::path p) : p_(std::move(p)) {}
  ~TreeGuard() {
    if (p_.empty()) return;
    std::error_code ec;
    fs::remove_all(p_, ec);
  }
  void release() { p_.clear(); }
  TreeGuard(const TreeGuard&) = delete;
  TreeGuard& operator=(const TreeGuard&) = delete;

 private:
  fs::path p_;
};

std::atomic<unsigned long> work_counter{0};

/// Runs `gnuplot script` with stdout and stderr captured into files in `work`; PlotError with
/// the stderr text on failure.
void run_gnuplot(const fs::path& gnuplot, const fs::path& script, const fs::path& work) {
  const fs::path out_file = work / "gnuplot.stdout";
  const fs::path err_file = work / "gnuplot.stderr";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string arg0 = gnuplot.string();
  std::string arg1 = script.string();
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, arg0.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw PlotError("cannot run gnuplot '" + arg0 +
                    "': " + std::error_code(rc, std::generic_category()).message());
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw PlotError("waiting for gnuplot failed: " +
                      std::error_code(errno, std::generic_category()).message());
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  std::string err;
  try {
    err = read_text_file(err_file);
  } catch (const PlotError&) {
  }
  while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
  const std::string how = WIFEXITED(status)
                              ? "exited with status " + std::to_string(WEXITSTATUS(status))
                              : "was killed by signal " + std::to_string(WTERMSIG(status));
  throw PlotError("gnuplot " + how + " running '" + script.string() + "'" +
                  (err.empty() ? std::string() : ":\n" + err));
}

// ---------------------------------------------------------------------------
// The figures
// ---------------------------------------------------------------------------

struct Points {
  // toe, ankle, knee, hip, head: x, y, z columns
  std::array<const std::vector<double>*, 5> x{}, y{}, z{};
};

class ScriptBuilder {
 public:
  ScriptBuilder(const Trajectory& tr, RunInfo info, fs::path work, fs::path out)
      : tr_(tr),
        events_(std::move(info.events)),
        title_(std::move(info.title)),
        pair_names_(std::move(info.pair_names)),
        work_(std::move(work)),
        out_(std::move(out)),
        t_(tr.get("t")) {
    std::stable_sort(events_.begin(), events_.end(),
                     [](const Event& a, const Event& b) { return a.t < b.t; });
    tmax_ = *std::max_element(t_.begin(), t_.end());
    if (!(tmax_ > 0)) tmax_ = 1;
  }

  std::vector<std::string> build() {
    s_ << "# saltus figures, generated by saltus::render_figures\n"
          "set encoding utf8\n";
    time_series();
    contact_forces();
    pitch("pitch_angles.png", "pitch_", "Pitch angles (relative to the vertical)",
          "pitch angle (rad)");
    pitch("pitch_rates.png", "pitch_rate_", "Pitch angular velocities", "pitch rate (rad/s)");
    const bool spatial = out_of_plane();
    if (spatial) roll_yaw();
    cog();
    energy();
    joint_torques();
    const Points pts = points();
    stick_strip(pts, false);
    if (spatial) stick_strip(pts, true);
    animation(pts);
    write_string_file(work_ / "figures.gp", s_.str());
    return files_;
  }

 private:
  // -- common pieces --------------------------------------------------------

  void begin(const std::string& file, int w, int h) {
    files_.push_back(file);
    s_ << "\n# ---- " << file << " ----\nreset\n"
       << "set terminal pngcairo size " << w << "," << h
       << " enhanced font 'DejaVu Sans,11' linewidth 1.5\n"
       << "set output " << gq(out_ / file) << "\n"
       << "set grid lc rgb '#dddddd' lw 0.5\n"
          "set key top right box opaque font ',10' samplen 2 spacing 1.1\n"
          "set border lw 1\n"
          "set tics nomirror\n";
  }
  /// A rows x cols multiplot with fixed margins (so the panels line up and the event names
  /// and panel titles fit between them); `right` leaves room for keys outside on the right.
  void multiplot(int rows, int cols, const std::string& title, double right = 0.97) {
    s_ << "set multiplot layout " << rows << "," << cols << " title " << dq(title)
       << " font ',13' margins " << (cols > 1 ? "0.075," : "0.085,") << num(right)
       << ",0.075,0.87 spacing " << (cols > 1 ? "0.085," : "0.08,") << "0.15\n";
    s_ << "set key outside right top\n";
  }
  void end() { s_ << "unset multiplot\nset output\n"; }

  /// x axis = time, with dashed event lines and their names.
  void time_axis() {
    s_ << "set xrange [0:" << num(tmax_) << "]\n"
       << "set xlabel 't (s)'\n"
          "unset arrow\nunset label\n";
    // A pulse's span is shaded; each event is a thin dashed line named above the frame.
    s_ << "unset object\n";
    const auto te = event("energise"), tp = event("pulse end");
    if (te && tp && *tp > *te) {
      s_ << "set object rect from first " << num(*te) << ", graph 0 to first " << num(*tp)
         << ", graph 1 fc rgb '#f2e8d5' fs solid 1.0 noborder behind\n";
    }
    // Names of events closer than 7% of the axis to the previous one go to the right of its
    // line, below the frame's top, on an opaque box, so that they do not overlap.
    s_ << "set style textbox opaque noborder\n";
    double previous = -1e300;
    for (const Event& e : events_) {
      const bool crowded = e.t - previous < 0.07 * tmax_;
      s_ << "set arrow from first " << num(e.t) << ", graph 0 to first " << num(e.t)
         << ", graph 1 nohead dt 2 lw 1 lc rgb '#555555' back\n"
         << "set label " << dq(e.name) << " at first " << num(e.t)
         << (crowded ? ", graph 1 left offset character 0.4,-0.7 boxed"
                     : ", graph 1 center offset character 0,0.6")
         << " font ',9' tc rgb '#444444' front\n";
      if (!crowded) previous = e.t;
    }
    s_ << "set title offset character 0,0.9\n";
  }

  std::string using_t(const std::string& col) const {
    return "using " + std::to_string(d_.col("t")) + ":" + std::to_string(d_.col(col));
  }
  std::string series() const { return gq(work_ / "series.dat"); }

  void panel(const std::string& title, const std::string& ylabel,
             const std::vector<std::pair<std::string, std::string>>& curves, bool key = true) {
    s_ << "set title " << dq(title) << "\nset ylabel " << dq(ylabel) << "\n"
       << (key ? "set key\n" : "unset key\n") << "plot ";
    for (std::size_t k = 0; k < curves.size(); ++k) {
      s_ << (k ? ", \\\n     " : "") << series() << ' ' << using_t(curves[k].first)
         << " with lines lw 1.5 lc rgb '" << kColours[k % 8] << "' title " << dq(curves[k].second);
    }
    s_ << "\n";
  }

  // -- time series ----------------------------------------------------------

  void time_series() {
    d_.add("t", t_);
    for (const char* c : {"gamma_x", "gamma_z", "com_x", "com_z", "foot_x", "foot_z", "kinetic",
                          "potential", "energy", "work"}) {
      d_.add(c, tr_.get(c));
    }
    for (int i = 1; i <= 4; ++i) {
      d_.add("pitch_" + std::to_string(i), tr_.get("pitch_" + std::to_string(i)));
      d_.add("pitch_rate_" + std::to_string(i), tr_.get("pitch_rate_" + std::to_string(i)));
    }
    for (const char* j : {"toes", "ankle", "knee", "hip"}) {
      d_.add(std::string("joint_torque_") + j, tr_.get(std::string("joint_torque_") + j));
    }
    for (const char* prefix : {"roll_", "yaw_"}) {
      for (int i = 1; i <= 4; ++i) {
        const std::string n = prefix + std::to_string(i);
        if (tr_.has(n)) d_.add(n, tr_.get(n));
      }
    }
    while (tr_.has("u_pitch_" + std::to_string(pairs_ + 1))) {
      ++pairs_;
      d_.add("u_pitch_" + std::to_string(pairs_), tr_.get("u_pitch_" + std::to_string(pairs_)));
    }
    // Energy balance: total - work, and its drift from the start.
    const auto& e = tr_.get("energy");
    const auto& w = tr_.get("work");
    std::vector<double> bal(e.size()), drift(e.size());
    for (std::size_t r = 0; r < e.size(); ++r) {
      bal[r] = e[r] - w[r];
      drift[r] = bal[r] - (e[0] - w[0]);
      min_drift_ = std::min(min_drift_, drift[r]);
      max_drift_ = std::max(max_drift_, drift[r]);
      energy_scale_ = std::max({energy_scale_, std::abs(e[r]), std::abs(w[r])});
    }
    d_.add("balance", bal);
    d_.add("drift", drift);
    d_.write(work_ / "series.dat");
  }

  void contact_forces() {
    begin("contact_forces.png", 1000, 760);
    multiplot(2, 1, "Ground force on the toe Γ_1 — " + title_);
    time_axis();
    panel("Fore-aft force Γ_x", "Γ_x (N)", {{"gamma_x", "Γ_x"}}, false);
    panel("Vertical force Γ_z", "Γ_z (N)", {{"gamma_z", "Γ_z"}}, false);
    end();
  }

  void pitch(const std::string& file, const std::string& prefix, const std::string& what,
             const std::string& ylabel) {
    begin(file, 1100, 800);
    multiplot(2, 2, what + " — " + title_);
    time_axis();
    for (int i = 0; i < 4; ++i) {
      s_ << "set title " << dq(std::string(kBodies[i]) + " (body " + std::to_string(i + 1) + ")")
         << "\nset ylabel " << dq(ylabel) << "\nunset key\nplot " << series() << ' '
         << using_t(prefix + std::to_string(i + 1)) << " with lines lw 1.5 lc rgb '" << kColours[i]
         << "' notitle\n";
    }
    end();
  }

  /// Roll and yaw of the four bodies (drawn only for a run with out-of-plane motion).
  void roll_yaw() {
    begin("roll_yaw.png", 1000, 860);
    multiplot(2, 1, "Roll and yaw angles — " + title_, 0.86);
    time_axis();
    for (const auto& [prefix, title, ylabel] : {std::tuple{"roll_", "Roll (about x)", "roll (rad)"},
                                                std::tuple{"yaw_", "Yaw (about z)", "yaw (rad)"}}) {
      std::vector<std::pair<std::string, std::string>> curves;
      for (int i = 1; i <= 4; ++i) {
        const std::string n = prefix + std::to_string(i);
        if (tr_.has(n)) curves.emplace_back(n, kBodies[i - 1]);
      }
      panel(title, ylabel, curves);
    }
    end();
  }

  void cog() {
    begin("cog.png", 1100, 800);
    multiplot(2, 2, "Centres of gravity — " + title_);
    time_axis();
    panel("Body CoG, fore-aft", "x (m)", {{"com_x", "body x"}}, false);
    panel("Body CoG, vertical", "z (m)", {{"com_z", "body z"}}, false);
    panel("Foot CoG, fore-aft", "x (m)", {{"foot_x", "foot x"}}, false);
    panel("Foot CoG, vertical", "z (m)", {{"foot_z", "foot z"}}, false);
    end();
  }

  void energy() {
    begin("energy.png", 1000, 860);
    multiplot(2, 1, "Energy — " + title_, 0.80);
    time_axis();
    s_ << "set key outside right top\n";
    panel("Energies and muscle work", "energy (J)",
          {{"kinetic", "kinetic"},
           {"potential", "potential"},
           {"energy", "total"},
           {"work", "muscle work"},
           {"balance", "total − work"}});
    // Drift panel: the axis spans the drift itself, but not less than the energies' rounding
    // in trajectory.csv (10 significant digits), so that rounding noise shows as such.
    const double resolution = kCsvResolution * std::max(energy_scale_, 1.0);
    double lo = min_drift_, hi = max_drift_;
    const double pad = std::max(0.1 * (hi - lo), 0.5 * resolution);
    lo -= pad;
    hi += pad;
    s_ << "set yrange [" << num(lo) << ":" << num(hi) << "]\n"
       << "set format y '% h'\n";
    panel("Energy balance: (total − work) − its value at t = 0;  max |drift| = " +
              num(std::max(std::abs(min_drift_), std::abs(max_drift_)), 3) + " J",
          "drift (J)", {{"drift", "(total − work) drift"}}, false);
    end();
  }

  void joint_torques() {
    begin("joint_torques.png", 1100, 860);
    multiplot(2, 1, "Torques — " + title_, 0.72);
    time_axis();
    // What a positive torque does (README, Conventions).
    panel("Joint torques (pitch), u = E_4^{-1} N", "torque (N m)",
          {{"joint_torque_toes", "toes (+: heel up)"},
           {"joint_torque_ankle", "ankle (+: dorsiflexes)"},
           {"joint_torque_knee", "knee (+: extends)"},
           {"joint_torque_hip", "hip (+: flexes)"}});
    std::vector<std::pair<std::string, std::string>> pairs;
    for (int k = 1; k <= pairs_; ++k) {
      const auto name = static_cast<std::size_t>(k - 1) < pair_names_.size()
                            ? literal_text(pair_names_[static_cast<std::size_t>(k - 1)])
                            : std::string();
      pairs.emplace_back("u_pitch_" + std::to_string(k),
                         std::to_string(k) + (name.empty() ? "" : " " + name));
    }
    if (pairs.empty()) {
      s_ << "set title 'Muscle pair torques (none in this run)'\nunset key\nplot 1/0 notitle\n";
    } else {
      panel("Muscle pair torques (pitch)", "torque (N m)", pairs);
    }
    end();
  }

  // -- stick figures ---------------------------------------------------------

  Points points() const {
    Points p;
    for (int k = 0; k < 5; ++k) {
      const std::string n = kPointNames[static_cast<std::size_t>(k)];
      p.x[k] = &tr_.get(n + "_x");
      p.z[k] = &tr_.get(n + "_z");
      if (tr_.has(n + "_y")) p.y[k] = &tr_.get(n + "_y");
    }
    return p;
  }

  bool out_of_plane() const {
    for (const char* prefix : {"roll_", "yaw_"}) {
      for (int i = 1; i <= 4; ++i) {
        const std::string n = prefix + std::to_string(i);
        if (!tr_.has(n)) continue;
        for (double v : tr_.get(n))
          if (std::abs(v) > 1e-6) return true;
      }
    }
    return false;
  }

  /// The sample nearest to t (the first of equal times).
  std::size_t row_at(double t) const {
    const auto it = std::lower_bound(t_.begin(), t_.end(), t - 1e-12);
    if (it == t_.end()) return t_.size() - 1;
    std::size_t r = static_cast<std::size_t>(it - t_.begin());
    if (r > 0 && std::abs(t_[r - 1] - t) < std::abs(t_[r] - t)) {
      --r;
      while (r > 0 && t_[r - 1] == t_[r]) --r;
    }
    return r;
  }

  std::optional<double> event(const std::string& name) const {
    for (const Event& e : events_)
      if (e.name == name) return e.t;
    return std::nullopt;
  }

  std::vector<KeyFrame> key_frames() const {
    std::vector<KeyFrame> f{{"squat", 0}};
    const auto te = event("energise"), tl = event("lift-off"), ta = event("apex");
    if (te) f.push_back({"energise", row_at(*te)});
    if (te && tl) f.push_back({"mid lift-off", row_at(0.5 * (*te + *tl))});
    if (tl) f.push_back({"lift-off", row_at(*tl)});
    if (ta)
      f.push_back({"apex", row_at(*ta)});
    else
      f.push_back({"end", t_.size() - 1});
    return f;
  }

  /// Horizontal coordinate column of the drawing plane.
  static const std::vector<double>& h(const Points& p, int k, bool frontal) {
    return frontal ? *p.y[static_cast<std::size_t>(k)] : *p.x[static_cast<std::size_t>(k)];
  }

  /// Segment rows "h z dh dz colour" for sample r, shifted by dx.
  static void segments(std::ostream& os, const Points& p, std::size_t r, double dx, bool frontal) {
    for (int k = 0; k < 4; ++k) {
      const double h0 = h(p, k, frontal)[r] + dx, z0 = (*p.z[k])[r];
      const double h1 = h(p, k + 1, frontal)[r] + dx, z1 = (*p.z[k + 1])[r];
      os << num(h0) << ' ' << num(z0) << ' ' << num(h1 - h0) << ' ' << num(z1 - z0) << ' '
         << (k + 1) << '\n';
    }
  }

  void stick_styles() {
    for (int k = 0; k < 4; ++k)
      s_ << "set linetype " << (k + 1) << " lc rgb '" << kColours[k] << "'\n";
  }

  std::string stick_plot(const std::string& file, const std::string& index) const {
    // Segments coloured per body, joints as dots, key entries per body.
    std::string idx = index.empty() ? "" : " index " + index;
    return gq(work_ / file) + idx +
           " using 1:2:3:4:5 with vectors nohead lw 5 lc variable notitle, \\\n     " +
           gq(work_ / file) + idx +
           " using 1:2 with points pt 7 ps 0.8 lc rgb '#333333' notitle, \\\n     " +
           gq(work_ / file) + idx +
           " using ($1+$3):($2+$4) with points pt 7 ps 0.8 lc rgb '#333333' notitle, \\\n"
           "     keyentry with lines lw 5 lc 1 title 'foot', \\\n"
           "     keyentry with lines lw 5 lc 2 title 'leg', \\\n"
           "     keyentry with lines lw 5 lc 3 title 'thigh', \\\n"
           "     keyentry with lines lw 5 lc 4 title 'trunk'";
  }

  void stick_strip(const Points& p, bool frontal) {
    if (frontal && (!p.y[0] || !tr_.has("com_y"))) return;
    const std::vector<double>& ch = tr_.get(frontal ? "com_y" : "com_x");
    const std::vector<double>& cz = tr_.get("com_z");
    const std::vector<KeyFrame> frames = key_frames();
    const double gap = 0.3;

    std::ostringstream sticks, path, now, labels;
    double right = 0, zmax = 0, hmin = 0, hmax = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const std::size_t r = frames[f].row;
      double lo = ch[r], hi = ch[r];
      for (int k = 0; k < 5; ++k) {
        lo = std::min(lo, h(p, k, frontal)[r]);
        hi = std::max(hi, h(p, k, frontal)[r]);
        zmax = std::max(zmax, (*p.z[k])[r]);
      }
      for (std::size_t q = 0; q <= r; ++q) {
        lo = std::min(lo, ch[q]);
        hi = std::max(hi, ch[q]);
        zmax = std::max(zmax, cz[q]);
      }
      // Each frame at least 0.5 m wide so the labels fit.
      if (hi - lo < 0.5) {
        const double c = 0.5 * (lo + hi);
        lo = c - 0.25;
        hi = c + 0.25;
      }
      const double dx = f == 0 ? 0.0 : right + gap - lo;
      if (f == 0) hmin = lo;
      right = hi + dx;
      hmax = right;
      segments(sticks, p, r, dx, frontal);
      for (std::size_t q = 0; q <= r; ++q) path << num(ch[q] + dx) << ' ' << num(cz[q]) << '\n';
      path << "\n";
      now << num(ch[r] + dx) << ' ' << num(cz[r]) << '\n';
      labels << "set label " << dq(frames[f].name + "\nt = " + fixed(t_[r], 3) + " s") << " at "
             << num(0.5 * (lo + hi) + dx) << ", ZLABEL center font ',11'\n";
    }
    const std::string base = frontal ? "frontal" : "strip";
    write_string_file(work_ / (base + "_sticks.dat"), sticks.str());
    write_string_file(work_ / (base + "_path.dat"), path.str());
    write_string_file(work_ / (base + "_now.dat"), now.str());

    const double ztop = zmax + 0.45;
    std::string lab = labels.str();
    for (std::size_t at; (at = lab.find("ZLABEL")) != std::string::npos;)
      lab.replace(at, 6, num(zmax + 0.22));

    const double width = hmax - hmin + 0.2;
    const double height = ztop + 0.1;
    // Pixel size with the plot's true aspect (plus room for the margins).
    const int ph = 820;
    const int pw = std::clamp(static_cast<int>(std::lround(ph * width / height)) + 120, 800, 2600);
    const std::string file = frontal ? "frontal_strip.png" : "stick_strip.png";
    begin(file, pw, ph);
    stick_styles();
    s_ << "set title "
       << dq((frontal ? "Key frames, frontal plane (y-z) — "
                      : "Key frames, sagittal plane (x-z) — ") +
             title_ + "  (frames shifted apart horizontally)")
       << " font ',13'\n"
       << "set size ratio -1\n"
       << "set xrange [" << num(hmin - 0.1) << ":" << num(hmax + 0.1) << "]\n"
       << "set yrange [-0.1:" << num(ztop) << "]\n"
       << "set xlabel " << dq(frontal ? "y + frame offset (m)" : "x + frame offset (m)") << "\n"
       << "set ylabel 'z (m)'\n"
       << "set key outside right top vertical\n"
       << lab
       << "set arrow from graph 0, first 0 to graph 1, first 0 nohead lw 2 lc rgb '#7f6a4f' back\n"
       << "plot " << gq(work_ / (base + "_path.dat"))
       << " using 1:2 with lines lw 1.2 dt 3 lc rgb '#000000' title 'CoG path', \\\n     "
       << gq(work_ / (base + "_now.dat"))
       << " using 1:2 with points pt 6 ps 1.6 lw 1.5 lc rgb '#000000' title 'CoG', \\\n     "
       << stick_plot(base + "_sticks.dat", "") << ", \\\n"
       << "     keyentry with lines lw 2 lc rgb '#7f6a4f' title 'ground'\n";
    end();
  }

  /// Simulated time between GIF frames: kGifFrameStep, or the largest gap between samples if
  /// that is longer (so that no two frames show the same sample).
  double frame_step() const {
    double gap = 0;
    for (std::size_t r = 1; r < t_.size(); ++r) gap = std::max(gap, t_[r] - t_[r - 1]);
    return std::max(kGifFrameStep, gap);
  }

  /// The GIF's frames: the sample nearest to each time t_0 + k step, through the last sample.
  std::vector<std::size_t> frame_rows(double step) const {
    const double t0 = t_.front();
    const auto frames = static_cast<std::size_t>(std::lround((t_.back() - t0) / step)) + 1;
    std::vector<std::size_t> rows(frames);
    for (std::size_t k = 0; k < frames; ++k) rows[k] = row_at(t0 + static_cast<double>(k) * step);
    return rows;
  }

  /// "4x slower than real time", "2x faster than real time" or "real time".
  static std::string slowdown_text(double slowdown) {
    const auto factor = [](double f) {
      return std::abs(f - std::round(f)) < 0.05 ? fixed(f, 0) : fixed(f, 1);
    };
    if (std::abs(slowdown - 1) < 0.05) return "real time";
    if (slowdown > 1) return factor(slowdown) + "x slower than real time";
    return factor(1 / slowdown) + "x faster than real time";
  }

  void animation(const Points& p) {
    const std::vector<double>& cx = tr_.get("com_x");
    const double step = frame_step();
    const std::vector<std::size_t> rows = frame_rows(step);
    const double slowdown = kGifDelay / 100.0 / step;

    double xlo = 1e300, xhi = -1e300, zhi = 0;
    for (std::size_t r = 0; r < t_.size(); ++r) {
      for (int k = 0; k < 5; ++k) {
        xlo = std::min(xlo, (*p.x[k])[r]);
        xhi = std::max(xhi, (*p.x[k])[r]);
        zhi = std::max(zhi, (*p.z[k])[r]);
      }
      xlo = std::min(xlo, cx[r]);
      xhi = std::max(xhi, cx[r]);
    }
    // At least 1 m wide, centred.
    if (xhi - xlo < 1.0) {
      const double c = 0.5 * (xlo + xhi);
      xlo = c - 0.5;
      xhi = c + 0.5;
    }
    xlo -= 0.15;
    xhi += 0.15;
    const double ztop = zhi + 0.15;

    std::ostringstream sticks;
    for (std::size_t f = 0; f < rows.size(); ++f) {
      if (f) sticks << "\n\n";
      segments(sticks, p, rows[f], 0.0, false);
    }
    write_string_file(work_ / "anim_sticks.dat", sticks.str());

    const int ph = 640;
    const int pw =
        std::clamp(static_cast<int>(std::lround(ph * (xhi - xlo) / (ztop + 0.1))) + 160, 400, 1200);
    files_.push_back("jump.gif");
    s_ << "\n# ---- jump.gif ----\nreset\n"
       << "set terminal gif animate delay " << kGifDelay << " loop 0 optimize size " << pw << ","
       << ph << " enhanced font 'DejaVu Sans,10'\n"
       << "set output " << gq(out_ / "jump.gif") << "\n";
    stick_styles();
    s_ << "set size ratio -1\n"
       << "set xrange [" << num(xlo) << ":" << num(xhi) << "]\n"
       << "set yrange [-0.1:" << num(ztop) << "]\n"
       << "set xlabel 'x (m)'\nset ylabel 'z (m)'\n"
          "set grid lc rgb '#dddddd'\n"
          "set key top left font ',9' samplen 1.5\n"
          "set arrow from graph 0, first 0 to graph 1, first 0 nohead lw 2 lc rgb '#7f6a4f' back\n"
       << "set label " << dq(slowdown_text(slowdown))
       << " at graph 0.98, graph 0.96 right font ',10' tc rgb '#444444' front\n";
    const std::string path = series() + " every ::0::";
    const std::string cols =
        " using " + std::to_string(d_.col("com_x")) + ":" + std::to_string(d_.col("com_z"));
    for (std::size_t f = 0; f < rows.size(); ++f) {
      const std::size_t r = rows[f];
      std::string phase = r < tr_.phase().size() ? tr_.phase()[r] : std::string();
      s_ << "set title "
         << dq(title_ + "   t = " + fixed(t_[r], 3) + " s" +
               (phase.empty() ? "" : "  (" + phase + ")"))
         << "\nplot " << path << r << cols
         << " with lines lw 1.2 dt 3 lc rgb '#000000' title 'CoG path', \\\n     " << series()
         << " every ::" << r << "::" << r << cols
         << " with points pt 6 ps 1.5 lw 1.5 lc rgb '#000000' title 'CoG', \\\n     "
         << stick_plot("anim_sticks.dat", std::to_string(f)) << "\n";
    }
    s_ << "set output\n";
  }

  const Trajectory& tr_;
  std::vector<Event> events_;
  std::string title_;
  std::vector<std::string> pair_names_;
  fs::path work_, out_;
  const std::vector<double>& t_;
  double tmax_ = 1;
  DataFile d_;
  int pairs_ = 0;
  double min_drift_ = 0, max_drift_ = 0, energy_scale_ = 0;
  std::ostringstream s_;
  std::vector<std::string> files_;
};

/// The title, event times and pair names from summary.json; without one, the directory's name
/// and the events of the phase column.
RunInfo read_run_info(const fs::path& dir, const Trajectory& tr) {
  RunInfo info;
  const fs::path summary = dir / "summary.json";
  std::error_code ec;
  if (fs::exists(summary, ec)) {
    const SummaryReader s(read_text_file(summary), summary.string());
    if (const auto t = s.number("energise_time")) info.events.push_back({"energise", *t});
    if (const auto t = s.number("pulse_end_time")) info.events.push_back({"pulse end", *t});
    if (const auto t = s.number("liftoff_time")) info.events.push_back({"lift-off", *t});
    if (const auto t = s.number("apex_time")) info.events.push_back({"apex", *t});
    const std::string name = s.text("scenario");
    const std::string status = s.text("status");
    // Names and statuses (contact_inconsistent) shown as written, not as enhanced text.
    info.title = literal_text((name.empty() ? dir.filename().string() : name) +
                              (status.empty() ? "" : " (" + status + ")"));
    info.pair_names = s.texts("pair_names");
    return info;
  }
  info.title = literal_text(dir.filename().string());
  const std::vector<std::string>& phase = tr.phase();
  const std::vector<double>& t = tr.get("t");
  for (std::size_t r = 1; r < phase.size(); ++r) {
    if (phase[r] != phase[r - 1] && phase[r] == "liftoff")
      info.events.push_back({"energise", t[r]});
    if (phase[r] != phase[r - 1] && phase[r] == "airborne")
      info.events.push_back({"lift-off", t[r]});
  }
  return info;
}

void check_outputs(const fs::path& dir, const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    const fs::path p = dir / f;
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (ec || size == 0) {
      throw PlotError("gnuplot did not write '" + p.string() + "'" +
                      (ec ? ": " + ec.message() : std::string(" (empty file)")));
    }
  }
}

// ---------------------------------------------------------------------------
// Sweep figures
// ---------------------------------------------------------------------------

/// The viridis palette, sampled at 0, 0.1, ..., 1.
constexpr const char* kViridis =
    "set palette defined (0 '#440154', 1 '#482475', 2 '#414487', 3 '#355f8d', 4 '#2a788e', "
    "5 '#21918c', 6 '#22a884', 7 '#44bf70', 8 '#7ad151', 9 '#bddf26', 10 '#fde725')\n";

/// An RFC 4180 CSV file as rows of cells (quoted cells unquoted; a quoted cell may hold commas,
/// quotes and line breaks).
std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  const std::string text = read_text_file(file);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = any = true;
    } else if (c == ',') {
      row.push_back(std::move(cell));
      cell.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (any || !cell.empty()) row.push_back(std::move(cell));
      if (!row.empty()) rows.push_back(std::move(row));
      row.clear();
      cell.clear();
      any = false;
    } else {
      cell += c;
      any = true;
    }
  }
  if (quoted) throw PlotError(file.string() + ": unterminated quoted cell");
  if (any || !cell.empty()) row.push_back(std::move(cell));
  if (!row.empty()) rows.push_back(std::move(row));
  return rows;
}

/// The cell as a finite number, or NaN (empty, text, non-finite).
double cell_number(const std::string& cell) {
  double v = 0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  if (first != last && *first == '+') ++first;
  const auto r = std::from_chars(first, last, v);
  return (first != last && r.ec == std::errc() && r.ptr == last && std::isfinite(v)) ? v
                                                                                     : std::nan("");
}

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
  write_string_file(data, d.str());

  const std::string metric = with_unit(f.metric, f.metric_unit);
  std::ostringstream g;
  g << "set terminal pngcairo noenhanced size 900,700 font 'DejaVu Sans,11'\n"
    << "set output " << gq(output) << "\n"
    << "set grid lc rgb '#dddddd'\n";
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
  write_string_file(script, g.str());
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

  const std::string tag = std::to_string(::getpid());
  const fs::path work = fs::temp_directory_path() /
                        ("saltus-plot-" + tag + "-" + std::to_string(work_counter.fetch_add(1)));
  std::error_code ec;
  fs::remove_all(work, ec);
  fs::create_directories(work, ec);
  if (ec) throw PlotError("cannot create '" + work.string() + "': " + ec.message());
  TreeGuard work_guard(work);
  fs::path tmp = figure.png;
  tmp += ".tmp-" + tag;
  sweep_script(figure, cols, work / "sweep.dat", work / "sweep.gp", tmp);
  try {
    run_gnuplot(gnuplot, work / "sweep.gp", work);
    check_outputs(tmp.parent_path(), {tmp.filename().string()});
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

std::vector<fs::path> render_figures(const fs::path& run_dir, const PlotOptions& options) {
  const fs::path gnuplot = find_gnuplot(options.gnuplot);

  const fs::path csv = run_dir / "trajectory.csv";
  std::error_code ec;
  if (!fs::is_regular_file(csv, ec)) {
    throw PlotError("no run data in '" + run_dir.string() + "': '" + csv.string() +
                    "' does not exist (write it with `saltus run ... --out DIR`)");
  }
  const Trajectory tr(csv);
  RunInfo info = read_run_info(run_dir, tr);

  const std::string tag = std::to_string(::getpid());
  const fs::path work = fs::temp_directory_path() /
                        ("saltus-plot-" + tag + "-" + std::to_string(work_counter.fetch_add(1)));
  const fs::path staging = run_dir / (std::string(kFiguresDirName) + ".tmp-" + tag);
  const fs::path target = run_dir / kFiguresDirName;
  fs::remove_all(work, ec);
  fs::remove_all(staging, ec);
  fs::create_directories(work, ec);
  if (ec) throw PlotError("cannot create '" + work.string() + "': " + ec.message());
  TreeGuard work_guard(work);
  fs::create_directory(staging, ec);
  if (ec) throw PlotError("cannot create '" + staging.string() + "': " + ec.message());
  TreeGuard staging_guard(staging);

  ScriptBuilder builder(tr, std::move(info), work, staging);
  const std::vector<std::string> files = builder.build();
  run_gnuplot(gnuplot, work / "figures.gp", work);
  check_outputs(staging, files);

  // Swap the staging directory in: move an older figures/ aside first, restore it on failure.
  const fs::path old = run_dir / (std::string(kFiguresDirName) + ".old-" + tag);
  fs::remove_all(old, ec);
  const bool had_old = fs::exists(fs::symlink_status(target, ec));
  if (had_old && ::rename(target.c_str(), old.c_str()) != 0) {
    throw PlotError("cannot move the old '" + target.string() +
                    "' aside: " + std::error_code(errno, std::generic_category()).message());
  }
  if (::rename(staging.c_str(), target.c_str()) != 0) {
    const int err = errno;
    if (had_old) ::rename(old.c_str(), target.c_str());
    throw PlotError("cannot rename '" + staging.string() + "' to '" + target.string() +
                    "': " + std::error_code(err, std::generic_category()).message());
  }
  staging_guard.release();
  if (had_old) fs::remove_all(old, ec);

  std::vector<fs::path> out;
  out.reserve(files.size());
  for (const std::string& f : files) out.push_back(target / f);
  return out;
}

}  // namespace saltus
