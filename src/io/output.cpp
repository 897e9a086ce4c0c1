#include "saltus/io/output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <iomanip>
#include <locale>
#include <ostream>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "resolved_scenario.hpp"
#include "saltus/io/columns.hpp"
#include "saltus/io/plot.hpp"
#include "saltus/io/scenario_yaml.hpp"
#include "saltus/version.hpp"

namespace saltus {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------
// Stream formatting
// ---------------------------------------------------------------------------

/// Sets classic locale, default float format and the given precision on a stream; restores the
/// caller's state on destruction.
class StreamFormat {
 public:
  StreamFormat(std::ostream& os, int precision)
      : os_(os),
        flags_(os.flags()),
        precision_(os.precision()),
        fill_(os.fill()),
        locale_(os.imbue(std::locale::classic())) {
    os_.flags(std::ios_base::dec);
    os_.precision(precision);
  }
  ~StreamFormat() {
    os_.imbue(locale_);
    os_.fill(fill_);
    os_.precision(precision_);
    os_.flags(flags_);
  }
  StreamFormat(const StreamFormat&) = delete;
  StreamFormat& operator=(const StreamFormat&) = delete;

 private:
  std::ostream& os_;
  std::ios_base::fmtflags flags_;
  std::streamsize precision_;
  char fill_;
  std::locale locale_;
};

std::string format_time(double t) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(10) << t;
  return s.str();
}

// ---------------------------------------------------------------------------
// Trajectory columns: the names and order of saltus/io/columns.hpp, each read from a Sample.
// ---------------------------------------------------------------------------

/// The shape of a trajectory of `model` with `pairs` pitch pairs and the musculotendons
/// `muscles`.
TrajectoryShape shape_for(const Model& model, int pairs, std::vector<std::string> muscles = {}) {
  if (pairs < 0 || pairs > kMaxPairs) {
    throw std::invalid_argument("trajectory_columns: pairs must be in [0, " +
                                std::to_string(kMaxPairs) + "], got " + std::to_string(pairs));
  }
  return model_shape(model, pairs, std::move(muscles));
}

/// The shape of a trajectory of the scenario's run.
TrajectoryShape shape_for(const Scenario& sc) {
  std::vector<std::string> muscles;
  for (const JointMuscle& m : sc.control.musculotendons) muscles.push_back(m.name);
  return shape_for(sc.model, sc.control.muscles.pairs(), std::move(muscles));
}

/// The number column c holds in sample s (the phase column holds none).
double value(const Sample& s, const TrajectoryColumn& c) {
  const int i = c.index, a = c.axis;
  switch (c.quantity) {
    case Quantity::time:
      return s.t;
    case Quantity::phase:
      break;
    case Quantity::foot:
      return s.U(a);
    case Quantity::com:
      return s.com(a);
    case Quantity::com_velocity:
      return s.com_v(a);
    case Quantity::pitch:
      return s.U(3 + 3 * i + 1);
    case Quantity::pitch_rate:
      return s.W(3 + 3 * i + 1);
    case Quantity::roll:
      return s.U(3 + 3 * i);
    case Quantity::yaw:
      return s.U(3 + 3 * i + 2);
    case Quantity::roll_rate:
      return s.W(3 + 3 * i);
    case Quantity::yaw_rate:
      return s.W(3 + 3 * i + 2);
    case Quantity::gamma:
      return s.gamma1(a);
    case Quantity::kinetic:
      return s.kinetic;
    case Quantity::potential:
      return s.potential;
    case Quantity::energy:
      return s.kinetic + s.potential;
    case Quantity::work:
      return s.work;
    case Quantity::ground_work:
      return s.ground_work;
    case Quantity::ground_energy:
      return s.ground_energy;
    case Quantity::dissipated:
      return s.dissipated;
    case Quantity::u_pitch:
      return s.u_pitch(i);
    case Quantity::joint_torque:
      return s.joint_torque_pitch(i);
    case Quantity::n_pitch:
      return s.link_torque(1, i);
    case Quantity::external_torque:
      return s.external_torque(a);
    case Quantity::point:
      return s.points(a, i);
    case Quantity::contact_velocity:
      return s.contact_velocity(a, i);
    case Quantity::contact_force:
      return s.contact_force(a, i);
    case Quantity::contact_state:
      break;
    case Quantity::fiber_work:
      return s.fiber_work;
    case Quantity::muscle_work:
      return s.muscle_work;
    case Quantity::excitation:
      return s.muscles[static_cast<std::size_t>(i)].excitation;
    case Quantity::activation:
      return s.muscles[static_cast<std::size_t>(i)].activation;
    case Quantity::muscle_force:
      return s.muscles[static_cast<std::size_t>(i)].force;
    case Quantity::fiber_length:
      return s.muscles[static_cast<std::size_t>(i)].fiber_length;
    case Quantity::fiber_velocity:
      return s.muscles[static_cast<std::size_t>(i)].fiber_velocity;
    case Quantity::fiber_power:
      return s.muscles[static_cast<std::size_t>(i)].fiber_power;
    case Quantity::tendon_energy:
      return s.muscles[static_cast<std::size_t>(i)].tendon_energy;
  }
  throw std::logic_error("trajectory: column '" + c.name + "' holds no number");
}

