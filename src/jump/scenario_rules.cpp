// The scenario's numeric rules (scenario_rules.hpp): looking one up, checking a value and the
// text of its message.
#include "scenario_rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "saltus/control/muscle_drive.hpp"
#include "saltus/jump/analysis.hpp"

namespace saltus::detail {

bool Range::contains(double v) const {
  const double x = absolute ? std::abs(v) : v;
  if (lo && (lo_open ? !(x > *lo) : !(x >= *lo))) return false;
  if (hi && (hi_open ? !(x < *hi) : !(x <= *hi))) return false;
  return true;
}

std::string Range::text() const {
  const std::string var = absolute ? "with |value| " : "";
  std::string s;
  if (lo) s += var + (lo_open ? "> " : ">= ") + fmt(*lo);
  if (hi) {
    if (!s.empty()) s += " and ";
    s += (s.empty() ? var : std::string()) + (hi_open ? "< " : "<= ") + fmt(*hi);
  }
  return s;
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  std::string s = buf;
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e);
    std::string exp = s.substr(e + 1);
    bool neg = false;
    if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) {
      neg = exp[0] == '-';
      exp.erase(0, 1);
    }
    while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
    s = mant + "e" + (neg ? "-" : "") + exp;
  }
  return s;
}

namespace {

std::string value_text(const char* what, const Range& r, std::string_view unit) {
  const std::string cond = r.text();
  std::string s = what;
  if (!cond.empty()) {
    s.append(" ").append(cond);
    if (!unit.empty()) s.append(" ").append(unit);
  } else if (!unit.empty()) {
    s.append(" in ").append(unit);
  }
  return s;
}

}  // namespace

std::string number_text(const Range& r, std::string_view unit) {
  return value_text("a number", r, unit);
}

std::string NumberRule::text() const {
  return value_text(integer ? "an integer" : "a number", range, unit);
}

const NumberRule& number_rule(std::string_view key) {
  for (const NumberRule& r : kNumberRules)
    if (r.key == key) return r;
  throw std::logic_error("no scenario rule for " + std::string(key));
}

bool satisfies(const NumberRule& rule, double v) {
  return std::isfinite(v) && rule.range.contains(v) && (!rule.integer || v == std::floor(v));
}

std::string BodyListRule::text(int n) const {
  const std::string N = std::to_string(n);
  std::string s = "a list of " + N + (triples ? " lists [roll, pitch, yaw]" : " numbers");
  if (!unit.empty()) s.append(" in ").append(unit);
  if (!what.empty()) s.append(" (").append(what).append(")");
  return s + ", one per body (N = " + N + ") in body order";
}

const BodyListRule& body_list_rule(std::string_view key) {
  for (const BodyListRule& r : kBodyListRules)
    if (r.key == key) return r;
  throw std::logic_error("no scenario list rule for " + std::string(key));
}

const BodyListRule& energise_rule(EnergiseType type) {
  for (const BodyListRule& r : kBodyListRules)
    if (r.energise == type) return r;
  throw std::logic_error("no scenario list rule for the energising type");
}

std::string pulse_ramps_error(const EnergiseSpec& e) {
  if (e.rise + e.fall <= e.width) return {};
  return "rise + fall (" + fmt(e.rise + e.fall) + " s) must not exceed the width (" + fmt(e.width) +
         " s)";
}

std::string MomentArmsRule::text(int n) const {
  const std::string N = std::to_string(n);
  return "a list of " + N + " rows, one per body (N = " + N +
         ") in body order, of P numbers, one per pair, " + N +
         " <= P <= " + std::to_string(max_pairs);
}

namespace {

/// "" if `joint` names a single-joint pair of sc, else the message that lists them.
std::string joint_name_error(const Scenario& sc, const std::string& joint) {
  if (joint_limit_index(sc, joint) >= 0) return {};
  std::string names;
  const int n = std::min(sc.model.size(), sc.control.muscles.pairs());
  for (int k = 0; k < n; ++k)
    names += (k ? ", " : "") + sc.control.muscles.names[static_cast<std::size_t>(k)];
  return "\"" + joint + "\" is not a single-joint pair (" + names + ")";
}

}  // namespace

std::string torque_table_time_error(const Eigen::VectorXd& time) {
  const Eigen::Index K = time.size();
  if (K < 2) return "needs at least two times (got " + std::to_string(K) + ")";
  if (!time.allFinite()) return "times must be finite";
  if (time(0) != 0.0) return "the first time must be 0 (the energising; got " + fmt(time(0)) + ")";
  for (Eigen::Index k = 1; k < K; ++k)
    if (!(time(k) > time(k - 1)))
      return "times must increase (" + fmt(time(k)) + " s after " + fmt(time(k - 1)) + " s)";
  if (time(K - 1) > 10.0) return "the last time must be <= 10 s (got " + fmt(time(K - 1)) + ")";
  return {};
}

