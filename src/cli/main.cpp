// saltus command-line entry point: run, check and describe jump scenarios.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <saltus/version.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "cli/commands.hpp"

namespace {

struct Command {
  std::string_view name;
  std::string_view synopsis;  ///< after "saltus "
  std::string_view help;      ///< what it does, lines indented by 17
  int (*run)(const std::vector<std::string>&);
};

constexpr Command kCommands[] = {
    {"run", "run SCENARIO.yaml --out DIR [--paper] [--plot]",
     "simulate one jump; write DIR/trajectory.csv, DIR/summary.json and DIR/scenario.yaml\n"
     "(the resolved scenario: running it reproduces the run); --paper: print the\n"
     "paper's reported values beside the results; --plot: also render the figures\n"
     "into DIR/figures (without --plot an older DIR/figures is removed)",
     saltus::cli::run_command},
    {"check", "check SCENARIO.yaml",
     "validate a scenario without running it: every error and warning at once",
     saltus::cli::check_command},
    {"describe", "describe SCENARIO.yaml",
     "print the model, the squat and the gains that would be simulated",
     saltus::cli::describe_command},
    {"plot", "plot DIR", "render the figures of a run written by `saltus run`",
     saltus::cli::plot_command},
    {"sweep",
     "sweep SCENARIO.yaml --vary KEY=START:STOP:COUNT [--vary ...] --out DIR [--threads N]\n"
     "       [--metric NAME]\n"
     "       saltus sweep SCENARIO.yaml --sample sobol:N|lhs:N [--seed S] --vary KEY=LO:HI\n"
     "       [--vary ...] --out DIR [--threads N] [--metric NAME]",
     "run a grid of scenarios (KEY a dotted YAML path, e.g. energise.pitch_rates.0), or\n"
     "N points of a Sobol sequence or a Latin hypercube over the keys' ranges; write\n"
     "DIR/sweep.csv, and for one or two keys DIR/NAME.png, a plot or a map of that\n"
     "numeric column of sweep.csv (default foot_rise)",
     saltus::cli::sweep_command},
};

constexpr std::string_view kOptionsNote =
    "options with a value take it as --out DIR or --out=DIR; --help after a command prints its "
    "usage";
constexpr std::string_view kExitStatus =
    "exit status: 0 success, 1 simulation or output failure, 2 bad input";

/// The help text indented by `indent` spaces on every line.
void print_indented(std::FILE* out, std::string_view text, int indent) {
  std::size_t start = 0;
  while (start < text.size()) {
    const auto end = std::min(text.find('\n', start), text.size());
    std::fprintf(out, "%*s%.*s\n", indent, "", static_cast<int>(end - start), text.data() + start);
    start = end + 1;
  }
}

void print_command_usage(std::FILE* out, const Command& c) {
  std::fprintf(out, "usage: saltus %.*s\n\n", static_cast<int>(c.synopsis.size()),
               c.synopsis.data());
  print_indented(out, c.help, 2);
  std::fprintf(out, "\n%.*s\n", static_cast<int>(kExitStatus.size()), kExitStatus.data());
}

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: saltus <command> [arguments]\n\ncommands:\n");
  for (const Command& c : kCommands) {
    std::fprintf(out, "  %.*s\n", static_cast<int>(c.synopsis.size()), c.synopsis.data());
    print_indented(out, c.help, 17);
  }
  std::fprintf(out,
               "  --version      print the saltus version\n"
               "  --help         print this message\n\n%.*s\n%.*s\n",
               static_cast<int>(kOptionsNote.size()), kOptionsNote.data(),
               static_cast<int>(kExitStatus.size()), kExitStatus.data());
}

bool asks_for_help(const std::vector<std::string>& args) {
  return std::any_of(args.begin(), args.end(),
                     [](const std::string& a) { return a == "--help" || a == "-h"; });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string_view name = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (name == "--version" || name == "version") {
    std::printf("saltus %s\n", saltus::version_string());
    return 0;
  }
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return 0;
  }
  const auto* c = std::find_if(std::begin(kCommands), std::end(kCommands),
                               [&](const Command& k) { return k.name == name; });
  if (c == std::end(kCommands)) {
    std::fprintf(stderr, "saltus: unknown command '%s'\n\n", argv[1]);
    print_usage(stderr);
    return 2;
  }
  if (asks_for_help(args)) {
    print_command_usage(stdout, *c);
    return 0;
  }
  try {
    return c->run(args);
  } catch (const saltus::cli::UsageError& e) {
    std::fprintf(stderr, "saltus %s: %s\n\n", argv[1], e.what());
    print_command_usage(stderr, *c);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saltus %s: error: %s\n", argv[1], e.what());
    return 1;
  }
}