/// Whether a column holds words (the phase, the feet's points' states), not numbers.
bool word_column(const TrajectoryColumn& c) {
  return c.quantity == Quantity::phase || c.quantity == Quantity::contact_state;
}

/// The numeric columns: all but t and the words.
std::vector<TrajectoryColumn> numeric_columns(std::vector<TrajectoryColumn> layout) {
  layout.erase(std::remove_if(layout.begin(), layout.end(),
                              [](const TrajectoryColumn& c) {
                                return c.quantity == Quantity::time || word_column(c);
                              }),
               layout.end());
  return layout;
}

/// Throws OutputError unless every sample is sized for `shape` and every number that would be
/// written is finite.
void check_trajectory(const JumpResult& result, const TrajectoryShape& shape,
                      const std::vector<TrajectoryColumn>& cols) {
  for (std::size_t r = 0; r < result.trajectory.size(); ++r) {
    const Sample& s = result.trajectory[r];
    if (!std::isfinite(s.t)) {
      throw OutputError("trajectory: non-finite time t = " + format_time(s.t) + " in sample " +
                        std::to_string(r));
    }
    // Each list as long as the model (and the muscles) say.
    const auto sized = [&](const char* what, Eigen::Index got, std::size_t expected,
                           const char* of) {
      if (got == static_cast<Eigen::Index>(expected)) return;
      throw OutputError("trajectory: sample at t = " + format_time(s.t) + " has " +
                        std::to_string(got) + " " + what + ", expected " +
                        std::to_string(expected) + " (" + of + ")");
    };
    const auto n = static_cast<std::size_t>(shape.bodies);
    sized("pitch pair torques", s.u_pitch.size(), static_cast<std::size_t>(shape.pairs),
          "the muscles' pairs");
    sized("coordinates U", s.U.size(), 3 + 3 * n, "3 + 3N");
    sized("velocities W", s.W.size(), 3 + 3 * n, "3 + 3N");
    sized("link torques", s.link_torque.cols(), n, "one a body");
    sized("joint torques", s.joint_torque_pitch.size(), shape.joints.size(), "one a joint");
    sized("points", s.points.cols(), shape.points.size(), "the model's points");
    sized("foot point velocities", s.contact_velocity.cols(), shape.contact_points.size(),
          "the feet's points");
    sized("foot point forces", s.contact_force.cols(), shape.contact_points.size(),
          "the feet's points");
    sized("musculotendons", static_cast<Eigen::Index>(s.muscles.size()), shape.muscles.size(),
          "control.musculotendons");
    for (const TrajectoryColumn& c : cols) {
      const double v = value(s, c);
      if (!std::isfinite(v)) {
        throw OutputError("trajectory: non-finite value " + format_time(v) + " in column '" +
                          c.name + "' at t = " + format_time(s.t) + " (sample " +
                          std::to_string(r) + ")");
      }
    }
  }
}

