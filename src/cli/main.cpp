// saltus command-line entry point.
#include <cstdio>
#include <string_view>

#include <saltus/version.hpp>

namespace {

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: saltus <command> ...\n"
               "\n"
               "commands:\n"
               "  --version    print the saltus version\n"
               "  --help       print this message\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string_view cmd = argv[1];
  if (cmd == "--version" || cmd == "version") {
    std::printf("saltus %s\n", saltus::version_string());
    return 0;
  }
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    print_usage(stdout);
    return 0;
  }
  std::fprintf(stderr, "saltus: unknown command '%s'\n\n", argv[1]);
  print_usage(stderr);
  return 2;
}
