#pragma once
// Helpers of the sweep tests: sweep files written into fresh temporary folders, file reading.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace coop::test {

inline const std::string kPaperScenario = std::string(COOP_SOURCE_DIR) + "/scenarios/paper.yaml";

/// A fresh, empty folder under the temporary directory.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("coop_sweep_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

/// A sweep file in `dir` over the paper's scenario: `body` follows the scenario line.
inline std::filesystem::path write_sweep(const std::filesystem::path& dir, const std::string& name,
                                         const std::string& body) {
  const std::filesystem::path p = dir / name;
  write_text(p, "scenario: " + kPaperScenario + "\n" + body);
  return p;
}

}  // namespace coop::test
