// Parameter sweeps over a scenario file's YAML tree (see saltus/jump/sweep.hpp).
#include "saltus/jump/sweep.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>

#include "../io/scenario_tree.hpp"
#include "saltus/io/scenario_yaml.hpp"
#include "saltus/jump/simulator.hpp"

namespace saltus {
namespace {

/// How often the calling thread reports progress while the points run.
constexpr std::chrono::milliseconds kProgressInterval{100};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(v);
}

bool parse_index(const std::string& s, std::size_t& v) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  v = std::stoul(s);
  return true;
}

/// Shortest text that reads back as exactly v.
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  // A plain YAML scalar "1e+03" reads as a number; keep the text as to_chars gives it.
  return s;
}

/// parts[0..n) joined with dots.
std::string join_parts(const std::vector<std::string>& parts, std::size_t n) {
  std::string s;
  for (std::size_t j = 0; j < n; ++j) {
    if (j) s += '.';
    s += parts[j];
  }
  return s;
}

/// Sets the node at parts[i..] below `node` to `text` (a plain scalar). Missing map keys are
/// created; a list index out of range or a path through a scalar is a SweepError.
void set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
              const std::string& text, const std::string& key) {
  const std::string& k = parts[i];
  const bool last = i + 1 == parts.size();
  std::string where = parts[0];
  for (std::size_t j = 1; j < i; ++j) where += "." + parts[j];
  if (node.IsSequence()) {
    std::size_t idx = 0;
    if (!parse_index(k, idx))
      throw SweepError("--vary " + key + ": '" + where + "' is a list, '" + k +
                       "' is not an index");
    if (idx >= node.size())
      throw SweepError("--vary " + key + ": index " + k + " is past the end of '" + where + "' (" +
                       std::to_string(node.size()) + " elements)");
    if (last) {
      node[idx] = text;
      node[idx].SetTag("?");  // a plain scalar, as the parser tags one
    } else {
      set_path(node[idx], parts, i + 1, text, key);
    }
    return;
  }
  if (node.IsMap() || node.IsNull()) {
    if (last) {
      node[k] = text;
      node[k].SetTag("?");
      return;
    }
    if (!node[k] || node[k].IsNull()) {
      // a list element needs its list in the file: a created node is a mapping
      std::size_t idx = 0;
      if (parse_index(parts[i + 1], idx))
        throw SweepError("--vary " + key + ": '" + join_parts(parts, i + 1) +
                         "' is not in the scenario file; give the whole list there to vary "
                         "element " +
                         parts[i + 1]);
      node[k] = YAML::Node(YAML::NodeType::Map);
    }
    set_path(node[k], parts, i + 1, text, key);
    return;
  }
  throw SweepError("--vary " + key + ": '" + where + "' is a scalar, it has no element '" + k +
                   "'");
}

/// Whether dotted key `outer` is `inner` or a key above it ("energise" of "energise.width").
bool is_key_or_above(const std::string& outer, const std::string& inner) {
  return inner == outer ||
         (inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
          inner[outer.size()] == '.');
}

/// The errors of a point's scenario that no value of an axis could mend: structural errors on
/// an axis key or on a key above it (check_scenario() gives the same for the file).
std::vector<Diagnostic> axis_key_errors(const YAML::Node& root, const std::string& file,
                                        const std::vector<std::string>& keys) {
  std::vector<Diagnostic> out;
  for (const auto& d : detail::read_scenario_tree(root, file)) {
    if (d.severity != Diagnostic::Severity::error || !d.structural || d.key.empty()) continue;
    for (const auto& key : keys) {
      if (is_key_or_above(d.key, key)) {
        out.push_back(d);
        break;
      }
    }
  }
  return out;
}

std::vector<std::size_t> grid_index(const std::vector<SweepAxis>& axes, std::size_t index) {
  std::vector<std::size_t> idx(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    const auto n = static_cast<std::size_t>(axes[a].count);
    idx[a] = index % n;
    index /= n;
  }
  return idx;
}

std::vector<double> grid_values(const std::vector<SweepAxis>& axes, std::size_t index) {
  const auto idx = grid_index(axes, index);
  std::vector<double> v(axes.size());
  for (std::size_t a = 0; a < axes.size(); ++a) v[a] = sweep_values(axes[a])[idx[a]];
  return v;
}

std::string read_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SweepError("cannot open scenario file '" + file + "'");
  std::ostringstream os;
  os << in.rdbuf();
  if (!in.good() && !in.eof()) throw SweepError("cannot read scenario file '" + file + "'");
  return os.str();
}

