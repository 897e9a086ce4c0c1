#pragma once
// The subcommands of the saltus command-line tool. Each returns the process exit status:
// 0 success, 1 simulation or output failure, 2 bad input.
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace saltus::cli {

/// Wrong arguments on the command line (exit status 2, with the usage).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One option of a command: its name ("--out") and whether it takes a value.
struct OptionSpec {
  std::string_view name;
  bool takes_value = false;
};

/// A command line split into positional arguments and options, in order.
struct Args {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;  ///< name, value ("" for a flag)

  bool has(std::string_view name) const;
  /// Every value given for the option, in order.
  std::vector<std::string> values(std::string_view name) const;
  /// The option's value; UsageError if it is given more than once. Empty if absent.
  std::string value(std::string_view name) const;
};

/// Splits a command's arguments: `--name value` and `--name=value` for options with values,
/// `--name` for flags. Throws UsageError for an unknown option, a missing value, or a value
/// given to a flag.
Args parse_args(const std::vector<std::string>& args, std::initializer_list<OptionSpec> options);

int run_command(const std::vector<std::string>& args);
int check_command(const std::vector<std::string>& args);
int describe_command(const std::vector<std::string>& args);
int plot_command(const std::vector<std::string>& args);
int sweep_command(const std::vector<std::string>& args);

}  // namespace saltus::cli
