// What the commands share: the stop flag, run selection, number lists, the Python commands.

#include "cli.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace coop::cli {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

namespace {

extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::vector<const RunSpec*> select_runs(const Scenario& sc, const std::vector<std::string>& names) {
  std::vector<const coop::RunSpec*> out;
  if (names.empty()) {
    for (const coop::RunSpec& r : sc.runs) out.push_back(&r);
    return out;
  }
  for (const std::string& n : names) {
    // --run X --run X runs X once.
    if (std::any_of(out.begin(), out.end(), [&](const coop::RunSpec* r) { return r->name == n; })) {
      continue;
    }
    const coop::RunSpec* found = nullptr;
    for (const coop::RunSpec& r : sc.runs) {
      if (r.name == n) found = &r;
    }
    if (found == nullptr) {
      std::string known;
      for (const coop::RunSpec& r : sc.runs) known += (known.empty() ? "" : ", ") + r.name;
      throw BadInput(fmt::format("{}: --run: no run named '{}' (runs: {})", sc.source, n, known));
    }
    out.push_back(found);
  }
  return out;
}

std::vector<double> parse_numbers(const std::string& text, std::string_view option,
                                  std::string_view what) {
  std::vector<double> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      throw BadInput(fmt::format("{}: expected comma-separated {}, got '{}'", option, what, text));
    }
    out.push_back(v);
    begin = end + 1;
  }
  return out;
}

// Runs `python3 -m coop.<module> DIR <options...>` (coop.plot: figures, animation, report.html;
// coop.view: the interactive view) and returns its exit code.
int python_command(const std::string& module, const std::string& dir,
                   const std::vector<std::string>& options) {
#ifdef COOP_PYTHON_EXECUTABLE
  if (!std::filesystem::is_directory(dir)) {
    throw BadInput(fmt::format("{}: no such results folder", dir));
  }
  std::string package_dir;
  if (const char* env = std::getenv("COOP_PYTHONPATH")) {
    package_dir = env;
  } else if (std::filesystem::exists(std::string(COOP_PYTHON_BUILD_DIR) + "/coop/__init__.py")) {
    package_dir = COOP_PYTHON_BUILD_DIR;
  } else {
    package_dir = COOP_PYTHON_INSTALL_DIR;
  }
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = old != nullptr && *old != '\0' ? package_dir + ":" + old : package_dir;
  ::setenv("PYTHONPATH", path.c_str(), 1);
  ::setenv("MPLBACKEND", "Agg", 0);
  std::fflush(stdout);
  std::vector<std::string> args = {COOP_PYTHON_EXECUTABLE, "-m", "coop." + module, dir};
  args.insert(args.end(), options.begin(), options.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, COOP_PYTHON_EXECUTABLE, nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error(fmt::format("cannot start {}", COOP_PYTHON_EXECUTABLE));
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) {
    throw std::runtime_error(fmt::format("the coop.{} process did not finish", module));
  }
  return WEXITSTATUS(status);
#else
  (void)dir;
  (void)options;
  throw std::runtime_error(fmt::format(
      "this coop was built without Python (COOP_BUILD_PYTHON=OFF): no coop {}", module));
#endif
}

int plot_command(const std::string& dir, bool animation, const std::string& metrics) {
  std::vector<std::string> options;
  if (!animation) options.emplace_back("--no-animation");
  if (!metrics.empty()) options.insert(options.end(), {"--metrics", metrics});
  return python_command("plot", dir, options);
}

}  // namespace coop::cli