/// A scenario file's YAML tree, to which each point's values are set in place: every point sets
/// the same nodes, so the tree after set(values) is that of those values whatever came before.
/// Each sweep worker has its own tree.
class PointTree {
 public:
  /// Throws SweepError if the text is not YAML or its top level is not a mapping.
  PointTree(const std::string& text, const std::vector<std::string>& keys)
      : PointTree(load(text), keys) {}
  /// The same for a tree already parsed (the caller gives it up).
  PointTree(YAML::Node root, const std::vector<std::string>& keys) : keys_(keys), root_(root) {
    if (!root_.IsMap()) throw SweepError("the scenario's top level is not a mapping");
    for (const auto& k : keys_) parts_.push_back(split(k, '.'));
  }

  /// Sets the keys to `values` (one per key). Throws SweepError if a key path cannot be set.
  void set(const std::vector<double>& values) {
    for (std::size_t a = 0; a < keys_.size(); ++a)
      set_path(root_, parts_[a], 0, shortest(values[a]), keys_[a]);
  }

  const YAML::Node& root() const { return root_; }

 private:
  static YAML::Node load(const std::string& text) {
    try {
      return YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw SweepError(std::string("the scenario is not valid YAML: ") + e.what());
    }
  }

  const std::vector<std::string>& keys_;
  std::vector<std::vector<std::string>> parts_;
  YAML::Node root_;
};

/// Runs sc on the worker's simulator, made at its first point and made anew after a run that
/// threw.
SweepRow run_point(std::unique_ptr<Simulator>& simulator, const Scenario& sc) {
  SweepRow row;
  try {
    SimulateOptions opts;
    opts.trajectory = false;  // a row needs the summary only
    if (!simulator) simulator = std::make_unique<Simulator>();
    const JumpResult r = simulator->simulate(sc, opts);
    const auto& s = r.summary;
    row.status = to_string(s.status);
    row.message = s.message;
    row.liftoff_time = s.liftoff_time;
    row.apex_time = s.apex_time;
    row.foot_rise = s.foot_rise;
    row.com_apex = s.com_apex;
    row.peak_contact_force_x = s.peak_contact_force.x();
    row.peak_contact_force_z = s.peak_contact_force.z();
    row.flight_time = s.flight_time;
    row.takeoff_rise = s.takeoff_rise;
    row.jump_height = s.jump_height;
    if (s.com_takeoff_velocity) row.takeoff_velocity_z = s.com_takeoff_velocity->z();
    row.friction_max_ratio = s.max_friction_ratio;
    if (s.impulse) row.impulse_energy = s.impulse->energy;
  } catch (const std::exception& e) {
    simulator.reset();
    row.status = to_string(Status::error);
    row.message = e.what();
  } catch (...) {
    simulator.reset();
    row.status = to_string(Status::error);
    row.message = "unknown exception";
  }
  return row;
}

/// The scenario of point k (the tree with the point's values set), checked, then run. A point
/// whose scenario is not valid is a row with status "invalid" and the errors.
SweepRow build_and_run_point(PointTree& tree, std::unique_ptr<Simulator>& simulator,
                             const std::string& scenario_file, std::size_t k,
                             const std::vector<double>& values) {
  SweepRow row;
  std::string errors;
  Scenario sc;
  try {
    tree.set(values);
    const auto diags = detail::read_scenario_tree(
        tree.root(), scenario_file + " [sweep point " + std::to_string(k) + "]", &sc);
    for (const auto& d : diags)
      if (d.severity == Diagnostic::Severity::error)
        errors += (errors.empty() ? "" : "; ") + to_string(d);
  } catch (const std::exception& e) {
    errors = e.what();
  }
  if (!errors.empty()) {
    row.status = "invalid";
    row.message = errors;
    return row;
  }
  return run_point(simulator, sc);
}

std::string csv_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v + 0.0);  // + 0.0: -0 becomes 0
  return buf;
}

std::string csv_field(const std::string& s) {
  return s.find_first_of(",\"\r\n") == std::string::npos ? s : csv_quote(s);
}

/// The KEY of a --vary spec "KEY=...", checked (non-empty, no empty component), into `key`;
/// returns what follows the '='. `form` names the spec's expected form in the errors.
std::string vary_key(const std::string& spec, const std::string& form, std::string& key) {
  const auto eq = spec.rfind('=');
  if (eq == std::string::npos) throw SweepError("bad --vary '" + spec + "': expected " + form);
  key = spec.substr(0, eq);
  if (key.empty()) throw SweepError("bad --vary '" + spec + "': empty KEY");
  for (const auto& part : split(key, '.'))
    if (part.empty())
      throw SweepError("bad --vary '" + spec + "': KEY '" + key + "' has an empty component");
  return spec.substr(eq + 1);
}

/// The keys of the axes, in order.
std::vector<std::string> axis_keys(const std::vector<SweepAxis>& axes) {
  std::vector<std::string> keys;
  for (const auto& a : axes) keys.push_back(a.key);
  return keys;
}

