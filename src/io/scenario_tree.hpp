#pragma once
// check_scenario() in its two steps, for callers that read one file into a YAML tree once and
// then check edited versions of it (the sweep's grid points). Not installed: yaml-cpp stays out
// of the public headers.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "saltus/io/scenario_yaml.hpp"

namespace saltus::detail {

/// The checks of check_scenario() up to the tree: size, encoding, YAML syntax, nesting depth,
/// one document, a mapping at the top level. Returns the errors; with none, the tree is in root.
std::vector<Diagnostic> load_scenario_tree(const std::string& text, const std::string& filename,
                                           YAML::Node& root);

/// The rest of check_scenario(): every key and value of the tree, then validate(). Returns every
/// error and warning; with no error and `out` not null, the Scenario is stored in *out. The tree
/// is only read. A tree whose top level is not a mapping is an error.
std::vector<Diagnostic> read_scenario_tree(const YAML::Node& root, const std::string& filename,
                                           Scenario* out = nullptr);

}  // namespace saltus::detail