// ---------------------------------------------------------------------------
// A small pretty-printing JSON emitter
// ---------------------------------------------------------------------------

/// Writes s as a JSON string literal: quotes, backslashes and control characters escaped,
/// invalid UTF-8 replaced by U+FFFD.
void write_json_string(std::ostream& os, std::string_view s) {
  static const char* const hex = "0123456789abcdef";
  os << '"';
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      switch (c) {
        case '"':
          os << "\\\"";
          break;
        case '\\':
          os << "\\\\";
          break;
        case '\b':
          os << "\\b";
          break;
        case '\f':
          os << "\\f";
          break;
        case '\n':
          os << "\\n";
          break;
        case '\r':
          os << "\\r";
          break;
        case '\t':
          os << "\\t";
          break;
        default:
          if (c < 0x20 || c == 0x7f) {
            os << "\\u00" << hex[c >> 4] << hex[c & 0xf];
          } else {
            os << static_cast<char>(c);
          }
      }
      ++i;
      continue;
    }
    // Multi-byte UTF-8: validate the lead byte, the continuation bytes and the ranges (no
    // overlong forms, no surrogates, nothing above U+10FFFF).
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xbf;  // allowed range of the second byte
    if (c >= 0xc2 && c <= 0xdf) {
      len = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    }
    bool valid = len != 0 && i + len <= s.size();
    for (std::size_t k = 1; valid && k < len; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      valid = k == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xbf);
    }
    if (valid) {
      os.write(s.data() + i, static_cast<std::streamsize>(len));
      i += len;
    } else {
      os << "\\ufffd";
      ++i;
    }
  }
  os << '"';
}

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& os) : os_(os) {}

  void begin_object() { open('{', false); }
  void end_object() { close('}'); }
  /// compact: all elements on one line ("[1, 2, 3]").
  void begin_array(bool compact) { open('[', compact); }
  void end_array() { close(']'); }

  void key(std::string_view k) {
    Frame& f = stack_.back();
    if (f.count > 0) os_ << ',';
    newline(stack_.size());
    write_json_string(os_, k);
    os_ << ": ";
    f.key = std::string(k);
    ++f.count;
  }

  void value(double v) {
    before_value();
    if (std::isfinite(v)) {
      os_ << v;
    } else {
      if (first_nonfinite_.empty()) first_nonfinite_ = path();
      os_ << "null";
    }
  }
  void value(long v) {
    before_value();
    os_ << v;
  }
  void value(bool v) {
    before_value();
    os_ << (v ? "true" : "false");
  }
  void value(std::string_view v) {
    before_value();
    write_json_string(os_, v);
  }
  void value(const char* v) { value(std::string_view(v)); }
  /// A number already formatted, written as it is.
  void raw_number(std::string_view text) {
    before_value();
    os_ << text;
  }
  void null() {
    before_value();
    os_ << "null";
  }
  void value(const std::optional<double>& v) {
    if (v) {
      value(*v);
    } else {
      null();
    }
  }
  template <typename Derived>
  void array(const Eigen::MatrixBase<Derived>& v) {
    begin_array(true);
    for (Eigen::Index i = 0; i < v.size(); ++i) value(static_cast<double>(v(i)));
    end_array();
  }

  template <typename T>
  void member(std::string_view k, const T& v) {
    key(k);
    value(v);
  }
  template <typename Derived>
  void array_member(std::string_view k, const Eigen::MatrixBase<Derived>& v) {
    key(k);
    array(v);
  }

  /// Where the first non-finite number went (e.g. "impulse.gamma_d[2]"); empty if none.
  const std::string& first_nonfinite() const { return first_nonfinite_; }

 private:
  struct Frame {
    bool object = true, compact = false;
    long count = 0;
    std::string key;  ///< last key (objects)
  };

  void newline(std::size_t depth) {
    os_ << '\n';
    for (std::size_t d = 0; d < depth; ++d) os_ << "  ";
  }

  void before_value() {
    if (stack_.empty() || stack_.back().object) return;  // root, or the key wrote the separator
    Frame& f = stack_.back();
    if (f.count > 0) os_ << ',';
    if (f.compact) {
      if (f.count > 0) os_ << ' ';
    } else {
      newline(stack_.size());
    }
    ++f.count;
  }

  void open(char c, bool compact) {
    before_value();
    os_ << c;
    stack_.push_back(Frame{c == '{', compact, 0, {}});
  }

  void close(char c) {
    const Frame f = stack_.back();
    stack_.pop_back();
    if (f.count > 0 && !f.compact) newline(stack_.size());
    os_ << c;
    if (stack_.empty()) os_ << '\n';
  }

  std::string path() const {
    std::string p;
    for (const Frame& f : stack_) {
      if (f.object) {
        if (!p.empty()) p += '.';
        p += f.key;
      } else {
        p += '[' + std::to_string(f.count - 1) + ']';
      }
    }
    return p;
  }

  std::ostream& os_;
  std::vector<Frame> stack_;
  std::string first_nonfinite_;
};