/// Runs the scenario file at each of `points` (values of `keys`, one per key); see run_sweep().
SweepResult run_points(const std::string& scenario_file, const std::vector<std::string>& keys,
                       std::vector<std::vector<double>> points, int threads,
                       const std::function<void(std::size_t, std::size_t)>& progress);

}  // namespace

SweepKeyError::SweepKeyError(std::vector<Diagnostic> diagnostics)
    : SweepError([&] {
        std::string s;
        for (const auto& d : diagnostics) {
          if (!s.empty()) s += '\n';
          s += to_string(d);
        }
        return s;
      }()),
      diagnostics_(std::move(diagnostics)) {}

SweepAxis parse_sweep_axis(const std::string& spec) {
  const std::string form = "KEY=START:STOP:COUNT (or KEY=LO:HI with --sample)";
  SweepAxis a;
  const auto nums = split(vary_key(spec, form, a.key), ':');
  if (nums.size() != 3) throw SweepError("bad --vary '" + spec + "': expected " + form);
  if (!parse_double(nums[0], a.start))
    throw SweepError("bad --vary '" + spec + "': START '" + nums[0] + "' is not a finite number");
  if (!parse_double(nums[1], a.stop))
    throw SweepError("bad --vary '" + spec + "': STOP '" + nums[1] + "' is not a finite number");
  std::size_t n = 0;
  if (!parse_index(nums[2], n) || n < 1 || n > 1000000)
    throw SweepError("bad --vary '" + spec + "': COUNT '" + nums[2] +
                     "' must be an integer in [1, 1000000]");
  a.count = static_cast<int>(n);
  return a;
}

SweepRange parse_sweep_range(const std::string& spec) {
  const std::string form = "KEY=LO:HI with --sample";
  SweepRange r;
  const auto nums = split(vary_key(spec, form, r.key), ':');
  if (nums.size() != 2) throw SweepError("bad --vary '" + spec + "': expected " + form);
  if (!parse_double(nums[0], r.low))
    throw SweepError("bad --vary '" + spec + "': LO '" + nums[0] + "' is not a finite number");
  if (!parse_double(nums[1], r.high))
    throw SweepError("bad --vary '" + spec + "': HI '" + nums[1] + "' is not a finite number");
  return r;
}

std::vector<double> sweep_values(const SweepAxis& axis) {
  if (axis.count <= 1) return {axis.start};
  std::vector<double> v(static_cast<std::size_t>(axis.count));
  const double n = axis.count - 1;
  for (int i = 0; i < axis.count; ++i) v[i] = axis.start + (axis.stop - axis.start) * (i / n);
  v.front() = axis.start;
  v.back() = axis.stop;
  return v;
}

std::size_t sweep_size(const std::vector<SweepAxis>& axes) {
  std::size_t n = 1;
  for (const auto& a : axes) n *= static_cast<std::size_t>(std::max(a.count, 1));
  return n;
}

std::string sweep_point_yaml(const std::string& scenario_text, const std::vector<SweepAxis>& axes,
                             std::size_t index) {
  return sweep_point_yaml(scenario_text, axis_keys(axes), grid_values(axes, index));
}

