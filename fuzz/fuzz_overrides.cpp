// libFuzzer target: `--set` overrides. Every line of the input ("key.path=value") is one override,
// applied in order to scenarios/paper.yaml (read once, from the path COOP_PAPER_YAML given at
// build time). Same policy as fuzz_scenario: coop::ScenarioError is fine, any other exception is
// turned into a crash, and crashes, hangs, leaks and sanitizer reports surface on their own.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "coop/io/scenario.hpp"

#ifndef COOP_PAPER_YAML
#error "COOP_PAPER_YAML (path of scenarios/paper.yaml) must be defined"
#endif

namespace {

const std::string& paper_text() {
  static const std::string text = [] {
    std::ifstream in(COOP_PAPER_YAML, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "fuzz_overrides: cannot read %s\n", COOP_PAPER_YAML);
      std::abort();
    }
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
  }();
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)paper_text();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::size_t start = 0;
  while (start <= input.size()) {
    const std::size_t end = input.find('\n', start);
    if (end == std::string::npos) {
      if (start < input.size()) overrides.push_back(input.substr(start));
      break;
    }
    overrides.push_back(input.substr(start, end - start));
    start = end + 1;
  }
  try {
    (void)coop::parse_scenario(paper_text(), COOP_PAPER_YAML, overrides);
  } catch (const coop::ScenarioError&) {
    // Rejected with a proper diagnostic: fine.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_overrides: unexpected exception: %s\n", e.what());
    __builtin_trap();
  }
  return 0;
}