/// The resolved scenario as a JSON object: numbers exact, choices and names as strings.
class JsonResolved : public detail::ResolvedWriter {
 public:
  explicit JsonResolved(JsonWriter& w) : w_(w) {}
  void begin_map(std::string_view key, bool) override {
    at(key);
    w_.begin_object();
  }
  void end_map() override { w_.end_object(); }
  void begin_list(std::string_view key, bool compact) override {
    at(key);
    w_.begin_array(compact);
  }
  void end_list() override { w_.end_array(); }
  void number(std::string_view key, std::string_view text) override {
    at(key);
    w_.raw_number(text);
  }
  void word(std::string_view key, std::string_view text) override {
    at(key);
    w_.value(text);
  }
  void text(std::string_view key, std::string_view text) override {
    at(key);
    w_.value(text);
  }

 private:
  void at(std::string_view key) {
    if (!key.empty()) w_.key(key);
  }
  JsonWriter& w_;
};

void write_stats(JsonWriter& w, const PhaseStats& s) {
  w.member("steps", s.steps);
  w.member("rhs_evals", s.rhs_evals);
  w.member("root_evals", s.root_evals);
  w.member("jac_evals", s.jac_evals);
  w.member("error_test_failures", s.error_test_failures);
  w.member("nonlinear_failures", s.nonlinear_failures);
}

/// The figures' shape of a model: its bodies, joints, points and feet's points by name, and the
/// stick figure's segments as [body, from point, to point].
void write_shape(JsonWriter& w, const TrajectoryShape& shape) {
  const auto names = [&w](const char* key, const std::vector<std::string>& list) {
    w.key(key);
    w.begin_array(true);
    for (const std::string& n : list) w.value(n);
    w.end_array();
  };
  w.key("model");
  w.begin_object();
  names("bodies", shape.body_names);
  names("joints", shape.joints);
  names("points", shape.points);
  names("contact_points", shape.contact_points);
  w.key("segments");
  w.begin_array(false);
  for (const StickSegment& g : shape.segments) {
    w.begin_array(true);
    w.value(shape.body_names[static_cast<std::size_t>(g.body)]);
    w.value(shape.points[static_cast<std::size_t>(g.from)]);
    w.value(shape.points[static_cast<std::size_t>(g.to)]);
    w.end_array();
  }
  w.end_array();
  w.end_object();
}

