// Reading outputs back for the figures (see output_readers.hpp): trajectory.csv, summary.json
// and sweep.csv.
#include "output_readers.hpp"

#include <charconv>
#include <cmath>
#include <system_error>
#include <utility>

#include "gnuplot.hpp"
#include "saltus/io/columns.hpp"
#include "saltus/io/output.hpp"
#include "saltus/io/plot.hpp"
#include "saltus/jump/result.hpp"

namespace saltus::detail {

namespace fs = std::filesystem;

namespace {

/// s without its leading and trailing spaces.
std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

// ---------------------------------------------------------------------------
// summary.json
// ---------------------------------------------------------------------------

/// The members of summary.json that are numbers, null, strings, arrays of strings or arrays of
/// arrays of strings, by their path ("status", "model.points"); nested objects are read too,
/// other values skipped. A deliberately small reader: enough for write_summary_json()'s output.
class SummaryReader {
 public:
  SummaryReader(std::string text, std::string file) : s_(std::move(text)), file_(std::move(file)) {
    ws();
    object("", 0);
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
  /// Whether the member is an array of strings (an empty array included).
  bool has_texts(const std::string& key) const { return string_lists_.count(key) != 0; }
  /// The member's rows if it is an array of arrays of strings; empty otherwise.
  std::vector<std::vector<std::string>> rows(const std::string& key) const {
    const auto it = string_rows_.find(key);
    return it == string_rows_.end() ? std::vector<std::vector<std::string>>() : it->second;
  }

 private:
  /// An object's members, their keys after `prefix`.
  void object(const std::string& prefix, int depth) {
    if (depth > 64) fail("nested too deeply");
    expect('{');
    ws();
    if (peek() == '}') {
      ++i_;
      return;
    }
    while (true) {
      ws();
      const std::string key = prefix + string();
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
        list(key, depth);
      } else if (c == '{') {
        object(key + ".", depth + 1);
      } else {
        skip_value(depth);
      }
      if (!more('}')) break;
    }
  }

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
  /// After an element: true past a ',' (another follows), false past `close` (the last).
  bool more(char close) {
    ws();
    if (peek() == ',') {
      ++i_;
      return true;
    }
    expect(close);
    return false;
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
  /// An array, kept as `key`'s strings if all its elements are strings, or as its rows if all
  /// are arrays of strings.
  void list(const std::string& key, int depth) {
    expect('[');
    std::vector<std::string> strings;
    std::vector<std::vector<std::string>> rows;
    bool all_strings = true, all_rows = true;
    ws();
    if (peek() == ']') {
      ++i_;
      string_lists_[key];
      return;
    }
    while (true) {
      ws();
      if (peek() == '"') {
        strings.push_back(string());
        all_rows = false;
      } else if (peek() == '[') {
        const std::size_t start = i_;
        if (auto row = string_row()) {
          rows.push_back(std::move(*row));
        } else {
          i_ = start;
          skip_value(depth + 1);
          all_rows = false;
        }
        all_strings = false;
      } else {
        skip_value(depth + 1);
        all_strings = all_rows = false;
      }
      if (!more(']')) break;
    }
    if (all_strings) string_lists_[key] = std::move(strings);
    if (all_rows) string_rows_[key] = std::move(rows);
  }
  /// An array of strings, or nullopt (where it stops) if an element is not a string.
  std::optional<std::vector<std::string>> string_row() {
    expect('[');
    std::vector<std::string> out;
    ws();
    if (peek() == ']') {
      ++i_;
      return out;
    }
    while (true) {
      ws();
      if (peek() != '"') return std::nullopt;
      out.push_back(string());
      if (!more(']')) break;
    }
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
        if (!more(close)) return;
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
  std::map<std::string, std::vector<std::vector<std::string>>> string_rows_;
};

/// The index of `name` in `names`, or PlotError naming what it is and the file.
int index_of(const std::vector<std::string>& names, const std::string& name, const char* what,
             const fs::path& file) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<int>(k);
  throw PlotError(file.string() + ": model.segments names " + what + " '" + name +
                  "', which model." + what + "s does not list");
}

/// The shape summary.json's `model` describes (write_summary_json()).
TrajectoryShape read_shape(const SummaryReader& s, const fs::path& file) {
  TrajectoryShape shape;
  shape.body_names = s.texts("model.bodies");
  shape.bodies = static_cast<int>(shape.body_names.size());
  shape.joints = s.texts("model.joints");
  shape.points = s.texts("model.points");
  shape.contact_points = s.texts("model.contact_points");
  if (shape.bodies == 0 || shape.points.empty())
    throw PlotError(file.string() + ": model lists no bodies or no points");
  for (const std::vector<std::string>& row : s.rows("model.segments")) {
    if (row.size() != 3)
      throw PlotError(file.string() + ": a model.segments entry is not [body, from, to]");
    shape.segments.push_back({index_of(shape.body_names, row[0], "body", file),
                              index_of(shape.points, row[1], "point", file),
                              index_of(shape.points, row[2], "point", file)});
  }
  return shape;
}

/// PlotError unless the trajectory has the per-body columns of exactly shape.bodies bodies.
void check_bodies(const TrajectoryShape& shape, const Trajectory& tr, const fs::path& dir,
                  bool described) {
  const int n = shape.bodies;
  if (tr.has(body_column(Quantity::pitch, n - 1)) && !tr.has(body_column(Quantity::pitch, n)))
    return;
  throw PlotError("'" + (dir / kTrajectoryFileName).string() +
                  "' does not hold the pitch angles of " + std::to_string(n) +
                  " bodies, pitch_1.." + body_column(Quantity::pitch, n - 1) +
                  (described ? ", as summary.json's model lists"
                             : " (the paper's body; summary.json describes any other model)"));
}

}  // namespace

double cell_number(std::string_view cell) {
  double v = 0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  if (first != last && *first == '+') ++first;
  const auto r = std::from_chars(first, last, v);
  return (first != last && r.ec == std::errc() && r.ptr == last && std::isfinite(v)) ? v
                                                                                     : std::nan("");
}

// ---------------------------------------------------------------------------
// trajectory.csv
// ---------------------------------------------------------------------------

Trajectory::Trajectory(const fs::path& file) : file_(file) {
  const std::string text = read_text_file(file);
  const std::string phase_name = scalar_column(Quantity::phase);
  std::size_t pos = 0;
  std::size_t line_no = 0;
  bool header_done = false;
  while (pos < text.size()) {
    // One line, without its '\r', split at the commas.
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
      cells.push_back(trim(line.substr(b, c == std::string_view::npos ? line.size() - b : c - b)));
      if (c == std::string_view::npos) break;
      b = c + 1;
    }
    // The first is the header.
    if (!header_done) {
      for (std::string_view cell : cells) {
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
      values_[k].push_back(cell_number(cells[k]));
      if (names_[k] == phase_name) phase_.emplace_back(cells[k]);
    }
  }
  if (!header_done) throw PlotError(file_.string() + ": empty file (no header)");
  if (rows() == 0) throw PlotError(file_.string() + ": no data rows");
}

const std::vector<double>& Trajectory::get(const std::string& name) const {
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

// ---------------------------------------------------------------------------
// summary.json
// ---------------------------------------------------------------------------

RunInfo read_run_info(const fs::path& dir, const Trajectory& tr) {
  RunInfo info;
  info.shape = chain_shape(0);
  const fs::path summary = dir / kSummaryFileName;
  std::error_code ec;
  if (fs::exists(summary, ec)) {
    const SummaryReader s(read_text_file(summary), summary.string());
    if (const auto t = s.number("energise_time")) info.events.push_back({"energise", *t});
    if (const auto t = s.number("pulse_end_time")) info.events.push_back({"pulse end", *t});
    if (const auto t = s.number("liftoff_time")) info.events.push_back({"lift-off", *t});
    if (const auto t = s.number("apex_time")) info.events.push_back({"apex", *t});
    if (const auto t = s.number("touchdown.time")) info.events.push_back({"touchdown", *t});
    const std::string name = s.text("scenario");
    const std::string status = s.text("status");
    info.title = (name.empty() ? dir.filename().string() : name) +
                 (status.empty() ? "" : " (" + status + ")");
    info.pair_names = s.texts("pair_names");
    // The model's shape if it is not the paper's body.
    const bool described = s.has_texts("model.bodies");
    if (described) info.shape = read_shape(s, summary);
    info.shape.muscles = s.texts("musculotendons");
    check_bodies(info.shape, tr, dir, described);
    return info;
  }
  // No summary: the paper's body, and the phase column's changes are the events.
  check_bodies(info.shape, tr, dir, false);
  info.title = dir.filename().string();
  const std::vector<std::string>& phase = tr.phase();
  const std::vector<double>& t = tr.get(scalar_column(Quantity::time));
  for (std::size_t r = 1; r < phase.size(); ++r) {
    if (phase[r] == phase[r - 1]) continue;
    if (phase[r] == to_string(Phase::liftoff)) info.events.push_back({"energise", t[r]});
    if (phase[r] == to_string(Phase::airborne)) info.events.push_back({"lift-off", t[r]});
  }
  return info;
}

// ---------------------------------------------------------------------------
// sweep.csv
// ---------------------------------------------------------------------------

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

}  // namespace saltus::detail
