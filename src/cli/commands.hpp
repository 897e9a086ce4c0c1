#pragma once
// The subcommands of the saltus command-line tool. Each returns the process exit status:
// 0 success, 1 simulation or output failure, 2 bad input.
#include <stdexcept>
#include <string>
#include <vector>

namespace saltus::cli {

/// Wrong arguments on the command line (exit status 2, with the usage).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

int run_command(const std::vector<std::string>& args);
int check_command(const std::vector<std::string>& args);
int describe_command(const std::vector<std::string>& args);
int plot_command(const std::vector<std::string>& args);
int sweep_command(const std::vector<std::string>& args);

}  // namespace saltus::cli