/// Writes the summary JSON; returns where the first non-finite number is (empty if none).
std::string write_summary(std::ostream& os, const JumpResult& result, const Scenario& scenario) {
  const StreamFormat format(os, 12);
  const Summary& s = result.summary;
  JsonWriter w(os);
  w.begin_object();
  w.member("status", to_string(s.status));
  w.member("message", s.message);
  w.member("scenario", scenario.name);
  w.member("saltus_version", version_string());
  // The muscle pairs' names, in the order of trajectory.csv's u_pitch_1..P.
  w.key("pair_names");
  w.begin_array(true);
  const Muscles& muscles = scenario.control.muscles;
  for (int k = 0; k < muscles.pairs(); ++k) w.value(muscles.names[static_cast<std::size_t>(k)]);
  w.end_array();
  // The musculotendons' names, in the order of their trajectory columns (only where there are).
  if (!scenario.control.musculotendons.empty()) {
    w.key("musculotendons");
    w.begin_array(true);
    for (const JointMuscle& m : scenario.control.musculotendons) w.value(m.name);
    w.end_array();
  }
  // The shape the figures draw, for any body but the paper's (whose outputs stay as they were).
  const TrajectoryShape shape = model_shape(scenario.model, 0);
  if (!(shape == chain_shape(0))) write_shape(w, shape);
  w.member("energise_time", s.energise_time);
  w.member("liftoff_time", s.liftoff_time);
  w.member("apex_time", s.apex_time);
  w.member("pulse_end_time", s.pulse_end_time);
  w.member("final_time", s.final_time);
  w.member("foot_rise", s.foot_rise);
  w.member("com_apex", s.com_apex);
  w.member("jump_height", s.jump_height);
  w.member("takeoff_rise", s.takeoff_rise);
  w.member("flight_time", s.flight_time);
  w.key("com_takeoff_velocity");
  if (s.com_takeoff_velocity)
    w.array(*s.com_takeoff_velocity);
  else
    w.null();
  w.array_member("peak_contact_force", s.peak_contact_force);
  if (s.impulse) {
    const ImpulseReport& im = *s.impulse;
    w.key("impulse");
    w.begin_object();
    w.array_member("gamma_d", im.gamma_d);
    w.array_member("nd_pitch", im.nd_pitch);
    w.array_member("v1", im.v1);
    w.array_member("pitch_rates", im.pitch_rates);
    w.member("energy", im.energy);
    w.end_object();
  }
  w.key("touchdown");
  if (s.touchdown) {
    const TouchdownReport& td = *s.touchdown;
    w.begin_object();
    w.member("time", td.time);
    w.member("point", td.point);
    w.array_member("position", td.position);
    w.array_member("velocity", td.velocity);
    w.array_member("U", td.U);
    w.array_member("W", td.W);
    w.end_object();
  } else {
    w.null();
  }
  // The landing after the touchdown: its impact, its peak force, how deep and how long.
  w.key("landing");
  if (s.landing) {
    const LandingReport& l = *s.landing;
    w.begin_object();
    w.array_member("impact_impulse", l.impact_impulse);
    w.member("impact_energy_lost", l.impact_energy_lost);
    w.member("impacts", static_cast<double>(l.impacts));
    w.member("peak_gamma_z", l.peak_gamma_z);
    w.member("peak_gamma_z_bw", l.peak_gamma_z_bw);
    w.member("peak_gamma_z_after_touchdown", l.peak_gamma_z_after);
    w.member("lowest_com_z", l.lowest_com_z);
    w.member("max_knee_flexion", l.max_knee_flexion);
    w.member("time_to_rest", l.time_to_rest);
    w.end_object();
  } else {
    w.null();
  }
  // The joint limits that acted: which, when, and how far.
  w.key("joint_limits");
  w.begin_array(false);
  for (const JointLimitReport& l : s.joint_limits) {
    w.begin_object();
    w.member("joint", l.joint);
    w.member("limit", std::string(l.torque ? "torque" : "range"));
    w.member("first_time", l.first_time);
    w.member("last_time", l.last_time);
    w.member("peak", l.peak);
    w.end_object();
  }
  w.end_array();
  w.key("friction");
  w.begin_object();
  w.member("max_ratio", s.max_friction_ratio);
  w.member("ratio_above_1_time", s.friction_ratio_above_1_time);
  w.end_object();
  w.key("momentum_balance");
  w.begin_object();
  w.member("contact_impulse_z", s.contact_impulse_z);
  w.member("momentum_gain_z", s.momentum_gain_z);
  w.end_object();
  w.key("stats");
  w.begin_object();
  write_stats(w, s.stats);
  w.key("phases");
  w.begin_object();
  for (Phase p : {Phase::squat, Phase::liftoff, Phase::airborne, Phase::contact}) {
    w.key(to_string(p));
    w.begin_object();
    write_stats(w, s.phase_stats[static_cast<std::size_t>(p)]);
    w.end_object();
  }
  w.end_object();
  w.end_object();
  w.key("warnings");
  w.begin_array(false);
  for (const std::string& warning : result.warnings) w.value(warning);
  w.end_array();
  w.key("resolved_scenario");
  JsonResolved resolved(w);
  detail::write_resolved_scenario(scenario, resolved);
  const std::string nonfinite = w.first_nonfinite();
  if (!nonfinite.empty()) w.member("nonfinite", true);
  w.end_object();
  return nonfinite;
}

