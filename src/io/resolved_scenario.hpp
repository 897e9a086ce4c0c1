#pragma once
// The resolved scenario: every key of a Scenario with the value in effect, walked once in the
// reader's key order and handed to a format (the YAML of scenario.yaml, the JSON object in
// summary.json). Not installed.

#include <charconv>
#include <string>
#include <string_view>

#include "saltus/jump/scenario.hpp"

namespace saltus::detail {

/// Receives the resolved scenario. `key` names the entry in a mapping and is empty for a list
/// element; a compact container is written on one line.
class ResolvedWriter {
 public:
  virtual ~ResolvedWriter() = default;
  virtual void begin_map(std::string_view key, bool compact) = 0;
  virtual void end_map() = 0;
  virtual void begin_list(std::string_view key, bool compact) = 0;
  virtual void end_list() = 0;
  /// A number as exact_number() writes it.
  virtual void number(std::string_view key, std::string_view text) = 0;
  /// One of a key's named choices (e.g. adams_bdf).
  virtual void word(std::string_view key, std::string_view text) = 0;
  /// Free text (the scenario's and the bodies' and pairs' names).
  virtual void text(std::string_view key, std::string_view text) = 0;
};

/// Walks every key of `s` into `out`. Keys that do not apply are left out: the values keys of
/// the other energise types, energise.width without a pulse, friction.mu for unbounded friction.
void write_resolved_scenario(const Scenario& s, ResolvedWriter& out);

/// The shortest text that reads back (std::from_chars) as exactly v: 0.1, 3e-11,
/// -1.1780972450961724.
inline std::string exact_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace saltus::detail
