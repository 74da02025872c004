#pragma once
// A text file's contents, for tests that edit a shipped scenario before parsing it.

#include <fstream>
#include <sstream>
#include <string>

namespace coop::test {

inline std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace coop::test