// ---------------------------------------------------------------------------
// Atomic file output
// ---------------------------------------------------------------------------

std::string system_message(int err) {
  return std::error_code(err, std::generic_category()).message();
}

[[noreturn]] void throw_io(const std::string& what, const fs::path& p, int err) {
  throw OutputError(what + " '" + p.string() + "': " + system_message(err));
}

/// Creates (or truncates) p and writes data to it, synced to disk.
void write_file(const fs::path& p, const std::string& data) {
  int fd;
  do {
    fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) throw_io("cannot create", p, errno);
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::write(fd, data.data() + off, data.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw_io("cannot write", p, err);
    }
    off += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    throw_io("cannot sync", p, err);
  }
  if (::close(fd) != 0) throw_io("cannot close", p, errno);
}

/// Best effort: make the renames durable.
void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

/// The header of a trajectory of this shape.
std::vector<std::string> column_names(const TrajectoryShape& shape) {
  std::vector<std::string> names;
  for (TrajectoryColumn& c : trajectory_layout(shape)) names.push_back(std::move(c.name));
  return names;
}

/// write_trajectory_csv() for a trajectory of this shape.
void write_trajectory(std::ostream& os, const JumpResult& result, const TrajectoryShape& shape) {
  const std::vector<TrajectoryColumn> layout = trajectory_layout(shape);
  const std::vector<TrajectoryColumn> cols = numeric_columns(layout);
  check_trajectory(result, shape, cols);

  const StreamFormat format(os, 10);
  for (std::size_t k = 0; k < layout.size(); ++k) os << (k ? "," : "") << layout[k].name;
  os << '\n';
  for (const Sample& s : result.trajectory) {
    os << s.t;
    for (std::size_t k = 1; k < layout.size(); ++k) {
      const TrajectoryColumn& c = layout[k];
      os << ',';
      if (c.quantity == Quantity::phase)
        os << phase_name(s, shape.contact_points);
      else if (c.quantity == Quantity::contact_state)
        os << to_string(s.contact_state[static_cast<std::size_t>(c.index)]);
      else
        os << value(s, c) + 0.0;  // + 0.0: -0 is written 0
    }
    os << '\n';
  }
}

std::atomic<unsigned long> temp_counter{0};

}  // namespace

// ---------------------------------------------------------------------------
// Public API
// ---------------------------------------------------------------------------

std::vector<std::string> trajectory_columns(const Model& model, int pairs) {
  return column_names(shape_for(model, pairs));
}

std::vector<std::string> trajectory_columns(int pairs) {
  return trajectory_columns(hemami_wyman_2012(), pairs);
}

std::vector<std::string> trajectory_columns(const Scenario& scenario) {
  return column_names(shape_for(scenario));
}

