#include "saltus/jump/result.hpp"

namespace saltus {

const char* to_string(PointState s) {
  switch (s) {
    case PointState::free:
      return "free";
    case PointState::stick:
      return "stick";
    case PointState::slide:
      return "slide";
    case PointState::pressed:
      return "pressed";
  }
  return "unknown";
}

const char* to_string(Phase p) {
  switch (p) {
    case Phase::squat:
      return "squat";
    case Phase::liftoff:
      return "liftoff";
    case Phase::airborne:
      return "airborne";
    case Phase::contact:
      return "contact";
  }
  return "unknown";
}

std::string phase_name(const Sample& s, const std::vector<std::string>& contact_points) {
  std::string name = to_string(s.phase);
  if (s.phase != Phase::contact) return name;
  char separator = ':';
  for (std::size_t c = 0; c < contact_points.size() && c < s.contact_state.size(); ++c) {
    if (s.contact_state[c] == PointState::free) continue;
    name += separator;
    name += contact_points[c];
    separator = '+';
  }
  return name;
}

const char* to_string(Status s) {
  switch (s) {
    case Status::apex:
      return "apex";
    case Status::end:
      return "end";
    case Status::slip:
      return "slip";
    case Status::fall:
      return "fall";
    case Status::no_liftoff:
      return "no_liftoff";
    case Status::touchdown:
      return "touchdown";
    case Status::contact_inconsistent:
      return "contact_inconsistent";
    case Status::contact_ambiguous:
      return "contact_ambiguous";
    case Status::rest:
      return "rest";
    case Status::error:
      return "error";
  }
  return "unknown";
}

PhaseStats& PhaseStats::operator+=(const PhaseStats& o) {
  steps += o.steps;
  rhs_evals += o.rhs_evals;
  root_evals += o.root_evals;
  jac_evals += o.jac_evals;
  error_test_failures += o.error_test_failures;
  nonlinear_failures += o.nonlinear_failures;
  return *this;
}

}  // namespace saltus
