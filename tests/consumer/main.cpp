// Downstream consumer of an installed saltus. Extend with more public headers as they appear.
#include <cstdio>

#include <saltus/version.hpp>

int main() {
  std::printf("saltus consumer: header %s, library %s\n", saltus::kVersionString,
              saltus::version_string());
  return 0;
}