std::string sweep_point_yaml(const std::string& scenario_text, const std::vector<std::string>& keys,
                             const std::vector<double>& values) {
  PointTree tree(scenario_text, keys);
  tree.set(values);
  YAML::Emitter out;
  out << tree.root();
  if (!out.good()) throw SweepError(std::string("cannot emit the YAML: ") + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

SweepResult run_sweep(const std::string& scenario_file, const std::vector<SweepAxis>& axes,
                      int threads, std::function<void(std::size_t, std::size_t)> progress) {
  for (const auto& a : axes)
    if (a.count < 1) throw SweepError("--vary " + a.key + ": COUNT must be >= 1");
  std::vector<std::vector<double>> points(sweep_size(axes));
  for (std::size_t k = 0; k < points.size(); ++k) points[k] = grid_values(axes, k);
  return run_points(scenario_file, axis_keys(axes), std::move(points), threads, progress);
}

std::vector<std::vector<double>> sweep_sample_values(const std::vector<SweepRange>& ranges,
                                                     const Sampling& sampling) {
  if (ranges.empty()) throw SweepError("a sample needs at least one --vary KEY=LO:HI");
  std::vector<std::vector<double>> points;
  try {
    points = unit_points(sampling, static_cast<int>(ranges.size()));
  } catch (const std::invalid_argument& e) {
    throw SweepError(std::string("--sample ") + to_string(sampling.design) + ": " + e.what());
  }
  for (auto& p : points)
    for (std::size_t a = 0; a < ranges.size(); ++a)
      p[a] = ranges[a].low + (ranges[a].high - ranges[a].low) * p[a];
  return points;
}

SweepResult run_sweep(const std::string& scenario_file, const std::vector<SweepRange>& ranges,
                      const Sampling& sampling, int threads,
                      std::function<void(std::size_t, std::size_t)> progress) {
  std::vector<std::string> keys;
  for (const auto& r : ranges) keys.push_back(r.key);
  SweepResult result =
      run_points(scenario_file, keys, sweep_sample_values(ranges, sampling), threads, progress);
  result.sampling = sampling;
  return result;
}

namespace {

SweepResult run_points(const std::string& scenario_file, const std::vector<std::string>& keys,
                       std::vector<std::vector<double>> points, int threads,
                       const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::string text = read_file(scenario_file);
  const std::size_t total = points.size();

  SweepResult result;
  result.keys = keys;
  result.rows.resize(total);

  // The file is parsed and its text checked once; a file that is not YAML, or not one mapping,
  // throws here.
  YAML::Node root;
  {
    std::string errors;
    for (const auto& d : detail::load_scenario_tree(text, scenario_file, root))
      if (d.severity == Diagnostic::Severity::error) errors += "\n" + to_string(d);
    if (!errors.empty()) throw SweepError("the scenario cannot be read:" + errors);
  }

  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(total, 1)));
  result.threads = threads;

  // One tree per worker, the first the one just checked, the others parsed here: yaml-cpp trees
  // are not shared between threads. A key path that cannot be set throws here, from point 0,
  // before anything runs (the paths are the same at every point).
  std::vector<PointTree> trees;
  trees.reserve(static_cast<std::size_t>(threads));
  trees.emplace_back(std::move(root), result.keys);
  for (int i = 1; i < threads; ++i) trees.emplace_back(text, result.keys);
  if (total > 0) {
    trees[0].set(points[0]);
    auto key_errors = axis_key_errors(trees[0].root(), scenario_file, result.keys);
    if (!key_errors.empty()) throw SweepKeyError(std::move(key_errors));
  }

  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mu;
  std::condition_variable cv;
  auto worker = [&](PointTree& tree) {
    std::unique_ptr<Simulator> simulator;  // one workspace for all the worker's points
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= total) return;
      // Each worker sets, checks and runs its own points, on its own tree, and writes only its
      // own rows.
      SweepRow r = build_and_run_point(tree, simulator, scenario_file, k, points[k]);
      r.values = points[k];
      result.rows[k] = std::move(r);
      // Only the last point wakes the calling thread, which otherwise looks at the count on a
      // timer: a wake-up per point would take a core from the workers thousands of times a
      // second.
      if (done.fetch_add(1) + 1 == total) {
        std::lock_guard<std::mutex> lock(mu);
        cv.notify_one();
      }
    }
  };

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker, std::ref(trees[i]));
  {
    std::unique_lock<std::mutex> lock(mu);
    std::size_t reported = 0;
    while (true) {
      cv.wait_for(lock, kProgressInterval, [&] { return done.load() == total; });
      const std::size_t now_done = done.load();
      const bool finished = now_done == total;
      if (progress && now_done != reported) {
        lock.unlock();
        progress(now_done, total);
        lock.lock();
      }
      reported = now_done;
      if (finished) break;
    }
  }
  for (auto& t : pool) t.join();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace

std::vector<std::string> sweep_csv_header(const std::vector<std::string>& keys) {
  std::vector<std::string> h(keys);
  h.push_back("status");
  for (const SweepColumn& c : kSweepColumns) h.emplace_back(c.name);
  h.push_back("message");
  return h;
}

std::span<const SweepMetric> sweep_metrics() { return kSweepColumns; }

const SweepMetric* find_sweep_metric(const std::string& name) {
  for (const SweepMetric& m : kSweepColumns)
    if (name == m.name) return &m;
  return nullptr;
}

void write_sweep_csv(const std::filesystem::path& path, const SweepResult& result) {
  std::ostringstream os;
  const auto header = sweep_csv_header(result.keys);
  for (std::size_t i = 0; i < header.size(); ++i) os << (i ? "," : "") << csv_field(header[i]);
  os << '\n';
  for (const auto& r : result.rows) {
    for (double v : r.values) os << csv_number(v) << ',';
    os << r.status << ',';
    for (const SweepColumn& c : kSweepColumns) {
      const std::optional<double>& v = r.*c.value;
      if (v) os << csv_number(*v);
      os << ',';
    }
    os << csv_quote(r.message) << '\n';
  }
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot create '" + tmp.string() + "'");
    const std::string s = os.str();
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write '" + tmp.string() + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ec2;
    std::filesystem::remove(tmp, ec2);
    throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + path.string() +
                             "': " + ec.message());
  }
}

}  // namespace saltus
