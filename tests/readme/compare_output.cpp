/// compare_output EXPECTED PROGRAM: runs PROGRAM and checks that it exits with status 0 and
/// prints what the file EXPECTED holds. The text between numbers must match exactly; each number
/// must be printed as in EXPECTED, except that two numbers both within 1e-12 of zero (a residual,
/// or a zero printed with either sign) count as equal, since such values are rounding errors that
/// move with the instruction set. Exit status 0 when they match, 1 when not (with the first
/// difference on stderr), 2 on bad usage.

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Token {
  bool number;
  std::string text;
};

/// Splits text into numbers (as printed) and the text between them.
std::vector<Token> tokens(const std::string& text) {
  static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  std::vector<Token> out;
  auto it = std::sregex_iterator(text.begin(), text.end(), number);
  std::size_t pos = 0;
  for (; it != std::sregex_iterator(); ++it) {
    const auto at = static_cast<std::size_t>(it->position());
    if (at > pos) out.push_back({false, text.substr(pos, at - pos)});
    out.push_back({true, it->str()});
    pos = at + static_cast<std::size_t>(it->length());
  }
  if (pos < text.size()) out.push_back({false, text.substr(pos)});
  return out;
}

bool same(const Token& a, const Token& b) {
  if (a.number != b.number) return false;
  if (a.text == b.text) return true;
  if (!a.number) return false;
  constexpr double kZero = 1e-12;
  return std::abs(std::strtod(a.text.c_str(), nullptr)) <= kZero &&
         std::abs(std::strtod(b.text.c_str(), nullptr)) <= kZero;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: compare_output EXPECTED PROGRAM\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "compare_output: cannot read " << argv[1] << "\n";
    return 2;
  }
  std::stringstream expected;
  expected << in.rdbuf();

  const std::string command = std::string("'") + argv[2] + "'";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    std::cerr << "compare_output: cannot run " << argv[2] << "\n";
    return 2;
  }
  std::string actual;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    actual.append(buffer, n);
  const int status = pclose(pipe);
  std::cout << actual;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "compare_output: " << argv[2] << " did not exit with status 0\n";
    return 1;
  }

  const auto want = tokens(expected.str()), got = tokens(actual);
  for (std::size_t k = 0; k < want.size() || k < got.size(); ++k) {
    if (k < want.size() && k < got.size() && same(want[k], got[k])) continue;
    std::cerr << "compare_output: the output differs from " << argv[1] << " at \""
              << (k < got.size() ? got[k].text : "(end)") << "\", expected \""
              << (k < want.size() ? want[k].text : "(end)") << "\"\n";
    return 1;
  }
  return 0;
}
