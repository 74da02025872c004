// libFuzzer target: the input is a scenario file's YAML text, handed to coop::parse_scenario().
// A coop::ScenarioError is the expected outcome for bad input; any other exception is a bug and
// is turned into a crash (__builtin_trap) so that libFuzzer reports and saves the input. Crashes,
// hangs, leaks and sanitizer reports inside the loader surface on their own.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "coop/io/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)coop::parse_scenario(text, "fuzz.yaml");
  } catch (const coop::ScenarioError&) {
    // Rejected with a proper diagnostic: fine.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_scenario: unexpected exception: %s\n", e.what());
    __builtin_trap();
  }
  return 0;
}
