#pragma once
// Runs the coop command-line tool (COOP_CLI, defined by tests/CMakeLists.txt) and captures its
// exit code and output, for the end-to-end tests of tests/apps/.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace coop::test {

struct CliResult {
  int code;         ///< exit code, −1 if the process did not exit normally
  std::string out;  ///< stdout and stderr
};

/// `prefix coop args 2>&1` through the shell (prefix: e.g. an environment assignment or mpirun).
inline CliResult run_cli(const std::string& args, const std::string& prefix = "") {
  const std::string cmd = prefix + std::string(COOP_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace coop::test