std::string torque_table_column_error(const Scenario& sc, const TorqueTable& table, std::size_t j) {
  const JointTorqueColumn& column = table.joints[j];
  const Eigen::Index times = table.time.size();
  if (std::string e = joint_name_error(sc, column.joint); !e.empty()) return e;
  for (std::size_t i = 0; i < j; ++i)
    if (table.joints[i].joint == column.joint) return "\"" + column.joint + "\" has two columns";
  if (column.torque.size() != times)
    return "\"" + column.joint + "\" has " + std::to_string(column.torque.size()) +
           " torques for " + std::to_string(times) + " times";
  if (!column.torque.allFinite() || column.torque.cwiseAbs().maxCoeff() > 1e5)
    return "\"" + column.joint + "\": torques must be finite with |value| <= 1e5 N m";
  return {};
}

std::string torque_table_error(const Scenario& sc) {
  const TorqueTable& table = sc.energise.table;
  if (std::string e = torque_table_time_error(table.time); !e.empty()) return "time: " + e;
  if (table.joints.empty()) return "needs a column of torques for at least one joint";
  if (sc.energise.rise != 0.0 || sc.energise.fall != 0.0)
    return "energise.rise and energise.fall are not for a table (its rows give its ramps)";
  for (std::size_t j = 0; j < table.joints.size(); ++j)
    if (std::string e = torque_table_column_error(sc, table, j); !e.empty()) return e;
  const double last = table.time(table.time.size() - 1);
  if (sc.energise.width != last)
    return "energise.width (" + fmt(sc.energise.width) + " s) must be the table's last time (" +
           fmt(last) + " s)";
  return {};
}

std::string column_name_error(std::string_view name) {
  const auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  };
  if (name.empty()) return "a name is empty";
  if (!std::all_of(name.begin(), name.end(), allowed))
    return std::string(1, '"').append(name).append(
        "\": a name of letters, digits, '_', '-' and '.' only");
  return {};
}

std::string musculotendons_error(const Scenario& sc) {
  for (const JointMuscle& m : sc.control.musculotendons)
    if (std::string e = column_name_error(m.name); !e.empty()) return e;
  try {
    make_muscle_drive(sc.control.musculotendons, sc.model.size());
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

std::string excitation_table_error(const Scenario& sc) {
  const ExcitationTable& table = sc.energise.excitations;
  if (sc.control.musculotendons.empty()) return "needs control.musculotendons to excite";
  if (std::string e = torque_table_time_error(table.time); !e.empty()) return "time: " + e;
  if (table.muscles.empty()) return "needs a column of excitations for at least one muscle";
  if (sc.energise.rise != 0.0 || sc.energise.fall != 0.0)
    return "energise.rise and energise.fall are not for a table (its rows give its ramps)";
  for (std::size_t j = 0; j < table.muscles.size(); ++j)
    if (std::string e = excitation_column_error(sc, table, j); !e.empty()) return e;
  return {};
}

std::string excitation_column_error(const Scenario& sc, const ExcitationTable& table,
                                    std::size_t j) {
  const MuscleExcitationColumn& column = table.muscles[j];
  const auto& units = sc.control.musculotendons;
  if (std::none_of(units.begin(), units.end(),
                   [&](const JointMuscle& m) { return m.name == column.muscle; }))
    return "\"" + column.muscle + "\" is not one of control.musculotendons";
  for (std::size_t i = 0; i < j; ++i)
    if (table.muscles[i].muscle == column.muscle)
      return "\"" + column.muscle + "\" has two columns";
  if (column.excitation.size() != table.time.size())
    return "\"" + column.muscle + "\" has " + std::to_string(column.excitation.size()) +
           " excitations for " + std::to_string(table.time.size()) + " times";
  if (!column.excitation.allFinite() || column.excitation.minCoeff() < 0 ||
      column.excitation.maxCoeff() > 1)
    return "\"" + column.muscle + "\": excitations must be in [0, 1]";
  return {};
}

std::string joint_limits_error(const Scenario& sc, const NamedJointLimits& l) {
  if (std::string e = joint_name_error(sc, l.joint); !e.empty()) return e;
  const JointLimits& L = l.limits;
  if (!L.has_torque && !L.has_range) return "gives no limit";
  if (L.has_torque) {
    if (std::string e = joint_torque_limit_error(L.positive); !e.empty()) return e;
    if (std::string e = joint_torque_limit_error(L.negative); !e.empty()) return e + " (negative)";
  }
  if (L.has_range) return joint_range_limit_error(L.range);
  return "";
}

}  // namespace saltus::detail
