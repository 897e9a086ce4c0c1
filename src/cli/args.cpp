// Command-line options of the saltus subcommands.
#include <algorithm>

#include "cli/commands.hpp"

namespace saltus::cli {

bool Args::has(std::string_view name) const {
  return std::any_of(options.begin(), options.end(),
                     [&](const auto& o) { return o.first == name; });
}

std::vector<std::string> Args::values(std::string_view name) const {
  std::vector<std::string> out;
  for (const auto& [n, v] : options)
    if (n == name) out.push_back(v);
  return out;
}

std::string Args::value(std::string_view name) const {
  const auto all = values(name);
  if (all.size() > 1) throw UsageError(std::string(name) + " given more than once");
  return all.empty() ? std::string() : all.front();
}

Args parse_args(const std::vector<std::string>& args, std::initializer_list<OptionSpec> options) {
  Args out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 2 || a[0] != '-') {
      out.positional.push_back(a);
      continue;
    }
    // split --name=value
    const auto eq = a.find('=');
    const std::string name = a.substr(0, eq);
    const auto spec = std::find_if(options.begin(), options.end(),
                                   [&](const OptionSpec& o) { return o.name == name; });
    if (spec == options.end()) throw UsageError("unknown option " + name);
    if (!spec->takes_value) {
      if (eq != std::string::npos) throw UsageError(name + " takes no value");
      out.options.emplace_back(name, "");
    } else if (eq != std::string::npos) {
      out.options.emplace_back(name, a.substr(eq + 1));
    } else {
      if (i + 1 >= args.size()) throw UsageError(name + " needs a value");
      out.options.emplace_back(name, args[++i]);
    }
    if (spec->takes_value && out.options.back().second.empty())
      throw UsageError(name + " needs a value");
  }
  return out;
}

}  // namespace saltus::cli