void write_trajectory_csv(std::ostream& os, const JumpResult& result, const Model& model,
                          const Muscles& muscles) {
  write_trajectory(os, result, shape_for(model, muscles.pairs()));
}

void write_trajectory_csv(std::ostream& os, const JumpResult& result, const Scenario& scenario) {
  write_trajectory(os, result, shape_for(scenario));
}

void write_summary_json(std::ostream& os, const JumpResult& result, const Scenario& scenario) {
  write_summary(os, result, scenario);
}

void write_run_outputs(const fs::path& dir, const JumpResult& result, const Scenario& scenario) {
  if (dir.empty()) throw OutputError("empty output directory path");

  // Render (and check) everything first: nothing touches the file system unless the whole
  // output is good.
  std::ostringstream csv, json;
  write_trajectory_csv(csv, result, scenario);
  const std::string nonfinite = write_summary(json, result, scenario);
  if (!nonfinite.empty()) {
    throw OutputError("summary: non-finite value at '" + nonfinite +
                      "' (final_time = " + format_time(result.summary.final_time) + ")");
  }
  if (!csv || !json) throw OutputError("formatting the outputs failed");

  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (st.type() == fs::file_type::not_found) {
    fs::create_directories(dir, ec);
    if (ec) {
      throw OutputError("cannot create output directory '" + dir.string() + "': " + ec.message());
    }
  } else if (ec) {
    throw OutputError("cannot access output directory '" + dir.string() + "': " + ec.message());
  } else if (!fs::is_directory(st)) {
    throw OutputError("output path '" + dir.string() + "' exists and is not a directory");
  }

  struct Output {
    fs::path target, temp;
    std::string data;
  };
  const std::string tag =
      std::to_string(::getpid()) + "-" + std::to_string(temp_counter.fetch_add(1));
  const auto temp_name = [&tag](const char* name) {
    // appended piecewise: GCC 12 warns falsely (-Wrestrict) about "." + std::string(...)
    std::string s(".");
    s.append(name).append(".tmp-").append(tag);
    return s;
  };
  Output outputs[3] = {
      {dir / kTrajectoryFileName, dir / temp_name(kTrajectoryFileName), std::move(csv).str()},
      {dir / kSummaryFileName, dir / temp_name(kSummaryFileName), std::move(json).str()},
      {dir / kScenarioFileName, dir / temp_name(kScenarioFileName),
       resolved_scenario_yaml(scenario)},
  };
  // An older run's figures would describe another run: moved aside before the renames, removed
  // after them.
  const fs::path figures = dir / kFiguresDirName;
  const fs::path stale_figures = dir / temp_name(kFiguresDirName);
  bool figures_moved = false;

  std::size_t renamed = 0;
  try {
    for (const Output& o : outputs) write_file(o.temp, o.data);
    if (fs::exists(fs::symlink_status(figures, ec))) {
      if (::rename(figures.c_str(), stale_figures.c_str()) != 0)
        throw_io("cannot move the older figures aside from", figures, errno);
      figures_moved = true;
    }
    for (const Output& o : outputs) {
      if (::rename(o.temp.c_str(), o.target.c_str()) != 0) {
        throw_io("cannot rename '" + o.temp.string() + "' to", o.target, errno);
      }
      ++renamed;
    }
  } catch (...) {
    for (const Output& o : outputs) ::unlink(o.temp.c_str());
    if (renamed > 0) {
      // Some targets are already new, the others still old: remove them all so that no
      // mismatched set remains (unlink never removes a directory).
      for (const Output& o : outputs) ::unlink(o.target.c_str());
      fs::remove_all(stale_figures, ec);
    } else if (figures_moved) {
      ::rename(stale_figures.c_str(), figures.c_str());
    }
    throw;
  }
  if (figures_moved) {
    fs::remove_all(stale_figures, ec);
    if (ec)
      throw OutputError("cannot remove the older figures '" + stale_figures.string() +
                        "': " + ec.message());
  }
  sync_directory(dir);
}

}  // namespace saltus
