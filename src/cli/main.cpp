// saltus command-line entry point: run, check and describe jump scenarios.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <saltus/version.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "cli/commands.hpp"

namespace {

void print_usage(std::FILE* out) {
  std::fprintf(
      out,
      "usage: saltus <command> [arguments]\n"
      "\n"
      "commands:\n"
      "  run SCENARIO.yaml --out DIR [--paper] [--plot]\n"
      "                 simulate one jump; write DIR/trajectory.csv and DIR/summary.json\n"
      "                 (--paper: print the paper's reported values beside the results;\n"
      "                 --plot: also render the figures into DIR)\n"
      "  check SCENARIO.yaml\n"
      "                 validate a scenario without running it (every problem at once)\n"
      "  describe SCENARIO.yaml\n"
      "                 print the model, the squat and the gains that would be simulated\n"
      "  plot DIR       render the figures of a run written by `saltus run`\n"
      "  sweep SCENARIO.yaml --vary KEY=START:STOP:COUNT [--vary ...] --out DIR [--threads N]\n"
      "        [--metric NAME]\n"
      "                 run a grid of scenarios (KEY a dotted YAML path, e.g.\n"
      "                 energise.pitch_rates.0); write DIR/sweep.csv, and for one or two keys\n"
      "                 DIR/NAME.png, a line plot or a heat map of that numeric column of\n"
      "                 sweep.csv (default foot_rise)\n"
      "  --version      print the saltus version\n"
      "  --help         print this message\n"
      "\n"
      "exit status: 0 success, 1 simulation or output failure, 2 bad input\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string_view cmd = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (cmd == "--version" || cmd == "version") {
      std::printf("saltus %s\n", saltus::version_string());
      return 0;
    }
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      print_usage(stdout);
      return 0;
    }
    if (cmd == "run") return saltus::cli::run_command(args);
    if (cmd == "check") return saltus::cli::check_command(args);
    if (cmd == "describe") return saltus::cli::describe_command(args);
    if (cmd == "plot") return saltus::cli::plot_command(args);
    if (cmd == "sweep") return saltus::cli::sweep_command(args);
  } catch (const saltus::cli::UsageError& e) {
    std::fprintf(stderr, "saltus %s: %s\n\n", argv[1], e.what());
    print_usage(stderr);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saltus %s: error: %s\n", argv[1], e.what());
    return 1;
  }
  std::fprintf(stderr, "saltus: unknown command '%s'\n\n", argv[1]);
  print_usage(stderr);
  return 2;
}
