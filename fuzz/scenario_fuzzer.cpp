// libFuzzer target: saltus::check_scenario must never throw, crash or hang on any input.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "saltus/io/scenario_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  saltus::Scenario sc;
  try {
    (void)saltus::check_scenario(text, "fuzz.yaml", &sc);
  } catch (...) {
    std::abort();  // documented: never throws for bad input
  }
  return 0;
}
